//! `pamkit reference`: a scenario's (or a reference file's) flat-output trajectory sampled
//! with its derivatives, the rig's feedforward along it (desired pressures and valve
//! commands, computed offline as seed 001 section 4.4 suggests), a feasibility check and a plot.

use crate::plot::plot_log;
use clap::Args;
use pamkit::cascade::feedforward::feedforward_for;
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::error::Error;
use pamkit::log::Log;
use pamkit::plant::{RigName, RigParams};
use pamkit_flatness::JET_LEN;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub(crate) struct ReferenceArgs {
    /// Built-in scenario: seed001 (linear-axis) or seed003 (high-speed-axis).
    #[arg(long)]
    scenario: Option<String>,
    /// Reference file instead of a scenario: a move-list CSV (t_s, duration_s and the rig's
    /// flat outputs) or a waypoint list .json (see README).
    #[arg(long, value_name = "FILE")]
    reference: Option<PathBuf>,
    /// Rig for --reference (a scenario brings its own).
    #[arg(long, default_value = "linear-axis")]
    rig: String,
    /// Rig parameter file (JSON, as printed by `pamkit rig show NAME`); default: embedded.
    #[arg(long, value_name = "FILE")]
    rig_file: Option<PathBuf>,
    /// Output CSV: time, each flat output and its derivatives, the feedforward.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Plot of the sampled reference, .png or .svg.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Sample time, seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = 1e-3)]
    sample_time_s: f64,
    /// Highest derivative written (1 to 4).
    #[arg(long, default_value_t = 3)]
    order: usize,
}

pub(crate) fn run(args: ReferenceArgs) -> Result<(), Error> {
    pamkit::error::require_positive("sample_time_s", args.sample_time_s)?;
    if !(1..JET_LEN).contains(&args.order) {
        return Err(Error::invalid("order", "must be 1 to 4"));
    }
    let scenario = match (&args.scenario, &args.reference) {
        (Some(name), None) => Scenario::builtin(name.parse::<ScenarioName>()?),
        (None, Some(path)) => Scenario::from_reference_file(args.rig.parse()?, path)?,
        _ => {
            return Err(Error::invalid(
                "scenario",
                "give either --scenario NAME or --reference FILE",
            ))
        }
    };
    let Scenario {
        name,
        rig,
        reference,
        duration_s,
        ..
    } = scenario;
    let params = RigParams::from_file_or_default(rig, args.rig_file.as_deref())?;
    let input_columns = params.simulator()?.excitation().input_columns;
    let mut inverse = feedforward_for(&params, reference.columns()).ok();
    let mut columns = vec!["t_s".to_string()];
    columns.extend(reference.sampled_columns(args.order));
    let drive = matches!(rig, RigName::LinearAxis | RigName::HighSpeedAxis);
    if inverse.is_some() {
        if drive {
            columns.extend(["ff_p_l_bar", "ff_p_r_bar"].map(String::from));
        }
        columns.extend(input_columns.iter().map(|c| format!("ff_{c}")));
    }
    let mut log = Log::new(columns);
    let outputs = reference.columns().len();
    let mut y = vec![[0.0; JET_LEN]; outputs];
    let mut row = Vec::new();
    let mut u = [0.0; 2];
    let steps = pamkit::plant::simulate::sample_count(duration_s, args.sample_time_s)?;
    for k in 0..=steps {
        let t = k as f64 * args.sample_time_s;
        row.clear();
        row.push(t);
        reference.sample_in_column_units(t, &mut y);
        for jet in &y {
            row.extend_from_slice(&jet[..=args.order]);
        }
        if let Some(inv) = inverse.as_mut() {
            reference.sample_si(t, &mut y);
            let infeasible = |e: pamkit_flatness::Infeasible| Error::Infeasible {
                t_s: t,
                detail: e.to_string(),
            };
            if drive {
                let x = inv.state_at(&y).map_err(infeasible)?;
                row.extend([x[2] * 1e-5, x[3] * 1e-5]);
            }
            inv.input_at(&y, &mut u).map_err(infeasible)?;
            row.extend_from_slice(&u[..input_columns.len()]);
        }
        log.push_row(&row);
    }
    log.write_csv(&args.out)?;
    say!(
        "{name} on {}: {} samples over {duration_s} s written to {}{}",
        rig.as_str(),
        log.rows(),
        args.out.display(),
        if inverse.is_some() {
            " (feasible for the rig at every sample)"
        } else {
            ""
        }
    );
    if let Some(path) = &args.plot {
        plot_log(&log, path, &format!("reference {name} ({})", rig.as_str()))?;
        say!("wrote {}", path.display());
    }
    Ok(())
}
