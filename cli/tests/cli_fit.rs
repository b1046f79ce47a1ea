//! `pamkit fit` as a user runs it: the datasheet force fit and its merge into a rig file, a
//! round trip through a simulated `carbonell-pma` log with seeded measurement noise, PI/ASPI
//! on a real bench file with a split and a loop plot, the polytropic exponent and the valve
//! flow characteristic from simulated linear-axis pressure logs, and clear errors on bad logs.

mod common;

use common::{assert_clean_failure, pamkit, stderr};

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Output;

fn ok(o: Output) -> Output {
    assert!(o.status.success(), "{}", stderr(&o));
    o
}

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn data(file: &str) -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .join("data")
        .join(file)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `pamkit fit merge` of `model` into `rig`'s embedded parameters, written to `out`.
fn merge(rig: &str, model: &Path, out: &Path) {
    ok(pamkit(&[
        "fit",
        "merge",
        "--rig",
        rig,
        "--model",
        s(model),
        "--out",
        s(out),
    ]));
}

/// The linear-axis parameters as `pamkit rig show` reads them from `file`.
fn show(file: &Path) -> Value {
    let o = ok(pamkit(&[
        "rig",
        "show",
        "linear-axis",
        "--rig-file",
        s(file),
    ]));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn datasheet_force_fit_follows_the_report_contract_and_merges_into_a_rig() {
    let dir = tempfile::tempdir().unwrap();
    let (model, report) = (
        dir.path().join("force.json"),
        dir.path().join("report.json"),
    );
    let plot = dir.path().join("force.png");
    ok(pamkit(&[
        "fit",
        "force",
        "--log",
        s(&data("festo-dmsp20-datasheet-force.csv")),
        "--column",
        "p=pressure_kpa",
        "--column",
        "dl=contraction",
        "--pressure-reference",
        "gauge",
        "--nominal-length-m",
        "1.5",
        "--out",
        s(&model),
        "--report",
        s(&report),
        "--plot",
        s(&plot),
    ]));
    let r = json(&report);
    for key in [
        "kind",
        "samples",
        "nrmse",
        "fit_percent",
        "r2",
        "coefficients",
        "std_errors",
        "validation",
    ] {
        assert!(r.get(key).is_some(), "report lacks {key}");
    }
    // 46 of the 47 datasheet rows have F > 0 (the 0 kPa, 0 % row is slack).
    assert_eq!(r["samples"], 46);
    assert!(r["fit_percent"].as_f64().unwrap() > 98.0, "{r}");
    assert_eq!(r["coefficients"].as_array().unwrap().len(), 10);
    assert!(std::fs::metadata(&plot).unwrap().len() > 1000);
    let rig = dir.path().join("rig.json");
    merge("linear-axis", &model, &rig);
    let params = show(&rig);
    assert_eq!(params["muscle"]["force_n"], json(&model)["force_n"]);
}

/// Seeded N(0, 1) samples (64-bit LCG and Box-Muller).
struct Lcg(u64);
impl Lcg {
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

#[test]
fn pma_round_trip_recovers_the_rig_coefficients_within_three_standard_errors() {
    let dir = tempfile::tempdir().unwrap();
    let sim = dir.path().join("sim.csv");
    ok(pamkit(&[
        "sim",
        "--rig",
        "carbonell-pma",
        "--input",
        "sine",
        "--amplitude",
        "500",
        "--frequency-hz",
        "1",
        "--duration",
        "10",
        "--log",
        s(&sim),
    ]));
    // 5 N of white measurement noise on the input (seeded): it dominates the rig's own
    // 0.1 N disturbance, so the residual is close to white and the standard errors apply.
    let text = std::fs::read_to_string(&sim).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let u_col = header.split(',').position(|c| c == "u_n").unwrap();
    let mut rng = Lcg(42);
    let mut noisy = format!("{header}\n");
    for line in lines {
        let mut cells: Vec<String> = line.split(',').map(String::from).collect();
        let u: f64 = cells[u_col].parse().unwrap();
        cells[u_col] = format!("{}", u + 5.0 * rng.normal());
        noisy.push_str(&cells.join(","));
        noisy.push('\n');
    }
    let log = dir.path().join("noisy.csv");
    std::fs::write(&log, noisy).unwrap();
    let (model, r) = fit_ok(dir.path(), "pma", &log);
    let truth: Value =
        serde_json::from_slice(&ok(pamkit(&["rig", "show", "carbonell-pma"])).stdout).unwrap();
    let names = r["coefficient_names"].as_array().unwrap();
    for (j, name) in names.iter().enumerate() {
        let name = name.as_str().unwrap();
        let (field, index) = match name.split_once('[') {
            Some((f, i)) => (f, Some(i.trim_end_matches(']').parse::<usize>().unwrap())),
            None => (name, None),
        };
        let expected = match index {
            Some(i) => truth[field][i].as_f64().unwrap(),
            None => truth[field].as_f64().unwrap(),
        };
        let (got, se) = (
            r["coefficients"][j].as_f64().unwrap(),
            r["std_errors"][j].as_f64().unwrap(),
        );
        assert!(
            (got - expected).abs() <= 3.0 * se,
            "{name}: {got} vs {expected} (se {se})"
        );
    }
    // The fitted model plugs into the rig.
    let rig = dir.path().join("rig.json");
    merge("carbonell-pma", &model, &rig);
    ok(pamkit(&[
        "rig",
        "show",
        "carbonell-pma",
        "--rig-file",
        s(&rig),
    ]));
}

#[test]
fn hysteresis_and_aspi_fit_a_real_bench_file_with_a_split_and_a_loop_plot() {
    let dir = tempfile::tempdir().unwrap();
    let log = data("festo-dmsp20-static/dmsp20_30cm_isometric_test10.csv");
    for kind in ["hysteresis", "aspi"] {
        let (model, report) = (
            dir.path().join(format!("{kind}.json")),
            dir.path().join(format!("{kind}-r.json")),
        );
        let plot = dir.path().join(format!("{kind}.png"));
        ok(pamkit(&[
            "fit",
            kind,
            "--log",
            s(&log),
            "--column",
            "input=pressure_kpa",
            "--column",
            "output=force_n",
            "--split",
            "0.7",
            "--out",
            s(&model),
            "--report",
            s(&report),
            "--plot",
            s(&plot),
        ]));
        let r = json(&report);
        assert_eq!(r["samples"], 20300);
        assert_eq!(r["validation"]["samples"], 8700);
        assert!(r["fit_percent"].as_f64().unwrap() > 95.0, "{kind}: {r}");
        let kkt = &r["solver"]["kkt"];
        assert!(kkt["dual"].as_f64().unwrap() < 1e-6, "{kind}: {kkt}");
        assert!(std::fs::metadata(&plot).unwrap().len() > 1000);
        // The rig's hysteresis is driven by contraction, not pressure: merging says so.
        let out = dir.path().join("rig.json");
        let o = pamkit(&[
            "fit",
            "merge",
            "--rig",
            "high-speed-axis",
            "--model",
            s(&model),
            "--out",
            s(&out),
        ]);
        assert_clean_failure(&o, &["contraction in m", "pressure_kpa"]);
        assert!(!out.exists());
    }
    let inverse = &json(&dir.path().join("hysteresis.json"))["inverse"];
    assert!(
        inverse["thresholds"].is_array(),
        "PI model has an inverse: {inverse}"
    );
}

/// Runs `pamkit fit KIND --log LOG` writing into `dir`; the model path and the report.
fn fit_ok(dir: &Path, kind: &str, log: &Path) -> (PathBuf, Value) {
    let model = dir.join(format!("{kind}.json"));
    let report = dir.join(format!("{kind}-report.json"));
    ok(pamkit(&[
        "fit",
        kind,
        "--log",
        s(log),
        "--out",
        s(&model),
        "--report",
        s(&report),
    ]));
    (model, json(&report))
}

fn fit_log(dir: &Path, kind: &str, text: &str) -> Output {
    common::fit_text(dir, kind, "bad.csv", text)
}

#[test]
fn bad_logs_are_clear_errors_with_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = fit_log(d, "force", "dl_m,p_bar,f_n\n0,1,2\n");
    assert_clean_failure(&o, &["bad.csv", "line 1", "missing column `force_n`"]);
    let o = fit_log(d, "pma", "t_s,x_m,u_n\n0,0,0\n0.001,NaN,0\n");
    assert_clean_failure(&o, &["bad.csv", "line 3", "not finite"]);
    let o = fit_log(d, "pma", "t_s,x_m,u_n\n0,0,0\n0.002,0,0\n0.001,0,0\n");
    assert_clean_failure(&o, &["bad.csv", "line 4", "time goes backwards"]);
    let o = fit_log(d, "force", "dl_m,p_bar,force_n\n0,2,10\n0.01,3,20\n");
    assert_clean_failure(
        &o,
        &["bad.csv", "line 3", "cannot determine 10 coefficients"],
    );
    // Repeated timestamps are a counted warning, not an error.
    let mut text = String::from("t_s,x_m,u_n\n");
    for k in 0..200 {
        let t = if k == 50 { 49.0 } else { k as f64 } * 1e-3;
        let x = 0.01 * (6.0 * t).sin();
        text.push_str(&format!("{t},{x},{}\n", 100.0 * x));
    }
    let o = fit_log(d, "pma", &text);
    assert!(
        stderr(&o).contains("1 repeated timestamps"),
        "{}",
        stderr(&o)
    );
    assert!(!stderr(&o).contains("panicked"));
}

#[test]
fn pressure_fit_recovers_the_polytropic_exponent_of_a_simulated_linear_axis() {
    let dir = tempfile::tempdir().unwrap();
    let sim = dir.path().join("sim.csv");
    simulate_linear_axis(None, &sim);
    let log = dir.path().join("pressure.csv");
    pressure_log(&sim, &log, false, None);
    let (model, _) = fit_ok(dir.path(), "pressure", &log);
    let n = json(&model)["polytropic_exponent"].as_f64().unwrap();
    // The rig simulates n = 1.26 (seed 001 section 2.1); differentiation bias stays below 1e-3.
    assert!((n - 1.26).abs() < 1e-3, "n = {n}");
    let rig = dir.path().join("rig.json");
    merge("linear-axis", &model, &rig);
    let shown: Value = show(&rig);
    assert_eq!(shown["gas"]["polytropic_exponent"].as_f64().unwrap(), n);
}

/// 5 s of the linear axis (default or `rig_file` parameters) under the sine input, logged to
/// `log`.
fn simulate_linear_axis(rig_file: Option<&Path>, log: &Path) {
    let mut args = vec![
        "sim",
        "--rig",
        "linear-axis",
        "--input",
        "sine",
        "--duration",
        "5",
    ];
    if let Some(file) = rig_file {
        args.extend(["--rig-file", s(file)]);
    }
    args.extend(["--log", s(log)]);
    ok(pamkit(&args));
}

/// A `pamkit fit pressure` log of the left muscle from a linear-axis `sim` log (its contraction
/// is the carriage position, seed 001: dl_l = x), optionally with the valve command and with
/// seeded Gaussian noise `(seed, sigma)` on the mass flow.
fn pressure_log(sim: &Path, out: &Path, command: bool, noise: Option<(u64, f64)>) {
    let text = std::fs::read_to_string(sim).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|c| *c == name).unwrap();
    let mut picks = vec![col("t_s"), col("p_l_bar"), col("x_m"), col("mdot_l_kgps")];
    let mut text = String::from("t_s,p_bar,dl_m,mdot_kgps");
    if command {
        picks.push(col("u_l_v"));
        text.push_str(",u_v");
    }
    text.push('\n');
    let (mut rng, sigma) = noise.map_or((Lcg(0), 0.0), |(seed, sd)| (Lcg(seed), sd));
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let mut row: Vec<String> = picks.iter().map(|&j| cells[j].to_string()).collect();
        let mdot: f64 = row[3].parse().unwrap();
        row[3] = format!("{}", mdot + sigma * rng.normal());
        text.push_str(&row.join(","));
        text.push('\n');
    }
    std::fs::write(out, text).unwrap();
}

