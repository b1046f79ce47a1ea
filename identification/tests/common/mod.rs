//! Seeded Gaussian noise for the synthetic round trips.

use rand::{RngExt, SeedableRng};
use rand_xorshift::XorShiftRng;

/// A seeded source of standard normal samples (Box-Muller).
#[allow(dead_code)] // each test file uses part of it
pub struct Noise(XorShiftRng);

#[allow(dead_code)]
impl Noise {
    /// The generator for `seed`.
    pub fn new(seed: u64) -> Noise {
        Noise(XorShiftRng::seed_from_u64(seed))
    }

    /// One N(0, 1) sample.
    pub fn normal(&mut self) -> f64 {
        let u1: f64 = self.0.random::<f64>().max(1e-300);
        let u2: f64 = self.0.random();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }

    /// A uniform sample in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.0.random::<f64>()
    }
}
