//! The outer loop of seed 003 (section 5.1, eq. 16-19): backstepping on the carriage position
//! with an adaptive estimate of the disturbance force.
//!
//! The carriage obeys `m z'' = u_F - F_U` where `u_F` is the force the muscles exert through the
//! tackles less the modelled friction and `F_U` every remaining (unknown, slowly varying) force
//! (eq. 1, 13). With the control input `u_1 = u_F / m` (eq. 13, the acceleration corrected by the
//! disturbance), `e_1 = z_d - z` and
//!
//! ```text
//!   e_2 = c_1 e_1 + c_2 e_1^3 + e_1'                                        (eq. 18)
//!   g_1 = e_1 (1 - c_1^2) + e_2 (c_1 + 3 c_2 e_1^2) - 4 c_1 c_2 e_1^3 - 3 c_2^2 e_1^5
//!   u_1 = z_d'' + g_1 + c_3 e_2 + c_4 e_2^3 + F_U^ / m                      (eq. 16)
//!   F_U^' = gamma e_2 / m                                                   (eq. 17)
//! ```
//!
//! the error system is `e_1' = e_2 - c_1 e_1 - c_2 e_1^3`,
//! `e_2' = -e_1 - c_3 e_2 - c_4 e_2^3 + (F_U - F_U^)/m`, and the control Lyapunov function
//! `V_1 = e_1^2/2 + e_2^2/2 + (F_U - F_U^)^2 / (2 gamma)` (eq. 19) has
//! `V_1' = -c_1 e_1^2 - c_2 e_1^4 - c_3 e_2^2 - c_4 e_2^4 <= 0` for a constant `F_U`
//! (negative semidefinite: LaSalle gives convergence of `e_1, e_2`). The estimate is integrated
//! by explicit Euler at the sample time. `gamma = 0` is plain backstepping (no estimate).

use crate::error::{require_non_negative, require_positive, Error};
use pamkit_flatness::Jet;
use serde::{Deserialize, Serialize};

/// Gains of the outer loop (the seed gives none numerically).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OuterGains {
    /// `c_1`, 1/s.
    pub c1: f64,
    /// `c_2`, 1/(s m^2).
    pub c2: f64,
    /// `c_3`, 1/s.
    pub c3: f64,
    /// `c_4`, s/m^2.
    pub c4: f64,
    /// Adaptation gain `gamma`, kg^2/s^... (0: no estimate).
    pub gamma: f64,
}

/// Outer error poles, 1/s: the linear part of the error system has the characteristic
/// polynomial `s^2 + (c_1 + c_3) s + c_1 c_3 + 1`, roots close to `-c_1` and `-c_3`; 40 1/s
/// (a 25 ms time constant) is a fifth of the pressure loops' [`INNER_POLE`], the usual cascade
/// separation, and 25 times the 1.6 1/s at which the seed003 moves' jerk-limited corners
/// change (150 m/s^3 over 8 m/s^2 is 19 1/s, still below 40).
pub const OUTER_POLE: f64 = 40.0;

/// Pole of the underlying pressure (eq. 24) and force (eq. 34) loops, 1/s: 200 1/s is a
/// 5 ms time constant, five samples at 1 ms (a pole that fast sampled at 1 ms stays within
/// 20 % of its continuous position, `exp(-0.2) = 0.82` against `1 - 0.2`), and below the
/// valve's own pressure-mode bound of the rig (`AntagonisticDrive::fastest_pressure_rate`).
pub const INNER_POLE: f64 = 200.0;

/// The error at which the cubic terms equal the linear ones, m: 2 mm (the seed's error level), so that the cubic
/// terms act on large transients only and leave the mm-level tracking to the linear design.
pub const CUBIC_ERROR_M: f64 = 0.002;