#[test]
fn valve_flow_round_trip_recovers_conductance_and_critical_ratio_within_three_standard_errors() {
    // A linear-axis rig with a valve unlike the default (550 l/min, b = 0.42), simulated, with
    // 2e-5 kg/s of seeded noise on the logged flow (about 4 % of its range).
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = d.join("base.json");
    let mut rig: Value =
        serde_json::from_slice(&ok(pamkit(&["rig", "show", "linear-axis"])).stdout).unwrap();
    rig["valve"]["nominal_flow_l_per_min"] = 550.0.into();
    rig["valve"]["critical_pressure_ratio"] = 0.42.into();
    std::fs::write(&base, rig.to_string()).unwrap();
    let sim = d.join("sim.csv");
    simulate_linear_axis(Some(&base), &sim);
    let log = d.join("pressure.csv");
    pressure_log(&sim, &log, true, Some((11, 2e-5)));
    let (model, report) = (d.join("m.json"), d.join("r.json"));
    ok(pamkit(&[
        "fit",
        "pressure",
        "--log",
        s(&log),
        "--rig-file",
        s(&base),
        "--out",
        s(&model),
        "--report",
        s(&report),
        "--plot",
        s(&d.join("valve.png")),
    ]));
    let r = json(&report);
    assert_eq!(r["solver"]["valve"]["status"], "converged");
    assert!(
        r["solver"]["valve"]["metrics"]["fit_percent"]
            .as_f64()
            .unwrap()
            > 90.0
    );
    // The conductance of the true valve, from the rig's own ISO 6358 conversion.
    let truth_c = pamkit::plant::valve::ValveParams {
        nominal_flow_l_per_min: 550.0,
        critical_pressure_ratio: 0.42,
        ..Default::default()
    }
    .conductance();
    for (j, truth) in [(1, truth_c), (2, 0.42)] {
        let (got, se) = (
            r["coefficients"][j].as_f64().unwrap(),
            r["std_errors"][j].as_f64().unwrap(),
        );
        assert!(
            se > 0.0 && (got - truth).abs() <= 3.0 * se,
            "{}: {got} vs {truth} (se {se})",
            r["coefficient_names"][j]
        );
    }
    // Merged into the default rig, the valve takes the fitted nominal flow and ratio.
    let merged = d.join("rig.json");
    merge("linear-axis", &model, &merged);
    let shown: Value = show(&merged);
    let m = json(&model);
    assert_eq!(
        shown["valve"]["critical_pressure_ratio"],
        m["valve"]["critical_pressure_ratio"]
    );
    let q = shown["valve"]["nominal_flow_l_per_min"].as_f64().unwrap();
    assert!((q - 550.0).abs() < 0.01 * 550.0, "nominal flow {q}");
    // A renamed command column that the log lacks is an error, not silently skipped.
    let o = pamkit(&[
        "fit",
        "pressure",
        "--log",
        s(&log),
        "--column",
        "u=u_missing_v",
        "--out",
        s(&model),
        "--report",
        s(&report),
    ]);
    assert_clean_failure(
        &o,
        &["pressure.csv", "line 1", "missing column `u_missing_v`"],
    );
}

