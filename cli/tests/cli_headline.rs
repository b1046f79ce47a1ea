//! README's headline figures of the seed 001 cascade, pinned in the commands' own
//! configuration: `pamkit demo` (seed001-mismatch, nmpc-hjb, the full 80 s) and `pamkit sim
//! --rig linear-axis --scenario seed001 --controller nmpc-hjb`. The figures are read from
//! README's table and must equal the runs' at the precision README prints them, so README and
//! the code cannot drift apart.

mod common;

use common::{pamkit, stderr};

const README: &str = include_str!("../../README.md");

/// The numbers of README's headline row that starts with `label`, in order.
fn readme_numbers(label: &str) -> Vec<(f64, usize)> {
    let row = README
        .lines()
        .find(|l| l.starts_with(&format!("| {label}")))
        .unwrap_or_else(|| panic!("README has no headline row `{label}`"));
    let figure = row.split('|').nth(2).expect("a figure cell");
    figure
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .filter(|s| !s.is_empty() && s.chars().any(|c| c.is_ascii_digit()))
        .map(|s| {
            let decimals = s.split_once('.').map_or(0, |(_, d)| d.len());
            (s.parse().unwrap(), decimals)
        })
        .collect()
}

/// `value` printed at `decimals` decimals, as README prints it.
fn as_printed(value: f64, decimals: usize) -> f64 {
    format!("{value:.decimals$}").parse().unwrap()
}

fn summary(args: &[&str], dir: &std::path::Path) -> serde_json::Value {
    let path = dir.join("summary.json");
    let mut all: Vec<&str> = args.to_vec();
    let p = path.to_str().unwrap();
    all.extend(["--summary", p]);
    let o = pamkit(&all);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

#[test]
fn the_demo_gives_readmes_headline_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("demo");
    let o = pamkit(&["demo", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let got = [
        s["phases"]["max_error_moving_m"].as_f64().unwrap() * 1e3,
        s["phases"]["steady_state_error_m"].as_f64().unwrap() * 1e3,
        s["tracking"]["mean_pressure_max_abs_bar"].as_f64().unwrap(),
        s["effort"]["input_hf_rms"].as_f64().unwrap(),
        s["effort"]["saturated_fraction"].as_f64().unwrap() * 100.0,
    ];
    // "0.435 mm moving, 0.066 mm at rest, 0.014 bar; valve HF RMS 0.083 V, 0 % saturated"
    let numbers = readme_numbers("seed 001 cascade on the mismatch plant");
    assert_eq!(numbers.len(), 5, "{numbers:?}");
    for ((readme, decimals), value) in numbers.into_iter().zip(got) {
        assert_eq!(
            as_printed(value, decimals),
            readme,
            "README {readme}, run {value}"
        );
    }
}

#[test]
fn the_nominal_cascade_gives_readmes_headline_figure() {
    let dir = tempfile::tempdir().unwrap();
    let s = summary(
        &[
            "sim",
            "--rig",
            "linear-axis",
            "--scenario",
            "seed001",
            "--controller",
            "nmpc-hjb",
            "--log",
            "/dev/null",
        ],
        dir.path(),
    );
    // "0.224 mm" (the row's label holds the target 0.5 mm first).
    let numbers = readme_numbers("seed 001 cascade, nominal plant");
    let (readme, decimals) = numbers[0];
    let moving = s["phases"]["max_error_moving_m"].as_f64().unwrap() * 1e3;
    assert_eq!(
        as_printed(moving, decimals),
        readme,
        "README {readme}, run {moving}"
    );
}
