//! A model-based estimate of the two muscle pressures of the linear axis, for inner loops that
//! must not pass the pressure sensors' noise on to the valves.
//!
//! The inner laws of seed 001 (eq. 16) are stiff in the pressure: on the default rig about
//! 140 V of valve command per bar of error at the Bryson tolerance of 0.1 bar, so 1 kPa of
//! sensor noise alone is 1.4 V RMS on the valve. The estimator predicts each pressure with the
//! controller's own pressure equation (seed 001 eq. 3: polytropic change of state, the volume
//! `V(dl, p)` of eq. 2) driven by the mass flow of the valve command *it sent* at the estimated
//! pressure, and corrects with the measurement:
//!
//! ```text
//!   p^-_(k+1) = p^_k + T (f(p^_k, dl_k, dl'_k, mdot(u_k, p^_k)) + b^_k)     prediction
//!   b^-_(k+1) = b^_k
//!   p^_k = p^-_k + l_p (y_k - p^-_k),   b^_k = b^-_k + l_b (y_k - p^-_k)    correction
//! ```
//!
//! The bias `b` (Pa/s) is a constant model error in the pressure rate (a valve that flows a
//! little more or less than its characteristic, a dead zone at a held command, a leak): with it
//! the estimate has no steady-state offset (the internal-model principle). Neglecting `df/dp`,
//! the estimation error `(p - p^-, b - b^-)` evolves with
//!
//! ```text
//!   [ 1 - l_p - T l_b   T ]        trace 2 - l_p - T l_b,   determinant 1 - l_p,
//!   [ -l_b              1 ]
//! ```
//!
//! so a double pole at `z_0 = exp(-w T)` for a chosen bandwidth `w` gives
//! `l_p = 1 - z_0^2` and `l_b = (1 - z_0)^2 / T`. The valve flow falls as the pressure rises
//! towards supply (and rises as it falls towards exhaust), so `df/dp < 0` and the neglected term
//! only moves the error pole further inside the unit circle.
//!
//! What the bandwidth trades: white sensor noise of variance `s^2` reaches the estimate with a
//! variance that grows with `w T` (a third of `s` at the default below, on a plant with flow and
//! spool errors, the tests),
//! while what the model does not predict (here chiefly the spool's 1.6 ms lag on a changing
//! command) is corrected at `w`. [`DEFAULT_ESTIMATOR_BANDWIDTH_RADPS`] says why 80 rad/s.

use crate::error::{require_positive, Error};
use crate::plant::drive::AntagonisticDrive;
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::pressure::pressure_rate;

/// Default estimator bandwidth, rad/s: 80. The inner pressure loops of the default cascade
/// close at about 140 rad/s through the prediction, so the correction only has to follow
/// what the model misses: the spool's lag (1.6 ms, i.e. 600 rad/s, seen as a short flow error
/// during fast command changes) and slow flow errors, which the bias state removes. The sweep
/// of `examples/effort_tradeoff.rs` on `seed001-mismatch` shows the trade: at the default
/// inner tolerance 20-80 rad/s give the same valve noise within 3 % (160 rad/s 13 % more), and
/// 80 rad/s tracks best (0.435 mm while moving against 0.462 and 0.460 mm at 40 and 20 rad/s)
/// and keeps the tracking where the slower estimates lose it at a softer inner loop (0.63 mm
/// at 0.7 bar against 1.13 mm at 40 rad/s; `docs/effort.md` has the sweep's table).
pub const DEFAULT_ESTIMATOR_BANDWIDTH_RADPS: f64 = 80.0;

/// The estimator of both muscles (see the module docs).
#[derive(Clone, Debug)]
pub struct PressureEstimator {
    drive: AntagonisticDrive,
    step_s: f64,
    gain_p: f64,
    gain_b: f64,
    prior: [f64; 2],
    bias: [f64; 2],
    estimate: [f64; 2],
}

impl PressureEstimator {
    /// The estimator on the nominal linear axis `params` with bandwidth `bandwidth_radps` at
    /// samples of `step_s` ([`PressureEstimator::for_drive`]).
    pub fn new(
        params: &LinearAxisParams,
        bandwidth_radps: f64,
        step_s: f64,
    ) -> Result<PressureEstimator, Error> {
        Self::for_drive(
            params.build()?,
            params.initial_pressure_pa,
            bandwidth_radps,
            step_s,
        )
    }

    /// The estimator on the nominal model `drive` of any antagonistic rig, starting at
    /// `initial_pressure_pa` in both muscles, with bandwidth `bandwidth_radps` at samples of
    /// `step_s` (the bandwidth must stay below the Nyquist rate `pi / step_s`).
    pub fn for_drive(
        drive: AntagonisticDrive,
        initial_pressure_pa: f64,
        bandwidth_radps: f64,
        step_s: f64,
    ) -> Result<PressureEstimator, Error> {
        require_positive("pressure_estimator_bandwidth_radps", bandwidth_radps)?;
        require_positive("sample_time_s", step_s)?;
        if bandwidth_radps * step_s >= std::f64::consts::PI {
            return Err(Error::invalid(
                "pressure_estimator_bandwidth_radps",
                format!("{bandwidth_radps} rad/s is above the Nyquist rate of {step_s} s samples"),
            ));
        }
        let (gain_p, gain_b) = gains(bandwidth_radps, step_s);
        Ok(PressureEstimator {
            drive,
            step_s,
            gain_p,
            gain_b,
            prior: [initial_pressure_pa; 2],
            bias: [0.0; 2],
            estimate: [initial_pressure_pa; 2],
        })
    }

    /// The correction gains `(l_p, l_b)`.
    pub fn gains(&self) -> (f64, f64) {
        (self.gain_p, self.gain_b)
    }

