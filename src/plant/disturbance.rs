//! The external disturbance force applied to a rig in open-loop simulation:
//! `d(t) = d_0 + A sin(2 pi f t)` (seed 000 section 6 injects a 0.1-amplitude, 10 Hz sine).

use crate::error::{require_finite, require_non_negative, Error};
use serde::{Deserialize, Serialize};

/// Constant plus sinusoidal disturbance, in the rig's generalised force unit (N or N m).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceParams {
    /// Constant part `d_0`.
    pub constant: f64,
    /// Amplitude `A` of the sine.
    pub amplitude: f64,
    /// Frequency `f` of the sine, Hz.
    pub frequency_hz: f64,
}

impl DisturbanceParams {
    /// Validates: finite values, non-negative frequency.
    pub fn validate(&self) -> Result<(), Error> {
        require_finite("constant", self.constant)?;
        require_finite("amplitude", self.amplitude)?;
        require_non_negative("frequency_hz", self.frequency_hz)
    }

    /// `d(t)`.
    #[inline]
    pub fn at(&self, t_s: f64) -> f64 {
        self.constant
            + self.amplitude * (2.0 * std::f64::consts::PI * self.frequency_hz * t_s).sin()
    }
}
