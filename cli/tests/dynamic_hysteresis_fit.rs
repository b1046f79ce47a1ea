//! `pamkit fit dynamic-hysteresis` on the real 23 and 40 cm isometric DMSP-20 logs (issue 33):
//! with the knot hinges of the default static curve, the in-sample free-run fit reaches the
//! independent SysIdentPy NARX figures (99.31 / 99.18 %, `docs/identification-narx-baseline.py
//! --isometric`) and issue 33's targets (99.3 / 99.2 %); samples held out with `--hold-out-s`
//! are scored in the report; bad windows are errors naming the flag.

mod common;

use common::pamkit;
use serde_json::Value;
use std::path::PathBuf;

/// Fits the `length` cm Test10 log with `extra` flags; the report.
fn fit(length: u32, extra: &[&str]) -> Result<Value, String> {
    let dir = tempfile::tempdir().unwrap();
    let (model, report): (PathBuf, PathBuf) =
        (dir.path().join("m.json"), dir.path().join("r.json"));
    let log = format!("data/festo-dmsp20-static/dmsp20_{length}cm_isometric_test10.csv");
    let mut args = vec![
        "fit",
        "dynamic-hysteresis",
        "--log",
        &log,
        "--column",
        "input=pressure_kpa",
        "--column",
        "output=force_n",
        "--column",
        "t=time_s",
        "--out",
        model.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ];
    args.extend(extra);
    let out = pamkit(&args);
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).to_string());
    }
    Ok(serde_json::from_str(&std::fs::read_to_string(report).unwrap()).unwrap())
}

#[test]
fn the_default_model_fits_23_and_40_cm_at_least_as_well_as_the_narx() {
    for (length, narx, target) in [(23, 99.31, 99.3), (40, 99.18, 99.2)] {
        let r = fit(length, &[]).unwrap();
        let f = r["fit_percent"].as_f64().unwrap();
        assert!(f >= narx && f >= target, "{length} cm: {f} %");
        // The plain cubic (no knots) is what the issue measured before: 98.71 / 99.03 %.
        let cubic = fit(length, &["--knots", "0"]).unwrap();
        let c = cubic["fit_percent"].as_f64().unwrap();
        assert!(c < f - 0.3, "{length} cm: knots {f} %, none {c} %");
    }
}

#[test]
fn held_out_windows_are_not_fitted_and_are_scored_in_the_report() {
    let r = fit(40, &["--hold-out-s", "12:13,27:28"]).unwrap();
    let h = &r["solver"]["hold_out"];
    // About 1 s each at the 1.9 ms mean step.
    let n = h["samples"].as_u64().unwrap();
    assert!((1000..1100).contains(&n), "{n}");
    assert_eq!(r["samples"].as_u64().unwrap() + n, 29_000);
    for key in [
        "fit_percent",
        "fit_percent_fitted_on_every_sample",
        "whole_run_fit_percent",
    ] {
        let v = h[key].as_f64().unwrap();
        assert!(v > 95.0 && v <= 100.0, "{key}: {v}");
    }
}

#[test]
fn bad_hold_out_windows_are_errors_naming_the_flag() {
    for (w, says) in [
        ("5:3", "0 <= t0 < t1"),
        ("abc", "is not T0:T1"),
        ("-1:2", "0 <= t0 < t1"),
        ("100:200", "holds no sample"),
    ] {
        let e = fit(40, &[&format!("--hold-out-s={w}")]).unwrap_err();
        assert!(
            e.contains(says) && (e.contains("hold") || e.contains(w)),
            "{w}: {e}"
        );
    }
}
