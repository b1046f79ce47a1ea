//! The NMPC outer loop of the linear axis in closed loop with ideal inner pressure loops:
//! every 5 ms the controller reads the carriage state, the commanded pressures are applied
//! exactly, and the carriage mechanics (the NMPC's own model, so "plant = model") are
//! integrated by RK4 between samples. This is the loop that `pamkit bench nmpc` times and
//! the closed-loop tests check; the full cascade (HJB pressure loops, valves, observer) builds
//! on it.
//!
//! Four solvers run the same problem: pamkit's Newton-Raphson NMPC (pressure bounds by the
//! penalty), its constrained Gauss-Newton QP variant with the bounds hard (dense box active
//! set or Clarabel), and OpEn's PANOC minimising the same merit `1/2 ||e_w||^2` over the same
//! scaled sequence with the pressure bounds as a box, warm-started by the same shift.
//!
//! The loop is a configuration of the one engine (`crate::cascade::engine`): the carriage
//! mechanics as its [`Rig`] ([`CarriageRig`]), the solver as its controller
//! (`crate::cascade::outer_controller`), a clock of `steps` samples each followed by its
//! integration, progress every [`OUTER_PROGRESS_EVERY`] samples; a SIGINT/SIGTERM ends the
//! run with the figures so far ([`OuterLoopRun::stopped_at_s`]), a divergence or a target the
//! solver rejects is an error.

use crate::cascade::engine::{run_engine, Clock, LoopSpec, Rig};
#[cfg(feature = "open-peer")]
pub use crate::cascade::open_outer::OpenOuterSolver;
use crate::cascade::outer_controller::OuterController;
pub use crate::cascade::outer_problem::{schedule_target, OuterLoop, OuterLoopRun, OuterSolver};
use crate::cascade::setpoints::Schedule;
use crate::control::linear_axis_nmpc::{
    outer_loop_settings, LinearAxisMechanics, OUTER_SAMPLE_TIME_S,
};
use crate::error::Error;
use crate::plant::linear_axis::LinearAxisParams;
use nalgebra::SVector;
use pamkit_flatness::Jet;

impl OuterLoop {
    /// `steps` samples of `solver` with the default settings of `params` for `horizon`
    /// ([`outer_loop_settings`]).
    pub fn new(
        params: &LinearAxisParams,
        horizon: usize,
        steps: usize,
        solver: OuterSolver,
    ) -> Self {
        OuterLoop {
            settings: outer_loop_settings(params, horizon),
            solver,
            steps,
        }
    }

    /// Runs the loop on the linear axis `params` along `schedule`, calling
    /// `progress(done, steps)` every [`OUTER_PROGRESS_EVERY`] samples (`pamkit bench nmpc`).
    /// A SIGINT/SIGTERM ends the loop between samples with the figures of the samples run
    /// ([`OuterLoopRun::stopped_at_s`]).
    pub fn run(
        &self,
        params: &LinearAxisParams,
        schedule: &Schedule,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<OuterLoopRun, Error> {
        crate::limits::check(&crate::limits::BENCH_STEPS, "steps", self.steps)?;
        let mut controller = OuterController::new(params, schedule, self)?;
        let mut rig = CarriageRig {
            plant: LinearAxisMechanics::new(params)?,
            x: SVector::from([schedule.at(0.0).x_m, 0.0]),
        };
        let reference = schedule.to_reference();
        let clock = Clock {
            sample_time_s: OUTER_SAMPLE_TIME_S,
            samples: self.steps as u64,
            advance_after_last: true,
            progress_every: OUTER_PROGRESS_EVERY,
        };
        let spec = LoopSpec::new(Some(&reference), clock);
        let run = run_engine(&mut rig, &mut controller, spec, progress)?;
        let stopped_at_s = match run.error {
            None => None,
            Some(Error::Interrupted { t_s }) => Some(t_s),
            Some(e) => return Err(e),
        };
        Ok(controller.into_run(run.log, stopped_at_s))
    }
}

/// Samples between two `progress` calls of an outer-loop run (`pamkit bench nmpc`'s
/// progress bar): 0.5 s of the 5 ms loop.
pub const OUTER_PROGRESS_EVERY: u64 = 100;

/// Runs `steps` outer-loop samples along `schedule` with the default settings for `horizon`
/// ([`outer_loop_settings`]); [`OuterLoop::run`] for other settings and progress.
pub fn run_outer_loop(
    params: &LinearAxisParams,
    schedule: &Schedule,
    horizon: usize,
    steps: usize,
    solver: OuterSolver,
) -> Result<OuterLoopRun, Error> {
    OuterLoop::new(params, horizon, steps, solver).run(params, schedule, &mut |_, _| {})
}

/// The engine's adapter of the carriage mechanics (the NMPC's own model: "plant = model")
/// with the commanded pressures applied exactly, integrated by RK4 in 5 steps per sample.
/// Measurement: `(x_m, v_mps)`; inputs: the two pressures, Pa; log:
/// `t_s, x_m, v_mps, x_ref_m, p_l_bar, p_r_bar, p_mean_bar, p_mean_ref_bar`.
pub struct CarriageRig {
    plant: LinearAxisMechanics,
    x: SVector<f64, 2>,
}

impl Rig for CarriageRig {
    fn columns(&self) -> Vec<String> {
        [
            "t_s",
            "x_m",
            "v_mps",
            "x_ref_m",
            "p_l_bar",
            "p_r_bar",
            "p_mean_bar",
            "p_mean_ref_bar",
        ]
        .map(String::from)
        .to_vec()
    }
    fn sizes(&self) -> (usize, usize) {
        (2, 2)
    }
    fn measure(&self, m: &mut [f64]) {
        m.copy_from_slice(self.x.as_slice());
    }
    fn row(&self, t_s: f64, r: &[Jet], _m: &[f64], u: &[f64], out: &mut [f64]) {
        let x = &self.x;
        out.copy_from_slice(&[
            t_s,
            x[0],
            x[1],
            r[0][0],
            u[0] * 1e-5,
            u[1] * 1e-5,
            0.5 * (u[0] + u[1]) * 1e-5,
            r[1][0] * 1e-5,
        ]);
    }
    fn advance(&mut self, t_s: f64, u: &[f64]) -> Result<(), Error> {
        let pressures = SVector::from([u[0], u[1]]);
        self.x = self.plant.advance_sample(t_s, &self.x, &pressures)?;
        Ok(())
    }
}
