//! Closed loops: one sampled [`Controller`] trait for every feedback law of pamkit (the seeds'
//! classical controllers here, the NMPC cascade later), and the loop that closes it around a
//! rig: at each sample `t_k` the controller sees the reference jets of the flat outputs and
//! the measured state `x(t_k)`, and writes the input held over `[t_k, t_k + t_s)`.
//!
//! The loop reuses the open-loop [`simulate`] (zero-order hold, any integrator, divergence
//! check): the plant is wrapped so that committing a sample's final state publishes it as the
//! next sample's measurement, so the controller sees `x(t_k)` without a sample of delay.

use crate::cascade::scenario::Scenario;
use crate::cascade::summary::{error_stats, SimSummary, SolverSummary, Tracking};
use crate::control::pma_inverse::PmaInverse;
use crate::error::Error;
use crate::log::Log;
use crate::plant::carbonell::CarbonellPma;
use crate::plant::model::ContinuousModel;
use crate::plant::simulate::{simulate, SimOptions};
use crate::plant::RigParams;
use nalgebra::{SMatrix, SVector};
use pamkit_flatness::{FlatSystem, Jet, JET_LEN};
use pamkit_poly::Scalar;
use std::cell::Cell;
use std::time::Instant;

/// What one controller step did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepStatus {
    /// The law was evaluated; `u` holds it.
    Ok,
    /// The law could not be evaluated (e.g. a non-finite measurement); `u` holds a fallback.
    Failed,
}

/// A sampled feedback law. `reset` may allocate; `step` must not (it runs every sample).
pub trait Controller {
    /// The controller's name (as on the command line).
    fn name(&self) -> &str;
    /// Prepares a run that starts at `t_s` from the measured state `measurement` (clears
    /// integrators and filters).
    fn reset(&mut self, t_s: f64, measurement: &[f64]);
    /// One sample at `t_s`: `reference` holds one jet per flat output (SI), `measurement` the
    /// rig's state (SI); writes the rig's inputs into `u`.
    fn step(
        &mut self,
        t_s: f64,
        reference: &[Jet],
        measurement: &[f64],
        u: &mut [f64],
    ) -> StepStatus;
}

/// A finished closed-loop run: the log and its summary.
#[derive(Clone, Debug)]
pub struct ClosedLoopRun {
    /// Per sample: `t_s, x_m, v_mps, u_n, d_n, x_ref_m, e_x_m` and `u_ff_n`, the rig's exact
    /// inverse dynamics along the reference (`crate::control::pma_inverse`, `d = 0`), against
    /// which the feedback's share of the input shows (single muscle).
    pub log: Log,
    /// The summary of DESIGN.md.
    pub summary: SimSummary,
}

/// A plant whose committed state is published for the controller.
struct Measured<'a, R, const N: usize> {
    plant: R,
    state: &'a Cell<SVector<f64, N>>,
}

impl<R: ContinuousModel<N, M>, const N: usize, const M: usize> ContinuousModel<N, M>
    for Measured<'_, R, N>
{
    fn rhs<T: Scalar>(&self, x: &[T; N], u: &[T; M], d: T) -> [T; N] {
        self.plant.rhs(x, u, d)
    }
    fn jacobians(
        &self,
        x: &SVector<f64, N>,
        u: &SVector<f64, M>,
        d: f64,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, M>) {
        self.plant.jacobians(x, u, d)
    }
    fn commit(&mut self, x: &SVector<f64, N>) {
        self.plant.commit(x);
        self.state.set(*x);
    }
}

/// Runs `controller` on the rig `params` along `scenario`, from the scenario's initial state
/// (or the rig's), calling `progress(done, total)` now and then.
pub fn run_closed_loop(
    params: &RigParams,
    scenario: &Scenario,
    controller: &mut dyn Controller,
    options: &SimOptions,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<ClosedLoopRun, Error> {
    options.validate()?;
    let RigParams::CarbonellPma(p) = params else {
        return Err(Error::invalid(
            "rig",
            format!(
                "closed loops run on carbonell-pma so far, not {}",
                scenario.rig.as_str()
            ),
        ));
    };
    let model = CarbonellPma::new(p.clone())?;
    let inverse = PmaInverse::new(model.clone());
    let x0 = match scenario.initial_state() {
        Some(x) => SVector::from_column_slice(&x),
        None => model.initial_state(),
    };
    let state = Cell::new(x0);
    let mut plant = Measured {
        plant: model,
        state: &state,
    };
    let reference = &scenario.reference;
    let disturbance = p.disturbance;
    let mut y = [[0.0; JET_LEN]; 1];
    controller.reset(0.0, x0.as_slice());
    let total = options.steps();
    let mut durations_us = Vec::with_capacity(total as usize + 1);
    let mut failures = 0u64;
    let mut log = Log::new(
        [
            "t_s", "x_m", "v_mps", "u_n", "d_n", "x_ref_m", "e_x_m", "u_ff_n",
        ]
        .map(String::from)
        .to_vec(),
    );
    log.reserve_rows(total as usize + 1);
    simulate(
        &mut plant,
        x0,
        options,
        |t, u| {
            reference.sample_si(t, &mut y);
            let x = state.get();
            let started = Instant::now();
            if controller.step(t, &y, x.as_slice(), u) == StepStatus::Failed {
                failures += 1;
            }
            durations_us.push(started.elapsed().as_secs_f64() * 1e6);
        },
        |t| disturbance.at(t),
        |k, t, _, x, u| {
            let mut jet = [[0.0; JET_LEN]; 1];
            reference.sample_si(t, &mut jet);
            let (r, u_ff) = (
                jet[0][0],
                inverse.inverse(&jet).map_or(f64::NAN, |p| p.input[0]),
            );
            log.push_row(&[t, x[0], x[1], u[0], disturbance.at(t), r, r - x[0], u_ff]);
            if k % 1000 == 0 {
                progress(k, total);
            }
        },
    )?;
    let (max, rms) = error_stats(&log, "e_x_m");
    let summary = SimSummary {
        rig: scenario.rig.as_str().into(),
        scenario: scenario.name.clone(),
        controller: controller.name().into(),
        duration_s: options.duration_s,
        samples: log.rows() as u64,
        tracking: Tracking {
            position_max_abs_m: max,
            position_rms_m: rms,
            mean_pressure_max_abs_bar: None,
            mean_force_max_abs_n: None,
        },
        solver: SolverSummary::from_durations(
            &mut durations_us,
            options.sample_time_s * 1e6,
            failures,
        ),
    };
    Ok(ClosedLoopRun { log, summary })
}
