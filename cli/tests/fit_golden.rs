//! Golden files of `pamkit fit`: every kind (with and without the pressure log's valve column,
//! both forms of force and volume, a split, a validation log, a joint fit) and `pamkit fit
//! merge` of each mergeable kind, run through the binary on the small logs of
//! `tests/data/fit_golden/`, their model, report and merged rig files compared byte for byte
//! with the files recorded there before the fit pipeline moved from `src/cli` into
//! `pamkit::fit`.
//!
//! Record (only when a change of the numbers is intended, in a commit of its own):
//! `PAMKIT_RECORD_FIT_GOLDEN=1 cargo test -p pamkit --test fit_golden`.

mod common;

use common::{pamkit, stderr};
use std::path::{Path, PathBuf};

/// Where the logs and the recorded files live, relative to the crate (the reports name their
/// logs by the path given, so the binary runs in the crate's directory with relative paths).
const DIR: &str = "tests/data/fit_golden";

/// The small dynamic hysteresis model of the golden cases: two plays, one time constant.
const DYNAMIC_SMALL: &[&str] = &["--operators", "2", "--time-constants-s", "0.5"];

/// One fit: its name (the recorded `NAME.model.json`, `NAME.report.json`), kind and flags
/// besides `--out` and `--report` (pieces, joined).
struct FitCase {
    name: &'static str,
    kind: &'static str,
    args: &'static [&'static [&'static str]],
}

/// The datasheet force table with its columns' renames and units.
const DATASHEET: &[&str] = &[
    "--log",
    "data/festo-dmsp20-datasheet-force.csv",
    "--column",
    "p=pressure_kpa",
    "--column",
    "dl=contraction",
    "--pressure-reference",
    "gauge",
    "--nominal-length-m",
    "1.5",
];

/// The bench logs' force against pressure.
const BENCH_COLUMNS: &[&str] = &[
    "--column",
    "input=pressure_kpa",
    "--column",
    "output=force_n",
];

/// The pma log's force against position.
const PMA_COLUMNS: &[&str] = &["--column", "input=x_m", "--column", "output=u_n"];

const FITS: &[FitCase] = &[
    FitCase {
        name: "force-separable",
        kind: "force",
        args: &[DATASHEET],
    },
    FitCase {
        name: "force-double-sum",
        kind: "force",
        args: &[
            DATASHEET,
            &[
                "--form",
                "double-sum",
                "--p-degree",
                "2",
                "--dl-degree",
                "3",
                "--split",
                "0.8",
            ],
        ],
    },
    FitCase {
        name: "volume-product",
        kind: "volume",
        args: &[&["--log", "tests/data/fit_golden/volume.csv"]],
    },
    FitCase {
        name: "volume-bivariate",
        kind: "volume",
        args: &[&[
            "--log",
            "tests/data/fit_golden/volume.csv",
            "--form",
            "bivariate",
            "--dl-degree",
            "2",
            "--p-degree",
            "2",
            "--split",
            "0.6",
        ]],
    },
    FitCase {
        name: "hysteresis",
        kind: "hysteresis",
        args: &[
            &["--log", "tests/data/fit_golden/bench30.csv"],
            BENCH_COLUMNS,
            &["--split", "0.7"],
        ],
    },
    FitCase {
        name: "hysteresis-joint-free",
        kind: "hysteresis",
        args: &[
            &[
                "--log",
                "tests/data/fit_golden/bench30.csv",
                "--log",
                "tests/data/fit_golden/bench23.csv",
            ],
            BENCH_COLUMNS,
            &[
                "--thresholds",
                "0,50,150,300",
                "--free-weights",
                "--no-offset",
            ],
        ],
    },
    FitCase {
        name: "aspi",
        kind: "aspi",
        args: &[
            &[
                "--log",
                "tests/data/fit_golden/bench30.csv",
                "--validate",
                "tests/data/fit_golden/bench23.csv",
            ],
            BENCH_COLUMNS,
            &["--operators", "3", "--shift-factors", "0.6,0.8"],
        ],
    },
    FitCase {
        name: "hysteresis-contraction",
        kind: "hysteresis",
        args: &[
            &["--log", "tests/data/fit_golden/pma.csv"],
            PMA_COLUMNS,
            &["--operators", "4"],
        ],
    },
    FitCase {
        name: "aspi-contraction",
        kind: "aspi",
        args: &[
            &["--log", "tests/data/fit_golden/pma.csv"],
            PMA_COLUMNS,
            &["--operators", "3", "--no-shifts", "--g-degree", "1"],
        ],
    },
    FitCase {
        name: "dynamic-hysteresis",
        kind: "dynamic-hysteresis",
        args: &[
            &[
                "--log",
                "tests/data/fit_golden/bench30.csv",
                "--validate",
                "tests/data/fit_golden/bench23.csv",
            ],
            BENCH_COLUMNS,
            DYNAMIC_SMALL,
            &["--knots", "0"],
        ],
    },
    FitCase {
        name: "dynamic-hysteresis-knots-hold-out",
        kind: "dynamic-hysteresis",
        args: &[
            &["--log", "tests/data/fit_golden/bench30.csv"],
            BENCH_COLUMNS,
            DYNAMIC_SMALL,
            &["--knots", "3", "--hold-out-s", "10:14,26:30"],
        ],
    },
    FitCase {
        name: "dynamic-hysteresis-force-lag",
        kind: "dynamic-hysteresis",
        args: &[
            &["--log", "tests/data/fit_golden/bench30.csv"],
            BENCH_COLUMNS,
            DYNAMIC_SMALL,
            &["--knots", "3", "--force-time-constant-s", "0.05"],
        ],
    },
    FitCase {
        name: "dynamic-hysteresis-no-time",
        kind: "dynamic-hysteresis",
        args: &[
            &["--log", "tests/data/fit_golden/pma.csv"],
            PMA_COLUMNS,
            &[
                "--operators",
                "1",
                "--g-degree",
                "2",
                "--time-constants-s",
                "0.2",
                "--sample-time-s",
                "0.002",
                "--knots",
                "0",
            ],
        ],
    },
    FitCase {
        name: "pma",
        kind: "pma",
        args: &[&["--log", "tests/data/fit_golden/pma.csv", "--split", "0.75"]],
    },
    FitCase {
        name: "pma-known-mass",
        kind: "pma",
        args: &[&[
            "--log",
            "tests/data/fit_golden/pma.csv",
            "--mass-kg",
            "2.5",
            "--min-speed-mps",
            "0.01",
            "--half-window",
            "6",
        ]],
    },
    FitCase {
        name: "pressure",
        kind: "pressure",
        args: &[&["--log", "tests/data/fit_golden/pressure.csv"]],
    },
    FitCase {
        name: "pressure-valve",
        kind: "pressure",
        args: &[&[
            "--log",
            "tests/data/fit_golden/pressure-valve.csv",
            "--validate",
            "tests/data/fit_golden/pressure-valve.csv",
            "--rig",
            "linear-axis",
            "--half-window",
            "8",
        ]],
    },
];

/// One merge: its name (the recorded `NAME.rig.json`), the rig and the fit whose model it
/// writes in.
const MERGES: &[(&str, &str, &str)] = &[
    ("merge-force", "linear-axis", "force-separable"),
    ("merge-volume", "ikerlan-arm", "volume-product"),
    ("merge-pressure", "high-speed-axis", "pressure"),
    ("merge-pressure-valve", "linear-axis", "pressure-valve"),
    ("merge-pma", "carbonell-pma", "pma"),
    (
        "merge-hysteresis",
        "high-speed-axis",
        "hysteresis-contraction",
    ),
    ("merge-aspi", "high-speed-axis", "aspi-contraction"),
];

fn crate_dir() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

/// Runs the binary in the crate's directory; panics with its standard error on failure.
fn run(args: &[&str]) {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_pamkit"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .current_dir(crate_dir())
        .args(args)
        .output()
        .expect("pamkit runs");
    assert!(o.status.success(), "pamkit {args:?}: {}", stderr(&o));
}

/// Compares `written` with the recorded `DIR/name` (or records it); a difference is pushed to
/// `diffs`.
fn check(written: &Path, name: &str, diffs: &mut Vec<String>) {
    let golden = crate_dir().join(DIR).join(name);
    let now = std::fs::read(written).unwrap_or_else(|e| panic!("{}: {e}", written.display()));
    if std::env::var_os("PAMKIT_RECORD_FIT_GOLDEN").is_some() {
        std::fs::write(&golden, &now).unwrap();
        return;
    }
    match std::fs::read(&golden) {
        Ok(recorded) if recorded == now => {}
        Ok(_) => diffs.push(format!("{name}: differs from {}", golden.display())),
        Err(e) => diffs.push(format!(
            "{name}: {e} (record with PAMKIT_RECORD_FIT_GOLDEN=1)"
        )),
    }
}

#[test]
fn every_fit_kind_and_merge_reproduce_the_recorded_files_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let out = |file: String| dir.path().join(file);
    let mut diffs = Vec::new();
    for case in FITS {
        let (model, report) = (
            out(format!("{}.model.json", case.name)),
            out(format!("{}.report.json", case.name)),
        );
        let mut args = vec!["fit", case.kind];
        args.extend(case.args.iter().flat_map(|a| a.iter().copied()));
        args.extend([
            "--out",
            model.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ]);
        run(&args);
        check(&model, &format!("{}.model.json", case.name), &mut diffs);
        check(&report, &format!("{}.report.json", case.name), &mut diffs);
    }
    for (name, rig, fit) in MERGES {
        let (model, merged) = (
            out(format!("{fit}.model.json")),
            out(format!("{name}.rig.json")),
        );
        run(&[
            "fit",
            "merge",
            "--rig",
            rig,
            "--model",
            model.to_str().unwrap(),
            "--out",
            merged.to_str().unwrap(),
        ]);
        check(&merged, &format!("{name}.rig.json"), &mut diffs);
    }
    assert!(diffs.is_empty(), "{}", diffs.join("\n"));
}

#[test]
fn an_unknown_fit_kind_is_a_clean_error() {
    let o = pamkit(&["fit", "gearbox", "--log", "x.csv"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("gearbox"), "{}", stderr(&o));
}
