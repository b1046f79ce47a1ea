//! `pamkit experiment` and `pamkit fit rig` as a rig engineer runs them: both experiments on a
//! hidden rig, the whole-rig fit, then the seed 001 cascade designed on the identified rig and
//! run on the hidden one (`sim --rig-file identified.json --plant-file hidden.json`); and the
//! clean errors that write no rig file.

mod common;

#[path = "../../tests/common/hidden_rig.rs"]
mod hidden_rig;

use common::{assert_clean_failure, pamkit, stderr, stdout};
use pamkit::RigParams;
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn read(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn experiments_then_fit_rig_then_the_cascade_on_the_hidden_rig() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name);
    std::fs::write(
        p("hidden.json"),
        RigParams::LinearAxis(hidden_rig::hidden_rig()).to_json(),
    )
    .unwrap();
    let o = pamkit(&[
        "experiment",
        "--kind",
        "static",
        "--rig-file",
        s(&p("hidden.json")),
        "--log",
        s(&p("static.csv")),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("312 points"), "{}", stdout(&o));
    let header = std::fs::read_to_string(p("static.csv")).unwrap();
    assert!(header.starts_with("muscle,x_m,dl_m,p_bar,force_n,volume_m3\n"));
    let o = pamkit(&[
        "experiment",
        "--kind",
        "dynamic",
        "--rig-file",
        s(&p("hidden.json")),
        "--log",
        s(&p("dynamic.csv")),
        "--plan",
        s(&p("plan.csv")),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let log = std::fs::read_to_string(p("dynamic.csv")).unwrap();
    assert!(log.starts_with("t_s,x_m,p_l_bar,p_r_bar,u_l_v,u_r_v\n"));
    assert_eq!(log.lines().count(), 120_001);
    let plan = std::fs::read_to_string(p("plan.csv")).unwrap();
    assert!(plan.starts_with("t_s,p_mean_ref_bar,dp_ref_bar,dither_l_v,dither_r_v\n"));
    let o = pamkit(&[
        "fit",
        "rig",
        "--log",
        s(&p("dynamic.csv")),
        "--static",
        s(&p("static.csv")),
        "--out",
        s(&p("identified.json")),
        "--report",
        s(&p("report.json")),
        "--plot",
        s(&p("fit.png")),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("| carriage_mass_kg |") && out.contains("free run on the last 30.0 s"),
        "{out}"
    );
    assert!(std::fs::metadata(p("fit.png")).unwrap().len() > 10_000);
    let identified = read(&p("identified.json"));
    let mass = identified["carriage_mass_kg"].as_f64().unwrap();
    assert!((mass - 36.0).abs() < 0.05 * 36.0, "{mass}");
    let report = read(&p("report.json"));
    assert!(report["validation"][0]["x_fit_percent"].as_f64().unwrap() >= 95.0);
    assert!(report["identifiability"][0]
        .as_str()
        .unwrap()
        .contains("force scale and carriage mass"));
    // The cascade designed on the identified rig, on the hidden plant.
    let o = pamkit(&[
        "sim",
        "--rig",
        "linear-axis",
        "--rig-file",
        s(&p("identified.json")),
        "--plant-file",
        s(&p("hidden.json")),
        "--scenario",
        "seed001-mismatch",
        "--controller",
        "nmpc-hjb",
        "--summary",
        s(&p("summary.json")),
        "--log",
        s(&p("run.csv")),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = read(&p("summary.json"));
    let moving = summary["phases"]["max_error_moving_m"].as_f64().unwrap();
    assert!(moving < 1e-3, "{moving}");
}

#[test]
fn a_fit_that_cannot_determine_the_rig_says_what_is_missing_and_writes_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name);
    let o = pamkit(&[
        "experiment",
        "--kind",
        "dynamic",
        "--duration",
        "20",
        "--log",
        s(&p("d.csv")),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (out, report) = (p("out.json"), p("r.json"));
    let fit = |extra: &[&str], log: &Path| {
        let mut args = vec![
            "fit",
            "rig",
            "--log",
            s(log),
            "--out",
            s(&out),
            "--report",
            s(&report),
        ];
        args.extend_from_slice(extra);
        pamkit(&args)
    };
    let o = fit(&[], &p("d.csv"));
    assert_clean_failure(
        &o,
        &["carriage mass and muscle force", "--static", "--mass-kg"],
    );
    assert!(!p("out.json").exists() && !p("r.json").exists());
    // A time glitch on line 1002 of the log.
    let text = std::fs::read_to_string(p("d.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let fields: Vec<String> = lines[1001].split(',').map(String::from).collect();
    lines[1001] = std::iter::once("1.0005".to_string())
        .chain(fields[1..].iter().cloned())
        .collect::<Vec<_>>()
        .join(",");
    std::fs::write(p("glitch.csv"), lines.join("\n")).unwrap();
    let o = fit(&["--mass-kg", "30"], &p("glitch.csv"));
    assert_clean_failure(&o, &["glitch.csv", "line 100", "not uniformly sampled"]);
    assert!(!p("out.json").exists());
    // Only linear-axis has the whole-rig experiments and fit.
    let o = pamkit(&[
        "experiment",
        "--kind",
        "dynamic",
        "--rig",
        "high-speed-axis",
        "--log",
        s(&p("x.csv")),
    ]);
    assert_clean_failure(&o, &["--rig", "linear axis"]);
    let o = pamkit(&[
        "experiment",
        "--kind",
        "static",
        "--plan",
        s(&p("plan.csv")),
        "--log",
        s(&p("x.csv")),
    ]);
    assert_clean_failure(&o, &["--plan"]);
    assert!(!p("x.csv").exists());
}

#[test]
fn outputs_are_checked_before_anything_is_written_and_the_plot_follows_its_log() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name);
    for (name, seconds) in [("short.csv", "12"), ("long.csv", "30")] {
        let o = pamkit(&[
            "experiment",
            "--kind",
            "dynamic",
            "--duration",
            seconds,
            "--log",
            s(&p(name)),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let o = pamkit(&[
        "experiment",
        "--kind",
        "static",
        "--log",
        s(&p("static.csv")),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (out, report) = (p("out.json"), p("r.json"));
    let (short, long, stat) = (p("short.csv"), p("long.csv"), p("static.csv"));
    let fit = |extra: &[&str]| {
        let mut args = vec![
            "fit",
            "rig",
            "--log",
            s(&short),
            "--log",
            s(&long),
            "--static",
            s(&stat),
            "--out",
            s(&out),
            "--report",
            s(&report),
        ];
        args.extend_from_slice(extra);
        pamkit(&args)
    };
    // Regression: a plot of an unknown format failed after the rig file and report were
    // written; --out equal to --report overwrote the rig file.
    let o = fit(&["--plot", s(&p("fit.jpg"))]);
    assert_clean_failure(&o, &["fit.jpg", ".png or .svg"]);
    assert!(!out.exists() && !report.exists());
    let o = pamkit(&[
        "fit",
        "rig",
        "--log",
        s(&p("long.csv")),
        "--static",
        s(&p("static.csv")),
        "--out",
        s(&out),
        "--report",
        s(&out),
    ]);
    assert_clean_failure(&o, &["--report", "same file as --out"]);
    assert!(!out.exists());
    let o = pamkit(&[
        "experiment",
        "--kind",
        "dynamic",
        "--duration",
        "6",
        "--log",
        s(&p("x.csv")),
        "--plan",
        s(&p("x.csv")),
    ]);
    assert_clean_failure(&o, &["--plan", "same file as --log"]);
    // Regression: the plot paired the first validation with the first log, whatever their
    // lengths; two logs of 12 and 30 s now plot the first log's held-out part.
    let o = fit(&["--plot", s(&p("fit.png"))]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = read(&report);
    assert_eq!(r["validation"][0]["log_index"], 0);
    assert_eq!(r["validation"][0]["first_sample"], 9000);
    assert_eq!(r["validation"][1]["first_sample"], 22500);
    assert!(std::fs::metadata(p("fit.png")).unwrap().len() > 10_000);
}
