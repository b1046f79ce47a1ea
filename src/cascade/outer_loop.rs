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
use crate::cascade::setpoints::Schedule;
use crate::control::linear_axis_nmpc::{
    outer_loop_qp_settings, outer_loop_settings, outer_target, LinearAxisMechanics, LinearAxisNmpc,
    OUTER_SAMPLE_TIME_S,
};
#[cfg(feature = "open-peer")]
use crate::control::open_peer::OpenPeerSettings;
use crate::error::Error;
use crate::log::Log;
use crate::plant::integrate::{advance_fixed, FixedMethod};
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::ContinuousModel;
use nalgebra::SVector;
use pamkit_flatness::Jet;
use pamkit_nmpc::{NmpcSettings, QpBackendKind, QpSettings, Target};

/// The outer-loop target at time `t_s` along `schedule`: the reference at the end of the
/// controller's horizon, and the mean pressure now, written into `p_mean_now` (which the
/// target borrows).
pub fn schedule_target<'a>(
    nmpc: &LinearAxisNmpc,
    schedule: &Schedule,
    t_s: f64,
    p_mean_now: &'a mut [f64; 1],
    bounds: (f64, f64),
) -> Target<'a, 2, 2> {
    let horizon_s = nmpc.settings().horizon as f64 * OUTER_SAMPLE_TIME_S;
    let end = schedule.at(t_s + horizon_s);
    p_mean_now[0] = schedule.at(t_s).p_mean_pa;
    outer_target(
        nmpc,
        (end.x_m, end.v_mps, end.a_mps2, end.p_mean_pa),
        p_mean_now,
        bounds,
    )
}

/// Which solver closes the loop.
#[derive(Clone, Debug, PartialEq)]
pub enum OuterSolver {
    /// pamkit's Newton-Raphson NMPC.
    Newton,
    /// pamkit's Newton-Raphson NMPC with the inverse-model warm start (seed 001 modification
    /// 2, eq. 41-43): every sample starts from the inverse dynamics' pressures along the
    /// reference (`crate::control::flat_guess::FlatGuess`) instead of the shifted sequence.
    NewtonWarmStarted,
    /// OpEn PANOC on the same merit, with the given settings (feature `open-peer`).
    #[cfg(feature = "open-peer")]
    Open(OpenPeerSettings),
    /// The constrained Gauss-Newton QP NMPC with the given QP settings (back end included).
    Qp(QpSettings),
}

impl OuterSolver {
    /// The constrained QP NMPC with `backend` and the default QP settings
    /// ([`outer_loop_qp_settings`]).
    pub fn qp(backend: QpBackendKind) -> OuterSolver {
        OuterSolver::Qp(outer_loop_qp_settings(backend))
    }
}

/// An outer-loop run's configuration: its NMPC settings, solver and length.
#[derive(Clone, Debug, PartialEq)]
pub struct OuterLoop {
    /// The NMPC settings (the peer, if any, uses the same weights and horizon, with the input
    /// bounds as its box).
    pub settings: NmpcSettings<2, 2>,
    /// Which solver closes the loop.
    pub solver: OuterSolver,
    /// Samples to run, 5 ms each; at most [`crate::limits::BENCH_STEPS`].
    pub steps: usize,
}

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

/// Result of a closed-loop run.
#[derive(Clone, Debug)]
pub struct OuterLoopRun {
    /// Per sample: `t_s, x_m, v_mps, x_ref_m, p_l_bar, p_r_bar, p_mean_bar, p_mean_ref_bar`.
    pub log: Log,
    /// Wall time of every solve, microseconds.
    pub solve_us: Vec<f64>,
    /// Whether each solve iterated (a sample at rest on its target is converged on entry and
    /// needs no step).
    pub iterated: Vec<bool>,
    /// Samples whose solver fell back or failed.
    pub failures: u64,
    /// Largest position error, m.
    pub position_max_abs_m: f64,
    /// Largest mean-pressure error, bar.
    pub mean_pressure_max_abs_bar: f64,
    /// Mean number of active input-penalty rows per sample (Newton solver only).
    pub mean_active_penalties: f64,
    /// Fraction of samples that took the full Newton step `eta = 1` (Newton solver only).
    pub full_step_fraction: f64,
    /// Mean line-search trials per sample (Newton solver only).
    pub mean_trials: f64,
    /// Mean input bounds active in the QP per sample (QP variants only).
    pub mean_active_bounds: f64,
    /// Samples whose QP was infeasible (QP variants only).
    pub infeasible: u64,
    /// Mean QP iterations per sample (working-set changes or interior-point iterations; QP
    /// variants only).
    pub mean_qp_iterations: f64,
    /// Time of the first sample not run when a SIGINT/SIGTERM stopped the loop early
    /// ([`crate::interrupt`]); the figures then cover the samples before it.
    pub stopped_at_s: Option<f64>,
}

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
        let (ts, u) = (OUTER_SAMPLE_TIME_S, SVector::from([u[0], u[1]]));
        let mut f = |_t: f64, s: &SVector<f64, 2>| self.plant.derivative(s, &u, 0.0);
        let x = advance_fixed(FixedMethod::Rk4, &mut f, t_s, &self.x, ts, 5);
        if !x.iter().all(|v| v.is_finite()) {
            return Err(Error::Diverged {
                t_s: t_s + ts,
                detail: format!("carriage state {x:?}"),
            });
        }
        self.x = x;
        Ok(())
    }
}