impl OuterGains {
    /// The gains of `adaptive-backstepping-*` for a reduced mass `m`: `c_1 = c_3 =`
    /// [`OUTER_POLE`], `c_2 = c_1 / e_c^2` with `e_c =` [`CUBIC_ERROR_M`] and
    /// `c_4 = c_3 / (c_1 e_c)^2` (`e_2 ~ c_1 e_1`, so the same error scale for both cubics),
    /// and `gamma = (m c_3)^2`: with `e_1` held, `e_2' = -c_3 e_2 + F~/m`,
    /// `F~' = -gamma e_2 / m` has the characteristic polynomial `s^2 + c_3 s + gamma / m^2`,
    /// here `s^2 + c_3 s + c_3^2`: natural frequency `c_3` (the estimate as fast as the outer
    /// poles), damping 0.5. The critically damped choice `(m c_3 / 2)^2` (double pole at
    /// `-c_3/2`) settled too slowly at rest on `seed003-mismatch`: near rest the smooth Coulomb
    /// friction acts as a steep viscous term (20 N per 5 mm/s, 4000 N s/m), the carriage then
    /// creeps at the stiffness over that slope (about 2 1/s) and the integrating estimate must
    /// build the remaining force; its steady-state error was 0.29 mm, with this `gamma` 0.13 mm.
    pub fn adaptive(mass_kg: f64) -> OuterGains {
        OuterGains::designed(mass_kg, OUTER_POLE, CUBIC_ERROR_M, 1.0)
    }

    /// The gains of [`OuterGains::adaptive`] with the outer poles `c_1 = c_3 = pole` (1/s),
    /// the cubic error scale `e_c = cubic_error_m` and the estimate's natural frequency
    /// `ratio c_3` (`gamma = (m ratio c_3)^2`): what `pamkit tune` searches.
    pub fn designed(mass_kg: f64, pole: f64, cubic_error_m: f64, ratio: f64) -> OuterGains {
        let cubic = pole / (cubic_error_m * cubic_error_m);
        OuterGains {
            c1: pole,
            c2: cubic,
            c3: pole,
            c4: cubic / (pole * pole),
            gamma: (mass_kg * ratio * pole).powi(2),
        }
    }

    /// The same without the estimate (`gamma = 0`: variants b and c of Fig. 5).
    pub fn fixed(mass_kg: f64) -> OuterGains {
        OuterGains {
            gamma: 0.0,
            ..OuterGains::adaptive(mass_kg)
        }
    }

    /// Checks the signs.
    pub fn validate(&self) -> Result<(), Error> {
        require_positive("c1", self.c1)?;
        require_non_negative("c2", self.c2)?;
        require_positive("c3", self.c3)?;
        require_non_negative("c4", self.c4)?;
        require_non_negative("gamma", self.gamma)
    }
}

/// The errors and the law at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OuterStep {
    /// `e_1 = z_d - z`, m.
    pub e1: f64,
    /// `e_2` of eq. 18, m/s.
    pub e2: f64,
    /// The commanded acceleration `u_1` of eq. 16, m/s^2.
    pub u1: f64,
}

/// The outer loop with its disturbance estimate.
#[derive(Clone, Debug, PartialEq)]
pub struct OuterLoop {
    gains: OuterGains,
    mass_kg: f64,
    sample_time_s: f64,
    estimate_n: f64,
}

impl OuterLoop {
    /// A loop for reduced mass `mass_kg` sampled every `sample_time_s`.
    pub fn new(gains: OuterGains, mass_kg: f64, sample_time_s: f64) -> Result<OuterLoop, Error> {
        gains.validate()?;
        require_positive("mass_kg", mass_kg)?;
        require_positive("sample_time_s", sample_time_s)?;
        Ok(OuterLoop {
            gains,
            mass_kg,
            sample_time_s,
            estimate_n: 0.0,
        })
    }

    /// The gains.
    pub fn gains(&self) -> &OuterGains {
        &self.gains
    }

    /// The disturbance estimate `F_U^`, N.
    pub fn estimate_n(&self) -> f64 {
        self.estimate_n
    }

    /// Clears the estimate.
    pub fn reset(&mut self) {
        self.estimate_n = 0.0;
    }

