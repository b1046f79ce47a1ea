//! The flatness feedforward on its own (`pamkit sim --controller feedforward`): the scenario's
//! reference through the rig's inverse dynamics gives the inputs, applied to the plant without
//! feedback. On the nominal plant this reproduces the reference up to the integration and
//! sampling error, the check of the inverse models (seed 001 section 3.2, seed 003 section 5).
//!
//! The plant holds each input over a sample (zero-order hold, as a rig controller does); the
//! held value is the average of the ideal continuous feedforward over the sample
//! ([`held_input`]), so the hold adds no half-sample lag. The whole reference is checked against the rig's limits before the run: what the rig
//! cannot follow is an error naming the time and the quantity.

use crate::cascade::reference::Reference;
use crate::cascade::scenario::Scenario;
use crate::cascade::summary::{error_stats, SimSummary, SolverSummary, Tracking};
use crate::control::drive_inverse::{DriveInverse, SecondFlatOutput};
use crate::control::pma_inverse::PmaInverse;
use crate::error::Error;
use crate::log::Log;
use crate::plant::carbonell::CarbonellPma;
use crate::plant::simulate::SimOptions;
use crate::plant::{RigName, RigParams};
use crate::run_outcome::RunOutcome;
use pamkit_flatness::{FlatSystem, Infeasible, Jet, JET_LEN};
use std::time::Instant;

/// A rig's inverse dynamics as an input source.
pub trait Feedforward {
    /// The input for the flat outputs' jets `y` (one per output); advances the memory.
    fn input_at(&mut self, y: &[Jet], u: &mut [f64]) -> Result<(), Infeasible>;
    /// The state at the flat outputs' jets `y`.
    fn state_at(&self, y: &[Jet]) -> Result<Vec<f64>, Infeasible>;
}

/// A flat system with `P` outputs, `N` states and `M` inputs as a [`Feedforward`].
struct Flat<S, const P: usize, const N: usize, const M: usize>(S);

impl<S, const P: usize, const N: usize, const M: usize> Feedforward for Flat<S, P, N, M>
where
    S: FlatSystem<P, N, M>,
{
    fn input_at(&mut self, y: &[Jet], u: &mut [f64]) -> Result<(), Infeasible> {
        let point = self.0.inverse(&std::array::from_fn(|j| y[j]))?;
        self.0.commit(&point);
        u[..M].copy_from_slice(&point.input);
        Ok(())
    }
    fn state_at(&self, y: &[Jet]) -> Result<Vec<f64>, Infeasible> {
        let point = self.0.inverse(&std::array::from_fn(|j| y[j]))?;
        Ok(point.state.to_vec())
    }
}

/// The inverse dynamics of the rig `params` for a reference with `columns` (a reference with
/// `f_mean_n` selects the mean-force flat output).
pub fn feedforward_for(
    params: &RigParams,
    columns: &[String],
) -> Result<Box<dyn Feedforward>, Error> {
    let second = if columns.iter().any(|c| c == "f_mean_n") {
        SecondFlatOutput::MeanForce
    } else {
        SecondFlatOutput::MeanPressure
    };
    Ok(match params {
        RigParams::LinearAxis(p) => Box::new(Flat::<_, 2, 4, 2>(DriveInverse::linear_axis(p)?)),
        RigParams::HighSpeedAxis(p) => Box::new(Flat::<_, 2, 4, 2>(DriveInverse::high_speed_axis(
            p, second,
        )?)),
        RigParams::CarbonellPma(p) => Box::new(Flat::<_, 1, 2, 1>(PmaInverse::new(
            CarbonellPma::new(p.clone())?,
        ))),
        RigParams::IkerlanArm(_) => {
            return Err(Error::invalid(
                "controller",
                "feedforward needs a flat nonlinear model; ikerlan-arm has none yet",
            ))
        }
    })
}

/// The log columns that hold the flat outputs of `rig` for a reference with `columns`.
fn tracked_columns(rig: RigName, columns: &[String]) -> Vec<String> {
    let position = match rig {
        RigName::HighSpeedAxis => "z_m",
        RigName::IkerlanArm => "theta_rad",
        _ => "x_m",
    };
    let mut out = vec![position.to_string()];
    out.extend(columns.iter().skip(1).cloned());
    out
}

