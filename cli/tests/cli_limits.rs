//! Issue 22 through the binary: every size a user types is checked before it is allocated.
//! One past each bound the run fails cleanly (exit 1, no panic) naming the field, the value and
//! the limit; at the bound it is accepted (cheap bounds run, expensive ones are stopped by a
//! SIGTERM and must end cleanly, not with the bound's error).

mod common;

use common::{
    assert_clean_failure, pamkit, run_then_terminate_after_cpu, run_then_terminate_when, stderr,
};
use pamkit::limits::{
    BENCH_RUNS, BENCH_STEPS, FAULTS, FIT_DEGREE, FIT_OPERATORS, GRID_SIDE, SUBSTEPS,
};
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `--name VALUE` past the bound: exit 1 naming `field`, `VALUE` and `at most MAX`.
fn past(args: &[&str], field: &str, value: u64, max: u64) {
    let o = pamkit(args);
    assert_clean_failure(
        &o,
        &[
            &format!("{field}`"),
            &format!("{value} "),
            &format!("at most {max}"),
        ],
    );
}

/// Accepted: whatever else happens, the bound's error does not.
fn accepted(o: &std::process::Output, field: &str) {
    let err = stderr(o);
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        !(err.contains(&format!("`{field}`")) && err.contains("at most")),
        "{field} rejected at its bound: {err}"
    );
}

