//! The reduced-order disturbance observer of the linear axis (seed 001 section 5.2).
//!
//! The observer is built on the equation of motion of the carriage (eq. 5) with the lumped
//! disturbance force `F_d` (friction, force-characteristic errors, a changed carriage mass: the
//! seed's `F_d = F_fs + Δm_s x_s'' - ΔF_M`) modelled as an integrator, `F_d' = 0`:
//!
//! ```text
//!   m_s v' = F_M(x_s, p_l, p_r) - d_v v + F_d,      F_d' = 0
//! ```
//!
//! where `F_M = F_l - F_r` is the model's net muscle force at the measured pressures and `d_v`
//! its viscous friction. With position and velocity measured ("the complete state vector is
//! forthcoming"), only `F_d` is estimated. The reduced-order observer with gain `l` (1/s),
//!
//! ```text
//!   F_d^ = z + l m_s v,      z' = -l (F_M - d_v v + F_d^),
//! ```
//!
//! has the error dynamics `(F_d - F_d^)' = -l (F_d - F_d^)` for constant `F_d`, without
//! differentiating the velocity. `z` is advanced by explicit Euler at the inner sample time
//! `h`, so the discrete error decays as `(1 - l h)^k`; [`DisturbanceObserver::new`] requires
//! `l h < 1` (a monotone, non-oscillating decay).
//!
//! The compensation "after an appropriate input transformation" is the pressure difference
//! that produces `-F_d^` at the current mean pressure: `Δp = -F_d^ / (∂F_l/∂p_l + ∂F_r/∂p_r)`
//! added to the left and subtracted from the right desired pressure
//! ([`pressure_compensation`]).

use crate::control::linear_axis_nmpc::LinearAxisMechanics;
use crate::error::{require_positive, Error};
use crate::plant::linear_axis::LinearAxisParams;

/// Default observer gain `l`, 1/s: a 20 ms time constant, four times faster than the NMPC's
/// 75 ms horizon (seed 001 section 6, M = 15 at 5 ms) so that the outer loop sees a settled
/// estimate, and slow enough that 3 mm/s of velocity noise gives `l m_s σ_v` = 4.5 N RMS on the
/// 30 kg carriage, about 1 % of the muscles' working force.
pub const DEFAULT_OBSERVER_GAIN: f64 = 50.0;

/// The observer (see the module docs).
#[derive(Clone, Debug)]
pub struct DisturbanceObserver {
    mechanics: LinearAxisMechanics,
    mass_kg: f64,
    viscous: f64,
    gain: f64,
    step_s: f64,
    z: f64,
}

impl DisturbanceObserver {
    /// The observer on the nominal model of `params` with gain `gain` (1/s), advanced every
    /// `step_s` seconds; `gain * step_s` must lie in `(0, 1)`.
    pub fn new(params: &LinearAxisParams, gain: f64, step_s: f64) -> Result<Self, Error> {
        require_positive("observer_gain", gain)?;
        require_positive("sample_time_s", step_s)?;
        if gain * step_s >= 1.0 {
            return Err(Error::invalid(
                "observer_gain",
                format!(
                    "gain x sample time = {} must be below 1 for a monotone Euler decay",
                    gain * step_s
                ),
            ));
        }
        Ok(DisturbanceObserver {
            mechanics: LinearAxisMechanics::new(params)?,
            mass_kg: params.carriage_mass_kg,
            viscous: params.friction.viscous,
            gain,
            step_s,
            z: 0.0,
        })
    }

    /// Restarts with the estimate `estimate_n` at velocity `v_mps`.
    pub fn reset(&mut self, estimate_n: f64, v_mps: f64) {
        self.z = estimate_n - self.gain * self.mass_kg * v_mps;
    }

    /// The estimate `F_d^` at the measured velocity `v_mps`, N.
    #[inline]
    pub fn estimate(&self, v_mps: f64) -> f64 {
        self.z + self.gain * self.mass_kg * v_mps
    }

