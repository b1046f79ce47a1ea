//! Initial input sequences (seed 001 modification 2, eq. 41-43): instead of the shifted
//! previous solution, an inverse model of the plant evaluated along the reference gives the
//! starting sequence. The flatness crate implements [`InitialGuess`] from reference trajectories;
//! [`ConstantInput`] is the steady-state special case.

use nalgebra::SVector;

/// A source of input sequences over the horizon.
pub trait InitialGuess<const M: usize> {
    /// Writes the inputs for the samples starting at time `t_s`, spaced `sample_time_s`, into
    /// `out` (one per horizon step). Must not allocate.
    fn fill(&self, t_s: f64, sample_time_s: f64, out: &mut [SVector<f64, M>]);
}

/// The same input at every step (a steady-state input).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstantInput<const M: usize>(pub SVector<f64, M>);

impl<const M: usize> InitialGuess<M> for ConstantInput<M> {
    fn fill(&self, _t_s: f64, _sample_time_s: f64, out: &mut [SVector<f64, M>]) {
        out.iter_mut().for_each(|u| *u = self.0);
    }
}
