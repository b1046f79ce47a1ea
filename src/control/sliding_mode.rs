//! Sliding-mode tracking of the single muscle (seed 000 section 4, Theorem 2, eq. 14-16) and
//! its boundary-layer variant.
//!
//! ```text
//!   z2  = x2 + k1 (x1 - x1d) - x1d'                                  (sliding surface, eq. 9)
//!   u   = K+(x1) x1 + B+(x2) x2 - M [k1 (x2 - x1d') - x1d''] - rho(x) sgn(z2)
//!   rho = sum_j |a_j^-| |x1|^(j+1) + |b_j^-| |x2|^(j+1) + D + M b   (eq. 16)
//! ```
//!
//! With `V2 = z2^2 / 2` (eq. 14), `V2' <= -b |z2|` (Appendix B, eq. B.2), so `|z2|` falls at
//! least at rate `b` and the surface is reached by `t_r = |z2(0)| / b`
//! ([`SlidingMode::reaching_time_bound`]); on it `z1` decays as `exp(-k1 t)`.
//!
//! As for the backstepping law, the nominal model and the known reference terms are
//! compensated and only the mode part and the disturbance are dominated: the printed eq. 16
//! dominates everything (its `M k1 |x2| + M k1 delta_1 + M delta_2` terms are the compensated
//! `M [k1 (x2 - x1d') - x1d'']`); with zero nominal coefficients the law is the seed's.
//! The boundary-layer variant replaces `sgn(z2)` by `sat(z2 / epsilon)` (section 6): no
//! chattering, ultimate boundedness with `|z2| <~ epsilon` instead of convergence.

use crate::control::backstepping::tracking_errors;
use crate::control::controller::StatelessLaw;
use crate::control::pma_bounds::PmaBounds;
use crate::error::{require_positive, Error};
use pamkit_flatness::Jet;
use serde::{Deserialize, Serialize};

/// Settings of the sliding-mode law.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlidingModeGains {
    /// Surface slope `k1`, 1/s.
    pub k1: f64,
    /// Reaching rate `b`, m/s^2 (eq. 16).
    pub b: f64,
    /// Boundary-layer width `epsilon` of `sat(z2 / epsilon)`, m/s (`None`: `sgn`).
    pub boundary_layer_mps: Option<f64>,
}

impl SlidingModeGains {
    /// The seed gives no numbers. `k1 = 20 1/s`: on the surface the error decays 30 times
    /// faster than the 0.1 Hz sine; `b = 1 m/s^2`: the surface from seed000's initial offset
    /// (|z2(0)| near 0.4 m/s) within 0.4 s, for a reaching margin `M b` of 4.5 N.
    pub const SIGN: SlidingModeGains = SlidingModeGains {
        k1: 20.0,
        b: 1.0,
        boundary_layer_mps: None,
    };
    /// As [`SlidingModeGains::SIGN`] with a 5 mm/s boundary layer: twice the per-sample
    /// jump `rho t_s / M` (about 2.5 mm/s for seed000's `rho` near 12 N at 1 ms), so that the
    /// layer's gain `rho / (M epsilon)` is below `1 / t_s` and the sampled loop does not
    /// chatter inside it.
    pub const SATURATED: SlidingModeGains = SlidingModeGains {
        boundary_layer_mps: Some(5e-3),
        ..SlidingModeGains::SIGN
    };

    /// Validates: positive slope, rate and layer width.
    pub fn validate(&self) -> Result<(), Error> {
        require_positive("k1", self.k1)?;
        require_positive("b", self.b)?;
        if let Some(w) = self.boundary_layer_mps {
            require_positive("boundary_layer_mps", w)?;
        }
        Ok(())
    }
}

/// The sliding-mode controller.
#[derive(Clone, Debug)]
pub struct SlidingMode {
    name: String,
    gains: SlidingModeGains,
    model: PmaBounds,
}

impl SlidingMode {
    /// The controller with `gains` for the muscle known as `model`.
    pub fn new(name: &str, gains: SlidingModeGains, model: PmaBounds) -> Result<Self, Error> {
        gains.validate()?;
        Ok(SlidingMode {
            name: name.into(),
            gains,
            model,
        })
    }

    /// The sliding variable `z2` at reference jet `r` and state `x`.
    pub fn surface(&self, r: &Jet, x: &[f64]) -> f64 {
        tracking_errors(self.gains.k1, r, x).1
    }

    /// Theorem 2's reaching-time bound from `z2(0)`: `|z2(0)| / b`, s.
    pub fn reaching_time_bound(&self, z2_0: f64) -> f64 {
        z2_0.abs() / self.gains.b
    }

    /// The switching gain `rho(x)` of eq. 16, N.
    pub fn switching_gain(&self, x: &[f64]) -> f64 {
        let m = &self.model;
        m.force_error_bound(x[0], x[1]) + m.mass_kg * self.gains.b
    }

    /// The law at reference jet `r` and state `x`.
    #[inline]
    pub fn law(&self, r: &Jet, x: &[f64]) -> f64 {
        let g = &self.gains;
        let m = &self.model;
        let z2 = self.surface(r, x);
        let switch = match g.boundary_layer_mps {
            None => z2.signum() * f64::from(u8::from(z2 != 0.0)),
            Some(w) => (z2 / w).clamp(-1.0, 1.0),
        };
        m.nominal_force(x[0], x[1])
            - m.mass_kg * (g.k1 * (x[1] - r[1]) - r[2])
            - self.switching_gain(x) * switch
    }
}

impl StatelessLaw for SlidingMode {
    fn law_name(&self) -> &str {
        &self.name
    }
    fn law(&self, r: &Jet, x: &[f64]) -> f64 {
        SlidingMode::law(self, r, x)
    }
}
