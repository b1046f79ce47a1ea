//! `pamkit demo`: the main job writes its four files, and the summary's numbers agree with the
//! same numbers recomputed from the log CSV it wrote.

mod common;

use common::{assert_clean_failure, pamkit, stderr, stdout};
use pamkit_nmpc::TimingStats;
use std::collections::HashMap;
use std::path::Path;

/// The log's columns by name.
fn read_log(path: &Path) -> HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for line in lines {
        for (c, cell) in columns.iter_mut().zip(line.split(',')) {
            c.push(cell.parse().unwrap());
        }
    }
    names.into_iter().zip(columns).collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-12)
}

#[test]
fn demo_writes_its_files_and_the_summary_matches_the_log() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("demo-out");
    let o = pamkit(&["demo", "--out", out.to_str().unwrap(), "--duration", "6"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let printed = stdout(&o);
    assert!(printed.contains("steady state max"), "{printed}");
    assert!(
        printed.contains("| steady-state position error |"),
        "{printed}"
    );
    for f in ["log.csv", "summary.json", "fig4.png", "solve-time.png"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let log = read_log(&out.join("log.csv"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["scenario"], "seed001-mismatch");
    assert_eq!(summary["controller"], "nmpc-hjb");
    let t = &log["t_s"];
    assert_eq!(summary["samples"].as_u64().unwrap() as usize, t.len());
    // Tracking figures from the error columns.
    let max_abs = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    let tracking = &summary["tracking"];
    let e_x = &log["e_x_m"];
    assert!(close(
        tracking["position_max_abs_m"].as_f64().unwrap(),
        max_abs(e_x)
    ));
    assert!(close(
        tracking["position_rms_m"].as_f64().unwrap(),
        rms(e_x)
    ));
    // The error columns are the reference minus the true output.
    for k in 0..t.len() {
        assert!((e_x[k] - (log["x_ref_m"][k] - log["x_m"][k])).abs() < 1e-12);
    }
    let e_p = &log["e_p_mean_bar"];
    let p_max = tracking["mean_pressure_max_abs_bar"].as_f64().unwrap();
    assert!(close(p_max, max_abs(e_p)));
    // Solver figures from the samples that ran an outer solve (one per 5 ms).
    let mut solves: Vec<f64> = log["outer_solve_us"]
        .iter()
        .zip(&log["outer_status"])
        .filter(|(_, s)| **s >= 0.0)
        .map(|(us, _)| *us)
        .collect();
    assert_eq!(solves.len(), 1201);
    let solver = &summary["solver"];
    let misses = solves.iter().filter(|us| **us > 5000.0).count() as u64;
    let stats = TimingStats::from_samples(&mut solves).unwrap();
    assert_eq!(solver["budget_us"].as_f64().unwrap(), 5000.0);
    assert!(close(
        solver["median_us"].as_f64().unwrap(),
        stats.median_us
    ));
    assert!(close(solver["p99_us"].as_f64().unwrap(), stats.p99_us));
    assert!(close(solver["max_us"].as_f64().unwrap(), stats.max_us));
    assert_eq!(solver["deadline_misses"].as_u64().unwrap(), misses);
    // Failures: the fallback statuses among the logged solves (codes are positions in
    // Status::ALL), and the failed steps.
    let fallbacks = log["outer_status"]
        .iter()
        .filter(|c| **c >= 0.0 && pamkit_nmpc::Status::ALL[**c as usize].is_fallback())
        .count() as u64;
    assert_eq!(solver["failures"].as_u64().unwrap(), fallbacks);
    let failed = log["step_failed"].iter().filter(|v| **v != 0.0).count() as u64;
    assert_eq!(summary["failed_steps"].as_u64().unwrap(), failed);
    // The final disturbance estimate is the log's last.
    let d_hat = &log["d_hat_n"];
    let phases = &summary["phases"];
    assert!(close(
        phases["final_estimate_n"].as_f64().unwrap(),
        *d_hat.last().unwrap()
    ));
    assert!(close(
        phases["peak_estimate_n"].as_f64().unwrap(),
        max_abs(d_hat)
    ));
    // Effort figures of each valve, recomputed from its command column by the definition
    // (an O(N W) loop: centred 20-sample window, 100 samples left out at each end).
    let effort = &summary["effort"];
    let mut worst_hf = 0.0f64;
    for (k, name) in ["u_l_v", "u_r_v"].iter().enumerate() {
        let u = &log[*name];
        let inner: Vec<usize> = (100..u.len() - 100).collect();
        let hf = (inner
            .iter()
            .map(|&j| (u[j] - u[j - 10..j + 10].iter().sum::<f64>() / 20.0).powi(2))
            .sum::<f64>()
            / inner.len() as f64)
            .sqrt();
        let rate =
            u.windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>() / ((u.len() - 1) as f64 * 1e-3);
        let saturated = u
            .iter()
            .filter(|v| **v <= 1e-8 || **v >= 10.0 - 1e-8)
            .count() as f64
            / u.len() as f64;
        let row = &effort["inputs"][k];
        assert_eq!(row["input"], *name);
        assert!(
            close(row["input_hf_rms"].as_f64().unwrap(), hf),
            "{row} {hf}"
        );
        assert!(close(row["input_mean_abs_rate"].as_f64().unwrap(), rate));
        assert!(close(
            row["saturated_fraction"].as_f64().unwrap(),
            saturated
        ));
        worst_hf = worst_hf.max(hf);
    }
    assert!(close(effort["input_hf_rms"].as_f64().unwrap(), worst_hf));
    assert!(
        printed.contains("| valve command HF RMS (worst valve) |"),
        "{printed}"
    );
}

#[test]
fn demo_refuses_a_controller_of_another_rig_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x");
    let o = pamkit(&[
        "demo",
        "--out",
        out.to_str().unwrap(),
        "--controller",
        "backstepping",
    ]);
    assert_clean_failure(&o, &["backstepping", "nmpc-hjb"]);
    assert!(!out.join("summary.json").exists());
}

#[test]
fn outer_sample_time_must_be_a_multiple_of_the_inner_one() {
    let o = pamkit(&[
        "sim",
        "--rig",
        "linear-axis",
        "--scenario",
        "seed001",
        "--controller",
        "nmpc-hjb",
        "--outer-sample-time-s",
        "0.0045",
        "--sample-time-s",
        "0.002",
    ]);
    assert_clean_failure(&o, &["outer_sample_time_s", "multiple"]);
}

/// Regression: `--reference FILE` on `seed001-mismatch` renamed the scenario
/// (`seed001-mismatch+FILE`) and silently ran the nominal plant. The mismatch plant's +10 %
/// muscle force and friction now show in the peak disturbance estimate, as without the file.
#[test]
fn a_reference_file_keeps_the_mismatch_plant() {
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join("moves.csv");
    std::fs::write(
        &reference,
        "t_s,duration_s,x_m,p_mean_bar\n0,0,0.155,4\n0.5,1.0,0.25,4\n",
    )
    .unwrap();
    let estimate = |scenario: &str| {
        let summary = dir.path().join(format!("{scenario}.json"));
        let o = pamkit(&[
            "sim",
            "--rig",
            "linear-axis",
            "--scenario",
            scenario,
            "--reference",
            reference.to_str().unwrap(),
            "--controller",
            "nmpc-hjb",
            "--duration",
            "3",
            "--summary",
            summary.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
        assert!(v["scenario"].as_str().unwrap().starts_with(scenario));
        v["phases"]["peak_estimate_n"].as_f64().unwrap()
    };
    let (nominal, mismatch) = (estimate("seed001"), estimate("seed001-mismatch"));
    println!("peak estimates: nominal {nominal} N, mismatch {mismatch} N");
    assert!(nominal.abs() < 10.0, "nominal estimate {nominal} N");
    assert!(
        mismatch.abs() > 3.0 * nominal.abs(),
        "mismatch estimate {mismatch} N"
    );
}
