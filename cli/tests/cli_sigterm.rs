//! A killed run (issue 11): SIGTERM in mid-simulation stops `pamkit sim` between samples. The
//! linear axis's streamed log is renamed into place complete up to the last sample and its
//! summary records the stop; the runs that keep their log in memory (open loop, the other
//! rigs' controllers) write the samples before the stop.

mod common;

use common::{run_then_terminate_after_cpu, terminate};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The rows of the CSV log at `path`, each checked complete, numeric and 1 ms after the last.
fn complete_rows(path: &Path) -> usize {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let columns = lines.next().unwrap().split(',').count();
    let mut rows = 0;
    for (k, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), columns, "row {k}: {line}");
        let t: f64 = cells[0].parse().unwrap();
        assert!((t - k as f64 * 1e-3).abs() < 1e-9, "row {k} at {t} s");
        assert!(cells.iter().all(|c| c.parse::<f64>().is_ok()), "row {k}");
        rows += 1;
    }
    rows
}

#[test]
fn sigterm_on_in_memory_runs_writes_the_samples_before_the_stop() {
    let dir = tempfile::tempdir().unwrap();
    for (name, args) in [
        (
            "open",
            vec!["sim", "--rig", "linear-axis", "--input", "sine"],
        ),
        (
            "seed003",
            vec![
                "sim",
                "--rig",
                "high-speed-axis",
                "--scenario",
                "seed003",
                "--controller",
                "adaptive-backstepping-aspi",
            ],
        ),
    ] {
        let log = dir.path().join(format!("{name}.csv"));
        let summary = dir.path().join(format!("{name}.json"));
        let mut args = args.clone();
        args.extend(["--duration", "20000", "--log", log.to_str().unwrap()]);
        if name != "open" {
            args.extend(["--summary", summary.to_str().unwrap()]);
        }
        // Stopped after 0.5 s of its own CPU time: well past the first samples.
        let (code, err) = run_then_terminate_after_cpu(&args, 0.5);
        assert_eq!(code, Some(1), "{name}: {err}");
        assert!(
            err.contains("interrupted") && !err.contains("panicked"),
            "{err}"
        );
        let rows = complete_rows(&log);
        assert!(rows > 10 && rows < 20_000_000, "{name}: {rows} rows");
        assert!(
            err.contains(&format!("{rows} samples before the stop")),
            "{err}"
        );
        if name != "open" {
            let s: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
            assert_eq!(s["samples"].as_u64().unwrap() as usize, rows);
            assert!(s["error"].as_str().unwrap().contains("interrupted"), "{s}");
        }
    }
}

#[test]
fn sigterm_leaves_a_complete_log_and_a_summary_that_records_it() {
    let dir = tempfile::tempdir().unwrap();
    let (log, summary) = (dir.path().join("run.csv"), dir.path().join("s.json"));
    let partial = dir.path().join("run.csv.partial");
    let child = Command::new(env!("CARGO_BIN_EXE_pamkit"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .args([
            "sim",
            "--rig",
            "linear-axis",
            "--scenario",
            "seed001-mismatch",
            "--controller",
            "nmpc-hjb",
            "--duration",
            "600",
            "--log",
            log.to_str().unwrap(),
            "--summary",
            summary.to_str().unwrap(),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the run has streamed a few thousand rows, then stop it.
    let started = Instant::now();
    loop {
        let rows = std::fs::read_to_string(&partial).map_or(0, |t| t.lines().count());
        if rows > 3000 {
            break;
        }
        assert!(
            started.elapsed() < Duration::from_secs(300),
            "the run never streamed"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let (code, err) = terminate(child);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("interrupted"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    // The log: renamed into place, every row complete, 1 ms apart from 0 without a gap.
    assert!(!partial.exists());
    let rows = complete_rows(&log);
    assert!(rows > 3000);
    // The summary covers exactly those rows and names the stop.
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(s["samples"].as_u64().unwrap() as usize, rows);
    assert!(s["error"].as_str().unwrap().contains("interrupted"), "{s}");
}
