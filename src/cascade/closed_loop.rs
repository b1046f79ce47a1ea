//! Closed loops: one sampled [`Controller`] trait for every feedback law of pamkit (the seeds'
//! classical controllers here, the NMPC cascade later), and the loop that closes it around a
//! rig: at each sample `t_k` the controller sees the reference jets of the flat outputs and
//! the measured state `x(t_k)`, and writes the input held over `[t_k, t_k + t_s)`.
//!
//! The loop reuses the open-loop [`simulate`] (zero-order hold, any integrator, divergence
//! check): the plant is wrapped so that committing a sample's final state publishes it as the
//! next sample's measurement, so the controller sees `x(t_k)` without a sample of delay.

use crate::cascade::effort::rig_effort;
use crate::cascade::faults::fault_reports;
use crate::cascade::linear_axis_loop::{run_linear_axis, LinearAxisRun};
use crate::cascade::motion_metrics::motion_metrics;
use crate::cascade::scenario::Scenario;
use crate::cascade::summary::{error_stats, SimSummary, SolverSummary, Tracking};
use crate::control::pma_inverse::PmaInverse;
use crate::error::{keep_log, Error};
use crate::log::Log;
use crate::plant::carbonell::CarbonellPma;
use crate::plant::disturbance::DisturbanceParams;
use crate::plant::ikerlan_arm::ArmModel;
use crate::plant::ikerlan_models::IkerlanLinearModel;
use crate::plant::linear_system::StateSpace;
use crate::plant::model::ContinuousModel;
use crate::plant::simulate::{simulate, SimOptions};
use crate::plant::RigParams;
use nalgebra::{DVector, SMatrix, SVector};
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
    /// Names of the internal signals the controller reports for the log (units in the
    /// names); none by default.
    fn signal_names(&self) -> &[&'static str] {
        &[]
    }
    /// Writes the internal signals of the last step, in the order of
    /// [`Controller::signal_names`]. Allocates nothing.
    fn signals(&self, _out: &mut [f64]) {}
    /// For a multi-rate controller with an outer solver: the wall time of every outer solve
    /// (us), its budget (us) and its failures, which then replace the per-step timing in the
    /// summary. `None` by default.
    fn outer_solves(&self) -> Option<(&[f64], f64, u64)> {
        None
    }
    /// Fault injection (`crate::cascade::faults`): while `on`, every outer solve of a
    /// multi-rate controller fails, so that its fallback runs. Ignored by default.
    fn force_outer_failure(&mut self, _on: bool) {}
    /// Fault injection: while `on`, every outer solve of a multi-rate controller overruns its
    /// budget, so that its late result is discarded and the previously planned input applied.
    /// Ignored by default.
    fn force_outer_overrun(&mut self, _on: bool) {}
}

/// A memoryless single-input law `u = law(r, x)` of the first output's reference jet and the
/// measured state; every such law is a [`Controller`] (a non-finite value is a failure and
/// applies `u = 0`).
pub trait StatelessLaw {
    /// The law's name (as on the command line).
    fn law_name(&self) -> &str;
    /// The input at reference jet `r` and state `x`.
    fn law(&self, r: &Jet, x: &[f64]) -> f64;
}

impl<L: StatelessLaw> Controller for L {
    fn name(&self) -> &str {
        self.law_name()
    }
    fn reset(&mut self, _t_s: f64, _measurement: &[f64]) {}
    fn step(&mut self, _t_s: f64, reference: &[Jet], x: &[f64], u: &mut [f64]) -> StepStatus {
        let v = self.law(&reference[0], x);
        u[0] = if v.is_finite() { v } else { 0.0 };
        if v.is_finite() {
            StepStatus::Ok
        } else {
            StepStatus::Failed
        }
    }
}

/// A finished closed-loop run: the log and its summary.
#[derive(Clone, Debug)]
pub struct ClosedLoopRun {
    /// Per sample. Single muscle: `t_s, x_m, v_mps, u_n, d_n, x_ref_m, e_x_m` and `u_ff_n`,
    /// the rig's exact inverse dynamics along the reference (`crate::control::pma_inverse`,
    /// `d = 0`), against which the feedback's share of the input shows. Linear arm models:
    /// `t_s, theta_rad, du_v, theta_ref_rad, e_theta_rad`.
    pub log: Log,
    /// The summary of DESIGN.md.
    pub summary: SimSummary,
    /// The log column of the tracked output.
    pub output_column: &'static str,
    /// The log column of the tracking error (reference - output).
    pub error_column: &'static str,
    /// The log column of the (first) input.
    pub input_column: &'static str,
}

