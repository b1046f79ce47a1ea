//! Helpers shared by the command-line tests: run the `pamkit` binary (from the workspace
//! root, so that the paths the tests pass are those README gives), check clean failures.
// Each test binary compiles this module and uses a subset of it.
#![allow(dead_code)]

use std::process::{Command, Output};

/// Runs `pamkit` with `args` and collects its output.
pub fn pamkit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pamkit"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .args(args)
        .output()
        .expect("pamkit runs")
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit code 1, no panic, and every needle in standard error.
pub fn assert_clean_failure(o: &Output, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(1), "exit code; stderr: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    for n in needles {
        assert!(err.contains(n), "stderr lacks `{n}`: {err}");
    }
}

/// `pamkit fit KIND` on a log `dir/log_name` holding `text`, with the model and report
/// written next to it.
pub fn fit_text(dir: &std::path::Path, kind: &str, log_name: &str, text: &str) -> Output {
    let log = dir.join(log_name);
    std::fs::write(&log, text).unwrap();
    let path = |p: std::path::PathBuf| p.to_str().unwrap().to_string();
    pamkit(&[
        "fit",
        kind,
        "--log",
        &path(log.clone()),
        "--out",
        &path(dir.join("m.json")),
        "--report",
        &path(dir.join("r.json")),
    ])
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}
