//! A model-based (complementary) filter of the measured carriage velocity of the linear axis.
//!
//! The velocity measurement is noisy (a differentiated or tachometric signal; 3 mm/s RMS on
//! `seed001-mismatch`), and the NMPC, which predicts from the measured state, passes that
//! noise straight into the pressure commands. The filter predicts with the controller's own
//! model of the carriage (eq. 44 with the disturbance estimate of
//! [`crate::control::disturbance_observer`]) and corrects with a fraction `alpha` of the
//! innovation:
//!
//! ```text
//!   v^-_k = v^_{k-1} + h (F_M(x_{k-1}, p_{k-1}) - d_v v^_{k-1} + F_d^_{k-1}) / m_s
//!   v^_k  = v^-_k + alpha (v_k - v^-_k)
//! ```
//!
//! White measurement noise of variance `s^2` leaves `alpha / (2 - alpha) s^2` (the first-order
//! filter's steady variance); what the model predicts passes without lag, and a model error
//! `Δa` in the acceleration leaves a bias `h Δa (1 - alpha) / alpha`, which the disturbance
//! estimate removes.
//!
//! Default `alpha = 0.2`: the noise drops to a third (`sqrt(0.2/1.8)`), and the correction's
//! time constant `h / alpha` is 5 ms at 1 ms samples, one outer sample of seed 001.

use crate::control::linear_axis_nmpc::LinearAxisMechanics;
use crate::error::Error;

/// Default correction gain per sample.
pub const DEFAULT_VELOCITY_GAIN: f64 = 0.2;

/// The filter (see the module docs).
#[derive(Clone, Debug)]
pub struct VelocityFilter {
    alpha: f64,
    step_s: f64,
    mass_kg: f64,
    viscous: f64,
    estimate: f64,
    acceleration: f64,
}

impl VelocityFilter {
    /// A filter with gain `alpha` in `(0, 1]` at samples of `step_s`, on a carriage of
    /// `mass_kg` with viscous friction `viscous` (N s/m).
    pub fn new(alpha: f64, step_s: f64, mass_kg: f64, viscous: f64) -> Result<Self, Error> {
        if !(alpha > 0.0 && alpha <= 1.0) {
            return Err(Error::invalid(
                "velocity_gain",
                format!("must lie in (0, 1], got {alpha}"),
            ));
        }
        crate::error::require_positive("sample_time_s", step_s)?;
        crate::error::require_positive("carriage_mass_kg", mass_kg)?;
        Ok(VelocityFilter {
            alpha,
            step_s,
            mass_kg,
            viscous,
            estimate: 0.0,
            acceleration: 0.0,
        })
    }

    /// Restarts at velocity `v_mps` with no acceleration.
    pub fn reset(&mut self, v_mps: f64) {
        self.estimate = v_mps;
        self.acceleration = 0.0;
    }

    /// One sample: the filtered velocity from the measured `v_mps` ([`VelocityFilter::correct`]),
    /// then the model's acceleration at position `x_m`, pressures `p_pa` and disturbance
    /// estimate `d_hat_n` for the next prediction ([`VelocityFilter::predict`]).
    #[inline]
    pub fn update(
        &mut self,
        mechanics: &LinearAxisMechanics,
        v_mps: f64,
        x_m: f64,
        p_pa: [f64; 2],
        d_hat_n: f64,
    ) -> f64 {
        self.correct(v_mps);
        self.predict(mechanics, x_m, p_pa, d_hat_n);
        self.estimate
    }

    /// The filtered velocity of this sample from the measured `v_mps`.
    #[inline]
    pub fn correct(&mut self, v_mps: f64) -> f64 {
        let predicted = self.estimate + self.step_s * self.acceleration;
        self.estimate = predicted + self.alpha * (v_mps - predicted);
        self.estimate
    }

    /// The model's acceleration for the next prediction, at position `x_m`, pressures `p_pa`
    /// and disturbance estimate `d_hat_n`.
    #[inline]
    pub fn predict(
        &mut self,
        mechanics: &LinearAxisMechanics,
        x_m: f64,
        p_pa: [f64; 2],
        d_hat_n: f64,
    ) {
        let net = mechanics.net_force(x_m, p_pa[0], p_pa[1]).0;
        self.acceleration = (net - self.viscous * self.estimate + d_hat_n) / self.mass_kg;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::linear_axis::LinearAxisParams;
    use crate::plant::sensors::Sensors;

    #[test]
    fn noise_variance_drops_as_the_first_order_formula_says_and_model_motion_passes() {
        let params = LinearAxisParams::default();
        let mech = LinearAxisMechanics::new(&params).unwrap();
        let (m, dv, h) = (params.carriage_mass_kg, params.friction.viscous, 1e-3);
        let mut filter = VelocityFilter::new(DEFAULT_VELOCITY_GAIN, h, m, dv).unwrap();
        let mut noise = Sensors::new(7, 1e-9, vec![3e-3]);
        // True motion: the model's own under a pressure difference (so the prediction is
        // exact up to Euler's error), measured with 3 mm/s white noise.
        let (mut x, mut v) = (0.155, 0.0);
        let (mut sum_sq, mut n) = (0.0, 0);
        let p = [4.05e5, 3.95e5];
        for k in 0..4000 {
            let mut meas = [0.0, v];
            noise.corrupt(&mut meas);
            let est = filter.update(&mech, meas[1], x, p, 0.0);
            if k > 100 {
                sum_sq += (est - v).powi(2);
                n += 1;
            }
            let a = (mech.net_force(x, p[0], p[1]).0 - dv * v) / m;
            x += h * v;
            v += h * a;
        }
        let rms = (sum_sq / n as f64).sqrt();
        let want = 3e-3 * (DEFAULT_VELOCITY_GAIN / (2.0 - DEFAULT_VELOCITY_GAIN)).sqrt();
        assert!((rms - want).abs() < 0.1 * want, "{rms} vs {want}");
    }
}