/// A plant whose committed state is published for the controller.
pub(crate) struct Measured<'a, R, const N: usize> {
    /// The plant.
    pub(crate) plant: R,
    /// Where the state at the end of each sample is published.
    pub(crate) state: &'a Cell<SVector<f64, N>>,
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

/// As [`run_closed_loop`], but on the linear axis the log is also streamed to `stream` as it
/// is written, and an error in mid-run (divergence, a SIGTERM) is returned beside the run
/// that stopped, whose log and summary hold every sample before it (the summary records the
/// error). Other rigs run as [`run_closed_loop`] does (their log is written by the caller).
pub fn run_closed_loop_streamed(
    params: &RigParams,
    scenario: &Scenario,
    controller: &mut dyn Controller,
    options: &SimOptions,
    stream: Option<&std::path::Path>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<(ClosedLoopRun, Option<Error>), Error> {
    if let RigParams::LinearAxis(p) = params {
        options.validate()?;
        let mut run = run_linear_axis(p, scenario, controller, options, stream, progress)?;
        let error = run.error.take();
        let mut done = linear_axis_run(run, params, scenario, &*controller, options);
        done.summary.error = error.as_ref().map(|e| e.to_string());
        if error.is_some() {
            // Honest about a stopped run: the time its logged samples cover, not the request.
            done.summary.duration_s = simulated_s(done.summary.samples, options);
        }
        return Ok((done, error));
    }
    run_closed_loop(params, scenario, controller, options, progress).map(|r| (r, None))
}

/// Simulated time covered by `samples` logged samples (each holds its input for one sample
/// time): the duration a stopped run reached.
pub fn simulated_s(samples: u64, options: &SimOptions) -> f64 {
    samples as f64 * options.sample_time_s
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
    if let RigParams::LinearAxis(_) = params {
        return match run_closed_loop_streamed(
            params, scenario, controller, options, None, progress,
        )? {
            (_, Some(e)) => Err(e),
            (run, None) => Ok(run),
        };
    }
    let initial = match params {
        RigParams::CarbonellPma(p) => scenario
            .initial_state()
            .unwrap_or_else(|| vec![p.initial_contraction_m, 0.0]),
        RigParams::IkerlanArm(p) => match (scenario.initial_state(), scenario.arm_model()) {
            // Seed 002 on the nonlinear arm: at rest at the reference's start.
            (Some(x), Some(ArmModel::Nonlinear)) => {
                scenario.arm_params(p).rest_state(x[0])?.as_slice().to_vec()
            }
            (Some(x), _) => x,
            (None, _) => p.initial_state().as_slice().to_vec(),
        },
        _ => vec![0.0],
    };
    controller.reset(0.0, &initial);
    let controller_name = controller.name().to_string();
    let mut durations_us = Vec::with_capacity(options.steps() as usize + 1);
    let mut failures = 0u64;
    let mut timed = |t: f64, y: &[Jet], x: &[f64], u: &mut [f64]| {
        let started = Instant::now();
        if controller.step(t, y, x, u) == StepStatus::Failed {
            failures += 1;
        }
        durations_us.push(started.elapsed().as_secs_f64() * 1e6);
    };
    let (log, output_column, error_column, input_column) = match params {
        RigParams::CarbonellPma(p) => {
            let log = run_pma(p, scenario, options, &mut timed, progress)?;
            (log, "x_m", "e_x_m", "u_n")
        }
        RigParams::IkerlanArm(p) => {
            let model = scenario.arm_model().unwrap_or(p.model);
            match model.linear() {
                Some(linear) => {
                    let log = run_linear_arm(linear, scenario, options, &mut timed, progress)?;
                    (log, "theta_rad", "e_theta_rad", "du_v")
                }
                None => {
                    let x0 = SVector::from_column_slice(&initial);
                    let two = p.valves.two_valves_for(&controller_name)?;
                    let p = &scenario.arm_params(p);
                    let log = run_arm(p, two, x0, scenario, options, &mut timed, progress)?;
                    let input = if two { "u_1_v" } else { "du_v" };
                    (log, "theta_rad", "e_theta_rad", input)
                }
            }
        }
        RigParams::HighSpeedAxis(p) => {
            let log = crate::cascade::high_speed_loop::run_high_speed_axis(
                p, scenario, options, &mut timed, progress,
            )?;
            (log, "z_m", "e_z_m", "u_l_v")
        }
        _ => {
            return Err(Error::invalid(
                "rig",
                format!(
                "closed loops run on carbonell-pma, ikerlan-arm and high-speed-axis so far, not {}",
                scenario.rig.as_str()
            ),
            ))
        }
    };
    let (max, rms) = error_stats(&log, error_column);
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
        effort: rig_effort(&log, params, options.sample_time_s),
        phases: None,
        failed_steps: None,
        faults: Vec::new(),
        error: None,
    };
    Ok(ClosedLoopRun {
        log,
        summary,
        output_column,
        error_column,
        input_column,
    })
}

