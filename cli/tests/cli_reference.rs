//! `pamkit reference` and `pamkit sim --scenario ... --controller feedforward` as a user runs
//! them: sampled references with derivatives and feedforward, summaries with the DESIGN.md
//! keys, `--reference FILE` replacing a scenario's reference, and clear errors.

mod common;

use common::{assert_clean_failure, pamkit};

#[test]
fn reference_writes_derivatives_feedforward_and_a_plot() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ref.csv");
    let plot = dir.path().join("ref.png");
    let o = pamkit(&[
        "reference",
        "--scenario",
        "seed001",
        "--out",
        out.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
        "--sample-time-s",
        "0.01",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let header = text.lines().next().unwrap();
    assert_eq!(
        header,
        "t_s,x_m,x_d1_mps,x_d2_mps2,x_d3_mps3,p_mean_bar,p_mean_d1_barps,p_mean_d2_barps2,\
         p_mean_d3_barps3,ff_p_l_bar,ff_p_r_bar,ff_u_l_v,ff_u_r_v"
    );
    assert_eq!(text.lines().count(), 1 + 8001);
    assert!(std::fs::metadata(&plot).unwrap().len() > 10_000);
    // At rest in the centre at 4 bar both muscles hold 4 bar and the valves are closed.
    let first: Vec<f64> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(
        (first[9] - 4.0).abs() < 1e-9 && (first[10] - 4.0).abs() < 1e-9,
        "{first:?}"
    );
    assert!(
        (first[11] - 5.0).abs() < 1e-9 && (first[12] - 5.0).abs() < 1e-9,
        "{first:?}"
    );
}

#[test]
fn feedforward_sim_writes_the_design_summary_and_takes_a_reference_file() {
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join("moves.csv");
    std::fs::write(
        &reference,
        "t_s,duration_s,x_m,p_mean_bar\n0,0,0.155,4\n0.2,1.0,0.25,4.5\n",
    )
    .unwrap();
    let summary = dir.path().join("summary.json");
    let log = dir.path().join("log.csv");
    let o = pamkit(&[
        "sim",
        "--rig",
        "linear-axis",
        "--scenario",
        "seed001",
        "--reference",
        reference.to_str().unwrap(),
        "--controller",
        "feedforward",
        "--summary",
        summary.to_str().unwrap(),
        "--log",
        log.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("position error"), "{stdout}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    for key in ["rig", "scenario", "controller", "duration_s", "samples"] {
        assert!(json.get(key).is_some(), "{key}");
    }
    for key in [
        "position_max_abs_m",
        "position_rms_m",
        "mean_pressure_max_abs_bar",
    ] {
        assert!(json["tracking"][key].is_number(), "{key}");
    }
    for key in [
        "budget_us",
        "median_us",
        "p99_us",
        "max_us",
        "deadline_misses",
        "failures",
    ] {
        assert!(json["solver"][key].is_number(), "{key}");
    }
    // The file's reference replaced the scenario's: 1.2 s of moves plus 2 s of settling.
    assert_eq!(json["duration_s"], 3.2);
    assert!(json["tracking"]["position_max_abs_m"].as_f64().unwrap() < 1e-4);
    assert!(std::fs::read_to_string(&log)
        .unwrap()
        .starts_with("t_s,x_m"));
}

#[test]
fn bad_scenario_runs_fail_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.csv");
    std::fs::write(
        &bad,
        "t_s,duration_s,x_m,p_mean_bar\n0,0,0.155,4\n1,x,0.2,4\n",
    )
    .unwrap();
    let o = pamkit(&[
        "sim",
        "--reference",
        bad.to_str().unwrap(),
        "--controller",
        "feedforward",
    ]);
    assert_clean_failure(&o, &["bad.csv", "line 3", "duration_s"]);
    let o = pamkit(&[
        "sim",
        "--rig",
        "linear-axis",
        "--scenario",
        "seed003",
        "--controller",
        "feedforward",
    ]);
    assert_clean_failure(&o, &["seed003 runs on high-speed-axis"]);
    let o = pamkit(&["sim", "--scenario", "seed001"]);
    assert_clean_failure(&o, &["--controller"]);
    let o = pamkit(&["sim", "--scenario", "seed001", "--controller", "pid"]);
    assert_clean_failure(&o, &["unknown controller", "feedforward"]);
    let fast = dir.path().join("fast.csv");
    std::fs::write(
        &fast,
        "t_s,duration_s,x_m,p_mean_bar\n0,0,0.02,4\n0.1,0.15,0.29,4\n",
    )
    .unwrap();
    let out = dir.path().join("never.csv");
    let o = pamkit(&[
        "reference",
        "--reference",
        fast.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_clean_failure(
        &o,
        &["cannot follow the reference at t = ", "beyond its limit"],
    );
    assert!(
        !out.exists(),
        "nothing is written for an infeasible reference"
    );
}
