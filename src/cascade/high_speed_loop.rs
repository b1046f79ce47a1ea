//! The high-speed axis (seed 003) in closed loop: the drive integrated with its ASPI memory,
//! the controller fed at each sample with the measurement `(z, z', p_l, p_r, F_l, F_r)` (the
//! forces are the plant's, hysteresis included, as the seed's strain gauges measure them), from
//! rest at the reference's initial position and mean pressure.
//!
//! On `seed003-mismatch` the plant is `crate::cascade::seed003_mismatch`'s perturbed rig and
//! the measurement passes through its sensor model (noise, 10 um encoder); the controller keeps
//! the nominal model it was built from.

use crate::cascade::scenario::Scenario;
use crate::cascade::seed003_mismatch::{mismatch_plant, seed003_sensors};
use crate::error::{keep_log, Error};
use crate::log::Log;
use crate::plant::drive::{at_rest, AntagonisticDrive};
use crate::plant::high_speed_axis::HighSpeedAxisParams;
use crate::plant::model::ContinuousModel;
use crate::plant::simulate::{simulate, SimOptions};
use nalgebra::{SMatrix, SVector};
use pamkit_flatness::{Jet, JET_LEN};
use pamkit_poly::Scalar;
use std::cell::Cell;

/// Entries of the measurement: state and the two muscle forces.
pub const MEASUREMENT_LEN: usize = 6;

/// The log columns of a high-speed-axis closed loop (`d_hat_n`: the controller's disturbance
/// estimate, 0 for controllers without one).
pub const COLUMNS: [&str; 13] = [
    "t_s", "z_m", "v_mps", "p_l_bar", "p_r_bar", "f_l_n", "f_r_n", "u_l_v", "u_r_v", "d_n",
    "d_hat_n", "z_ref_m", "e_z_m",
];

/// A controller step as the loop calls it: time, reference jets, measurement, input slots.
pub type ControllerStep<'a> = dyn FnMut(f64, &[Jet], &[f64], &mut [f64]) + 'a;

/// The plant's state and forces after a sample, published for the controller.
struct Measured<'a> {
    drive: AntagonisticDrive,
    published: &'a Cell<[f64; MEASUREMENT_LEN]>,
}

fn measurement_of(drive: &AntagonisticDrive, x: &SVector<f64, 4>) -> [f64; MEASUREMENT_LEN] {
    [
        x[0],
        x[1],
        x[2],
        x[3],
        drive.side_force(0, x),
        drive.side_force(1, x),
    ]
}

impl ContinuousModel<4, 2> for Measured<'_> {
    fn rhs<T: Scalar>(&self, x: &[T; 4], u: &[T; 2], d: T) -> [T; 4] {
        self.drive.rhs(x, u, d)
    }
    fn jacobians(
        &self,
        x: &SVector<f64, 4>,
        u: &SVector<f64, 2>,
        d: f64,
    ) -> (SMatrix<f64, 4, 4>, SMatrix<f64, 4, 2>) {
        self.drive.jacobians(x, u, d)
    }
    fn commit(&mut self, x: &SVector<f64, 4>) {
        self.drive.commit(x);
        self.published.set(measurement_of(&self.drive, x));
    }
}

/// Closes `step` (time, reference jets, measurement, input with a third slot for the
/// disturbance estimate) around the high-speed axis `params` along `scenario`.
pub fn run_high_speed_axis(
    params: &HighSpeedAxisParams,
    scenario: &Scenario,
    options: &SimOptions,
    step: &mut ControllerStep<'_>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Log, Error> {
    let mismatch = scenario.is_mismatch();
    let reference = &scenario.reference;
    let mut y = vec![[0.0; JET_LEN]; reference.columns().len()];
    reference.sample_si(0.0, &mut y);
    let p0 = y.get(1).map_or(params.initial_pressure_pa, |p| p[0]);
    let plant_params = HighSpeedAxisParams {
        initial_position_m: y[0][0],
        initial_pressure_pa: p0,
        ..if mismatch {
            mismatch_plant(params)
        } else {
            params.clone()
        }
    };
    let drive = plant_params.build()?;
    let x0 = at_rest(y[0][0], p0);
    let published = Cell::new(measurement_of(&drive, &x0));
    let mut plant = Measured {
        drive,
        published: &published,
    };
    let mut sensors = mismatch.then(seed003_sensors);
    let disturbance = plant_params.disturbance;
    let total = options.steps();
    let mut log = Log::new(COLUMNS.iter().map(|c| c.to_string()).collect());
    log.reserve_rows(total as usize + 1);
    let mut r = [[0.0; JET_LEN]; 2];
    let mut slots = [0.0; 3];
    let estimate = Cell::new(0.0);
    let outcome = simulate(
        &mut plant,
        x0,
        options,
        |t, u| {
            reference.sample_si(t, &mut y);
            let mut m = published.get();
            if let Some(s) = sensors.as_mut() {
                s.corrupt(&mut m);
            }
            slots[2] = 0.0;
            step(t, &y, &m, &mut slots);
            u.copy_from_slice(&slots[..2]);
            estimate.set(slots[2]);
        },
        |t| disturbance.at(t),
        |k, t, model, x, u| {
            reference.sample_si(t, &mut r);
            let f = [model.drive.side_force(0, x), model.drive.side_force(1, x)];
            log.push_row(&[
                t,
                x[0],
                x[1],
                x[2] * 1e-5,
                x[3] * 1e-5,
                f[0],
                f[1],
                u[0],
                u[1],
                disturbance.at(t),
                estimate.get(),
                r[0][0],
                r[0][0] - x[0],
            ]);
            if k % 1000 == 0 {
                progress(k, total);
            }
        },
    );
    keep_log(outcome, log)
}