#[test]
fn volume_product_fit_round_trip_is_within_three_standard_errors() {
    // V = (a0 + a1 dl + a2 dl^2 + a3 dl^3)(1 + b1 p_gauge), the seed 001 eq. 2 degrees, with
    // 1e-7 m^3 of seeded noise; pressures logged absolute in bar as the rigs log them.
    let (a, b1) = ([4.0e-4, 1.5e-3, -4.0e-3, -2.0e-2], 2.0e-8);
    let mut rng = Lcg(7);
    let mut text = String::from("dl_m,p_bar,volume_m3\n");
    for i in 0..40 {
        for k in 0..25 {
            let dl = 0.005 * i as f64;
            let p_gauge = 25_000.0 * k as f64;
            let v = (a[0] + dl * (a[1] + dl * (a[2] + dl * a[3]))) * (1.0 + b1 * p_gauge);
            let p_bar = (p_gauge + 1e5) * 1e-5;
            text.push_str(&format!("{dl},{p_bar},{}\n", v + 1e-7 * rng.normal()));
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("volume.csv");
    std::fs::write(&log, text).unwrap();
    let (model, r) = fit_ok(dir.path(), "volume", &log);
    assert_eq!(r["solver"]["gauss_newton"]["status"], "converged");
    let truth = [a[0], a[1], a[2], a[3], b1];
    for (j, t) in truth.iter().enumerate() {
        let (got, se) = (
            r["coefficients"][j].as_f64().unwrap(),
            r["std_errors"][j].as_f64().unwrap(),
        );
        assert!(
            (got - t).abs() <= 3.0 * se,
            "{}: {got} vs {t} (se {se})",
            r["coefficient_names"][j]
        );
    }
    let rig = dir.path().join("rig.json");
    merge("ikerlan-arm", &model, &rig);
}

#[test]
fn a_validation_log_without_the_training_logs_valve_command_is_an_error_not_a_panic() {
    // Regression: the valve validation indexed the command column of the validation log
    // without checking that it had one.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sim = d.join("sim.csv");
    simulate_linear_axis(None, &sim);
    let (with_u, without_u) = (d.join("train.csv"), d.join("validate.csv"));
    pressure_log(&sim, &with_u, true, None);
    pressure_log(&sim, &without_u, false, None);
    let out = d.join("m.json");
    let o = pamkit(&[
        "fit",
        "pressure",
        "--log",
        s(&with_u),
        "--validate",
        s(&without_u),
        "--rig",
        "linear-axis",
        "--out",
        s(&out),
        "--report",
        s(&d.join("r.json")),
    ]);
    assert_clean_failure(&o, &["validate.csv", "line 1", "missing column `u_v`"]);
    assert!(!out.exists());
}
