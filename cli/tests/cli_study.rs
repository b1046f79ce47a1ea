//! `pamkit study` as a user runs it: `--list`, the horizon study on a short run whose M = 15
//! row is the figure `pamkit sim` gives for the same run at the default horizon (an
//! independent route through the engine), its files, and clean errors.

mod common;

use common::{assert_clean_failure, pamkit, stderr, stdout};

fn read(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn list_names_the_studies() {
    let o = pamkit(&["study", "--list"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("| horizon | seed 001 sections 4.2 and 6"),
        "{}",
        stdout(&o)
    );
    assert!(
        stdout(&o).contains("| seed002-bode | seed 002 Fig. 3"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn the_bode_study_writes_its_files_with_a_verdict_per_load() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let o = pamkit(&["study", "seed002-bode", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let loads = read(&out.join("seed002-bode.json"));
    let loads = loads.as_array().unwrap();
    assert_eq!(loads.len(), 3);
    assert_eq!(loads[1]["model"], "G3N");
    assert_eq!(loads[1]["points"].as_array().unwrap().len(), 31);
    for f in [
        "seed002-bode.md",
        "seed002-bode-magnitude.png",
        "seed002-bode-phase.png",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let o = pamkit(&["study", "seed002-bode", "--horizons", "15"]);
    assert_clean_failure(&o, &["--horizons", "horizon study"]);
}

#[test]
fn the_horizon_study_matches_sim_at_the_seeds_horizon_and_writes_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let o = pamkit(&[
        "study",
        "horizon",
        "--horizons",
        "6,15",
        "--duration",
        "10",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let study = read(&out.join("horizon.json"));
    let rows = study["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    for f in ["horizon.md", "horizon-error.png", "horizon-solve-time.png"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    for scenario in ["seed001", "seed001-mismatch"] {
        let summary = dir.path().join(format!("{scenario}.json"));
        let o = pamkit(&[
            "sim",
            "--rig",
            "linear-axis",
            "--scenario",
            scenario,
            "--controller",
            "nmpc-hjb",
            "--duration",
            "10",
            "--summary",
            summary.to_str().unwrap(),
            "--log",
            "/dev/null",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let sim = read(&summary);
        let row = rows
            .iter()
            .find(|r| r["scenario"] == scenario && r["horizon"] == 15)
            .unwrap();
        assert_eq!(
            row["max_error_moving_m"], sim["phases"]["max_error_moving_m"],
            "{scenario}"
        );
        assert_eq!(
            row["rms_error_m"], sim["phases"]["rms_error_m"],
            "{scenario}"
        );
    }
    // M = 6 is the seed's "instability" on both plants: tens of mm against below 1 mm.
    for r in rows.iter().filter(|r| r["horizon"] == 6) {
        assert!(r["max_error_moving_m"].as_f64().unwrap() > 0.01, "{r}");
    }
    let verdicts = study["verdicts"].as_array().unwrap();
    assert!(
        verdicts[1].as_str().unwrap().contains("unstable at M = 6"),
        "{verdicts:?}"
    );
}

#[test]
fn bad_studies_and_horizons_fail_cleanly() {
    let o = pamkit(&["study", "nowhere"]);
    assert_clean_failure(&o, &["study", "nowhere", "horizon"]);
    let o = pamkit(&["study", "horizon", "--horizons", "6,8"]);
    assert_clean_failure(&o, &["horizons", "M = 15"]);
    let o = pamkit(&["study", "horizon", "--horizons", "0,15"]);
    assert_clean_failure(&o, &["--horizons", "1-200"]);
}
