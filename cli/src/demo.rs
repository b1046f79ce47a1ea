//! `pamkit demo`: the product's main job on the embedded default rig, no files needed:
//! `pamkit sim --rig linear-axis --scenario seed001-mismatch --controller nmpc-hjb`, the full
//! seed 001 cascade on the plant that differs from its model, writing the log, the summary,
//! the Fig. 4 plot and the solve-time histogram into one folder.

use super::sim::SimArgs;
use clap::{Args, Parser};
use pamkit::cascade::summary::SimSummary;
use pamkit::error::Error;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub(crate) struct DemoArgs {
    /// Output folder (created if missing): log.csv, summary.json, fig4.png, solve-time.png.
    #[arg(long, value_name = "DIR", default_value = "pamkit-out")]
    out: PathBuf,
    /// Scenario: seed001-mismatch (the rig-like plant) or seed001 (plant = model).
    #[arg(long, default_value = "seed001-mismatch")]
    scenario: String,
    /// Controller: nmpc-hjb or one of its ablations (see `pamkit sim --help`).
    #[arg(long, default_value = "nmpc-hjb")]
    controller: String,
    /// Simulated time, seconds; default: the scenario's 80 s.
    #[arg(long, value_name = "SECONDS")]
    duration: Option<f64>,
}

/// `sim`'s arguments parsed on their own.
#[derive(Parser, Debug)]
struct SimCommand {
    #[command(flatten)]
    args: SimArgs,
}

pub(crate) fn run(demo: DemoArgs) -> Result<(), Error> {
    let out = |name: &str| demo.out.join(name).to_string_lossy().into_owned();
    let mut argv = vec![
        "sim".to_string(),
        "--rig".into(),
        "linear-axis".into(),
        "--scenario".into(),
        demo.scenario.clone(),
        "--controller".into(),
        demo.controller.clone(),
        "--log".into(),
        out("log.csv"),
        "--summary".into(),
        out("summary.json"),
        "--plot".into(),
        out("fig4.png"),
        "--histogram".into(),
        out("solve-time.png"),
    ];
    if let Some(d) = demo.duration {
        argv.extend(["--duration".into(), d.to_string()]);
    }
    eprintln!("pamkit {}", argv.join(" "));
    let sim = SimCommand::try_parse_from(&argv)
        .map_err(|e| Error::invalid("demo", e.to_string().trim().to_string()))?;
    std::fs::create_dir_all(&demo.out).map_err(|e| Error::io(&demo.out, e))?;
    let summary = super::scenario_run::run(&sim.args)?;
    say!("\n{}", figures_table(&summary, demo.scenario == "seed001"));
    Ok(())
}

/// The summary's figures against the targets and seed 001's real-rig figures
/// (section 6: about 4 mm during the moves, negligible at rest, about 0.12 bar).
fn figures_table(s: &SimSummary, nominal: bool) -> String {
    let solver = &s.solver;
    let (moving, steady) = s.phases.map_or((f64::NAN, f64::NAN), |p| {
        (p.max_error_moving_m, p.steady_state_error_m)
    });
    let pressure = s.tracking.mean_pressure_max_abs_bar.unwrap_or(f64::NAN);
    let (budget, p99) = (solver.budget_us, solver.p99_us);
    let moving_target = if nominal { "<= 0.5 mm" } else { "<= 1 mm" };
    let effort = s.effort.as_ref().map(|e| e.worst).unwrap_or_default();
    let rows = [
        (
            "max position error while moving",
            format!("{:.3} mm", 1e3 * moving),
            moving_target,
            "about 4 mm",
        ),
        (
            "steady-state position error",
            format!("{:.3} mm", 1e3 * steady),
            "< 0.1 mm",
            "negligible",
        ),
        (
            "max mean-pressure error",
            format!("{pressure:.3} bar"),
            "<= 0.12 bar",
            "about 0.12 bar",
        ),
        (
            "valve command HF RMS (worst valve)",
            format!("{:.3} V", effort.input_hf_rms),
            "<= 0.1 V",
            "-",
        ),
        (
            "valve command mean rate / saturated",
            format!(
                "{:.1} V/s / {} %",
                effort.input_mean_abs_rate,
                pamkit::cascade::effort::percent_cell(effort.saturated_fraction)
            ),
            "-",
            "-",
        ),
        (
            "outer solve time p99",
            format!("{p99:.2} us ({:.3} % of {budget} us)", 100.0 * p99 / budget),
            "< 1 % of the budget",
            "-",
        ),
        (
            "deadline misses / failures",
            format!("{} / {}", solver.deadline_misses, solver.failures),
            "0 / 0",
            "-",
        ),
    ];
    let mut t =
        String::from("| figure | this run | target | seed 001 real rig |\n|---|---|---|---|\n");
    for (name, value, target, seed) in rows {
        t += &format!("| {name} | {value} | {target} | {seed} |\n");
    }
    t
}
