//! Seed 003's cascades as a user runs them: `pamkit sim --rig high-speed-axis --scenario
//! seed003 --controller NAME` (log with the disturbance estimate) and `pamkit compare
//! --scenario seed003-mismatch` (the Fig. 5 table and overlay), and clean errors.

mod common;

use common::{assert_clean_failure, pamkit, stderr, stdout};

const SEED003: [&str; 4] = [
    "adaptive-backstepping-aspi",
    "backstepping-aspi",
    "backstepping",
    "adaptive-backstepping-force",
];

#[test]
fn sim_runs_the_adaptive_cascade_and_logs_the_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("run.csv");
    let o = pamkit(&[
        "sim",
        "--rig",
        "high-speed-axis",
        "--scenario",
        "seed003",
        "--controller",
        "adaptive-backstepping-aspi",
        "--duration",
        "2",
        "--log",
        log.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("controller adaptive-backstepping-aspi"),
        "{out}"
    );
    assert!(out.contains("0 failures"), "{out}");
    let text = std::fs::read_to_string(&log).unwrap();
    let header = text.lines().next().unwrap();
    for c in ["z_m", "p_l_bar", "f_r_n", "d_hat_n", "e_z_m"] {
        assert!(header.split(',').any(|h| h == c), "{header}");
    }
    // The first move (1 s to about 1.5 s) on the nominal plant: tracked within 20 um.
    let e = header.split(',').position(|h| h == "e_z_m").unwrap();
    let worst = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(e).unwrap().parse::<f64>().unwrap().abs())
        .fold(0.0f64, f64::max);
    assert!(worst < 20e-6, "{worst}");
}

#[test]
fn compare_prints_the_fig5_table_and_writes_the_overlay() {
    let dir = tempfile::tempdir().unwrap();
    let (json, plot) = (dir.path().join("c.json"), dir.path().join("c.png"));
    let o = pamkit(&[
        "compare",
        "--scenario",
        "seed003-mismatch",
        "--duration",
        "3",
        "--json",
        json.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("| controller | max error moving (mm) | steady-state error (mm)"),
        "{out}"
    );
    for name in SEED003 {
        assert!(out.contains(&format!("| {name} |")), "{out}");
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["scenario"], "seed003-mismatch");
    assert_eq!(v["rows"].as_array().unwrap().len(), SEED003.len());
    assert!(std::fs::metadata(&plot).unwrap().len() > 1000);
}

#[test]
fn an_unknown_controller_on_the_high_speed_axis_is_a_clean_error() {
    let o = pamkit(&[
        "sim",
        "--rig",
        "high-speed-axis",
        "--scenario",
        "seed003",
        "--controller",
        "sliding-mode",
    ]);
    assert_clean_failure(&o, &["sliding-mode", "adaptive-backstepping-aspi"]);
}

#[test]
fn feedforward_refuses_the_mismatch_scenario_instead_of_running_the_nominal_plant() {
    // Regression: the feedforward runner built the nominal plant for seed003-mismatch.
    let o = pamkit(&[
        "sim",
        "--rig",
        "high-speed-axis",
        "--scenario",
        "seed003-mismatch",
        "--controller",
        "feedforward",
    ]);
    assert_clean_failure(&o, &["feedforward runs on the nominal plant only"]);
}
