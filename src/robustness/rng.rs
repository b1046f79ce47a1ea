//! The generator of one sample: seeded by the sweep's seed and the sample's index only, so a
//! sample draws the same parameters whatever the shard, the thread or the order it runs in.
//!
//! The two numbers are mixed by SplitMix64 (Steele, Lea and Flood 2014, the finaliser of
//! `java.util.SplittableRandom`), whose output bits each depend on every input bit, into the
//! seed of the xorshift generator the sensor models use (`rand_xorshift`, seeded by
//! `seed_from_u64`); the standard normals are `rand_distr`'s `StandardNormal` (its ziggurat
//! sampler) drawn from it, as in `crate::plant::sensors`.
//!
//! SplitMix64 is hand-written because it serves here as a mixing function of two numbers,
//! not as a generator: five lines, checked against the reference outputs in the tests below,
//! where `rand_xoshiro::SplitMix64` (a generator) would add a dependency for them.

use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_xorshift::XorShiftRng;

/// One SplitMix64 step: the state advanced by the golden-ratio increment, then finalised.
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The generator of sample `index` of the sweep seeded `seed`.
pub fn sample_rng(seed: u64, index: u64) -> SampleRng {
    SampleRng(XorShiftRng::seed_from_u64(splitmix64(
        splitmix64(seed) ^ index,
    )))
}

/// A sample's generator of standard normals.
#[derive(Clone, Debug)]
pub struct SampleRng(XorShiftRng);

impl SampleRng {
    /// A standard normal (`rand_distr::StandardNormal`).
    pub fn normal(&mut self) -> f64 {
        self.0.sample(StandardNormal)
    }

    /// `n` standard normals.
    pub fn normals(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.normal()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_matches_the_reference_sequence() {
        // SplitMix64 from state 0: the first outputs of the reference implementation
        // (Vigna's splitmix64.c), 0xe220a8397b1dcdaf and 0x6e789e6aa1b965f4.
        assert_eq!(splitmix64(0), 0xe220_a839_7b1d_cdaf);
        assert_eq!(splitmix64(0x9E37_79B9_7F4A_7C15), 0x6e78_9e6a_a1b9_65f4);
    }

    #[test]
    fn a_sample_depends_on_seed_and_index_only() {
        let a = sample_rng(7, 3).normals(4);
        assert_eq!(a, sample_rng(7, 3).normals(4));
        assert_ne!(a, sample_rng(7, 4).normals(4));
        assert_ne!(a, sample_rng(8, 3).normals(4));
    }
}
