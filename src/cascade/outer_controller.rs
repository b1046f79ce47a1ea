//! The NMPC outer loop's solvers as the engine's [`Controller`]
//! (`crate::cascade::outer_loop` runs it): at each 5 ms sample it builds the target along
//! the schedule ([`schedule_target`]), solves with the chosen solver from the measured
//! carriage state, writes the two pressures (Pa) and keeps the loop's figures: the wall time
//! of every solve, whether it iterated, failures, the largest tracking errors and the solvers'
//! own counters (kept as sums in the [`OuterLoopRun`] until [`OuterController::into_run`]
//! divides them by the samples run).

#[cfg(feature = "open-peer")]
use crate::cascade::open_outer::OpenOuterSolver;
use crate::cascade::outer_problem::{schedule_target, OuterLoop, OuterLoopRun, OuterSolver};
use crate::cascade::setpoints::Schedule;
use crate::control::controller::{Controller, StepStatus};
use crate::control::flat_guess::{FlatGuess, MechanicsInverse};
use crate::control::linear_axis_nmpc::{
    linear_axis_nmpc, linear_axis_qp_nmpc, pressure_bounds, LinearAxisNmpc, LinearAxisQpNmpc,
    OUTER_SAMPLE_TIME_S,
};
use crate::error::Error;
use crate::log::Log;
use crate::plant::linear_axis::LinearAxisParams;
use nalgebra::SVector;
use pamkit_flatness::Jet;
use pamkit_nmpc::Status;
use std::time::Instant;

/// What closes the loop beside the Newton NMPC that builds every target.
enum Solve {
    /// The Newton NMPC itself; `warm_start`: every solve starts from the inverse model.
    Newton { warm_start: bool },
    /// The constrained QP NMPC.
    Qp(Box<LinearAxisQpNmpc>),
    /// OpEn's PANOC on the same merit.
    #[cfg(feature = "open-peer")]
    Open(Box<OpenOuterSolver>),
}

/// The outer loop's solver with its figures. Reset does nothing: a run builds a new one.
pub struct OuterController<'a> {
    schedule: &'a Schedule,
    guess: FlatGuess<'a, MechanicsInverse, 2, 2>,
    nmpc: LinearAxisNmpc,
    solve: Solve,
    bounds: (f64, f64),
    /// The figures so far, the means as sums.
    figures: OuterLoopRun,
    error: Option<Error>,
}

