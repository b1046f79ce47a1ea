//! A killed run (issue 11): SIGTERM in mid-simulation stops `pamkit sim` between samples; the
//! log it streamed is renamed into place complete up to the last sample, and the summary
//! records the stop.

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn sigterm_leaves_a_complete_log_and_a_summary_that_records_it() {
    let dir = tempfile::tempdir().unwrap();
    let (log, summary) = (dir.path().join("run.csv"), dir.path().join("s.json"));
    let partial = dir.path().join("run.csv.partial");
    let mut child = Command::new(env!("CARGO_BIN_EXE_pamkit"))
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
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert_eq!(status.code(), Some(1), "{err}");
    assert!(err.contains("interrupted"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    // The log: renamed into place, every row complete, 1 ms apart from 0 without a gap.
    assert!(!partial.exists());
    let text = std::fs::read_to_string(&log).unwrap();
    let mut lines = text.lines();
    let columns = lines.next().unwrap().split(',').count();
    let mut rows = 0usize;
    for (k, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), columns, "row {k}: {line}");
        let t: f64 = cells[0].parse().unwrap();
        assert!((t - k as f64 * 1e-3).abs() < 1e-9, "row {k} at {t} s");
        assert!(cells.iter().all(|c| c.parse::<f64>().is_ok()), "row {k}");
        rows += 1;
    }
    assert!(rows > 3000);
    // The summary covers exactly those rows and names the stop.
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(s["samples"].as_u64().unwrap() as usize, rows);
    assert!(s["error"].as_str().unwrap().contains("interrupted"), "{s}");
}
