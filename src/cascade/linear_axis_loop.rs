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
use crate::cascade::scenario::Scenario;
use crate::cascade::seed001_mismatch::{mismatch_plant, seed001_sensors};
use crate::control::drive_inverse::DriveInverse;
use crate::error::Error;
use crate::log::Log;
use crate::plant::disturbance::DisturbanceParams;
use crate::plant::drive::at_rest;
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::model::ContinuousModel;
use crate::plant::sensors::Sensors;
use crate::plant::simulate::{simulate, SimOptions};
use nalgebra::SVector;
use pamkit_flatness::JET_LEN;
use std::cell::{Cell, RefCell};
use std::time::Instant;

/// The loop's own log columns (the controller's signals follow).
pub const COLUMNS: [&str; 15] = [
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
];

/// A finished linear-axis run.
#[derive(Clone, Debug)]
pub struct LinearAxisRun {
    /// The log (see the module docs).
    pub log: Log,
    /// Wall time of every controller step, us.
    pub step_us: Vec<f64>,
    /// Steps the controller reported as failed.
    pub failed_steps: u64,
}

/// Closes `controller` around the linear axis `params` along `scenario`.
pub fn run_linear_axis(
    params: &LinearAxisParams,
    scenario: &Scenario,
    controller: &mut dyn Controller,
    options: &SimOptions,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<LinearAxisRun, Error> {
    options.validate()?;
    let mut y = [[0.0; JET_LEN]; 2];
    scenario.reference.sample_si(0.0, &mut y);
    let (x0, p_mean0) = (y[0][0], y[1][0]);
    let rest = DriveInverse::linear_axis(params)?
        .pressures(&[[x0, 0.0, 0.0, 0.0, 0.0], [p_mean0, 0.0, 0.0, 0.0, 0.0]])
        .map_err(|e| {
            Error::invalid("reference", format!("the initial point is infeasible: {e}"))
        })?;
    let mut x_rest = at_rest(x0, p_mean0);
    x_rest[2] = rest[0];
    x_rest[3] = rest[1];
    let loop_parts = Parts {
        scenario,
        disturbance: params.disturbance,
        options,
    };
    if scenario.is_mismatch() {
        let plant = mismatch_plant(params, x0)?;
        let state = plant.state(&x_rest);
        loop_parts.run(plant, state, Some(seed001_sensors()), controller, progress)
    } else {
        let mut drive = params.build()?;
        drive.reset_hysteresis(x0);
        loop_parts.run(drive, x_rest, None, controller, progress)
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
        plant: R,
        x0: SVector<f64, N>,
        mut sensors: Option<Sensors>,
        controller: &mut dyn Controller,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<LinearAxisRun, Error> {
        let reference = &self.scenario.reference;
        let state = Cell::new(x0);
        let mut plant = Measured {
            plant,
            state: &state,
        };
        let measure = |x: &SVector<f64, N>| [x[0], x[1], x[2], x[3]];
        controller.reset(0.0, &measure(&x0));
        let names: Vec<&'static str> = controller.signal_names().to_vec();
        let mut columns: Vec<String> = COLUMNS.iter().map(|c| c.to_string()).collect();
        columns.extend(names.iter().map(|c| c.to_string()));
        let total = self.options.steps();
        let mut log = Log::new(columns);
        log.reserve_rows(total as usize + 1);
        let mut row = vec![0.0; COLUMNS.len() + names.len()];
        let signals = RefCell::new(vec![0.0; names.len()]);
        let measured = Cell::new([0.0; 4]);
        let mut step_us = Vec::with_capacity(total as usize + 1);
        let mut failed_steps = 0u64;
        let mut y = [[0.0; JET_LEN]; 2];
        let disturbance = self.disturbance;
        simulate(
            &mut plant,
            x0,
            self.options,
            |t, u| {
                reference.sample_si(t, &mut y);
                let mut m = measure(&state.get());
                if let Some(s) = sensors.as_mut() {
                    s.corrupt(&mut m);
                }
                measured.set(m);
                let clock = Instant::now();
                if controller.step(t, &y, &m, u) == StepStatus::Failed {
                    failed_steps += 1;
                }
                step_us.push(clock.elapsed().as_secs_f64() * 1e6);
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
                ]);
                row[COLUMNS.len()..].copy_from_slice(&signals.borrow());
                log.push_row(&row);
                if k % 1000 == 0 {
                    progress(k, total);
                }
            },
        )?;
        Ok(LinearAxisRun {
            log,
            step_us,
            failed_steps,
        })
    }
}