    /// One sample with the measured position, velocity and pressures; returns the estimate
    /// valid for this sample (before the update). A non-finite measurement leaves the
    /// observer unchanged and returns `None`.
    #[inline]
    pub fn update(&mut self, x_m: f64, v_mps: f64, p_l_pa: f64, p_r_pa: f64) -> Option<f64> {
        if !(x_m.is_finite() && v_mps.is_finite() && p_l_pa.is_finite() && p_r_pa.is_finite()) {
            return None;
        }
        let estimate = self.estimate(v_mps);
        let net = self.mechanics.net_force(x_m, p_l_pa, p_r_pa).0;
        self.z -= self.step_s * self.gain * (net - self.viscous * v_mps + estimate);
        Some(estimate)
    }

    /// The model's mechanics (for the compensation's input transformation).
    pub fn mechanics(&self) -> &LinearAxisMechanics {
        &self.mechanics
    }
}

/// The pressure difference `Δp` (Pa, added to the left and subtracted from the right muscle's
/// desired pressure) whose net force cancels the estimate `estimate_n` at position `x_m` and
/// desired pressures `p_d` (see the module docs).
#[inline]
pub fn pressure_compensation(
    mechanics: &LinearAxisMechanics,
    estimate_n: f64,
    x_m: f64,
    p_d: [f64; 2],
) -> f64 {
    let (_, _, d_pl, d_pr) = mechanics.net_force(x_m, p_d[0], p_d[1]);
    let slope = d_pl - d_pr;
    if slope.is_finite() && slope > 0.0 {
        -estimate_n / slope
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimate_converges_to_a_constant_force_at_the_euler_rate() {
        let params = LinearAxisParams::default();
        let h = 1e-3;
        let mut obs = DisturbanceObserver::new(&params, DEFAULT_OBSERVER_GAIN, h).unwrap();
        let mech = LinearAxisMechanics::new(&params).unwrap();
        // A carriage moving under a known 40 N disturbance, integrated exactly enough (small
        // Euler steps of the true motion, which the observer does not see).
        let (d, m, dv) = (40.0, params.carriage_mass_kg, params.friction.viscous);
        let (mut x, mut v) = (0.155, 0.0);
        let p = |t: f64| (4e5 + 0.3e5 * (3.0 * t).sin(), 4e5 - 0.3e5 * (3.0 * t).sin());
        let fine = 100;
        let mut last = 0.0;
        for k in 0..400 {
            let t = k as f64 * h;
            let (pl, pr) = p(t);
            last = obs.update(x, v, pl, pr).unwrap();
            for _ in 0..fine {
                let a = (mech.net_force(x, pl, pr).0 - dv * v + d) / m;
                x += v * h / fine as f64;
                v += a * h / fine as f64;
            }
            if k == 99 {
                // After 100 samples the error is (1 - l h)^100 of the initial 40 N (plus
                // the pressure's motion within a sample, which the observer holds).
                let want = d * (1.0 - DEFAULT_OBSERVER_GAIN * h).powi(100);
                assert!(((d - last) - want).abs() < 0.05 * d, "{last} vs {want}");
            }
        }
        assert!((last - d).abs() < 0.01 * d, "{last}");
    }

    #[test]
    fn compensation_cancels_the_estimate_to_first_order() {
        let params = LinearAxisParams::default();
        let mech = LinearAxisMechanics::new(&params).unwrap();
        let (x, p) = (0.1, [4.2e5, 3.8e5]);
        let dp = pressure_compensation(&mech, 30.0, x, p);
        let f0 = mech.net_force(x, p[0], p[1]).0;
        let f1 = mech.net_force(x, p[0] + dp, p[1] - dp).0;
        assert!((f1 - f0 + 30.0).abs() < 1e-6 * 30.0, "{}", f1 - f0);
    }

    #[test]
    fn bad_gains_and_non_finite_measurements_are_refused() {
        let params = LinearAxisParams::default();
        assert!(DisturbanceObserver::new(&params, 2000.0, 1e-3).is_err());
        assert!(DisturbanceObserver::new(&params, -1.0, 1e-3).is_err());
        let mut obs = DisturbanceObserver::new(&params, 50.0, 1e-3).unwrap();
        assert_eq!(obs.update(f64::NAN, 0.0, 4e5, 4e5), None);
        assert_eq!(obs.estimate(0.0), 0.0);
    }
}
