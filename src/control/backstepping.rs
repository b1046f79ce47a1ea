//! Robust backstepping tracking of the single muscle (seed 000 section 3, Theorem 1,
//! eq. 7-13).
//!
//! ```text
//!   z1 = x1 - x1d,   z2 = x2 + k1 z1 - x1d'                         (eq. 7-9)
//!   V  = z1^2 / 2 + z2^2 / 2                                         (eq. 11)
//!   u  = K+(x1) x1 + B+(x2) x2 - M [k1 (x2 - x1d') - x1d''] - M z1
//!        - M (k2 / 2) z2 - gamma phi(x) z2                           (eq. 13, see below)
//! ```
//!
//! Along the closed loop (eq. 12 with Young's inequality on every uncompensated coefficient
//! and on the disturbance, as in Appendix A)
//!
//! ```text
//!   V' <= -k1 z1^2 - (k2 / 4) z2^2 + c0,
//!   c0  = sum_j (|a_j^-|^2 + |b_j^-|^2) / (4 gamma M) + D^2 / (k2 M^2),
//! ```
//!
//! so `V' < 0` wherever `k1 z1^2 + (k2/4) z2^2 > c0`, and `V` is ultimately below
//! `c0 / min(2 k1, k2 / 2)` ([`Backstepping::ultimate_bound`]): the bound shrinks as the gains
//! grow (Theorem 1). `phi` is [`PmaBounds::young_weight`]: eq. 13's six powers of `x1`, `x2`,
//! kept where the bound of the coefficient is not zero.
//!
//! Differences from the printed eq. 13 (whose constants are partly illegible): the nominal
//! mode-averaged model and the known reference terms are compensated rather than dominated
//! (with zero nominal coefficients the law is the seed's), the cross term `z1 z2` is
//! cancelled by `-M z1` instead of dominated with `(k1^2 - 1)^2 / (2 k1)`, and the mass is the
//! nominal one. Domination of the whole spring force by `gamma phi z2` in SI units would need
//! gains far beyond what a 1 ms sampled loop tolerates.

use crate::control::controller::StatelessLaw;
use crate::control::pma_bounds::PmaBounds;
use crate::error::{require_positive, Error};
use pamkit_flatness::Jet;
use serde::{Deserialize, Serialize};

/// Gains of the backstepping law.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BacksteppingGains {
    /// `k1`, 1/s: rate of the tracking error on the surface `z2 = 0`.
    pub k1: f64,
    /// `k2`, 1/s: damping of `z2`.
    pub k2: f64,
    /// `gamma`, N s^3/m^3 for the velocity terms: weight of the robust damping.
    pub gamma: f64,
}

impl Default for BacksteppingGains {
    /// The seed gives no numbers. `k1 = 20 1/s` makes the tracking error 30 times faster than
    /// the 0.1 Hz sine; `k2 = 400 1/s` makes `z2` (rate `k2/2`) ten times faster than `z1`
    /// and keeps `k2/2 t_s = 0.2` at 1 ms sampling; `gamma = 2e4` keeps the robust rate
    /// `gamma x2^2 / M` below `1 / t_s` up to the 0.4 m/s of seed000's transient (with
    /// `k1 = 50` the transient reaches 1 m/s and that rate is 4400 1/s: the sampled loop
    /// still holds at 1 ms, with a 6 kN input peak, but doubling it diverges).
    fn default() -> Self {
        BacksteppingGains {
            k1: 20.0,
            k2: 400.0,
            gamma: 2e4,
        }
    }
}

impl BacksteppingGains {
    /// Validates: all gains positive.
    pub fn validate(&self) -> Result<(), Error> {
        require_positive("k1", self.k1)?;
        require_positive("k2", self.k2)?;
        require_positive("gamma", self.gamma)
    }
}

/// The tracking errors `(z1, z2)` of eq. 7-9 for the reference jet `r`.
#[inline]
pub fn tracking_errors(k1: f64, r: &Jet, x: &[f64]) -> (f64, f64) {
    let z1 = x[0] - r[0];
    (z1, x[1] + k1 * z1 - r[1])
}

/// The robust backstepping controller.
#[derive(Clone, Debug)]
pub struct Backstepping {
    name: String,
    gains: BacksteppingGains,
    model: PmaBounds,
}

impl Backstepping {
    /// The controller with `gains` for the muscle known as `model`.
    pub fn new(
        name: &str,
        gains: BacksteppingGains,
        model: PmaBounds,
    ) -> Result<Backstepping, Error> {
        gains.validate()?;
        Ok(Backstepping {
            name: name.into(),
            gains,
            model,
        })
    }

    /// The gains.
    pub fn gains(&self) -> &BacksteppingGains {
        &self.gains
    }

    /// `V = (z1^2 + z2^2) / 2` (eq. 11).
    pub fn lyapunov(&self, r: &Jet, x: &[f64]) -> f64 {
        let (z1, z2) = tracking_errors(self.gains.k1, r, x);
        0.5 * (z1 * z1 + z2 * z2)
    }

    /// `c0` of the module docs: `V' <= -k1 z1^2 - (k2/4) z2^2 + c0`.
    pub fn remainder(&self) -> f64 {
        let (g, m) = (&self.gains, self.model.mass_kg);
        let d = self.model.disturbance_bound_n;
        self.model.squared_bounds() / (4.0 * g.gamma * m) + d * d / (g.k2 * m * m)
    }

    /// The ultimate bound of `V`: `c0 / min(2 k1, k2 / 2)`.
    pub fn ultimate_bound(&self) -> f64 {
        self.remainder() / (2.0 * self.gains.k1).min(0.5 * self.gains.k2)
    }

    /// The law at reference jet `r` and state `x`.
    #[inline]
    pub fn law(&self, r: &Jet, x: &[f64]) -> f64 {
        let g = &self.gains;
        let m = &self.model;
        let (z1, z2) = tracking_errors(g.k1, r, x);
        m.nominal_force(x[0], x[1])
            - m.mass_kg * (g.k1 * (x[1] - r[1]) - r[2])
            - m.mass_kg * z1
            - m.mass_kg * 0.5 * g.k2 * z2
            - g.gamma * m.young_weight(x[0], x[1]) * z2
    }
}

impl StatelessLaw for Backstepping {
    fn law_name(&self) -> &str {
        &self.name
    }
    fn law(&self, r: &Jet, x: &[f64]) -> f64 {
        Backstepping::law(self, r, x)
    }
}
