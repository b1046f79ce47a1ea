//! Issue 11 item 1: one test per class of bad input, run through the binary as a user meets
//! it. Every case must exit with code 1, print no panic, and name the file and the line or the
//! field (`assert_clean_failure`).

mod common;

use common::{assert_clean_failure, pamkit, stderr};
use std::path::{Path, PathBuf};

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `pamkit fit pma` on a log `log.csv` holding `text`.
fn fit_pma(dir: &Path, text: &str) -> std::process::Output {
    common::fit_text(dir, "pma", "log.csv", text)
}

/// `pamkit reference` along a move list (the linear axis's `x_m, p_mean_bar`) with `text`.
fn reference(dir: &Path, text: &str) -> std::process::Output {
    let file = write(dir, "moves.csv", text);
    pamkit(&[
        "reference",
        "--reference",
        s(&file),
        "--out",
        s(&dir.join("ref-out.csv")),
    ])
}

const MOVES_HEADER: &str = "t_s,duration_s,x_m,p_mean_bar\n";

#[test]
fn csv_missing_column() {
    let d = tempfile::tempdir().unwrap();
    let o = fit_pma(d.path(), "t_s,x_m,force_n\n0,0,0\n");
    assert_clean_failure(
        &o,
        &["log.csv", "line 1", "missing column `u_n`", "force_n"],
    );
}

#[test]
fn csv_duplicated_column() {
    let d = tempfile::tempdir().unwrap();
    let o = reference(
        d.path(),
        "t_s,duration_s,x_m,x_m,p_mean_bar\n0,0,0.1,0.2,4\n",
    );
    assert_clean_failure(
        &o,
        &[
            "moves.csv",
            "line 1",
            "`x_m` appears 2 times (columns 3 and 4)",
        ],
    );
}

#[test]
fn csv_non_numeric_and_empty_cells() {
    let d = tempfile::tempdir().unwrap();
    let o = fit_pma(d.path(), "t_s,x_m,u_n\n0,0,0\n0.001,0.0o1,0\n");
    assert_clean_failure(
        &o,
        &[
            "log.csv",
            "line 3",
            "column `x_m`",
            "`0.0o1` is not a number",
        ],
    );
    let o = fit_pma(d.path(), "t_s,x_m,u_n\n0,0,0\n0.001,,0\n");
    assert_clean_failure(&o, &["log.csv", "line 3", "empty cell"]);
}

#[test]
fn csv_nan_and_infinity() {
    let d = tempfile::tempdir().unwrap();
    for bad in ["NaN", "inf", "-infinity", "1e999"] {
        let o = fit_pma(d.path(), &format!("t_s,x_m,u_n\n0,0,0\n0.001,0,{bad}\n"));
        assert_clean_failure(&o, &["log.csv", "line 3", "column `u_n`", "not finite"]);
    }
}

#[test]
fn csv_ragged_row() {
    let d = tempfile::tempdir().unwrap();
    let o = fit_pma(d.path(), "t_s,x_m,u_n\n0,0,0\n0.001,0\n");
    assert_clean_failure(&o, &["log.csv", "line 3", "2 fields"]);
}

#[test]
fn csv_time_running_backwards_in_a_fit_log_an_input_table_and_a_move_list() {
    let d = tempfile::tempdir().unwrap();
    let o = fit_pma(d.path(), "t_s,x_m,u_n\n0,0,0\n0.002,0,0\n0.001,0,0\n");
    assert_clean_failure(&o, &["log.csv", "line 4", "time goes backwards"]);
    let input = write(
        d.path(),
        "u.csv",
        "t_s,u_l_v,u_r_v\n0,5,5\n0.2,5,5\n0.1,5,5\n",
    );
    let o = pamkit(&[
        "sim",
        "--input",
        s(&input),
        "--duration",
        "0.3",
        "--log",
        s(&d.path().join("sim.csv")),
    ]);
    assert_clean_failure(&o, &["u.csv", "line 4", "t_s must increase"]);
    let o = reference(
        d.path(),
        &format!("{MOVES_HEADER}0,0,0.1,4\n1,0.5,0.2,4\n0.5,0.5,0.1,4\n"),
    );
    assert_clean_failure(
        &o,
        &["moves.csv", "line 4", "before the previous move ends"],
    );
}

