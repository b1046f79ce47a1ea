//! Speed and acceleration of a measured signal by a second-order state-variable filter, for
//! loops that measure only a position (seed 002's enhanced PID sees only the encoder angle):
//!
//! ```text
//!   H(s) = w^2 / (s^2 + 2 zeta w s + w^2)
//!   speed = s H(s) y,   acceleration = s^2 H(s) y
//! ```
//!
//! realised with the states `(y_f, y_f')`, `y_f'' = w^2 (y - y_f) - 2 zeta w y_f'`, and
//! discretised by Tustin's rule at the loop's sample time (`crate::control::linear_controller::
//! tustin`), so that both outputs match their continuous responses at the prewarped frequency.
//! Below `w` the outputs are the derivatives themselves, delayed by about `2 zeta / w`; above
//! it the filter rolls the encoder's quantisation off.

use crate::control::linear_controller::tustin;
use crate::error::{require_positive, Error};
use crate::plant::linear_system::StateSpace;
use nalgebra::{DMatrix, Matrix2, Vector2};

/// Bandwidth and damping of the filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DerivativeFilterSettings {
    /// Natural frequency `w`, rad/s.
    pub omega_rad_s: f64,
    /// Damping `zeta`.
    pub damping: f64,
}

/// A sampled speed and acceleration estimator (allocation-free per step).
#[derive(Clone, Debug)]
pub struct DerivativeFilter {
    ad: Matrix2<f64>,
    bd: Vector2<f64>,
    c: Matrix2<f64>,
    d: Vector2<f64>,
    /// The steady state per unit of a constant input: `(I - Ad)^-1 Bd`.
    rest: Vector2<f64>,
    state: Vector2<f64>,
}

impl DerivativeFilter {
    /// The filter of `settings` sampled every `ts_s`.
    pub fn new(settings: DerivativeFilterSettings, ts_s: f64) -> Result<Self, Error> {
        require_positive("omega_rad_s", settings.omega_rad_s)?;
        require_positive("damping", settings.damping)?;
        let (w, z) = (settings.omega_rad_s, settings.damping);
        let (w2, zw2) = (w * w, 2.0 * z * w);
        let ss = StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w2, -zw2]),
            DMatrix::from_row_slice(2, 1, &[0.0, w2]),
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w2, -zw2]),
            DMatrix::from_row_slice(2, 1, &[0.0, w2]),
        )
        .map_err(|e| Error::invalid("derivative_filter", e.to_string()))?;
        let discrete = tustin(&ss, ts_s)?;
        let ad = Matrix2::from_fn(|i, j| discrete.ad[(i, j)]);
        let bd = Vector2::from_fn(|i, _| discrete.bd[(i, 0)]);
        let rest = (Matrix2::identity() - ad)
            .try_inverse()
            .map(|m| m * bd)
            .ok_or_else(|| Error::invalid("derivative_filter", "a pole at z = 1"))?;
        Ok(DerivativeFilter {
            ad,
            bd,
            c: Matrix2::from_fn(|i, j| discrete.c[(i, j)]),
            d: Vector2::from_fn(|i, _| discrete.d[(i, 0)]),
            rest,
            state: Vector2::zeros(),
        })
    }

    /// Rests the filter on the constant input `y` (zero speed and acceleration).
    pub fn reset(&mut self, y: f64) {
        self.state = self.rest * y;
    }

    /// One sample of the input `y`: returns (speed, acceleration) at this sample and advances.
    pub fn step(&mut self, y: f64) -> (f64, f64) {
        let out = self.c * self.state + self.d * y;
        self.state = self.ad * self.state + self.bd * y;
        (out[0], out[1])
    }
}