/// `x_m` -> `x_ref_m`, `p_mean_bar` -> `p_mean_ref_bar`, `x` -> `x_ref`.
fn reference_name(column: &str) -> String {
    match column.rsplit_once('_') {
        Some((stem, unit)) if ["m", "bar", "n", "rad"].contains(&unit) => {
            format!("{stem}_ref_{unit}")
        }
        _ => format!("{column}_ref"),
    }
}

/// A finished run: the log (plant signals, reference and errors) and its summary.
#[derive(Clone, Debug)]
pub struct FeedforwardRun {
    /// Every signal per sample.
    pub log: Log,
    /// The summary of DESIGN.md.
    pub summary: SimSummary,
}

/// Inputs are averaged over this many equally spaced points of each sample (see
/// [`held_input`]). The open-loop error from a jerk jump inside a sample falls as one over the
/// points: on seed003 at 1 ms, 1 point gave 1.0 mm, 4 gave 0.18 mm, 8 gave 0.12 mm and 16 gave
/// 0.055 mm, at about 0.3 us per point.
pub const POINTS_PER_SAMPLE: usize = 16;

/// The input held over the sample `[t_s, t_s + dt_s]`: the average of the ideal continuous
/// feedforward at the midpoints of [`POINTS_PER_SAMPLE`] equal parts of the sample (composite
/// midpoint rule: second order where the reference is smooth, and a jump of the jerk inside
/// the sample, as time-optimal profiles have, is weighted by where it falls). The memory of the
/// inverse is advanced point by point. Returns the first point the rig cannot follow.
pub fn held_input(
    inverse: &mut dyn Feedforward,
    reference: &Reference,
    t_s: f64,
    dt_s: f64,
    y: &mut [Jet],
    u: &mut [f64],
) -> Result<(), (f64, Infeasible)> {
    let mut point = [0.0; 2];
    let mut sum = [0.0; 2];
    for i in 0..POINTS_PER_SAMPLE {
        let t = t_s + (i as f64 + 0.5) / POINTS_PER_SAMPLE as f64 * dt_s;
        reference.sample_si(t, y);
        inverse.input_at(y, &mut point).map_err(|e| (t, e))?;
        sum.iter_mut().zip(&point).for_each(|(s, p)| *s += p);
    }
    for (u, s) in u.iter_mut().zip(&sum) {
        *u = s / POINTS_PER_SAMPLE as f64;
    }
    Ok(())
}

/// Checks the whole reference against the rig, at the times the run will evaluate it.
pub fn check_feasible(
    params: &RigParams,
    reference: &Reference,
    options: &SimOptions,
) -> Result<(), Error> {
    let mut inverse = feedforward_for(params, reference.columns())?;
    let dt = options.sample_time_s;
    let mut y = vec![[0.0; JET_LEN]; reference.columns().len()];
    let mut u = [0.0; 2];
    for k in 0..=options.steps() {
        held_input(
            inverse.as_mut(),
            reference,
            k as f64 * dt,
            dt,
            &mut y,
            &mut u,
        )
        .map_err(|(t_s, e)| Error::Infeasible {
            t_s,
            detail: e.to_string(),
        })?;
    }
    Ok(())
}