#[test]
fn csv_repeated_timestamps_are_a_counted_warning_not_an_error() {
    let d = tempfile::tempdir().unwrap();
    let mut text = String::from("t_s,x_m,u_n\n");
    for k in 0..300 {
        // Samples 100 and 200 repeat their predecessor's time, as the bench loggers do.
        let t = if k == 100 || k == 200 { k - 1 } else { k } as f64 * 1e-3;
        let x = 0.01 * (6.0 * t).sin();
        text.push_str(&format!("{t},{x},{}\n", 100.0 * x));
    }
    let o = fit_pma(d.path(), &text);
    let err = stderr(&o);
    assert!(
        err.contains("warning:") && err.contains("log.csv: 2 repeated timestamps"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn csv_empty_and_header_only_files() {
    let d = tempfile::tempdir().unwrap();
    let o = fit_pma(d.path(), "");
    assert_clean_failure(&o, &["log.csv", "line 1", "the file is empty"]);
    let o = fit_pma(d.path(), "t_s,x_m,u_n\n");
    assert_clean_failure(&o, &["log.csv", "line 2", "no data rows"]);
}

#[test]
fn csv_wrong_delimiter_is_named() {
    let d = tempfile::tempdir().unwrap();
    let o = fit_pma(d.path(), "t_s;x_m;u_n\n0;0;0\n");
    assert_clean_failure(
        &o,
        &["log.csv", "line 1", "separated by ';'", "comma-separated"],
    );
    let o = reference(d.path(), "t_s\tduration_s\tx_m\tp_mean_bar\n0\t0\t0.1\t4\n");
    assert_clean_failure(&o, &["moves.csv", "line 1", "separated by '\\t'"]);
}

#[test]
fn csv_units_that_do_not_match_the_column_name() {
    let d = tempfile::tempdir().unwrap();
    // Pascal under a `_bar` header (4 bar = 400000 Pa).
    let o = reference(
        d.path(),
        &format!("{MOVES_HEADER}0,0,0.1,400000\n1,0.5,0.2,400000\n"),
    );
    assert_clean_failure(&o, &["moves.csv", "line 2", "p_mean_bar", "look like Pa"]);
    // Millimetres under a `_m` header.
    let o = reference(d.path(), &format!("{MOVES_HEADER}0,0,100,4\n1,0.5,200,4\n"));
    assert_clean_failure(&o, &["moves.csv", "line 2", "x_m", "look like mm"]);
}

/// A rig's shown parameters with `edit` applied to the JSON value.
fn edited_rig(dir: &Path, rig: &str, edit: impl Fn(&mut serde_json::Value)) -> PathBuf {
    let o = pamkit(&["rig", "show", rig]);
    assert!(o.status.success());
    let mut v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    edit(&mut v);
    write(dir, "rig.json", &serde_json::to_string_pretty(&v).unwrap())
}

fn sim_rig(dir: &Path, rig: &str, file: &Path) -> std::process::Output {
    pamkit(&[
        "sim",
        "--rig",
        rig,
        "--rig-file",
        s(file),
        "--duration",
        "0.01",
        "--log",
        s(&dir.join("sim.csv")),
    ])
}

#[test]
fn json_unknown_fields_are_rejected_in_every_file_kind() {
    let d = tempfile::tempdir().unwrap();
    // A nested rig field (the hysteresis of the high-speed axis).
    let file = edited_rig(d.path(), "high-speed-axis", |v| {
        v["hysteresis"]["play_weight"] = 1.0.into();
    });
    let o = sim_rig(d.path(), "high-speed-axis", &file);
    assert_clean_failure(&o, &["rig.json", "line", "unknown field `play_weight`"]);
    // A law file for `pamkit eval`.
    let law = write(
        d.path(),
        "law.json",
        r#"{"degree": 1, "feedback": [{"nvars": 1, "terms": []}],
           "value": {"nvars": 1, "terms": []}, "gain": 2}"#,
    );
    let o = pamkit(&["eval", s(&law), "--x", "0.1"]);
    assert_clean_failure(&o, &["law.json", "line 2", "unknown field `gain`"]);
    // Pressure-loop settings for `pamkit synth pressure-table`.
    let settings = write(
        d.path(),
        "settings.json",
        r#"{"side": "left", "expansion_pressure_bar": 4.0, "taylor_degree": 5, "degree": 3,
           "pressure_tolerance_bar": 0.1, "position_m": [0.02, 0.29],
           "velocity_mps": [-0.4, 0.4], "grid": "11x11"}"#,
    );
    let o = pamkit(&[
        "synth",
        "pressure-table",
        "--settings",
        s(&settings),
        "--grid",
        "3x3",
        "--out",
        s(&d.path().join("t.json")),
    ]);
    assert_clean_failure(&o, &["settings.json", "line 3", "unknown field `grid`"]);
}

#[test]
fn json_physically_invalid_rig_values_name_file_and_field() {
    let d = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, f64, &[&str]); 4] = [
        ("ikerlan-arm", "tip_mass_kg", -3.0, &["tip_mass_kg", ">= 0"]),
        ("carbonell-pma", "mass_kg", 0.0, &["mass_kg", "> 0"]),
        (
            "high-speed-axis",
            "pressure_max_pa",
            5e4,
            &["pressure_max_pa", "valve.exhaust_pa = 100000"],
        ),
        (
            "linear-axis",
            "initial_pressure_pa",
            9e5,
            &["initial_pressure_pa", "valve.supply_pa = 700000"],
        ),
    ];
    for (rig, field, value, needles) in cases {
        let file = edited_rig(d.path(), rig, |v| v[field] = value.into());
        let o = sim_rig(d.path(), rig, &file);
        let mut all = vec!["rig.json"];
        all.extend_from_slice(needles);
        assert_clean_failure(&o, &all);
    }
    // Pressure limits out of order.
    let file = edited_rig(d.path(), "linear-axis", |v| {
        v["pressure_min_pa"] = 6e5.into();
        v["pressure_max_pa"] = 2e5.into();
    });
    let o = sim_rig(d.path(), "linear-axis", &file);
    assert_clean_failure(
        &o,
        &["rig.json", "pressure_max_pa", "must exceed pressure_min_pa"],
    );
}

