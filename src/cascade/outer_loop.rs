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

pub use crate::cascade::open_outer::OpenOuterSolver;
use crate::cascade::setpoints::Schedule;
use crate::control::flat_guess::{FlatGuess, MechanicsInverse};
use crate::control::linear_axis_nmpc::{
    linear_axis_nmpc, linear_axis_qp_nmpc, outer_loop_qp_settings, outer_loop_settings,
    outer_target, pressure_bounds, LinearAxisMechanics, LinearAxisNmpc, LinearAxisQpNmpc,
    OUTER_SAMPLE_TIME_S,
};
use crate::control::open_peer::OpenPeerSettings;
use crate::error::Error;
use crate::log::Log;
use crate::plant::integrate::{advance_fixed, FixedMethod};
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::ContinuousModel;
use nalgebra::SVector;
use pamkit_nmpc::{NmpcSettings, QpBackendKind, QpSettings, SolveInfo, Status, Target};
use std::time::Instant;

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
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OuterSolver {
    /// pamkit's Newton-Raphson NMPC.
    Newton,
    /// OpEn PANOC on the same merit, with the given settings.
    Open(OpenPeerSettings),
    /// The constrained Gauss-Newton QP NMPC, dense box back end, default QP settings
    /// ([`outer_loop_qp_settings`]).
    QpBox,
    /// The constrained Gauss-Newton QP NMPC, Clarabel back end, default QP settings.
    QpClarabel,
}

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
/// ([`outer_loop_settings`]).
pub fn run_outer_loop(
    params: &LinearAxisParams,
    schedule: &Schedule,
    horizon: usize,
    steps: usize,
    solver: OuterSolver,
) -> Result<OuterLoopRun, Error> {
    run_outer_loop_with(
        params,
        schedule,
        outer_loop_settings(params, horizon),
        steps,
        solver,
    )
}

/// Runs `steps` outer-loop samples along `schedule` with the given NMPC settings (the peer, if
/// any, uses the same weights and horizon, with the input bounds as its box).
pub fn run_outer_loop_with(
    params: &LinearAxisParams,
    schedule: &Schedule,
    settings: NmpcSettings<2, 2>,
    steps: usize,
    solver: OuterSolver,
) -> Result<OuterLoopRun, Error> {
    let qp = match solver {
        OuterSolver::QpBox => Some(outer_loop_qp_settings(QpBackendKind::Box)),
        OuterSolver::QpClarabel => Some(outer_loop_qp_settings(QpBackendKind::Clarabel)),
        _ => None,
    };
    match qp {
        Some(q) => run_outer_loop_qp(params, schedule, settings, q, steps),
        None => run_loop(
            params,
            schedule,
            settings,
            steps,
            How::of(solver),
            &mut |_, _| {},
        ),
    }
}

/// Runs `steps` samples of the Newton-Raphson NMPC along `schedule` with the inverse-model
/// warm start (seed 001 modification 2, eq. 41-43): every sample starts from the inverse
/// dynamics' pressures along the reference ([`FlatGuess`]) instead of the shifted sequence.
pub fn run_outer_loop_warm_started(
    params: &LinearAxisParams,
    schedule: &Schedule,
    settings: NmpcSettings<2, 2>,
    steps: usize,
) -> Result<OuterLoopRun, Error> {
    let how = How::newton(None, true);
    run_loop(params, schedule, settings, steps, how, &mut |_, _| {})
}

/// Runs `steps` outer-loop samples along `schedule` with the constrained QP NMPC, the given
/// NMPC settings and QP settings.
pub fn run_outer_loop_qp(
    params: &LinearAxisParams,
    schedule: &Schedule,
    settings: NmpcSettings<2, 2>,
    qp_settings: QpSettings,
    steps: usize,
) -> Result<OuterLoopRun, Error> {
    let how = How::newton(Some(qp_settings), false);
    run_loop(params, schedule, settings, steps, how, &mut |_, _| {})
}

