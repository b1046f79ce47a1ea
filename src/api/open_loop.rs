//! An open-loop simulation (`pamkit sim --input ...`, `pamkit.simulate` in Python): the
//! integrator chosen by name, a generated excitation or a table of inputs on the rig's
//! nominal input, and the run.

use crate::error::Error;
use crate::log::Log;
use crate::plant::integrate::{AdaptiveSettings, FixedMethod};
use crate::plant::rig::SimRig;
use crate::plant::signal::{InputSource, OpenLoopInput, Waveform};
use crate::plant::simulate::{Integrator, SimOptions};
use crate::run_outcome::RunOutcome;

/// Open-loop runs last 10 s unless told otherwise: a few periods of the default 0.5 Hz sine.
pub const OPEN_LOOP_DURATION_S: f64 = 10.0;

/// The time of the `step` input, s: after 0.5 s at the nominal input, so that the log shows
/// the rest state before the step.
pub const STEP_TIME_S: f64 = 0.5;

/// The integrator `method` (`euler`, `heun`, `rk4` with `substeps` per sample, default the
/// rig's own for `sample_time_s`; or the adaptive `rk45`).
pub fn integrator_named(
    method: &str,
    substeps: Option<u32>,
    sim: &dyn SimRig,
    sample_time_s: f64,
) -> Result<Integrator, Error> {
    Ok(match method {
        "rk45" => Integrator::Adaptive(AdaptiveSettings::default()),
        other => Integrator::Fixed {
            method: other
                .parse::<FixedMethod>()
                .map_err(|_| Error::UnknownName {
                    what: "integrator",
                    name: other.to_string(),
                    valid: "euler, heun, rk4, rk45".into(),
                })?,
            substeps: substeps
                .unwrap_or_else(|| sim.default_substeps(sample_time_s))
                .max(1),
        },
    })
}

/// A generated input of `waveform` with `amplitude` (checked).
pub fn generated(waveform: Waveform, amplitude: f64) -> Result<InputSource, Error> {
    waveform.validate()?;
    if !amplitude.is_finite() {
        return Err(Error::invalid("amplitude", "must be finite"));
    }
    Ok(InputSource::Generated {
        waveform,
        amplitude,
    })
}

/// Runs `sim` open loop: `source` on the rig's nominal input along its excitation pattern.
/// [`RunOutcome::Stopped`] carries the samples before a stop (a signal, a divergence).
pub fn run_open_loop(
    sim: &mut dyn SimRig,
    source: InputSource,
    options: &SimOptions,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<RunOutcome<Log>, Error> {
    options.validate()?;
    let excitation = sim.excitation();
    let input = OpenLoopInput {
        nominal: excitation.nominal,
        pattern: excitation.pattern,
        source,
    };
    sim.run(&mut |t, u| input.at(t, u), options, progress)
}
