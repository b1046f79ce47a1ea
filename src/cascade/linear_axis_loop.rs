//! The linear axis (seed 001) in closed loop: the drive integrated between inner samples, the
//! controller fed at each sample with the measurement `(x_s, x_s', p_l, p_r)`, from rest at the
//! reference's initial position and mean pressure (the nominal model's equilibrium pressures
//! there).
//!
//! On `seed001-mismatch` the plant is `crate::cascade::seed001_mismatch`'s perturbed rig (with
//! spool dynamics, so six states) and the measurement passes through its sensor model; the
//! controller keeps the nominal model it was built from.
//!
//! Log columns: the true state, the valve commands, the injected disturbance, the reference and
//! the errors of both flat outputs, the measured position and velocity, then the controller's
//! own signals ([`Controller::signal_names`]).

use crate::cascade::closed_loop::{Controller, Measured, StepStatus};
use crate::cascade::faults::{FaultKind, MASS_FACTOR, SPIKE_M, SUPPLY_FACTOR};
use crate::cascade::reference::Reference;
use crate::cascade::scenario::Scenario;
use crate::cascade::seed001_mismatch::{mismatch_plant, seed001_sensors};
use crate::control::drive_inverse::DriveInverse;
use crate::error::Error;
use crate::log::{Log, LogWriter};
use crate::plant::disturbance::DisturbanceParams;
use crate::plant::drive::at_rest;
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::model::{dual_jacobians, ContinuousModel};
use crate::plant::sensors::Sensors;
use crate::plant::simulate::{simulate, SimOptions};
use nalgebra::{SMatrix, SVector};
use pamkit_flatness::JET_LEN;
use pamkit_poly::Scalar;
use std::cell::{Cell, RefCell};
use std::path::Path;
use std::time::Instant;

/// The loop's own log columns (the controller's signals follow).
pub const COLUMNS: [&str; 19] = [
    "t_s",
    "x_m",
    "v_mps",
    "p_l_bar",
    "p_r_bar",
    "u_l_v",
    "u_r_v",
    "d_n",
    "x_ref_m",
    "e_x_m",
    "p_mean_bar",
    "p_mean_ref_bar",
    "e_p_mean_bar",
    "x_meas_m",
    "v_meas_mps",
    "p_l_meas_bar",
    "p_r_meas_bar",
    "fault_code",
    "step_failed",
];

/// A finished linear-axis run.
#[derive(Debug)]
pub struct LinearAxisRun {
    /// The log (see the module docs), up to the last sample simulated.
    pub log: Log,
    /// What stopped the simulation before its end (divergence, a signal), if anything; the
    /// log and the streamed file then hold every sample before it.
    pub error: Option<Error>,
    /// Wall time of every controller step, us.
    pub step_us: Vec<f64>,
    /// Steps the controller reported as failed.
    pub failed_steps: u64,
}

/// Closes `controller` around the linear axis `params` along `scenario`; with `stream`, every
/// row is also written and flushed to `<stream>.partial` as it is logged, and the file is
/// renamed to `stream` at the end, also when the run stops early (`LinearAxisRun::error`).
/// Errors before the first sample (bad parameters, an unwritable file) are `Err`.
pub fn run_linear_axis(
    params: &LinearAxisParams,
    scenario: &Scenario,
    controller: &mut dyn Controller,
    options: &SimOptions,
    stream: Option<&Path>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<LinearAxisRun, Error> {
    options.validate()?;
    let x_rest = rest_state(params, &scenario.reference)?;
    let x0 = x_rest[0];
    let loop_parts = Parts {
        scenario,
        disturbance: params.disturbance,
        options,
    };
    // The plant as built, and a copy with the lowered supply for `supply-drop` faults.
    let mut low = params.clone();
    low.valve.supply_pa *= SUPPLY_FACTOR;
    if scenario.is_mismatch() {
        let (plant, degraded) = (mismatch_plant(params, x0)?, mismatch_plant(&low, x0)?);
        let state = plant.state(&x_rest);
        let sensors = Some(seed001_sensors());
        loop_parts.run(
            [plant, degraded],
            state,
            sensors,
            controller,
            stream,
            progress,
        )
    } else {
        let drives = [params.build()?, low.build()?];
        loop_parts.run(drives, x_rest, None, controller, stream, progress)
    }
}

/// The drive's initial state: at rest at the reference's initial position and mean pressure,
/// with the nominal model's equilibrium pressures there.
pub fn rest_state(
    params: &LinearAxisParams,
    reference: &Reference,
) -> Result<SVector<f64, 4>, Error> {
    let mut y = [[0.0; JET_LEN]; 2];
    reference.sample_si(0.0, &mut y);
    let (x0, p_mean0) = (y[0][0], y[1][0]);
    let rest = DriveInverse::linear_axis(params)?
        .pressures(&[[x0, 0.0, 0.0, 0.0, 0.0], [p_mean0, 0.0, 0.0, 0.0, 0.0]])
        .map_err(|e| {
            Error::invalid("reference", format!("the initial point is infeasible: {e}"))
        })?;
    let mut x_rest = at_rest(x0, p_mean0);
    x_rest[2] = rest[0];
    x_rest[3] = rest[1];
    Ok(x_rest)
}

/// The plant under the faults that change it: `[normal, low supply]` copies (both committed,
/// so their memories agree), the one in use chosen per sample, and the carriage's
/// acceleration divided by the mass factor (all forces unchanged: the mass alone doubles).
struct FaultyPlant<'a, R> {
    copies: [R; 2],
    low_supply: &'a Cell<bool>,
    mass_factor: &'a Cell<f64>,
}