/// The summary of a linear-axis run: both flat outputs' errors, and the outer solver's timing
/// against its own budget when the controller has one.
fn linear_axis_run(
    run: LinearAxisRun,
    params: &RigParams,
    scenario: &Scenario,
    controller: &dyn Controller,
    options: &SimOptions,
) -> ClosedLoopRun {
    let (max, rms) = error_stats(&run.log, "e_x_m");
    let (p_max, _) = error_stats(&run.log, "e_p_mean_bar");
    let solver = match controller.outer_solves() {
        Some((solves, budget_us, failures)) => {
            SolverSummary::from_durations(&mut solves.to_vec(), budget_us, failures)
        }
        None => SolverSummary::from_durations(
            &mut run.step_us.clone(),
            options.sample_time_s * 1e6,
            run.failed_steps,
        ),
    };
    let summary = SimSummary {
        rig: scenario.rig.as_str().into(),
        scenario: scenario.name.clone(),
        controller: controller.name().into(),
        duration_s: options.duration_s,
        samples: run.log.rows() as u64,
        tracking: Tracking {
            position_max_abs_m: max,
            position_rms_m: rms,
            mean_pressure_max_abs_bar: Some(p_max),
            mean_force_max_abs_n: None,
        },
        solver,
        effort: rig_effort(&run.log, params, options.sample_time_s),
        phases: Some(motion_metrics(
            &run.log,
            &scenario.reference,
            "e_x_m",
            "d_hat_n",
        )),
        failed_steps: Some(run.failed_steps),
        faults: fault_reports(&run.log, &scenario.faults),
        error: None,
    };
    ClosedLoopRun {
        log: run.log,
        summary,
        output_column: "x_m",
        error_column: "e_x_m",
        input_column: "u_l_v",
    }
}

/// A controller step as the loops call it: time, reference jets, measurement, input.
type Step<'a> = dyn FnMut(f64, &[Jet], &[f64], &mut [f64]) + 'a;

/// Closes `step` around `plant` from `x0`; `row(t, r, x, u, out)` fills the log row of a
/// sample from the reference jet `r` of the first output.
#[allow(clippy::too_many_arguments)]
fn run_model<const N: usize, const M: usize, R: ContinuousModel<N, M>>(
    plant: R,
    x0: SVector<f64, N>,
    scenario: &Scenario,
    disturbance: DisturbanceParams,
    options: &SimOptions,
    step: &mut Step<'_>,
    progress: &mut dyn FnMut(u64, u64),
    columns: &[&str],
    mut row: impl FnMut(f64, &Jet, &SVector<f64, N>, &SVector<f64, M>, &mut [f64]),
) -> Result<Log, Error> {
    let state = Cell::new(x0);
    let mut plant = Measured {
        plant,
        state: &state,
    };
    let reference = &scenario.reference;
    let mut y = [[0.0; JET_LEN]; 1];
    let mut r = [[0.0; JET_LEN]; 1];
    let total = options.steps();
    let mut log = Log::new(columns.iter().map(|c| c.to_string()).collect());
    log.reserve_rows(total as usize + 1);
    let mut buffer = vec![0.0; columns.len()];
    let outcome = simulate(
        &mut plant,
        x0,
        options,
        |t, u| {
            reference.sample_si(t, &mut y);
            step(t, &y, state.get().as_slice(), u);
        },
        |t| disturbance.at(t),
        |k, t, _, x, u| {
            reference.sample_si(t, &mut r);
            row(t, &r[0], x, u, &mut buffer);
            log.push_row(&buffer);
            if k % 1000 == 0 {
                progress(k, total);
            }
        },
    );
    keep_log(outcome, log)
}

