//! `pamkit sim`: open-loop simulation of a rig.

use crate::error::Error;
use crate::plant::integrate::{AdaptiveSettings, FixedMethod};
use crate::plant::signal::{InputSource, InputTable, OpenLoopInput, Waveform};
use crate::plant::simulate::{Integrator, SimOptions};
use crate::plant::{RigName, RigParams};
use crate::plot::plot_log;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub(crate) struct SimArgs {
    /// Rig to simulate (see `pamkit rigs`).
    #[arg(long, default_value = "linear-axis")]
    rig: String,
    /// Rig parameter file (JSON, as printed by `pamkit rig show NAME`); default: embedded.
    #[arg(long, value_name = "FILE")]
    rig_file: Option<PathBuf>,
    /// Input: `step`, `sine`, `chirp`, or a CSV file with `t_s` and the rig's input columns
    /// (e.g. `u_l_v,u_r_v` for the linear axis), interpolated linearly.
    #[arg(long, default_value = "sine")]
    input: String,
    /// Simulated time, seconds.
    #[arg(
        long,
        value_name = "SECONDS",
        default_value_t = 10.0,
        alias = "duration-s"
    )]
    duration: f64,
    /// Sample time (input hold and log period), seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = 1e-3)]
    sample_time_s: f64,
    /// Excitation amplitude in the rig's input unit (V for valves, N for the single muscle);
    /// default: the rig's own (printed at start).
    #[arg(long)]
    amplitude: Option<f64>,
    /// Sine frequency, Hz; default: the rig's own.
    #[arg(long)]
    frequency_hz: Option<f64>,
    /// Step time, seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = 0.5)]
    step_time_s: f64,
    /// Chirp start frequency, Hz.
    #[arg(long, default_value_t = 0.1)]
    chirp_start_hz: f64,
    /// Chirp end frequency, Hz (reached at the end of the run).
    #[arg(long, default_value_t = 5.0)]
    chirp_end_hz: f64,
    /// Integrator: euler, heun, rk4 (fixed steps) or rk45 (adaptive reference).
    #[arg(long, default_value = "rk4")]
    method: String,
    /// Integrator steps per sample (fixed-step methods); default: the rig's own, enough for
    /// its fastest mode (printed at start).
    #[arg(long)]
    substeps: Option<u32>,
    /// Output CSV log.
    #[arg(long, value_name = "FILE")]
    log: PathBuf,
    /// Plot of the log, .png or .svg.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

pub(crate) fn run(args: SimArgs) -> Result<(), Error> {
    let rig: RigName = args.rig.parse()?;
    let params = match &args.rig_file {
        Some(path) => RigParams::from_file(rig, path)?,
        None => RigParams::default_for(rig),
    };
    let mut sim = params.simulator()?;
    let integrator = match args.method.as_str() {
        "rk45" => Integrator::Adaptive(AdaptiveSettings::default()),
        other => Integrator::Fixed {
            method: other
                .parse::<FixedMethod>()
                .map_err(|_| Error::UnknownName {
                    what: "integrator",
                    name: other.to_string(),
                    valid: "euler, heun, rk4, rk45".into(),
                })?,
            substeps: args
                .substeps
                .unwrap_or_else(|| sim.default_substeps(args.sample_time_s))
                .max(1),
        },
    };
    let options = SimOptions {
        duration_s: args.duration,
        sample_time_s: args.sample_time_s,
        integrator,
    };
    options.validate()?;
    let excitation = sim.excitation();
    let amplitude = args.amplitude.unwrap_or(excitation.amplitude);
    let frequency_hz = args.frequency_hz.unwrap_or(excitation.frequency_hz);
    let columns = &excitation.input_columns;
    let source = match args.input.as_str() {
        "step" => generated(
            Waveform::Step {
                at_s: args.step_time_s,
            },
            amplitude,
        )?,
        "sine" => generated(Waveform::Sine { frequency_hz }, amplitude)?,
        "chirp" => generated(
            Waveform::Chirp {
                start_hz: args.chirp_start_hz,
                end_hz: args.chirp_end_hz,
                duration_s: args.duration,
            },
            amplitude,
        )?,
        file => {
            let refs: Vec<&str> = columns.iter().map(String::as_str).collect();
            InputSource::Table(InputTable::from_csv(file.as_ref(), &refs)?)
        }
    };
    if let Integrator::Fixed { method, substeps } = integrator {
        eprintln!(
            "integrator: {method}, {substeps} step(s) per {} s sample",
            args.sample_time_s
        );
    }
    if let InputSource::Generated { .. } = source {
        eprintln!(
            "{}: {} input, amplitude {amplitude} on {} (pattern {:?}, nominal {:?})",
            rig.as_str(),
            args.input,
            columns.join(", "),
            excitation.pattern,
            excitation.nominal
        );
    }
    let input = OpenLoopInput {
        nominal: excitation.nominal,
        pattern: excitation.pattern,
        source,
    };
    let bar = ProgressBar::new(options.steps());
    bar.set_style(
        ProgressStyle::with_template("{spinner} simulating [{bar:40}] {pos}/{len} samples {eta}")
            .expect("static template")
            .progress_chars("=> "),
    );
    let started = std::time::Instant::now();
    let log = sim.run(&input, &options, &mut |done, _| bar.set_position(done))?;
    bar.finish_and_clear();
    let elapsed = started.elapsed();
    log.write_csv(&args.log)?;
    eprintln!(
        "wrote {} ({} samples, {:.1} s simulated in {:.3} s)",
        args.log.display(),
        log.rows(),
        args.duration,
        elapsed.as_secs_f64()
    );
    if let Some(plot) = &args.plot {
        let title = format!("{} open loop, {} input", rig.as_str(), args.input);
        plot_log(&log, plot, &title)?;
        eprintln!("wrote {}", plot.display());
    }
    Ok(())
}

fn generated(waveform: Waveform, amplitude: f64) -> Result<InputSource, Error> {
    waveform.validate()?;
    if !amplitude.is_finite() {
        return Err(Error::invalid("amplitude", "must be finite"));
    }
    Ok(InputSource::Generated {
        waveform,
        amplitude,
    })
}
