//! What the NMPC steers to at one sample.

use nalgebra::SVector;

/// The desired values of one solve (seed 001 eq. 20, 31-32, 40).
#[derive(Clone, Copy, Debug)]
pub struct Target<'a, const N: usize, const M: usize> {
    /// Desired state `x_d` at the end of the horizon (eq. 20).
    pub end_state: SVector<f64, N>,
    /// Desired states at the intermediate points, in the order of
    /// `NmpcSettings::intermediate_points` (eq. 40).
    pub intermediate_states: &'a [SVector<f64, N>],
    /// Desired values of the input outputs, in the order of `NmpcSettings::input_outputs`.
    pub outputs: &'a [f64],
    /// The input inserted at the end of the sequence by the shift: the steady-state input of
    /// the end target, `x_d = F(x_d, u_d)` (eq. 31-32), or the inverse-model input there.
    pub tail_input: SVector<f64, M>,
}

impl<const N: usize, const M: usize> Target<'_, N, M> {
    /// Whether every number is finite.
    pub fn is_finite(&self) -> bool {
        self.end_state.iter().all(|v| v.is_finite())
            && self.tail_input.iter().all(|v| v.is_finite())
            && self.outputs.iter().all(|v| v.is_finite())
            && self
                .intermediate_states
                .iter()
                .all(|x| x.iter().all(|v| v.is_finite()))
    }
}