impl<R: ContinuousModel<N, 2>, const N: usize> ContinuousModel<N, 2> for FaultyPlant<'_, R> {
    fn rhs<T: Scalar>(&self, x: &[T; N], u: &[T; 2], d: T) -> [T; N] {
        let mut r = self.copies[usize::from(self.low_supply.get())].rhs(x, u, d);
        r[1] /= self.mass_factor.get();
        r
    }
    fn jacobians(
        &self,
        x: &SVector<f64, N>,
        u: &SVector<f64, 2>,
        d: f64,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, 2>) {
        dual_jacobians(self, x, u, d)
    }
    fn commit(&mut self, x: &SVector<f64, N>) {
        for c in &mut self.copies {
            c.commit(x);
        }
    }
}

struct Parts<'a> {
    scenario: &'a Scenario,
    disturbance: DisturbanceParams,
    options: &'a SimOptions,
}

impl Parts<'_> {
    fn run<const N: usize, R: ContinuousModel<N, 2>>(
        &self,
        copies: [R; 2],
        x0: SVector<f64, N>,
        mut sensors: Option<Sensors>,
        controller: &mut dyn Controller,
        stream: Option<&Path>,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<LinearAxisRun, Error> {
        let reference = &self.scenario.reference;
        let faults = &self.scenario.faults;
        let (low_supply, mass_factor) = (Cell::new(false), Cell::new(1.0));
        let state = Cell::new(x0);
        let mut plant = Measured {
            plant: FaultyPlant {
                copies,
                low_supply: &low_supply,
                mass_factor: &mass_factor,
            },
            state: &state,
        };
        let mut stuck: Option<[f64; 2]> = None;
        let mut last_u = [0.0; 2];
        let failed = Cell::new(false);
        let measure = |x: &SVector<f64, N>| [x[0], x[1], x[2], x[3]];
        controller.reset(0.0, &measure(&x0));
        let names: Vec<&'static str> = controller.signal_names().to_vec();
        let mut columns: Vec<String> = COLUMNS.iter().map(|c| c.to_string()).collect();
        columns.extend(names.iter().map(|c| c.to_string()));
        let total = self.options.steps();
        let mut writer = match stream {
            Some(path) => Some(LogWriter::create(path, &columns)?),
            None => None,
        };
        let mut write_error: Option<Error> = None;
        let mut log = Log::new(columns);
        log.reserve_rows(total as usize + 1);
        let mut row = vec![0.0; COLUMNS.len() + names.len()];
        let signals = RefCell::new(vec![0.0; names.len()]);
        let measured = Cell::new([0.0; 4]);
        let mut step_us = Vec::with_capacity(total as usize + 1);
        let mut failed_steps = 0u64;
        let mut y = [[0.0; JET_LEN]; 2];
        let disturbance = self.disturbance;
        let outcome = simulate(
            &mut plant,
            x0,
            self.options,
            |t, u| {
                reference.sample_si(t, &mut y);
                let mut m = measure(&state.get());
                if let Some(s) = sensors.as_mut() {
                    s.corrupt(&mut m);
                }
                if faults.active(FaultKind::Dropout, t) {
                    m = [f64::NAN; 4];
                }
                if faults.active(FaultKind::Spike, t) {
                    m[0] += SPIKE_M;
                }
                low_supply.set(faults.active(FaultKind::SupplyDrop, t));
                mass_factor.set(if faults.active(FaultKind::Mass, t) {
                    MASS_FACTOR
                } else {
                    1.0
                });
                controller.force_outer_failure(faults.active(FaultKind::SolverFail, t));
                controller.force_outer_overrun(faults.active(FaultKind::SolverOverrun, t));
                measured.set(m);
                let clock = Instant::now();
                let status = controller.step(t, &y, &m, u);
                step_us.push(clock.elapsed().as_secs_f64() * 1e6);
                failed.set(status == StepStatus::Failed);
                failed_steps += u64::from(failed.get());
                if faults.active(FaultKind::ValveStuck, t) {
                    let held = *stuck.get_or_insert(last_u);
                    u.copy_from_slice(&held);
                } else {
                    stuck = None;
                }
                last_u = *u;
                controller.signals(&mut signals.borrow_mut());
            },
            |t| disturbance.at(t),
            |k, t, _, x, u| {
                let mut r = [[0.0; JET_LEN]; 2];
                reference.sample_si(t, &mut r);
                let m = measured.get();
                let (p_mean, p_ref) = (0.5 * (x[2] + x[3]), r[1][0]);
                row[..COLUMNS.len()].copy_from_slice(&[
                    t,
                    x[0],
                    x[1],
                    x[2] * 1e-5,
                    x[3] * 1e-5,
                    u[0],
                    u[1],
                    disturbance.at(t),
                    r[0][0],
                    r[0][0] - x[0],
                    p_mean * 1e-5,
                    p_ref * 1e-5,
                    (p_ref - p_mean) * 1e-5,
                    m[0],
                    m[1],
                    m[2] * 1e-5,
                    m[3] * 1e-5,
                    faults.code(t),
                    f64::from(u8::from(failed.get())),
                ]);
                row[COLUMNS.len()..].copy_from_slice(&signals.borrow());
                log.push_row(&row);
                if let (Some(w), None) = (writer.as_mut(), &write_error) {
                    write_error = w.push_row(&row).err();
                }
                if k % 1000 == 0 {
                    progress(k, total);
                }
            },
        )
        .err();
        let finished = writer.map(LogWriter::finish).transpose().err();
        Ok(LinearAxisRun {
            error: outcome.or(write_error).or(finished),
            log,
            step_us,
            failed_steps,
        })
    }
}