#[test]
fn nmpc_horizon_from_the_command_line_and_from_a_settings_file() {
    // The issue's reproduction: this aborted with a 320 GB allocation.
    past(
        &["bench", "nmpc", "--horizon", "100000", "--steps", "10"],
        "horizon",
        100_000,
        500,
    );
    past(
        &["bench", "nmpc", "--horizon", "501", "--steps", "1"],
        "horizon",
        501,
        500,
    );
    let o = pamkit(&["bench", "nmpc", "--horizon", "500", "--steps", "1"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // A settings file whose horizon is 1e9 (printed settings, edited).
    let d = tempfile::tempdir().unwrap();
    let o = pamkit(&["bench", "nmpc", "--print-settings"]);
    let mut json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    json["horizon"] = serde_json::json!(1_000_000_000u64);
    let file = d.path().join("settings.json");
    std::fs::write(&file, json.to_string()).unwrap();
    past(
        &["bench", "nmpc", "--settings", s(&file), "--steps", "1"],
        "horizon",
        1_000_000_000,
        500,
    );
}

#[test]
fn bench_steps_past_the_bound_fail_and_at_the_bound_stop_on_sigterm_with_figures() {
    // The issue's reproduction: 1e11 steps aborted on a 6.4 TB allocation.
    past(
        &["bench", "nmpc", "--steps", "100000000000"],
        "steps",
        100_000_000_000,
        BENCH_STEPS.max,
    );
    let max = BENCH_STEPS.max.to_string();
    past(
        &[
            "bench",
            "nmpc",
            "--steps",
            &(BENCH_STEPS.max + 1).to_string(),
        ],
        "steps",
        BENCH_STEPS.max + 1,
        BENCH_STEPS.max,
    );
    let d = tempfile::tempdir().unwrap();
    let json = d.path().join("bench.json");
    // Stopped after 1 s of its own CPU time: set up and well into its steps.
    let (code, err) =
        run_then_terminate_after_cpu(&["bench", "nmpc", "--steps", &max, "--json", s(&json)], 1.0);
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("stopped by a signal after") && err.contains("interrupted"),
        "{err}"
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let samples = report["samples"].as_u64().unwrap();
    assert!(samples > 0 && samples < BENCH_STEPS.max, "{report}");
    // Stopped at the first sample not run: samples x 5 ms.
    let t = report["stopped_at_s"].as_f64().unwrap();
    assert!((t - samples as f64 * 5e-3).abs() < 1e-9, "{report}");
}

#[test]
fn substeps_at_and_past_the_bound() {
    // The issue's reproduction: 1e9 substeps ran until killed.
    past(
        &[
            "sim",
            "--rig",
            "linear-axis",
            "--scenario",
            "seed001",
            "--controller",
            "nmpc-hjb",
            "--duration",
            "1",
            "--substeps",
            "1000000000",
        ],
        "substeps",
        1_000_000_000,
        SUBSTEPS.max,
    );
    let d = tempfile::tempdir().unwrap();
    let log = d.path().join("open.csv");
    let open = |substeps: u64| {
        pamkit(&[
            "sim",
            "--rig",
            "linear-axis",
            "--input",
            "sine",
            "--duration",
            "0.002",
            "--substeps",
            &substeps.to_string(),
            "--log",
            s(&log),
        ])
    };
    let o = open(SUBSTEPS.max);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_clean_failure(
        &open(SUBSTEPS.max + 1),
        &["`substeps`", "100001 steps per sample", "at most 100000"],
    );
}

#[test]
fn an_interrupted_run_reports_the_time_it_reached_not_the_time_asked_for() {
    let d = tempfile::tempdir().unwrap();
    let (log, summary) = (d.path().join("run.csv"), d.path().join("s.json"));
    let partial = d.path().join("run.csv.partial");
    let (code, err) = run_then_terminate_when(
        &[
            "sim",
            "--rig",
            "linear-axis",
            "--scenario",
            "seed001",
            "--controller",
            "nmpc-hjb",
            "--duration",
            "600",
            "--log",
            s(&log),
            "--summary",
            s(&summary),
        ],
        // Regression: a fixed 12 s wait let an unloaded machine finish the 600 s before the
        // signal. The run streams its log into `run.csv.partial` (renamed at the end): stop
        // it once 400 kB are written (a few seconds of the 600), long before its end.
        |_| std::fs::metadata(&partial).is_ok_and(|m| m.len() > 400_000),
    );
    assert_eq!(code, Some(1), "{err}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    let samples = s["samples"].as_u64().unwrap();
    let reached = s["duration_s"].as_f64().unwrap();
    assert!(reached < 600.0, "{s}");
    assert!((reached - samples as f64 * 1e-3).abs() < 1e-9, "{s}");
    assert!(
        err.contains(&format!("{reached} s simulated in")) && err.contains("600 s were asked for"),
        "{err}"
    );
}

#[test]
fn bench_cascade_runs_at_and_past_the_bound() {
    let runs = |n: u64| {
        vec![
            "bench".into(),
            "cascade".into(),
            "--runs".into(),
            n.to_string(),
        ]
    };
    let args: Vec<String> = runs(BENCH_RUNS.max + 1);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    past(&args, "runs", BENCH_RUNS.max + 1, BENCH_RUNS.max);
    // At the bound the runs start and a SIGTERM stops them cleanly.
    let args: Vec<String> = runs(BENCH_RUNS.max);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, err) = run_then_terminate_after_cpu(&args, 0.5);
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("interrupted") && !err.contains("at most"),
        "{err}"
    );
}

#[test]
fn faults_at_and_past_the_bound() {
    let d = tempfile::tempdir().unwrap();
    let summary = d.path().join("s.json");
    let run = |n: u64| {
        let mut args: Vec<String> = [
            "sim",
            "--rig",
            "linear-axis",
            "--scenario",
            "seed001",
            "--controller",
            "feedforward",
            "--duration",
            "0.01",
            "--summary",
            s(&summary),
        ]
        .map(String::from)
        .to_vec();
        for k in 0..n {
            args.extend(["--fault".into(), format!("mass@{}", k as f64 * 1e-4)]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        pamkit(&args)
    };
    let o = run(FAULTS.max);
    accepted(&o, "fault");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_clean_failure(
        &run(FAULTS.max + 1),
        &["`fault`", "33 faults", "at most 32"],
    );
}

#[test]
fn synth_grid_side_and_points_past_the_bound() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("t.json");
    let table = |grid: &str| pamkit(&["synth", "pressure-table", "--grid", grid, "--out", s(&out)]);
    let side = GRID_SIDE.max + 1;
    assert_clean_failure(&table(&format!("{side}x2")), &["`grid`", "2 to 10000"]);
    // Both sides within 10^4 but 1001 x 1000 grid points: the HJB crate's bound.
    assert_clean_failure(
        &table("1001x1000"),
        &["axes.points", "1001000 grid points", "at most 1000000"],
    );
    assert!(!out.exists());
}

#[test]
fn hjb_degree_past_the_bound() {
    let d = tempfile::tempdir().unwrap();
    let system = d.path().join("sys.json");
    std::fs::write(
        &system,
        r#"{"n": 1, "m": 1, "f": [{"nvars": 1, "terms": [{"exp": [1], "coef": -1.0}]}],
            "g": [[{"nvars": 1, "terms": [{"exp": [0], "coef": 1.0}]}]],
            "q": [[1.0]], "r": [[1.0]]}"#,
    )
    .unwrap();
    let out = d.path().join("law.json");
    let hjb = |degree: &str| {
        pamkit(&[
            "synth",
            "hjb",
            "--system",
            s(&system),
            "--degree",
            degree,
            "--out",
            s(&out),
        ])
    };
    let o = hjb("32");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_clean_failure(&hjb("33"), &["degree`", "33 degree", "at most 32"]);
    assert_clean_failure(&hjb("4000000000"), &["degree`", "at most 32"]);
}

#[test]
fn fit_degrees_and_operators_at_and_past_the_bound() {
    let d = tempfile::tempdir().unwrap();
    let log = d.path().join("log.csv");
    let mut text = String::from("input,output\n");
    for k in 0..400 {
        let u = (k as f64 * 0.05).sin();
        text.push_str(&format!("{u},{}\n", 2.0 * u));
    }
    std::fs::write(&log, text).unwrap();
    let fit = |kind: &str, extra: &[&str]| {
        let mut args = vec![
            "fit",
            kind,
            "--log",
            s(&log),
            "--out",
            "/dev/null",
            "--report",
            "/dev/null",
        ];
        args.extend_from_slice(extra);
        pamkit(&args)
    };
    let max = FIT_OPERATORS.max.to_string();
    let past_ops = (FIT_OPERATORS.max + 1).to_string();
    accepted(&fit("hysteresis", &["--operators", &max]), "operators");
    assert_clean_failure(
        &fit("hysteresis", &["--operators", &past_ops]),
        &["`operators`", "101 operators", "at most 100"],
    );
    let deg = FIT_DEGREE.max.to_string();
    let past_deg = (FIT_DEGREE.max + 1).to_string();
    accepted(&fit("aspi", &["--g-degree", &deg]), "g_degree");
    assert_clean_failure(
        &fit("aspi", &["--g-degree", &past_deg]),
        &["`g_degree`", "11 degree", "at most 10"],
    );
    assert_clean_failure(
        &fit("force", &["--f1-degree", "4000000000"]),
        &["`f1_degree`", "at most 10"],
    );
}

#[test]
fn a_csv_past_the_size_bound_is_refused_before_it_is_read() {
    let d = tempfile::tempdir().unwrap();
    let log = d.path().join("huge.csv");
    // A sparse file: 1 GiB + 1 byte on disk in no time, never read.
    let f = std::fs::File::create(&log).unwrap();
    f.set_len((1 << 30) + 1).unwrap();
    let o = pamkit(&[
        "fit",
        "pma",
        "--log",
        s(&log),
        "--out",
        "/dev/null",
        "--report",
        "/dev/null",
    ]);
    assert_clean_failure(
        &o,
        &["huge.csv: size", "1073741825 bytes", "at most 1073741824"],
    );
}