const SYSTEM_2X1: &str = r#"{"n": 2, "m": 1,
  "f": [{"nvars": 2, "terms": [{"exp": [0, 1], "coef": 1.0}]},
        {"nvars": 2, "terms": [{"exp": [2, 0], "coef": 1.0}]}],
  "g": [[{"nvars": 2, "terms": []}], [{"nvars": 2, "terms": [{"exp": [0, 0], "coef": 1.0}]}]],
  "q": [[1.0, 0.0], [0.0, 1.0]], "r": [[1.0]]}"#;

#[test]
fn json_weights_that_are_not_definite_name_q_or_r() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("law.json");
    let cases: [(&str, &str, &[&str]); 3] = [
        (
            "[0.0, 1.0]]",
            "[0.0, -2.0]]",
            &["system.json: q`", "positive semi-definite", "-2e0"],
        ),
        (
            r#""r": [[1.0]]"#,
            r#""r": [[-1.0]]"#,
            &["r is not positive definite"],
        ),
        ("[0.0, 1.0]]", "[0.5, 1.0]]", &["q is not symmetric"]),
    ];
    for (from, to, needles) in cases {
        let sys = write(d.path(), "system.json", &SYSTEM_2X1.replace(from, to));
        let o = pamkit(&["synth", "hjb", "--system", s(&sys), "--out", s(&out)]);
        let mut all = vec!["system.json"];
        all.extend_from_slice(needles);
        assert_clean_failure(&o, &all);
    }
    assert!(!out.exists(), "no law is written on failure");
}

