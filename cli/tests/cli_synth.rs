//! `pamkit synth hjb`, `pamkit eval` and `pamkit synth pressure-table` as a user runs them:
//! outputs checked against closed forms and the library, clean failures on bad input.

mod common;

use common::{assert_clean_failure, pamkit, stdout};

use pamkit::control::pressure_loop::{PressureLoop, PressureLoopSettings, PressureLoopTable};
use pamkit::plant::linear_axis::LinearAxisParams;
use std::path::Path;

/// `x' = x² + u`, `J = 1/2 ∫ x² + u² dt`: `V' = x² + x sqrt(1 + x²)`.
const SCALAR: &str = r#"{"n": 1, "m": 1,
  "f": [{"nvars": 1, "terms": [{"exp": [2], "coef": 1.0}]}],
  "g": [[{"nvars": 1, "terms": [{"exp": [0], "coef": 1.0}]}]],
  "q": [[1.0]], "r": [[1.0]]}"#;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn parse_after(out: &str, key: &str) -> f64 {
    let line = out.lines().find(|l| l.starts_with(key)).expect(key);
    line[key.len()..]
        .trim_matches(|c| c == '[' || c == ']' || c == ' ')
        .parse()
        .unwrap()
}

#[test]
fn synth_hjb_then_eval_gives_the_closed_form_series() {
    let dir = tempfile::tempdir().unwrap();
    let sys = write(dir.path(), "sys.json", SCALAR);
    let law = dir.path().join("law.json");
    let law = law.to_str().unwrap();
    let o = pamkit(&[
        "synth", "hjb", "--system", &sys, "--degree", "3", "--out", law,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout(&o).contains("order"), "{}", stdout(&o));
    let o = pamkit(&["eval", law, "--x", "0.5"]);
    assert!(o.status.success());
    let out = stdout(&o);
    // u = -x - x² - x³/2 and V = x²/2 + x³/3 + x⁴/8 at x = 0.5.
    let (x, u, v) = (0.5f64, parse_after(&out, "u = "), parse_after(&out, "V = "));
    assert!((u - (-x - x * x - x.powi(3) / 2.0)).abs() < 1e-12, "{out}");
    assert!(
        (v - (x * x / 2.0 + x.powi(3) / 3.0 + x.powi(4) / 8.0)).abs() < 1e-12,
        "{out}"
    );
    let o = pamkit(&["eval", law, "--x", "0.5,0.1"]);
    assert_clean_failure(&o, &["`x`", "1 states"]);
}

#[test]
fn synth_hjb_rejects_bad_systems_naming_file_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("law.json");
    let out = out.to_str().unwrap();
    let cases: [(&str, &str, &str, &[&str]); 3] = [
        (
            "r.json",
            r#""r": [[1.0]]"#,
            r#""r": [[0.0]]"#,
            &["r.json", "not positive definite"],
        ),
        (
            "q.json",
            r#""q": [[1.0]]"#,
            r#""q": [[1.0, 0.0]]"#,
            &["q.json", "q[0]"],
        ),
        (
            "t.json",
            r#""q":"#,
            r#""Q":"#,
            &["t.json", "line", "unknown field `Q`"],
        ),
    ];
    for (name, from, to, needles) in cases {
        let sys = write(dir.path(), name, &SCALAR.replace(from, to));
        let o = pamkit(&[
            "synth", "hjb", "--system", &sys, "--degree", "2", "--out", out,
        ]);
        assert_clean_failure(&o, needles);
    }
    assert!(!Path::new(out).exists(), "no output on failure");
}

#[test]
fn pressure_table_writes_a_table_and_a_plot() {
    let dir = tempfile::tempdir().unwrap();
    let table = dir.path().join("table.json");
    let plot = dir.path().join("law.svg");
    let o = pamkit(&[
        "synth",
        "pressure-table",
        "--rig",
        "linear-axis",
        "--degree",
        "3",
        "--grid",
        "11x5",
        "--out",
        table.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::metadata(&plot).unwrap().len() > 1000);
    let t = PressureLoopTable::from_json(&std::fs::read_to_string(&table).unwrap()).unwrap();
    assert_eq!(
        (
            t.table.axes[0].points,
            t.table.axes[1].points,
            t.table.degree
        ),
        (11, 5, 3)
    );
    // The same table from the library.
    let pl = PressureLoop::new(
        &LinearAxisParams::default(),
        PressureLoopSettings::default(),
    )
    .unwrap();
    let want = pl.synthesise_table([11, 5], &|| {}).unwrap();
    assert_eq!(
        t.table.feedback_coefficients,
        want.table.feedback_coefficients
    );
}

#[test]
fn pressure_table_rejects_bad_grids_rigs_and_settings() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.json");
    let out = out.to_str().unwrap();
    let o = pamkit(&["synth", "pressure-table", "--grid", "101", "--out", out]);
    assert_clean_failure(&o, &["`grid`", "101"]);
    let o = pamkit(&[
        "synth",
        "pressure-table",
        "--rig",
        "carbonell-pma",
        "--out",
        out,
    ]);
    assert_clean_failure(&o, &["carbonell-pma", "linear-axis"]);
    let o = pamkit(&["synth", "pressure-table", "--print-settings"]);
    assert!(o.status.success());
    let settings = write(
        dir.path(),
        "s.json",
        &stdout(&o).replace("\"taylor_degree\": 5", "\"taylor_degree\": 2"),
    );
    let o = pamkit(&[
        "synth",
        "pressure-table",
        "--settings",
        &settings,
        "--out",
        out,
    ]);
    assert_clean_failure(&o, &["taylor_degree"]);
    assert!(!Path::new(out).exists());
}

#[test]
fn an_absurd_grid_is_an_error_not_an_overflow() {
    // Regression: the grid sides were multiplied unchecked for the progress bar.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.json");
    let o = pamkit(&[
        "synth",
        "pressure-table",
        "--rig",
        "linear-axis",
        "--grid",
        "99999999999x99999999999",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_clean_failure(&o, &["grid", "each 2 to 10000"]);
    assert!(!out.exists());
}
