//! The zero-order-hold discretisation's result `x_{k+1} = A_d x_k + B_d u_k` (module docs of
//! [`super`]): order, simulation step and DC gain `D + C (I - A_d)^-1 B_d`.

use super::{siso_output, solve_finite, LinearSystemError};
use nalgebra::{DMatrix, DVector};

/// Discrete-time state-space model `x_{k+1} = Ad x_k + Bd u_k`,
/// `y_k = C x_k + D u_k`, sample time `ts_s`.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteStateSpace {
    /// Discrete state matrix `e^{A ts}`, `n × n`.
    pub ad: DMatrix<f64>,
    /// Discrete input matrix `∫_0^ts e^{Aτ} dτ B`, `n × m`.
    pub bd: DMatrix<f64>,
    /// Output matrix, `p × n`.
    pub c: DMatrix<f64>,
    /// Feedthrough matrix, `p × m`.
    pub d: DMatrix<f64>,
    /// Sample time in seconds.
    pub ts_s: f64,
}

impl DiscreteStateSpace {
    /// Number of states `n`.
    pub fn order(&self) -> usize {
        self.ad.nrows()
    }

    /// One sample of the SISO channel. Convention: on entry `x` holds `x_k`;
    /// returns `y_k = C x_k + D u_k` (the output *before* the update), then
    /// overwrites `x` with `x_{k+1} = Ad x_k + Bd u_k`. `scratch` is a work
    /// vector of length `n`; it is resized (the only allocation) if its length
    /// differs. Panics if `x.len() != n`.
    pub fn step(&self, x: &mut DVector<f64>, u: f64, scratch: &mut DVector<f64>) -> f64 {
        let n = self.order();
        assert_eq!(x.len(), n, "state vector x must have length n = {n}");
        if scratch.len() != n {
            *scratch = DVector::zeros(n);
        }
        let y = siso_output(&self.c, x) + self.d[(0, 0)] * u;
        scratch.gemv(1.0, &self.ad, x, 0.0);
        scratch.axpy(u, &self.bd.column(0), 1.0);
        x.copy_from(scratch);
        y
    }

    /// Output sequence `y_0, y_1, …` for `inputs` from the zero state.
    pub fn simulate(&self, inputs: &[f64]) -> Vec<f64> {
        let mut x = DVector::zeros(self.order());
        let mut scratch = DVector::zeros(self.order());
        inputs
            .iter()
            .map(|&u| self.step(&mut x, u, &mut scratch))
            .collect()
    }

    /// Static gain `D + C (I − Ad)^{-1} Bd`; error if `I − Ad` is singular
    /// (a pole at `z = 1`).
    pub fn dc_gain(&self) -> Result<f64, LinearSystemError> {
        let n = self.order();
        let why = "the discrete dc gain needs I - Ad invertible (pole at z = 1)";
        let err = LinearSystemError::Singular("I - ad", why);
        let x = solve_finite(DMatrix::identity(n, n) - &self.ad, &self.bd, err)?;
        Ok(self.d[(0, 0)] + siso_output(&self.c, &x))
    }
}
