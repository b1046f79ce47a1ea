//! `pamkit compare --scenario S [--json FILE] [--plot FILE]`: every controller of the
//! scenario's rig on the scenario; a Markdown table on stdout, the comparison JSON of
//! DESIGN.md and an overlay plot of the tracking errors and inputs.

use crate::cascade::compare::{overlay, run_comparison};
use crate::cascade::scenario::{Scenario, ScenarioName};
use crate::error::Error;
use crate::plant::integrate::FixedMethod;
use crate::plant::simulate::{Integrator, SimOptions};
use crate::plant::RigParams;
use crate::plot::plot_log;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub(crate) struct CompareArgs {
    /// Built-in scenario: seed000 or seed000-slow (carbonell-pma).
    #[arg(long)]
    scenario: String,
    /// Rig parameter file (JSON, as printed by `pamkit rig show NAME`); default: embedded.
    #[arg(long, value_name = "FILE")]
    rig_file: Option<PathBuf>,
    /// Simulated time, seconds; default: the scenario's.
    #[arg(long, value_name = "SECONDS")]
    duration: Option<f64>,
    /// Controller sample time, seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = 1e-3)]
    sample_time_s: f64,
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
    let sim = params.simulator()?;
    let options = SimOptions {
        duration_s: args.duration.unwrap_or(scenario.duration_s),
        sample_time_s: args.sample_time_s,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: sim.default_substeps(args.sample_time_s),
        },
    };
    options.validate()?;
    let (comparison, runs) = run_comparison(&params, &scenario, &options)?;
    say!(
        "{} on {}, {} s at {} s sampling (metrics after {} s)\n",
        scenario.name,
        scenario.rig.as_str(),
        options.duration_s,
        options.sample_time_s,
        crate::cascade::compare::TRANSIENT_S
    );
    say!("{}", comparison.markdown());
    if let Some(path) = &args.json {
        comparison.write_json(path)?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(path) = &args.plot {
        let title = format!("{}: tracking error and input", scenario.name);
        plot_log(&overlay(&comparison, &runs), path, &title)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}
