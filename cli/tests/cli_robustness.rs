//! `pamkit robustness` (issue 23): the sampler against a known covariance, one zero-spread
//! sample against `pamkit sim`, the shards merged against the single run, failures counted
//! instead of aborting, and bad spreads and covariances as errors naming the field and file.
//! Short runs (`--duration`, a few samples) keep the debug build quick.

mod common;

use common::{assert_clean_failure, pamkit, stderr};
use pamkit::robustness::mvn::MultivariateNormal;
use pamkit::robustness::rng::sample_rng;
use serde_json::Value;
use std::path::Path;

fn read(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
// The index loops read as the formulas of the sample moments.
#[allow(clippy::needless_range_loop)]
fn samples_reproduce_a_known_mean_and_covariance() {
    // A correlated covariance with scales 1e-6 to 1e4 (as a force fit's coefficients), and a
    // singular one (the third variable is the sum of the first two).
    let sd = [1e-6, 1.0, 1e4];
    let rho = [[1.0, 0.6, -0.3], [0.6, 1.0, 0.2], [-0.3, 0.2, 1.0]];
    let full: Vec<Vec<f64>> = (0..3)
        .map(|i| (0..3).map(|j| rho[i][j] * sd[i] * sd[j]).collect())
        .collect();
    let singular = vec![
        vec![4.0, 1.0, 5.0],
        vec![1.0, 9.0, 10.0],
        vec![5.0, 10.0, 15.0],
    ];
    let n = 20_000u64;
    for (c, mean) in [(full, [1e-3, -2.0, 5e4]), (singular, [0.0, 1.0, 2.0])] {
        let mvn = MultivariateNormal::new(mean.to_vec(), &c, "test").unwrap();
        let draws: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let z = sample_rng(42, i).normals(3);
                let mut x = [0.0; 3];
                mvn.transform(&z, &mut x);
                x
            })
            .collect();
        let m: Vec<f64> = (0..3)
            .map(|k| draws.iter().map(|d| d[k]).sum::<f64>() / n as f64)
            .collect();
        for k in 0..3 {
            // Four standard errors of the mean.
            let se = (c[k][k] / n as f64).sqrt();
            assert!(
                (m[k] - mean[k]).abs() <= 4.0 * se,
                "mean {k}: {} vs {}",
                m[k],
                mean[k]
            );
        }
        for i in 0..3 {
            for j in 0..3 {
                let cov = draws
                    .iter()
                    .map(|d| (d[i] - m[i]) * (d[j] - m[j]))
                    .sum::<f64>()
                    / (n - 1) as f64;
                // Standard error of a normal sample covariance: sqrt((s_ii s_jj + s_ij^2) / n).
                let se = ((c[i][i] * c[j][j] + c[i][j] * c[i][j]) / n as f64).sqrt();
                assert!(
                    (cov - c[i][j]).abs() <= 4.0 * se,
                    "cov {i}{j}: {cov} vs {}",
                    c[i][j]
                );
            }
        }
    }
}

/// `pamkit robustness` on the single muscle (cheap: seed 000's backstepping) into `out`.
fn pma_sweep(out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "robustness",
        "--rig",
        "carbonell-pma",
        "--scenario",
        "seed000",
        "--controller",
        "backstepping",
        "--out",
        s(out),
    ];
    args.extend_from_slice(extra);
    pamkit(&args)
}

