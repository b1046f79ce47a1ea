//! `pamkit tune` as a user runs it: `--list`, a tune whose file `sim --tuned`, `compare
//! --tuned` and `robustness --tuned` apply (the tuned run's figures are the tune's at the
//! optimum), `compare --tune-budget`, and clean errors that leave no file behind.

mod common;

use common::{assert_clean_failure, pamkit, stderr, stdout};

fn read(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn list_prints_each_declared_tunable_with_unit_default_and_bounds() {
    let o = pamkit(&["tune", "--list", "--controller", "pressure-loops"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for row in [
        "| kp | bar/deg | 0.21 | 0.021 | 2.1 | log |",
        "| p0_bar | bar | 3 | 1 | 5 | linear |",
    ] {
        assert!(out.contains(row), "no `{row}` in\n{out}");
    }
}

#[test]
fn a_tune_writes_the_file_that_sim_compare_and_robustness_apply() {
    let dir = tempfile::tempdir().unwrap();
    let tuned = dir.path().join("tuned.json");
    let t = tuned.to_str().unwrap();
    let o = pamkit(&[
        "tune",
        "--scenario",
        "seed000",
        "--controller",
        "gain-scheduling",
        "--budget",
        "16",
        "--out",
        t,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("| tuned |"), "{}", stdout(&o));
    let file = read(&tuned);
    assert_eq!(file["controller"], "gain-scheduling");
    assert_eq!(file["budget"]["candidates_requested"], 16);
    let best = &file["at_optimum"]["figures"];
    // `pamkit sim --tuned` runs the tuned law: its summary has the optimum's effort.
    let summary = dir.path().join("s.json");
    let o = pamkit(&[
        "sim",
        "--rig",
        "carbonell-pma",
        "--scenario",
        "seed000",
        "--controller",
        "gain-scheduling",
        "--tuned",
        t,
        "--summary",
        summary.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = read(&summary);
    assert_eq!(s["effort"]["input_hf_rms"], best["input_hf_rms"]);
    // `pamkit compare --tuned` prints the defaults' table and the tuned one.
    let o = pamkit(&["compare", "--scenario", "seed000", "--tuned", t]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("At the seed's gains") && out.contains("Tuned (gain-scheduling)"));
    // `pamkit robustness --tuned` runs it on every sample.
    let rb = dir.path().join("rb");
    let o = pamkit(&[
        "robustness",
        "--rig",
        "carbonell-pma",
        "--scenario",
        "seed000",
        "--controller",
        "gain-scheduling",
        "--samples",
        "2",
        "--tuned",
        t,
        "--out",
        rb.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn compare_tunes_every_controller_with_one_budget() {
    let o = pamkit(&[
        "compare",
        "--scenario",
        "seed002-ramp-40deg-0kg-linear",
        "--tune-budget",
        "10",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for c in ["pi", "enhanced-pid", "sliding-mode-observer"] {
        assert!(
            out.contains(&format!("| {c} | tuned |")),
            "{c} untuned:\n{out}"
        );
    }
    assert!(
        stderr(&o).contains("hinf: nothing to tune"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn bad_tunes_fail_cleanly_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.json");
    let o_arg = out.to_str().unwrap();
    let base = [
        "tune",
        "--scenario",
        "seed000",
        "--controller",
        "backstepping",
    ];
    let cases: [(&[&str], &[&str]); 7] = [
        (&["--budget", "0"], &["budget"]),
        (
            &["--bound", "k9=1:2"],
            &["has no tunable k9", "k1, k2, gamma"],
        ),
        (&["--bound", "k1=-1:2"], &["bound k1"]),
        (&["--objective", "weight=x"], &["objective weight=x"]),
        (&["--samples", "3"], &["--spread"]),
        (&["--objective", "max-saturated=2"], &["a fraction"]),
        (&["--fault", "dropout@1"], &["linear-axis"]),
    ];
    for (extra, needles) in cases {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--out", o_arg]);
        let o = pamkit(&args);
        assert_clean_failure(&o, needles);
        assert!(!out.exists(), "{extra:?} wrote {o_arg}");
    }
    // A tuned file of another controller is refused by name.
    std::fs::write(
        &out,
        r#"{"controller": "sliding-mode", "parameters": {"k1": 30}}"#,
    )
    .unwrap();
    let o = pamkit(&[
        "sim",
        "--rig",
        "carbonell-pma",
        "--scenario",
        "seed000",
        "--controller",
        "backstepping",
        "--tuned",
        o_arg,
    ]);
    assert_clean_failure(&o, &["tuned for sliding-mode, not backstepping"]);
}