    /// The errors of eq. 18 for the position reference jet `r` and the measured `z`, `z'`.
    pub fn errors(&self, r: &Jet, z: f64, zd: f64) -> (f64, f64) {
        let g = &self.gains;
        let e1 = r[0] - z;
        (e1, g.c1 * e1 + g.c2 * e1.powi(3) + (r[1] - zd))
    }

    /// The law of eq. 16 with the estimate before this sample, then the estimate advanced
    /// over the sample by eq. 17.
    pub fn step(&mut self, r: &Jet, z: f64, zd: f64) -> OuterStep {
        let g = &self.gains;
        let (e1, e2) = self.errors(r, z, zd);
        let g1 = e1 * (1.0 - g.c1 * g.c1) + e2 * (g.c1 + 3.0 * g.c2 * e1 * e1)
            - 4.0 * g.c1 * g.c2 * e1.powi(3)
            - 3.0 * g.c2 * g.c2 * e1.powi(5);
        let u1 = r[2] + g1 + g.c3 * e2 + g.c4 * e2.powi(3) + self.estimate_n / self.mass_kg;
        if e2.is_finite() {
            self.estimate_n += self.sample_time_s * g.gamma * e2 / self.mass_kg;
        }
        OuterStep { e1, e2, u1 }
    }

    /// `V_1` of eq. 19 for errors `e1`, `e2` and the true disturbance `f_u` (N); without
    /// adaptation the estimate term is left out.
    pub fn lyapunov(&self, e1: f64, e2: f64, f_u: f64) -> f64 {
        let quadratic = 0.5 * (e1 * e1 + e2 * e2);
        if self.gains.gamma > 0.0 {
            quadratic + (f_u - self.estimate_n).powi(2) / (2.0 * self.gains.gamma)
        } else {
            quadratic
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The error system integrated with the law on a double integrator `z'' = u_1 - F_U/m`
    /// (exact inner loops): `V_1` never increases and the estimate converges to `F_U`.
    #[test]
    fn lyapunov_decreases_and_estimate_converges_on_a_double_integrator() {
        let (m, dt, f_u) = (5.0, 1e-4, 30.0);
        let mut outer = OuterLoop::new(OuterGains::adaptive(m), m, dt).unwrap();
        let (mut z, mut v) = (0.005, 0.0);
        let r = [0.0; 5];
        let (e1, e2) = outer.errors(&r, z, v);
        let mut last = outer.lyapunov(e1, e2, f_u);
        for _ in 0..40_000 {
            let s = outer.step(&r, z, v);
            let a = s.u1 - f_u / m;
            z += dt * v + 0.5 * dt * dt * a;
            v += dt * a;
            let (e1, e2) = outer.errors(&r, z, v);
            let now = outer.lyapunov(e1, e2, f_u);
            assert!(now <= last * (1.0 + 1e-3) + 1e-15, "{now} > {last}");
            last = now;
        }
        assert_relative_eq!(outer.estimate_n(), f_u, max_relative = 1e-4);
        assert!(z.abs() < 1e-7, "{z}");
    }

    #[test]
    fn g1_is_the_expansion_of_the_backstepping_terms() {
        // g_1 = (c_1 + 3 c_2 e_1^2)(e_2 - c_1 e_1 - c_2 e_1^3) + e_1 (the derivation of eq. 16).
        let mut outer = OuterLoop::new(OuterGains::fixed(5.0), 5.0, 1e-3).unwrap();
        let g = *outer.gains();
        let r = [0.013, 0.2, 1.5, 0.0, 0.0];
        let (z, zd) = (0.001, -0.1);
        let (e1, e2) = outer.errors(&r, z, zd);
        let g1 = (g.c1 + 3.0 * g.c2 * e1 * e1) * (e2 - g.c1 * e1 - g.c2 * e1.powi(3)) + e1;
        let u1 = r[2] + g1 + g.c3 * e2 + g.c4 * e2.powi(3);
        assert_relative_eq!(outer.step(&r, z, zd).u1, u1, max_relative = 1e-12);
    }
}