/// As [`run_outer_loop_with`] (`qp: None`) or [`run_outer_loop_qp`], calling
/// `progress(done, steps)` every 100 samples: `pamkit bench nmpc`.
pub fn run_outer_loop_with_progress(
    params: &LinearAxisParams,
    schedule: &Schedule,
    settings: NmpcSettings<2, 2>,
    qp: Option<QpSettings>,
    steps: usize,
    solver: OuterSolver,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<OuterLoopRun, Error> {
    let how = match qp {
        Some(_) => How::newton(qp, false),
        None => How::of(solver),
    };
    run_loop(params, schedule, settings, steps, how, progress)
}

/// Which solver [`run_loop`] runs, and how.
struct How {
    solver: OuterSolver,
    /// Replaces the Newton solver by the QP variant.
    qp: Option<QpSettings>,
    /// Starts every Newton solve from the inverse model along the reference.
    warm_start: bool,
}

impl How {
    /// The Newton NMPC, or with `qp` its QP variant.
    fn newton(qp: Option<QpSettings>, warm_start: bool) -> How {
        How {
            solver: OuterSolver::Newton,
            qp,
            warm_start,
        }
    }

    fn of(solver: OuterSolver) -> How {
        How {
            solver,
            qp: None,
            warm_start: false,
        }
    }
}

/// The loop; `qp` replaces the Newton solver by the QP variant; `warm_start` starts every
/// Newton solve from the inverse model along the reference. `steps` is bounded by
/// [`crate::limits::BENCH_STEPS`]; a SIGINT/SIGTERM ends the loop between samples with the
/// figures of the samples run (`stopped_at_s`).
fn run_loop(
    params: &LinearAxisParams,
    schedule: &Schedule,
    settings: NmpcSettings<2, 2>,
    steps: usize,
    how: How,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<OuterLoopRun, Error> {
    let How {
        solver,
        qp,
        warm_start,
    } = how;
    crate::limits::check(&crate::limits::BENCH_STEPS, "steps", steps)?;
    let start = schedule.at(0.0);
    let guess: FlatGuess<_, 2, 2> = FlatGuess {
        system: MechanicsInverse::new(params)?,
        reference: schedule.move_list(),
    };
    // The Newton NMPC also builds every sample's target (its model's inverse pressures).
    let mut nmpc = linear_axis_nmpc(params, settings.clone(), start.x_m, start.p_mean_pa)?;
    let plant = LinearAxisMechanics::new(params)?;
    let bounds = pressure_bounds(params);
    let mut peer = match solver {
        OuterSolver::Open(peer_settings) => Some(OpenOuterSolver::with_settings(
            params,
            &settings,
            peer_settings,
            start.x_m,
            start.p_mean_pa,
        )?),
        _ => None,
    };
    let mut constrained: Option<LinearAxisQpNmpc> = match qp {
        Some(q) => Some(linear_axis_qp_nmpc(
            params,
            settings.clone(),
            q,
            start.x_m,
            start.p_mean_pa,
        )?),
        None => None,
    };
    let (mut active_bounds, mut infeasible, mut qp_iterations) = (0usize, 0u64, 0u64);
    let columns = [
        "t_s",
        "x_m",
        "v_mps",
        "x_ref_m",
        "p_l_bar",
        "p_r_bar",
        "p_mean_bar",
        "p_mean_ref_bar",
    ];
    let mut log = Log::new(columns.map(String::from).to_vec());
    log.reserve_rows(steps);
    let mut solve_us = Vec::with_capacity(steps);
    let mut iterated = Vec::with_capacity(steps);
    let mut x = SVector::from([start.x_m, 0.0]);
    let (mut failures, mut e_x, mut e_p) = (0u64, 0.0f64, 0.0f64);
    let (mut penalties, mut full_steps, mut trials) = (0usize, 0usize, 0u64);
    let ts = OUTER_SAMPLE_TIME_S;
    let mut stopped_at_s = None;
    for k in 0..steps {
        let t = k as f64 * ts;
        if crate::interrupt::requested() {
            stopped_at_s = Some(t);
            break;
        }
        if k % 100 == 0 {
            progress(k as u64, steps as u64);
        }
        let now = schedule.at(t);
        let mut p_mean = [0.0];
        let target = schedule_target(&nmpc, schedule, t, &mut p_mean, bounds);
        let clock = Instant::now();
        let (u, ok, steps_taken) = match (peer.as_mut(), constrained.as_mut()) {
            (_, Some(c)) => {
                let (u, info) = c
                    .solve(&x, &target)
                    .map_err(|e| Error::invalid("target", e.to_string()))?;
                active_bounds += c.last_qp().active_bounds;
                qp_iterations += u64::from(c.last_qp().qp_iterations);
                infeasible += u64::from(matches!(
                    info.status,
                    Status::Infeasible | Status::AlmostInfeasible
                ));
                (u, !info.status.is_fallback(), info.iterations > 0)
            }
            (None, None) => {
                if warm_start {
                    nmpc.warm_start(&guess, t, ts);
                }
                let (u, info): (SVector<f64, 2>, SolveInfo) = nmpc
                    .solve(&x, &target)
                    .map_err(|e| Error::invalid("target", e.to_string()))?;
                penalties += info.active_penalties;
                trials += u64::from(info.trials);
                full_steps += usize::from(info.step_width == 1.0);
                let ok = !info.status.is_fallback() && info.status != Status::NonFinite;
                (u, ok, info.iterations > 0)
            }
            (Some(p), None) => p.solve(&x, &target),
        };
        iterated.push(steps_taken);
        solve_us.push(clock.elapsed().as_secs_f64() * 1e6);
        if !ok {
            failures += 1;
        }
        log.push_row(&[
            t,
            x[0],
            x[1],
            now.x_m,
            u[0] * 1e-5,
            u[1] * 1e-5,
            0.5 * (u[0] + u[1]) * 1e-5,
            now.p_mean_pa * 1e-5,
        ]);
        e_x = e_x.max((x[0] - now.x_m).abs());
        e_p = e_p.max((0.5 * (u[0] + u[1]) - now.p_mean_pa).abs() * 1e-5);
        let mut f = |_t: f64, s: &SVector<f64, 2>| plant.derivative(s, &u, 0.0);
        x = advance_fixed(FixedMethod::Rk4, &mut f, t, &x, ts, 5);
        if !x.iter().all(|v| v.is_finite()) {
            return Err(Error::Diverged {
                t_s: t + ts,
                detail: format!("carriage state {x:?}"),
            });
        }
    }
    // Means over the samples run (all of them unless a signal stopped the loop).
    let done = solve_us.len().max(1) as f64;
    Ok(OuterLoopRun {
        log,
        solve_us,
        iterated,
        failures,
        position_max_abs_m: e_x,
        mean_pressure_max_abs_bar: e_p,
        mean_active_penalties: penalties as f64 / done,
        full_step_fraction: full_steps as f64 / done,
        mean_trials: trials as f64 / done,
        mean_active_bounds: active_bounds as f64 / done,
        infeasible,
        mean_qp_iterations: qp_iterations as f64 / done,
        stopped_at_s,
    })
}
