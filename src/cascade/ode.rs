//! A continuous plant as the engine integrates it: the model, its state, the integrator of
//! the run and the injected disturbance. Every ODE rig adapter (`crate::cascade::rigs`,
//! `high_speed_loop`, `linear_axis_loop`, `open_loop`) holds one and advances it with
//! [`crate::plant::simulate::advance_sample`], the step of the open-loop simulation.

use crate::error::Error;
use crate::plant::disturbance::DisturbanceParams;
use crate::plant::model::ContinuousModel;
use crate::plant::simulate::{advance_sample, SimOptions};
use nalgebra::SVector;

/// A plant `R` with `N` states and `M` inputs, at its current state.
pub struct Ode<R, const N: usize, const M: usize> {
    /// The model (with its memory).
    pub model: R,
    /// The state at the current sample.
    pub x: SVector<f64, N>,
    /// The integrator and the sample time.
    pub options: SimOptions,
    /// The disturbance force, evaluated at every integrator stage.
    pub disturbance: DisturbanceParams,
}

impl<R: ContinuousModel<N, M>, const N: usize, const M: usize> Ode<R, N, M> {
    /// Advances the state from `t_s` over one sample with the first `M` slots of `u` held.
    pub fn advance(&mut self, t_s: f64, u: &[f64]) -> Result<(), Error> {
        let u = SVector::<f64, M>::from_column_slice(&u[..M]);
        let d = self.disturbance;
        self.x = advance_sample(&mut self.model, &self.x, &u, t_s, &self.options, &|t| {
            d.at(t)
        })?;
        Ok(())
    }
}

/// The first log entries of a two-muscle rig: `t_s`, position, velocity and the two muscle
/// pressures in bar (states 0-3).
pub fn drive_row<const N: usize>(t_s: f64, x: &SVector<f64, N>) -> [f64; 5] {
    [t_s, x[0], x[1], x[2] * 1e-5, x[3] * 1e-5]
}