/// The single muscle in closed loop, from the scenario's initial state (or the rig's).
fn run_pma(
    p: &crate::plant::carbonell::CarbonellParams,
    scenario: &Scenario,
    options: &SimOptions,
    step: &mut Step<'_>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Log, Error> {
    let model = CarbonellPma::new(p.clone())?;
    let inverse = PmaInverse::new(model.clone());
    let x0 = match scenario.initial_state() {
        Some(x) => SVector::from_column_slice(&x),
        None => model.initial_state(),
    };
    let d = p.disturbance;
    let columns = [
        "t_s", "x_m", "v_mps", "u_n", "d_n", "x_ref_m", "e_x_m", "u_ff_n",
    ];
    run_model(
        model,
        x0,
        scenario,
        d,
        options,
        step,
        progress,
        &columns,
        |t, r, x, u, out| {
            let u_ff = inverse.inverse(&[*r]).map_or(f64::NAN, |p| p.input[0]);
            out.copy_from_slice(&[t, x[0], x[1], u[0], d.at(t), r[0], r[0] - x[0], u_ff]);
        },
    )
}

/// The nonlinear arm in closed loop from `x0`, on two valves (`u_1_v, u_2_v`) or on one
/// (`du_v`, `crate::plant::ikerlan_arm_circuit`).
fn run_arm(
    p: &crate::plant::ikerlan_arm::IkerlanArmParams,
    two_valves: bool,
    x0: SVector<f64, 4>,
    scenario: &Scenario,
    options: &SimOptions,
    step: &mut Step<'_>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Log, Error> {
    use crate::plant::ikerlan_arm_circuit::{SingleValveArm, TwoValveArm};
    let mut drive = p.build_profiled(!two_valves)?;
    drive.drive.reset_hysteresis(x0[0]);
    let inputs: &[&str] = if two_valves {
        &["u_1_v", "u_2_v"]
    } else {
        &["du_v"]
    };
    let columns: Vec<&str> = ["t_s", "theta_rad", "omega_radps", "p_1_bar", "p_2_bar"]
        .into_iter()
        .chain(inputs.iter().copied())
        .chain(["theta_ref_rad", "e_theta_rad"])
        .collect();
    fn row<const M: usize>(
        t: f64,
        r: &Jet,
        x: &SVector<f64, 4>,
        u: &SVector<f64, M>,
        out: &mut [f64],
    ) {
        out[..5].copy_from_slice(&[t, x[0], x[1], x[2] * 1e-5, x[3] * 1e-5]);
        out[5..5 + M].copy_from_slice(u.as_slice());
        out[5 + M..].copy_from_slice(&[r[0], r[0] - x[0]]);
    }
    let d = p.disturbance;
    if two_valves {
        let plant = TwoValveArm(drive);
        run_model(
            plant, x0, scenario, d, options, step, progress, &columns, row::<2>,
        )
    } else {
        let plant = SingleValveArm(drive);
        run_model(
            plant, x0, scenario, d, options, step, progress, &columns, row::<1>,
        )
    }
}

/// A linear arm model (valve voltage to angle in degrees, seed 002 section III), discretised
/// with a zero-order hold at the sample time, from rest at the reference's start.
fn run_linear_arm(
    model: IkerlanLinearModel,
    scenario: &Scenario,
    options: &SimOptions,
    step: &mut Step<'_>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Log, Error> {
    let plant = StateSpace::from_transfer_function(&model.transfer_function())
        .discretize_zoh(options.sample_time_s)
        .map_err(|e| Error::invalid("sample_time_s", e.to_string()))?;
    let n = plant.order();
    let (mut x, mut scratch) = (DVector::zeros(n), DVector::zeros(n));
    let reference = &scenario.reference;
    let mut r = [[0.0; JET_LEN]; 1];
    let total = options.steps();
    let mut log = Log::new(
        ["t_s", "theta_rad", "du_v", "theta_ref_rad", "e_theta_rad"]
            .map(String::from)
            .to_vec(),
    );
    log.reserve_rows(total as usize + 1);
    let mut u = [0.0];
    for k in 0..=total {
        let t = k as f64 * options.sample_time_s;
        // The models are strictly proper: the angle is C x before the new input.
        let theta = (0..n)
            .map(|j| plant.c[(0, j)] * x[j])
            .sum::<f64>()
            .to_radians();
        if crate::interrupt::requested() {
            return keep_log(Err(Error::Interrupted { t_s: t }), log);
        }
        reference.sample_si(t, &mut r);
        step(t, &r, &[theta], &mut u);
        plant.step(&mut x, u[0], &mut scratch);
        if !theta.is_finite() {
            let detail = format!("{} angle = {theta}", model.name());
            return keep_log(Err(Error::Diverged { t_s: t, detail }), log);
        }
        log.push_row(&[t, theta, u[0], r[0][0], r[0][0] - theta]);
        if k % 1000 == 0 {
            progress(k, total);
        }
    }
    Ok(log)
}