#[test]
fn shards_merged_equal_the_single_run_whatever_the_threads() {
    let dir = tempfile::tempdir().unwrap();
    let single = dir.path().join("single");
    let sweep = ["--duration", "0.5", "--seed", "7", "--samples", "7"];
    let spreads: Vec<&str> = "--spread mass_kg=5 --spread damping_inflation.0=10"
        .split(' ')
        .collect();
    let run =
        |out: &Path, extra: &[&str]| pma_sweep(out, &[&sweep[..], &spreads[..], extra].concat());
    let o = run(&single, &["--threads", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut shards = Vec::new();
    for k in 1..=3 {
        let out = dir.path().join(format!("shard{k}"));
        let shard = format!("{k}/3");
        let o = run(&out, &["--shard", &shard, "--threads", "1"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let r = read(&out.join("robustness.json"));
        let indices: Vec<u64> = r["rows"]
            .as_array()
            .unwrap()
            .iter()
            .map(|row| row["index"].as_u64().unwrap())
            .collect();
        let expected: Vec<u64> = (0..7).filter(|i| i % 3 == k - 1).collect();
        assert_eq!(indices, expected, "shard {k}/3");
        shards.push(out.join("robustness.json"));
    }
    let merged = dir.path().join("merged");
    // Given out of order: the merge sorts the samples by index.
    let o = pamkit(&[
        "robustness",
        "merge",
        s(&shards[2]),
        s(&shards[0]),
        s(&shards[1]),
        "--out",
        s(&merged),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let a = read(&single.join("robustness.json"));
    let b = read(&merged.join("robustness.json"));
    assert_eq!(a, b);
    assert_eq!(a["samples"], 7);
    assert_eq!(
        std::fs::read_to_string(single.join("samples.csv")).unwrap(),
        std::fs::read_to_string(merged.join("samples.csv")).unwrap()
    );
    // The draws vary, and the statistics come from the rows.
    let rows = a["rows"].as_array().unwrap();
    let masses: Vec<f64> = rows
        .iter()
        .map(|r| r["parameters"][0].as_f64().unwrap())
        .collect();
    assert!(masses.windows(2).all(|w| w[0] != w[1]), "{masses:?}");
    let e: Vec<f64> = rows
        .iter()
        .map(|r| {
            r["figures"]["tracking.position_max_abs_m"]
                .as_f64()
                .unwrap()
        })
        .collect();
    let max = e.iter().copied().fold(f64::MIN, f64::max);
    let stats = &a["figures"]["tracking.position_max_abs_m"];
    assert_eq!(stats["max"].as_f64().unwrap(), max);
    let mean = e.iter().sum::<f64>() / e.len() as f64;
    assert!((stats["mean"].as_f64().unwrap() - mean).abs() <= 1e-15 * max);
    // A missing or repeated shard is an error naming it.
    let merge =
        |a: &Path, b: &Path| pamkit(&["robustness", "merge", s(a), s(b), "--out", s(&merged)]);
    assert_clean_failure(&merge(&shards[0], &shards[1]), &["shard 3/3 is missing"]);
    assert_clean_failure(&merge(&shards[0], &shards[0]), &["shard 1/3 is also"]);
}

#[test]
fn invalid_samples_are_failures_with_their_reason_and_the_sweep_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("wide");
    // One sigma of 100 % draws a non-positive mass for about one sample in six.
    let wide: Vec<&str> = "--duration 0.2 --samples 24 --spread mass_kg=100"
        .split(' ')
        .collect();
    let o = pma_sweep(&out, &wide);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = read(&out.join("robustness.json"));
    let rows = r["rows"].as_array().unwrap();
    let bad: Vec<u64> = rows
        .iter()
        .filter(|row| row["parameters"][0].as_f64().unwrap() <= 0.0)
        .map(|row| row["index"].as_u64().unwrap())
        .collect();
    assert!(!bad.is_empty(), "no non-positive mass drawn in 24 samples");
    let failures = r["failures"].as_array().unwrap();
    let failed: Vec<u64> = failures
        .iter()
        .map(|f| f["index"].as_u64().unwrap())
        .collect();
    assert_eq!(failed, bad);
    for f in failures {
        assert!(f["reason"].as_str().unwrap().contains("mass_kg"), "{f}");
    }
    assert_eq!(
        r["figures"]["tracking.position_max_abs_m"]["samples"],
        24 - bad.len()
    );
    let csv = std::fs::read_to_string(out.join("samples.csv")).unwrap();
    assert_eq!(
        csv.lines().filter(|l| l.contains(",failed,")).count(),
        bad.len()
    );
}

#[test]
fn one_zero_spread_sample_equals_pamkit_sim() {
    let dir = tempfile::tempdir().unwrap();
    let summary = dir.path().join("summary.json");
    let common: Vec<&str> =
        "--rig linear-axis --scenario seed001-mismatch --controller nmpc-hjb --duration 0.5"
            .split(' ')
            .collect();
    let mut sim = vec!["sim", "--summary", s(&summary)];
    sim.extend_from_slice(&common);
    let o = pamkit(&sim);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("one");
    let mut rob = vec![
        "robustness",
        "--samples",
        "1",
        "--spread",
        "carriage_mass_kg=0",
        "--out",
        s(&out),
    ];
    rob.extend_from_slice(&common);
    let o = pamkit(&rob);
    assert!(o.status.success(), "{}", stderr(&o));
    let sim = read(&summary);
    let r = read(&out.join("robustness.json"));
    let f = &r["rows"][0]["figures"];
    assert_eq!(r["rows"][0]["parameters"][0], 30.0);
    let pairs = [
        (
            "tracking.position_max_abs_m",
            &sim["tracking"]["position_max_abs_m"],
        ),
        (
            "tracking.position_rms_m",
            &sim["tracking"]["position_rms_m"],
        ),
        (
            "tracking.mean_pressure_max_abs_bar",
            &sim["tracking"]["mean_pressure_max_abs_bar"],
        ),
        (
            "phases.max_error_moving_m",
            &sim["phases"]["max_error_moving_m"],
        ),
        (
            "phases.steady_state_error_m",
            &sim["phases"]["steady_state_error_m"],
        ),
        ("phases.rms_error_m", &sim["phases"]["rms_error_m"]),
        ("phases.peak_estimate_n", &sim["phases"]["peak_estimate_n"]),
        ("effort.input_hf_rms", &sim["effort"]["input_hf_rms"]),
        (
            "effort.input_mean_abs_rate",
            &sim["effort"]["input_mean_abs_rate"],
        ),
        (
            "effort.saturated_fraction",
            &sim["effort"]["saturated_fraction"],
        ),
        ("failed_steps", &sim["failed_steps"]),
        ("solver.failures", &sim["solver"]["failures"]),
    ];
    for (name, expected) in pairs {
        assert_eq!(f[name].as_f64(), expected.as_f64(), "{name}");
    }
    assert_eq!(f.as_object().unwrap().len(), pairs.len(), "{f}");
    assert_eq!(r["failures"].as_array().unwrap().len(), 0);
    for png in ["moving-error.png", "effort.png", "worst-fig4.png"] {
        assert!(out.join(png).metadata().unwrap().len() > 1000, "{png}");
    }
}

#[test]
fn bad_spreads_and_covariances_are_errors_naming_the_field_and_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let rob = |extra: &[&str]| {
        let base = [
            "robustness",
            "--scenario",
            "seed001",
            "--controller",
            "nmpc-hjb",
        ];
        pamkit(&[&base[..], extra, &["--out", s(&out)]].concat())
    };
    for (spread, needle) in [
        ("carriage_mas_kg=5", "spread carriage_mas_kg"),
        ("friction.coulomb=-5", "spread friction.coulomb"),
        ("friction.coulomb=NaN", "spread friction.coulomb"),
        ("muscle.nominal_length_m", "FIELD=PERCENT"),
    ] {
        let o = rob(&["--spread", spread]);
        assert_clean_failure(&o, &[needle]);
    }
    // A force fit of the embedded datasheet, then its report's covariance spoiled.
    let model = dir.path().join("force.json");
    let report = dir.path().join("force-report.json");
    let data = concat!(
        concat!(env!("CARGO_MANIFEST_DIR"), "/.."),
        "/data/festo-dmsp20-datasheet-force.csv"
    );
    let fit_args = "--column dl=contraction --column p=pressure_kpa --pressure-reference gauge \
                    --nominal-length-m 1.5";
    let mut args = vec![
        "fit",
        "force",
        "--log",
        data,
        "--out",
        s(&model),
        "--report",
        s(&report),
    ];
    args.extend(fit_args.split_whitespace());
    let o = pamkit(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let fit = read(&report);
    assert_eq!(fit["covariance"].as_array().unwrap().len(), 10);
    let spoiled = |edit: &dyn Fn(&mut Value), needles: &[&str]| {
        let mut r = fit.clone();
        edit(&mut r);
        let path = dir.path().join("spoiled.json");
        std::fs::write(&path, r.to_string()).unwrap();
        let o = rob(&["--model", s(&model), "--report", s(&path)]);
        let mut all = vec!["spoiled.json"];
        all.extend_from_slice(needles);
        assert_clean_failure(&o, &all);
    };
    // Not positive semi-definite: a variance made negative, or the first two coefficients
    // given a correlation above one.
    spoiled(
        &|r| r["covariance"][1][1] = Value::from(-1.0),
        &["covariance", ">= 0"],
    );
    spoiled(
        &|r| {
            let (a, b) = (
                r["covariance"][0][0].as_f64().unwrap(),
                r["covariance"][1][1].as_f64().unwrap(),
            );
            let c = Value::from(2.0 * (a * b).sqrt());
            r["covariance"][0][1] = c.clone();
            r["covariance"][1][0] = c;
        },
        &["covariance", "not positive semi-definite"],
    );
    spoiled(
        &|r| {
            r["covariance"].as_array_mut().unwrap().pop();
        },
        &["covariance", "10 x 10"],
    );
    spoiled(
        &|r| r["covariance"] = Value::Null,
        &["covariance", "missing"],
    );
    spoiled(
        &|r| r["coefficient_names"][2] = Value::from("x^2"),
        &["coefficient_names[2]"],
    );
    spoiled(
        &|r| r["coefficients"][0] = Value::from(1.0),
        &["different fits"],
    );
}

/// `--plant-file`: the samples are drawn about the plant file while the controller keeps the
/// rig file's model; the rig file itself as the plant is the sweep without it, a heavier
/// plant moves every figure, and the report records the file (issue 29).
#[test]
fn plant_file_draws_the_samples_about_another_plant() {
    let dir = tempfile::tempdir().unwrap();
    let shown = pamkit(&["rig", "show", "carbonell-pma"]);
    let nominal = dir.path().join("nominal.json");
    std::fs::write(&nominal, &shown.stdout).unwrap();
    let mut heavy: Value = serde_json::from_slice(&shown.stdout).unwrap();
    heavy["mass_kg"] = serde_json::json!(6.0);
    let heavy_path = dir.path().join("heavy.json");
    std::fs::write(&heavy_path, heavy.to_string()).unwrap();
    let sweep = |name: &str, plant: Option<&Path>| {
        let out = dir.path().join(name);
        let mut extra = vec!["--samples", "2", "--spread", "mass_kg=5"];
        if let Some(p) = plant {
            extra.extend(["--plant-file", s(p)]);
        }
        let o = pma_sweep(&out, &extra);
        assert!(o.status.success(), "{}", stderr(&o));
        read(&out.join("robustness.json"))
    };
    let alone = sweep("alone", None);
    let same = sweep("same", Some(&nominal));
    assert_eq!(same["figures"], alone["figures"]);
    assert_eq!(same["spec"]["plant_file"], s(&nominal));
    let on_heavy = sweep("heavy", Some(&heavy_path));
    assert_ne!(on_heavy["figures"], alone["figures"]);
    // The drawn masses are about 6 kg, not the model's 4.54 kg.
    for r in on_heavy["rows"].as_array().unwrap() {
        let m = r["parameters"][0].as_f64().unwrap();
        assert!(
            (m - 6.0).abs() < 0.9,
            "drawn mass {m} (5 % of 6 kg: within 0.9 kg at 3 sigma)"
        );
    }
}