/// Runs the feedforward along `scenario` on the rig `params`, from the reference's initial
/// state, calling `progress(done, total)` now and then. A run stopped early (a signal, a
/// divergence) is [`RunOutcome::Stopped`] with the plant's log of the samples before it.
pub fn run_feedforward(
    params: &RigParams,
    scenario: &Scenario,
    options: &SimOptions,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<RunOutcome<FeedforwardRun>, Error> {
    options.validate()?;
    let reference = &scenario.reference;
    check_feasible(params, reference, options)?;
    let mut sim = params.simulator()?;
    let mut inverse = feedforward_for(params, reference.columns())?;
    let outputs = reference.columns().len();
    let mut y = vec![[0.0; JET_LEN]; outputs];
    reference.sample_si(0.0, &mut y);
    let x0 = inverse.state_at(&y).map_err(|e| Error::Infeasible {
        t_s: 0.0,
        detail: e.to_string(),
    })?;
    sim.set_initial_state(&x0)?;
    let dt = options.sample_time_s;
    let mut durations_us = Vec::with_capacity(options.steps() as usize + 1);
    let mut failures = 0u64;
    let outcome = sim.run(
        &mut |t, u| {
            let started = Instant::now();
            if held_input(inverse.as_mut(), reference, t, dt, &mut y, u).is_err() {
                // Checked feasible above; keep the previous input should rounding disagree.
                failures += 1;
            }
            durations_us.push(started.elapsed().as_secs_f64() * 1e6);
        },
        options,
        progress,
    )?;
    let mut log = match outcome {
        RunOutcome::Completed(log) => log,
        RunOutcome::Stopped(stopped) => return Ok(RunOutcome::Stopped(stopped)),
    };
    append_tracking(&mut log, scenario.rig, reference)?;
    let tracked = tracked_columns(scenario.rig, reference.columns());
    let (position_max, position_rms) = error_stats(&log, &format!("e_{}", tracked[0]));
    let second_max = |unit: &str| {
        tracked
            .get(1)
            .filter(|c| c.ends_with(unit))
            .map(|c| error_stats(&log, &format!("e_{c}")).0)
    };
    let summary = SimSummary {
        rig: scenario.rig.as_str().into(),
        scenario: scenario.name.clone(),
        controller: "feedforward".into(),
        duration_s: options.duration_s,
        samples: log.rows() as u64,
        tracking: Tracking {
            position_max_abs_m: position_max,
            position_rms_m: position_rms,
            mean_pressure_max_abs_bar: second_max("_bar"),
            mean_force_max_abs_n: second_max("_n"),
        },
        solver: SolverSummary::from_durations(&mut durations_us, dt * 1e6, failures),
        effort: crate::cascade::effort::rig_effort(&log, params, dt),
        phases: None,
        failed_steps: None,
        faults: Vec::new(),
        error: None,
    };
    Ok(RunOutcome::Completed(FeedforwardRun { log, summary }))
}

/// Appends the reference (`*_ref_*`, in the columns' units) and the errors `e_* = reference -
/// actual` of the tracked outputs; a mean force is first computed from the muscle forces.
fn append_tracking(log: &mut Log, rig: RigName, reference: &Reference) -> Result<(), Error> {
    let tracked = tracked_columns(rig, reference.columns());
    if tracked.iter().any(|c| c == "f_mean_n") && log.column("f_mean_n").is_none() {
        let (l, r) = (column_index(log, "f_l_n")?, column_index(log, "f_r_n")?);
        log.append_columns(&["f_mean_n".into()], |row, out| {
            out[0] = 0.5 * (row[l] + row[r]);
        });
    }
    let t = column_index(log, "t_s")?;
    let actual = tracked
        .iter()
        .map(|c| column_index(log, c))
        .collect::<Result<Vec<_>, _>>()?;
    let mut names: Vec<String> = tracked.iter().map(|c| reference_name(c)).collect();
    names.extend(tracked.iter().map(|c| format!("e_{c}")));
    let n = tracked.len();
    let mut y = vec![[0.0; JET_LEN]; n];
    log.append_columns(&names, |row, out| {
        reference.sample_in_column_units(row[t], &mut y);
        for j in 0..n {
            out[j] = y[j][0];
            out[n + j] = y[j][0] - row[actual[j]];
        }
    });
    Ok(())
}

fn column_index(log: &Log, name: &str) -> Result<usize, Error> {
    log.columns().iter().position(|c| c == name).ok_or_else(|| {
        Error::invalid(
            "reference",
            format!("the rig's log has no `{name}` to track"),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_columns_get_ref_before_their_unit() {
        assert_eq!(reference_name("x_m"), "x_ref_m");
        assert_eq!(reference_name("p_mean_bar"), "p_mean_ref_bar");
        assert_eq!(reference_name("x"), "x_ref");
    }
}
