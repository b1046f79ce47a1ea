//! `pamkit experiment`: the identification experiments of `pamkit::identify` on a simulated
//! rig (the "true" plant of `--rig-file`), written as the logs `pamkit fit rig` reads, and the
//! dynamic experiment's references as a plan to play on a real rig.

use crate::plot::check_distinct_outputs;
use crate::sim::progress_bar;
use clap::{Args, ValueEnum};
use pamkit::error::Error;
use pamkit::identify::{DynamicExperiment, StaticExperiment};
use pamkit::plant::{RigName, RigParams};
use std::path::PathBuf;

/// Which experiment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum Kind {
    /// Carriage clamped at 12 positions, pressures stepped 0-6 bar gauge; load cell and volume
    /// read at each point (columns muscle, x_m, dl_m, p_bar [gauge], force_n, volume_m3).
    Static,
    /// Free carriage under two pressure loops with random steps of mean and differential
    /// pressure and a valve dither (columns t_s, x_m, p_l_bar, p_r_bar [absolute], u_l_v,
    /// u_r_v).
    Dynamic,
}

#[derive(Args, Debug)]
pub(crate) struct ExperimentArgs {
    /// static or dynamic.
    #[arg(long, value_enum)]
    kind: Kind,
    /// The rig (linear-axis: the seed 001 axis).
    #[arg(long, default_value = "linear-axis")]
    rig: String,
    /// The true plant's parameters (default: the embedded rig).
    #[arg(long, value_name = "FILE")]
    rig_file: Option<PathBuf>,
    /// Dynamic: duration, s.
    #[arg(long, value_name = "S", default_value_t = 120.0)]
    duration: f64,
    /// Dynamic: sample time, s.
    #[arg(long, value_name = "S", default_value_t = 1e-3)]
    sample_time_s: f64,
    /// Dynamic: largest differential pressure step, bar.
    #[arg(long, value_name = "BAR", default_value_t = 1.0)]
    differential_bar: f64,
    /// Dynamic: valve dither amplitude, V.
    #[arg(long, value_name = "V", default_value_t = 0.4)]
    dither_v: f64,
    /// Static: clamped carriage positions, evenly over the stroke 0.02-0.29 m.
    #[arg(long, default_value_t = 12)]
    positions: usize,
    /// Static: pressure levels, evenly over 0 to --max-gauge-bar.
    #[arg(long, default_value_t = 13)]
    pressure_levels: usize,
    /// Static: first and last clamped position, m (inside the rig's [0, max_contraction_m]).
    #[arg(long, value_name = "LO:HI", default_value = "0.02:0.29", value_parser = parse_range)]
    stroke_m: (f64, f64),
    /// Static: highest gauge pressure of the steps, bar (at most the rig's maximum).
    #[arg(long, value_name = "BAR", default_value_t = 6.0)]
    max_gauge_bar: f64,
    /// Seed of the excitation and of the instruments' noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// The log to write (CSV).
    #[arg(long, value_name = "FILE")]
    log: PathBuf,
    /// Dynamic: also write the references and dithers (CSV) to play on a real rig.
    #[arg(long, value_name = "FILE")]
    plan: Option<PathBuf>,
}

pub(crate) fn run(args: ExperimentArgs) -> Result<(), Error> {
    let rig: RigName = args.rig.parse()?;
    if let Some(plan) = &args.plan {
        check_distinct_outputs(&[("--log", args.log.as_path()), ("--plan", plan.as_path())])?;
    }
    let params = RigParams::from_file_or_default(rig, args.rig_file.as_deref())?;
    let RigParams::LinearAxis(axis) = params else {
        return Err(Error::invalid(
            "--rig",
            format!(
                "the identification experiments are those of the linear axis (seed 001); {} \
                 has no whole-rig experiment (docs/identify-then-control.md says why)",
                rig.as_str()
            ),
        ));
    };
    match args.kind {
        Kind::Static => {
            if args.plan.is_some() {
                return Err(Error::invalid(
                    "--plan",
                    "the static experiment's plan is its grid of positions and pressures \
                     (the log's x_m and p_bar columns)",
                ));
            }
            let experiment = StaticExperiment {
                seed: args.seed,
                positions: args.positions,
                pressure_levels: args.pressure_levels,
                stroke_m: args.stroke_m,
                max_gauge_bar: args.max_gauge_bar,
            };
            let log = experiment.run(&axis)?;
            log.write_csv(&args.log)?;
            say!(
                "static experiment: {} positions x {} pressures x 2 muscles = {} points",
                experiment.positions,
                experiment.pressure_levels,
                log.rows()
            );
        }
        Kind::Dynamic => {
            let experiment = DynamicExperiment {
                duration_s: args.duration,
                sample_time_s: args.sample_time_s,
                differential_bar: args.differential_bar,
                dither_v: args.dither_v,
                seed: args.seed,
                ..DynamicExperiment::default()
            };
            crate::signals::install()?;
            let bar = progress_bar(0);
            let run = experiment.run(&axis, &mut |done, total| {
                bar.set_length(total);
                bar.set_position(done);
            });
            bar.finish_and_clear();
            let run = run?;
            run.log.write_csv(&args.log)?;
            if let Some(plan) = &args.plan {
                run.plan.write_csv(plan)?;
            }
            say!(
                "dynamic experiment: {} samples over {} s; carriage {:.1}-{:.1} mm, pressures \
                 {:.2}-{:.2} bar, valve commands at a limit {:.2} % of the time",
                run.log.rows(),
                args.duration,
                run.position_range_m.0 * 1e3,
                run.position_range_m.1 * 1e3,
                run.pressure_range_pa.0 * 1e-5,
                run.pressure_range_pa.1 * 1e-5,
                100.0 * run.saturated_fraction
            );
            if let Some(plan) = &args.plan {
                say!("wrote {}", plan.display());
            }
        }
    }
    say!("wrote {}", args.log.display());
    Ok(())
}

/// `LO:HI` as two numbers.
fn parse_range(text: &str) -> Result<(f64, f64), String> {
    let (a, b) = text
        .split_once(':')
        .ok_or_else(|| format!("`{text}`: expected LO:HI, e.g. 0.02:0.29"))?;
    let number = |s: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|e| format!("`{s}` in `{text}`: {e}"))
    };
    Ok((number(a)?, number(b)?))
}
