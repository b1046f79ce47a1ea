//! Viscous plus smooth Coulomb friction, `F_f(v) = d_v v + F_c tanh(v / v_s)`.
//!
//! The `tanh` blend replaces the discontinuous `sign(v)` so that the model stays differentiable
//! (the NMPC and the Jacobian checks need that); `v_s` sets the velocity below which the
//! Coulomb part fades out.

use crate::error::{require_non_negative, require_positive, Error};
use pamkit_poly::Scalar;
use serde::{Deserialize, Serialize};

/// Friction parameters (units of the rig's coordinate: N and m/s, or N m and rad/s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionParams {
    /// Viscous coefficient `d_v`, force per velocity.
    pub viscous: f64,
    /// Coulomb level `F_c`, force.
    pub coulomb: f64,
    /// Smoothing velocity `v_s`.
    pub smoothing_velocity: f64,
}

impl FrictionParams {
    /// Validates: non-negative coefficients, positive smoothing velocity.
    pub fn validate(&self) -> Result<(), Error> {
        require_non_negative("viscous", self.viscous)?;
        require_non_negative("coulomb", self.coulomb)?;
        require_positive("smoothing_velocity", self.smoothing_velocity)
    }

    /// Friction force opposing motion at velocity `v`.
    #[inline]
    pub fn force<T: Scalar>(&self, v: T) -> T {
        v * self.viscous + (v / self.smoothing_velocity).tanh() * self.coulomb
    }

    /// `dF_f/dv`.
    #[inline]
    pub fn slope(&self, v: f64) -> f64 {
        let t = (v / self.smoothing_velocity).tanh();
        self.viscous + self.coulomb * (1.0 - t * t) / self.smoothing_velocity
    }
}