impl<'a> OuterController<'a> {
    /// The solver of `outer` on the linear axis `params`, starting at the schedule's initial
    /// point, with room for the figures of its samples.
    pub fn new(
        params: &LinearAxisParams,
        schedule: &'a Schedule,
        outer: &OuterLoop,
    ) -> Result<OuterController<'a>, Error> {
        let (settings, solver) = (&outer.settings, &outer.solver);
        let start = schedule.at(0.0);
        let guess = FlatGuess {
            system: MechanicsInverse::new(params)?,
            reference: schedule.move_list(),
        };
        let nmpc = linear_axis_nmpc(params, settings.clone(), start.x_m, start.p_mean_pa)?;
        let solve = match solver {
            OuterSolver::Qp(q) => Solve::Qp(Box::new(linear_axis_qp_nmpc(
                params,
                settings.clone(),
                q.clone(),
                start.x_m,
                start.p_mean_pa,
            )?)),
            #[cfg(feature = "open-peer")]
            OuterSolver::Open(peer) => Solve::Open(Box::new(OpenOuterSolver::with_settings(
                params,
                settings,
                *peer,
                start.x_m,
                start.p_mean_pa,
            )?)),
            OuterSolver::Newton => Solve::Newton { warm_start: false },
            OuterSolver::NewtonWarmStarted => Solve::Newton { warm_start: true },
        };
        Ok(OuterController {
            schedule,
            guess,
            nmpc,
            solve,
            bounds: pressure_bounds(params),
            figures: OuterLoopRun {
                log: Log::new(Vec::new()),
                solve_us: Vec::with_capacity(outer.steps),
                iterated: Vec::with_capacity(outer.steps),
                failures: 0,
                position_max_abs_m: 0.0,
                mean_pressure_max_abs_bar: 0.0,
                mean_active_penalties: 0.0,
                full_step_fraction: 0.0,
                mean_trials: 0.0,
                mean_active_bounds: 0.0,
                infeasible: 0,
                mean_qp_iterations: 0.0,
                stopped_at_s: None,
            },
            error: None,
        })
    }

    /// The run: the engine's `log`, the figures of the samples run (the means over them:
    /// the sums of whole numbers are exact, so this is the mean of the counts) and where a
    /// signal stopped it.
    pub fn into_run(self, log: Log, stopped_at_s: Option<f64>) -> OuterLoopRun {
        let mut run = self.figures;
        let done = run.solve_us.len().max(1) as f64;
        for mean in [
            &mut run.mean_active_penalties,
            &mut run.full_step_fraction,
            &mut run.mean_trials,
            &mut run.mean_active_bounds,
            &mut run.mean_qp_iterations,
        ] {
            *mean /= done;
        }
        OuterLoopRun {
            log,
            stopped_at_s,
            ..run
        }
    }

    /// Solves at `t_s` from `x` (timed from the target on): the pressures and whether the
    /// solve succeeded.
    fn solve(&mut self, t_s: f64, x: &SVector<f64, 2>) -> Result<(SVector<f64, 2>, bool), Error> {
        let mut p_mean = [0.0];
        let target = schedule_target(&self.nmpc, self.schedule, t_s, &mut p_mean, self.bounds);
        let clock = Instant::now();
        let f = &mut self.figures;
        let rejected = |e: pamkit_nmpc::TargetError| Error::invalid("target", e.to_string());
        let (u, ok, iterated) = match &mut self.solve {
            Solve::Qp(c) => {
                let (u, info) = c.solve(x, &target).map_err(rejected)?;
                f.mean_active_bounds += c.last_qp().active_bounds as f64;
                f.mean_qp_iterations += f64::from(c.last_qp().qp_iterations);
                f.infeasible += u64::from(matches!(
                    info.status,
                    Status::Infeasible | Status::AlmostInfeasible
                ));
                (u, !info.status.is_fallback(), info.iterations > 0)
            }
            Solve::Newton { warm_start } => {
                if *warm_start {
                    self.nmpc.warm_start(&self.guess, t_s, OUTER_SAMPLE_TIME_S);
                }
                let (u, info) = self.nmpc.solve(x, &target).map_err(rejected)?;
                f.mean_active_penalties += info.active_penalties as f64;
                f.mean_trials += f64::from(info.trials);
                f.full_step_fraction += f64::from(u8::from(info.step_width == 1.0));
                let ok = !info.status.is_fallback() && info.status != Status::NonFinite;
                (u, ok, info.iterations > 0)
            }
            #[cfg(feature = "open-peer")]
            Solve::Open(p) => p.solve(x, &target),
        };
        f.iterated.push(iterated);
        f.solve_us.push(clock.elapsed().as_secs_f64() * 1e6);
        Ok((u, ok))
    }
}

impl Controller for OuterController<'_> {
    fn name(&self) -> &str {
        "outer-loop"
    }
    fn reset(&mut self, _t_s: f64, _measurement: &[f64]) {}
    /// `r`: position and mean pressure (SI), `m`: the carriage state; writes the two muscle
    /// pressures, Pa.
    fn step(&mut self, t_s: f64, r: &[Jet], m: &[f64], u: &mut [f64]) -> StepStatus {
        let x = SVector::from([m[0], m[1]]);
        let (p, ok) = match self.solve(t_s, &x) {
            Ok(solved) => solved,
            Err(e) => {
                self.error = Some(e);
                return StepStatus::Failed;
            }
        };
        let f = &mut self.figures;
        f.failures += u64::from(!ok);
        u[..2].copy_from_slice(p.as_slice());
        f.position_max_abs_m = f.position_max_abs_m.max((x[0] - r[0][0]).abs());
        let p_mean_error = (0.5 * (p[0] + p[1]) - r[1][0]).abs() * 1e-5;
        f.mean_pressure_max_abs_bar = f.mean_pressure_max_abs_bar.max(p_mean_error);
        if ok {
            StepStatus::Ok
        } else {
            StepStatus::Failed
        }
    }
    fn take_error(&mut self) -> Option<Error> {
        self.error.take()
    }
}
