//! `pamkit compare --scenario S [--json FILE] [--plot FILE]`: every controller of the
//! scenario's rig on the scenario; a Markdown table on stdout, the comparison JSON of
//! DESIGN.md and an overlay plot of the tracking errors and inputs.

use crate::plot::plot_log;
use clap::Args;
use pamkit::api::compare::compare_scenario;
use pamkit::cascade::compare::{overlay, DisplayUnits, TRANSIENT_S};
use pamkit::cascade::phase_compare::{phase_markdown, phase_overlay};
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::error::Error;
use pamkit::plant::{RigName, RigParams};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub(crate) struct CompareArgs {
    /// Built-in scenario: seed000, seed000-slow (carbonell-pma), seed002-ramp-10deg[-upper|
    /// -middle|-lower], seed002-ramp-40deg-0kg, -3kg, -6kg (ikerlan-arm: all five controllers
    /// on the nonlinear arm; add the suffix -linear, e.g. seed002-ramp-40deg-0kg-linear, for the
    /// single-valve laws on the seed's linear models G0, G3N, G6), seed001,
    /// seed001-mismatch (linear-axis: the cascade and its ablations), seed003,
    /// seed003-mismatch (high-speed-axis).
    #[arg(long)]
    scenario: String,
    /// Rig parameter file (JSON, as printed by `pamkit rig show NAME`); default: embedded.
    #[arg(long, value_name = "FILE")]
    rig_file: Option<PathBuf>,
    /// Simulated time, seconds; default: the scenario's.
    #[arg(long, value_name = "SECONDS")]
    duration: Option<f64>,
    /// Controller sample time, seconds; default: the scenario's (2 ms on seed 002's, section
    /// V), else 1 ms.
    #[arg(long, value_name = "SECONDS")]
    sample_time_s: Option<f64>,
    /// Comparison JSON (`{"scenario", "rows": [{"controller", "metrics"}]}`).
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Overlay plot of the tracking errors and inputs, .png or .svg.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

pub(crate) fn run(args: CompareArgs) -> Result<(), Error> {
    let scenario = Scenario::builtin(args.scenario.parse::<ScenarioName>()?);
    let params = match &args.rig_file {
        Some(path) => RigParams::from_file(scenario.rig, path)?,
        None => RigParams::default_for(scenario.rig),
    };
    let (comparison, runs, options) =
        compare_scenario(&params, &scenario, args.duration, args.sample_time_s)?;
    let window = match scenario.reference.sine() {
        Some(_) => format!("tracking metrics after {} s", TRANSIENT_S),
        None => "metrics from the start of the move".into(),
    };
    say!(
        "{} on {}, {} s at {} s sampling ({window})\n",
        scenario.name,
        scenario.rig.as_str(),
        options.duration_s,
        options.sample_time_s,
    );
    say!("{}", comparison.markdown(DisplayUnits::of(scenario.rig)));
    let phased = matches!(scenario.rig, RigName::HighSpeedAxis | RigName::LinearAxis);
    if phased {
        say!("By phase (moving: while the reference moves; steady state: after 0.5 s at rest)\n");
        say!(
            "{}",
            phase_markdown(&comparison, &runs, &scenario.reference)
        );
    }
    if let Some(path) = &args.json {
        comparison.write_json(path)?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(path) = &args.plot {
        let title = format!("{}: every controller", scenario.name);
        let log = if phased {
            phase_overlay(&comparison, &runs)
        } else {
            overlay(&comparison, &runs)
        };
        plot_log(&log, path, &title)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}