#[test]
fn cli_arguments_non_finite_negative_or_absurd() {
    let d = tempfile::tempdir().unwrap();
    let log = d.path().join("sim.csv");
    let sim = |extra: &[&str]| {
        let mut args = vec!["sim", "--log", s(&log)];
        args.extend_from_slice(extra);
        pamkit(&args)
    };
    assert_clean_failure(&sim(&["--duration", "nan"]), &["duration_s", "finite"]);
    assert_clean_failure(&sim(&["--duration", "inf"]), &["duration_s", "finite"]);
    assert_clean_failure(&sim(&["--duration=-1"]), &["duration_s", "> 0"]);
    assert_clean_failure(&sim(&["--sample-time-s", "0"]), &["sample_time_s", "> 0"]);
    assert_clean_failure(&sim(&["--sample-time-s=-0.001"]), &["sample_time_s"]);
    // A sample time in the wrong unit: 1e13 samples would overflow the log's allocation.
    assert_clean_failure(
        &sim(&["--sample-time-s", "1e-12", "--duration", "10"]),
        &["duration_s", "1.000e13 samples", "at most 1e8"],
    );
    assert_clean_failure(&sim(&["--amplitude", "nan"]), &["amplitude", "finite"]);
    assert!(!log.exists(), "a failed run writes no log");
    let out = d.path().join("ref.csv");
    let o = pamkit(&[
        "reference",
        "--scenario",
        "seed001",
        "--sample-time-s",
        "1e-12",
        "--out",
        s(&out),
    ]);
    assert_clean_failure(&o, &["duration_s", "at most 1e8"]);
    let o = pamkit(&[
        "fit", "pma", "--log", "x.csv", "--split", "nan", "--out", "m.json", "--report", "r.json",
    ]);
    assert_clean_failure(&o, &["x.csv"]);
    let sys = write(d.path(), "system.json", SYSTEM_2X1);
    let o = pamkit(&[
        "synth",
        "hjb",
        "--system",
        s(&sys),
        "--degree",
        "100000",
        "--out",
        s(&d.path().join("law.json")),
    ]);
    assert_clean_failure(&o, &["system.json", "degree", "monomials"]);
}

#[test]
fn the_real_bench_data_with_repeated_timestamps_still_fits() {
    let d = tempfile::tempdir().unwrap();
    // Columns force_n, pressure_kpa, time_s, phase; time_s repeats (data/README.md).
    let data = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .join("data/festo-dmsp20-static/dmsp20_30cm_isometric_test10.csv");
    let o = pamkit(&[
        "fit",
        "hysteresis",
        "--log",
        s(&data),
        "--column",
        "input=pressure_kpa",
        "--column",
        "output=force_n",
        "--out",
        s(&d.path().join("m.json")),
        "--report",
        s(&d.path().join("r.json")),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn outputs_that_cannot_be_written_leave_no_partial_file() {
    let d = tempfile::tempdir().unwrap();
    // The log's target is a non-empty folder: the rename onto it fails after the data was
    // written to the temporary file, which must be removed again.
    let busy = d.path().join("busy.csv");
    std::fs::create_dir(&busy).unwrap();
    std::fs::write(busy.join("keep"), "x").unwrap();
    let o = pamkit(&["sim", "--duration", "0.05", "--log", s(&busy)]);
    assert_clean_failure(&o, &["busy.csv"]);
    let mut left: Vec<String> = std::fs::read_dir(d.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["busy.csv"], "no temporary file may remain");
    assert_eq!(std::fs::read_to_string(busy.join("keep")).unwrap(), "x");
    // A plot that cannot be drawn (unknown extension) leaves nothing either.
    let log = d.path().join("ok.csv");
    let o = pamkit(&[
        "sim",
        "--duration",
        "0.05",
        "--log",
        s(&log),
        "--plot",
        s(&d.path().join("plot.jpg")),
    ]);
    assert_clean_failure(&o, &["plot.jpg", ".png or .svg"]);
    assert!(!d.path().join("plot.jpg").exists());
    assert!(std::fs::read_dir(d.path()).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .contains("partial")));
}
