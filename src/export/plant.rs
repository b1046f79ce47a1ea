//! The simulated plant of an exported configuration, one sample at a time: the same
//! integration `crate::cascade::linear_axis_loop` runs between samples (the one plant step,
//! `crate::plant::simulate::advance_sample`) (the configuration's
//! fixed-step method and substeps, the rig's disturbance at every stage, the model's memory
//! committed at the end of the sample, a non-finite state an error), from the same rest state,
//! so that a C loop over [`ExportedPlant`] and [`super::ExportedController`] reproduces
//! `pamkit sim`. On `seed001-mismatch` it is the perturbed rig with spools and hysteresis,
//! measured through the seeded sensor model, drawn once per sample.

use crate::cascade::linear_axis_loop::rest_state;
use crate::cascade::seed001_mismatch::{mismatch_plant, seed001_sensors};
use crate::error::Error;
use crate::export::controller_file::{Configuration, ControllerFile, PlantKind};
use crate::plant::disturbance::DisturbanceParams;
use crate::plant::drive::AntagonisticDrive;
use crate::plant::sensors::Sensors;
use crate::plant::simulate::{advance_sample, Integrator, SimOptions};
use crate::plant::spool::DriveWithSpools;
use nalgebra::SVector;

enum Model {
    Nominal(Box<AntagonisticDrive>, SVector<f64, 4>),
    Mismatch(Box<DriveWithSpools>, SVector<f64, 6>, Box<Sensors>),
}

/// The plant (see the module docs).
pub struct ExportedPlant {
    model: Model,
    disturbance: DisturbanceParams,
    /// The configuration's sample time and fixed-step integrator.
    options: SimOptions,
    k: u64,
    measured: [f64; 4],
}

impl ExportedPlant {
    /// Builds the plant from the JSON text of an exported file.
    pub fn from_json(text: &str) -> Result<ExportedPlant, Error> {
        ExportedPlant::new(&ControllerFile::from_json(text)?)
    }

    /// Builds the plant at rest at the reference's start.
    pub fn new(c: &Configuration) -> Result<ExportedPlant, Error> {
        let params = &c.plant_params;
        let x_rest = rest_state(params, &c.reference)?;
        let Integrator::Fixed { .. } = c.options.integrator else {
            return Err(Error::invalid("integrator", "must be a fixed-step method"));
        };
        let model = match c.plant {
            PlantKind::Nominal => Model::Nominal(Box::new(params.build()?), x_rest),
            PlantKind::Seed001Mismatch => {
                let plant = mismatch_plant(params, x_rest[0])?;
                let x = plant.state(&x_rest);
                Model::Mismatch(Box::new(plant), x, Box::new(seed001_sensors()))
            }
        };
        let mut plant = ExportedPlant {
            model,
            disturbance: params.disturbance,
            options: c.options,
            k: 0,
            measured: [0.0; 4],
        };
        plant.measure_state();
        Ok(plant)
    }

    /// The true carriage state and pressures `x_m, v_mps, p_l_pa, p_r_pa` (no sensor model).
    pub fn state(&self) -> [f64; 4] {
        match &self.model {
            Model::Nominal(_, x) => [x[0], x[1], x[2], x[3]],
            Model::Mismatch(_, x, _) => [x[0], x[1], x[2], x[3]],
        }
    }

    fn measure_state(&mut self) {
        let mut m = self.state();
        if let Model::Mismatch(_, _, sensors) = &mut self.model {
            sensors.corrupt(&mut m);
        }
        self.measured = m;
    }

    /// The measurement of the current sample (`crate::export::controller::MEASUREMENT_NAMES`);
    /// the same until the next [`ExportedPlant::step`].
    pub fn measure(&self) -> [f64; 4] {
        self.measured
    }

    /// The time of the current sample, s.
    pub fn t_s(&self) -> f64 {
        self.k as f64 * self.options.sample_time_s
    }

    /// Holds the valve commands `input` (V) over one sample. Allocates nothing.
    ///
    /// # Errors
    /// [`Error::Diverged`] if the state became non-finite (the plant keeps its last state).
    pub fn step(&mut self, input: &[f64; 2]) -> Result<(), Error> {
        let t = self.t_s();
        let u = SVector::from(*input);
        let d = &self.disturbance;
        let disturbance = |tau: f64| d.at(tau);
        match &mut self.model {
            Model::Nominal(m, x) => {
                *x = advance_sample(m.as_mut(), x, &u, t, &self.options, &disturbance)?;
            }
            Model::Mismatch(m, x, _) => {
                *x = advance_sample(m.as_mut(), x, &u, t, &self.options, &disturbance)?;
            }
        }
        self.k += 1;
        self.measure_state();
        Ok(())
    }
}
