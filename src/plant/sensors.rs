//! Sensor models of the mismatch scenarios: a quantised position encoder and additive white
//! Gaussian noise on every other measured quantity, from a seeded generator (so runs repeat).
//!
//! The generator is `rand_xorshift`'s `XorShiftRng`, seeded by `seed_from_u64`; the standard
//! normals are `rand_distr`'s `StandardNormal` (its ziggurat sampler) drawn from it.
//!
//! The measurement vector's entry 0 is the encoder's position, rounded to its resolution; the
//! entries after it get noise of the standard deviations given, in order.

use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_xorshift::XorShiftRng;

/// A seeded sensor model (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Sensors {
    rng: XorShiftRng,
    /// Encoder resolution, m.
    pub resolution_m: f64,
    /// Noise standard deviations of the measurement entries after the position (SI).
    pub sigma: Vec<f64>,
}

impl Sensors {
    /// An encoder of `resolution_m` and noise `sigma` on the entries after it, seeded `seed`.
    pub fn new(seed: u64, resolution_m: f64, sigma: Vec<f64>) -> Sensors {
        Sensors {
            rng: XorShiftRng::seed_from_u64(seed),
            resolution_m,
            sigma,
        }
    }

    /// A standard normal sample (`rand_distr::StandardNormal`).
    fn normal(&mut self) -> f64 {
        self.rng.sample(StandardNormal)
    }

    /// Turns the true measurement into the sensed one, in place: entry 0 quantised, the next
    /// `sigma.len()` entries noisy, any further entries untouched. Allocates nothing.
    pub fn corrupt(&mut self, m: &mut [f64]) {
        if let Some(first) = m.first_mut() {
            *first = (*first / self.resolution_m).round() * self.resolution_m;
        }
        for j in 0..self.sigma.len().min(m.len().saturating_sub(1)) {
            m[1 + j] += self.sigma[j] * self.normal();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encoder_quantises_and_noise_is_seeded_with_its_spread() {
        let make = || Sensors::new(3, 10e-6, vec![3e-3, 1e3]);
        let (mut a, mut b) = (make(), make());
        let mut sum_sq = 0.0;
        for k in 0..4000 {
            let mut m = [1.234_567e-3 * k as f64, 0.0, 4e5, 7.0];
            let mut n = m;
            a.corrupt(&mut m);
            b.corrupt(&mut n);
            assert_eq!(m, n);
            assert_eq!(m[3], 7.0);
            let counts = m[0] / 10e-6;
            assert!((counts - counts.round()).abs() < 1e-6);
            sum_sq += (m[2] - 4e5).powi(2);
        }
        let rms = (sum_sq / 4000.0).sqrt();
        assert!((rms - 1e3).abs() < 60.0, "{rms}");
    }
}
