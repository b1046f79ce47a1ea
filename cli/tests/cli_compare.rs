//! `pamkit compare` and the closed-loop controllers of `pamkit sim --scenario --controller`
//! as a user runs them: the Markdown table, the comparison JSON of DESIGN.md, the overlay
//! plot, and clean errors.

mod common;

use common::{assert_clean_failure, pamkit, stderr, stdout};

const SEED000: [&str; 5] = [
    "backstepping",
    "backstepping-high-gain",
    "sliding-mode",
    "sliding-mode-sat",
    "gain-scheduling",
];

/// Runs `pamkit compare --scenario S --json F` plus `extra`; returns stdout, the JSON and the
/// controllers of its rows in order.
fn compare_json(scenario: &str, extra: &[&str]) -> (String, serde_json::Value, Vec<String>) {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("c.json");
    let mut args = vec![
        "compare",
        "--scenario",
        scenario,
        "--json",
        json.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = pamkit(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let names = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["controller"].as_str().unwrap().to_string())
        .collect();
    (stdout(&o), v, names)
}

#[test]
fn compare_prints_the_table_and_writes_the_json_and_the_overlay() {
    let dir = tempfile::tempdir().unwrap();
    let (json, plot) = (dir.path().join("c.json"), dir.path().join("c.png"));
    let o = pamkit(&[
        "compare",
        "--scenario",
        "seed000",
        "--json",
        json.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("| controller | max error (mm)"), "{out}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["scenario"], "seed000");
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), SEED000.len());
    for (row, name) in rows.iter().zip(SEED000) {
        assert_eq!(row["controller"], name);
        assert!(out.contains(&format!("| {name} |")), "{out}");
        for key in [
            "tracking_max_abs",
            "tracking_rms",
            "steady_state_abs",
            "control_total_variation",
            "control_peak_abs",
        ] {
            let x = row["metrics"][key].as_f64().unwrap();
            assert!(x.is_finite() && x > 0.0, "{name} {key} = {x}");
        }
        // Every controller tracks the 20 mm sine to well under a millimetre.
        assert!(row["metrics"]["tracking_max_abs"].as_f64().unwrap() < 1e-3);
    }
    let png = std::fs::read(&plot).unwrap();
    assert!(png.starts_with(b"\x89PNG") && png.len() > 10_000);
}

#[test]
fn every_seed000_controller_runs_through_sim_with_a_summary() {
    let dir = tempfile::tempdir().unwrap();
    for name in SEED000 {
        let summary = dir.path().join(format!("{name}.json"));
        let o = pamkit(&[
            "sim",
            "--rig",
            "carbonell-pma",
            "--scenario",
            "seed000-slow",
            "--controller",
            name,
            "--duration",
            "6",
            "--summary",
            summary.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
        assert_eq!(v["controller"], name);
        assert_eq!(v["scenario"], "seed000-slow");
        assert_eq!(v["samples"], 6001);
        // The run starts 20 mm off the reference (x(0) = (1, 0) in seed units).
        let max = v["tracking"]["position_max_abs_m"].as_f64().unwrap();
        assert!((max - 0.02).abs() < 1e-9, "{name}: {max}");
        assert!(v["tracking"]["position_rms_m"].as_f64().unwrap() < 5e-3);
    }
}

#[test]
fn unknown_controllers_and_mismatched_rigs_fail_cleanly() {
    let o = pamkit(&[
        "sim",
        "--rig",
        "carbonell-pma",
        "--scenario",
        "seed000",
        "--controller",
        "pid",
    ]);
    assert_clean_failure(
        &o,
        &["pid", "backstepping", "gain-scheduling", "feedforward"],
    );
    let o = pamkit(&[
        "sim",
        "--rig",
        "linear-axis",
        "--scenario",
        "seed000",
        "--controller",
        "backstepping",
    ]);
    assert_clean_failure(&o, &["seed000 runs on carbonell-pma"]);
    let o = pamkit(&["compare", "--scenario", "seed999"]);
    assert_clean_failure(&o, &["seed999", "seed000-slow"]);
}

#[test]
fn seed002_ramps_compare_with_step_metrics_and_run_through_sim() {
    let (out, v, _) = compare_json("seed002-ramp-40deg-6kg-linear", &[]);
    assert!(
        out.contains("at 0.002 s sampling") && out.contains("overshoot (%)"),
        "{out}"
    );
    let dir = tempfile::tempdir().unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows[0]["controller"], "pi");
    assert_eq!(rows[1]["controller"], "hinf");
    let hinf = &rows[1]["metrics"];
    for key in ["rise_time_s", "settling_time_s", "overshoot_percent"] {
        assert!(hinf[key].as_f64().unwrap() >= 0.0, "{key}: {hinf}");
    }
    // The PI has not settled by the end: `null`.
    assert!(rows[0]["metrics"]["settling_time_s"].is_null());
    let summary = dir.path().join("s.json");
    let o = pamkit(&[
        "sim",
        "--rig",
        "ikerlan-arm",
        "--scenario",
        "seed002-ramp-10deg",
        "--controller",
        "hinf",
        "--sample-time-s",
        "0.002",
        "--summary",
        summary.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(v["samples"], 2001);
    assert_eq!(v["solver"]["budget_us"], 2000.0);
}

#[test]
fn all_five_run_on_the_nonlinear_arm_and_the_pressure_loops_not_on_the_linear_models() {
    let (_, v, names) = compare_json("seed002-ramp-10deg-middle", &[]);
    assert_eq!(
        names,
        [
            "pi",
            "hinf",
            "enhanced-pid",
            "sliding-mode-observer",
            "pressure-loops"
        ]
    );
    // Every row carries the effort figures; the single-valve laws' input is du_v (+-5 V).
    for row in v["rows"].as_array().unwrap() {
        let m = &row["metrics"];
        assert!(m["input_hf_rms"].as_f64().unwrap() >= 0.0, "{row}");
        assert!(m["saturated_fraction"].as_f64().unwrap() <= 1.0, "{row}");
    }
    let (_, _, names) = compare_json("seed002-ramp-40deg-0kg-linear", &[]);
    assert!(!names.iter().any(|n| n == "pressure-loops"), "{names:?}");
    let o = pamkit(&[
        "sim",
        "--rig",
        "ikerlan-arm",
        "--scenario",
        "seed002-ramp-10deg-linear",
        "--controller",
        "pressure-loops",
    ]);
    assert_clean_failure(&o, &["pressure-loops does not fit scenario"]);
}

#[test]
fn enhanced_pid_and_sliding_mode_observer_join_the_seed002_comparison_and_sim() {
    let (_, v, names) = compare_json("seed002-ramp-10deg-linear", &[]);
    assert_eq!(
        names,
        ["pi", "hinf", "enhanced-pid", "sliding-mode-observer"]
    );
    // On the nominal model the sliding mode settles (in 1.2 s), the enhanced PID not within
    // the 4 s run.
    let rows = v["rows"].as_array().unwrap();
    assert!(rows[2]["metrics"]["settling_time_s"].is_null());
    assert!(rows[3]["metrics"]["settling_time_s"].as_f64().unwrap() < 1.5);
    for controller in ["enhanced-pid", "sliding-mode-observer"] {
        let o = pamkit(&[
            "sim",
            "--rig",
            "ikerlan-arm",
            "--scenario",
            "seed002-ramp-40deg-3kg",
            "--controller",
            controller,
            "--sample-time-s",
            "0.002",
        ]);
        assert!(o.status.success(), "{controller}: {}", stderr(&o));
    }
}

#[test]
fn seed001_mismatch_compares_the_cascade_with_its_ablations() {
    let (out, _, names) = compare_json("seed001-mismatch", &["--duration", "4"]);
    assert!(out.contains("max mean-pressure error (bar)"), "{out}");
    assert_eq!(
        names,
        [
            "nmpc-hjb",
            "nmpc-hjb-no-observer",
            "nmpc-hjb-no-feedforward",
            "nmpc-hjb-linear",
            "nmpc-qp-hjb",
            "nmpc-hjb-stiff"
        ]
    );
}