    /// Restarts at the pressures `p_pa` with no bias.
    pub fn reset(&mut self, p_pa: [f64; 2]) {
        self.prior = p_pa;
        self.estimate = p_pa;
        self.bias = [0.0; 2];
    }

    /// The estimate at this sample from the measured pressures `p_measured_pa` (correction).
    #[inline]
    pub fn correct(&mut self, p_measured_pa: [f64; 2]) -> [f64; 2] {
        for (i, measured) in p_measured_pa.into_iter().enumerate() {
            let innovation = measured - self.prior[i];
            self.estimate[i] = self.prior[i] + self.gain_p * innovation;
            self.bias[i] += self.gain_b * innovation;
        }
        self.estimate
    }

    /// The prediction for the next sample, with the carriage at `x_m`, `v_mps` and the valve
    /// commands `u_v` applied until then.
    #[inline]
    pub fn predict(&mut self, x_m: f64, v_mps: f64, u_v: [f64; 2]) {
        let d = &self.drive;
        for (i, (side, u)) in d.sides.iter().zip(u_v).enumerate() {
            let p = self.estimate[i];
            let mdot = d.valve.mass_flow(u, p);
            let rate: f64 = pressure_rate(
                &d.gas,
                &d.muscle,
                side.muscles,
                side.contraction(x_m),
                side.contraction_gain * v_mps,
                p,
                mdot,
            );
            self.prior[i] = p + self.step_s * (rate + self.bias[i]);
        }
    }

    /// The latest estimate, Pa.
    pub fn estimate(&self) -> [f64; 2] {
        self.estimate
    }

    /// The bias estimates, Pa/s.
    pub fn bias(&self) -> [f64; 2] {
        self.bias
    }
}

/// `(l_p, l_b)` of a double error pole at `exp(-w T)` (see the module docs).
pub fn gains(bandwidth_radps: f64, step_s: f64) -> (f64, f64) {
    let z0 = (-bandwidth_radps * step_s).exp();
    (1.0 - z0 * z0, (1.0 - z0).powi(2) / step_s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::model::ContinuousModel;
    use crate::plant::sensors::Sensors;
    use nalgebra::{Matrix2, SVector};

    #[test]
    fn the_error_matrix_has_the_chosen_double_pole() {
        for (w, t) in [(40.0, 1e-3), (10.0, 5e-3), (200.0, 1e-3)] {
            let (lp, lb) = gains(w, t);
            let a = Matrix2::new(1.0 - lp - t * lb, t, -lb, 1.0);
            let z0 = (-w * t).exp();
            // Both eigenvalues at z0: (A - z0 I)^2 = 0 (a double, defective pole).
            let m = a - Matrix2::identity() * z0;
            assert!((m * m).norm() < 1e-12, "{w} {t}: {}", (m * m).norm());
        }
    }

    /// The plant with a valve that flows 3 % more than the controller's model, a spool
    /// that follows the command with a first-order lag of 1.6 ms, and 1 kPa sensor noise:
    /// the estimate's error must be well below the sensor noise.
    #[test]
    fn the_estimate_beats_the_sensor_on_a_plant_with_flow_and_spool_errors() {
        let params = LinearAxisParams::default();
        let mut real = params.clone();
        real.valve.nominal_flow_l_per_min *= 1.03;
        let plant = real.build().unwrap();
        let h = 1e-3;
        let mut est =
            PressureEstimator::new(&params, DEFAULT_ESTIMATOR_BANDWIDTH_RADPS, h).unwrap();
        let mut noise = Sensors::new(3, 1e-12, vec![1e3, 1e3]);
        let mut x = SVector::from([0.155, 0.0, 4e5, 4e5]);
        est.reset([4e5; 2]);
        let mut spool = [5.0; 2];
        let (mut sq_est, mut sq_meas, mut n) = (0.0, 0.0, 0);
        for k in 0..6000 {
            let t = k as f64 * h;
            // Pressures swung antagonistically by a 2 Hz command of +-0.6 V.
            let du = 0.6 * (2.0 * std::f64::consts::PI * 2.0 * t).sin();
            let u = [5.0 + du, 5.0 - du];
            // Entry 0 is the (here unused) encoder, the pressures carry the noise.
            let mut sensed = [x[0], x[2], x[3]];
            noise.corrupt(&mut sensed);
            let y = [sensed[1], sensed[2]];
            let p_hat = est.correct(y);
            if k > 500 {
                for i in 0..2 {
                    sq_est += (p_hat[i] - x[2 + i]).powi(2);
                    sq_meas += (y[i] - x[2 + i]).powi(2);
                    n += 1;
                }
            }
            est.predict(x[0], x[1], u);
            // The plant: 10 RK-free Euler substeps of the spool lag and the drive.
            for _ in 0..10 {
                let dt = h / 10.0;
                for i in 0..2 {
                    spool[i] += dt / 1.6e-3 * (u[i] - spool[i]);
                }
                let dx = plant.derivative(&x, &SVector::from(spool), 0.0);
                x += dx * dt;
            }
        }
        let (rms_est, rms_meas) = ((sq_est / n as f64).sqrt(), (sq_meas / n as f64).sqrt());
        assert!((rms_meas - 1e3).abs() < 50.0, "{rms_meas}");
        // 0.31 measured: noise and the lagging, 3 % stronger valve together.
        assert!(rms_est < 0.4 * rms_meas, "{rms_est} vs {rms_meas}");
    }

    #[test]
    fn a_bandwidth_above_nyquist_is_refused() {
        let params = LinearAxisParams::default();
        assert!(PressureEstimator::new(&params, 4000.0, 1e-3).is_err());
        assert!(PressureEstimator::new(&params, -1.0, 1e-3).is_err());
    }
}
