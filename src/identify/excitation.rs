//! The excitation of the dynamic identification experiment: three seeded random step
//! sequences and two random telegraph dithers, sampled at the log's rate.
//!
//! Why these signals (each fit of `crate::identify::rig_fit` needs its own content):
//! - **differential pressure** `dp(t)`: levels uniform in `[-dp_max, dp_max]`, each held a
//!   random 0.2-1.0 s. A step of differential pressure is a step of net force on the carriage;
//!   the muscles' stiffness makes the axis a lightly damped oscillator (about 2 Hz on the
//!   default rig), so each step rings with accelerations of several m/s^2 and velocities of
//!   both signs up to 0.5-0.9 m/s: the content the mass, viscous and Coulomb fits need. The
//!   holds are shorter than the ringing decays so that the velocity rarely dwells at zero.
//! - **mean pressure** `p_m(t)`: levels uniform in `[p_lo, p_hi]`, each held 2-5 s. It moves
//!   the operating point of the force and volume characteristics and the pressure ratios
//!   across the valve (choked and unchoked flow, filling and venting), what the valve's
//!   critical ratio needs.
//! - **valve dithers** `d_l(t)`, `d_r(t)`: independent telegraphs of amplitude `A`, switching
//!   with probability `dt / dwell` per sample. They make the valve flow vary independently of
//!   the carriage motion; without them the pressure loop's command follows the compression of
//!   the muscle by the motion, and the polytropic exponent (which scales the compression term)
//!   and the valve conductance (which scales the flow) are nearly collinear.

use rand::{RngExt, SeedableRng};
use rand_xorshift::XorShiftRng;

/// A piecewise-constant random level sequence: levels uniform in `levels`, each held a time
/// uniform in `hold_s`.
fn steps(
    rng: &mut XorShiftRng,
    samples: usize,
    dt: f64,
    levels: (f64, f64),
    hold_s: (f64, f64),
    first: f64,
) -> Vec<f64> {
    let mut out = Vec::with_capacity(samples);
    let mut level = first;
    let mut left = hold(rng, hold_s, dt);
    for _ in 0..samples {
        if left == 0 {
            level = levels.0 + (levels.1 - levels.0) * rng.random::<f64>();
            left = hold(rng, hold_s, dt);
        }
        out.push(level);
        left -= 1;
    }
    out
}

/// A hold time uniform in `hold_s`, in whole samples of `dt` (at least one).
fn hold(rng: &mut XorShiftRng, hold_s: (f64, f64), dt: f64) -> usize {
    let t = hold_s.0 + (hold_s.1 - hold_s.0) * rng.random::<f64>();
    ((t / dt).round() as usize).max(1)
}

/// A random telegraph of amplitude `a`: `+a` or `-a`, switching with probability
/// `dt / dwell_s` at each sample.
fn telegraph(rng: &mut XorShiftRng, samples: usize, dt: f64, a: f64, dwell_s: f64) -> Vec<f64> {
    let p = (dt / dwell_s).min(1.0);
    let mut sign = 1.0;
    (0..samples)
        .map(|_| {
            if rng.random::<f64>() < p {
                sign = -sign;
            }
            sign * a
        })
        .collect()
}

/// The sampled excitation (module docs), SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation {
    /// Mean pressure reference, absolute Pa.
    pub mean_pa: Vec<f64>,
    /// Differential pressure reference `p_l - p_r`, Pa.
    pub differential_pa: Vec<f64>,
    /// Dither on each valve's command, V.
    pub dither_v: [Vec<f64>; 2],
}

/// What [`Excitation::generate`] draws.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExcitationShape {
    /// Samples and their spacing, s.
    pub samples: usize,
    /// Sample time, s.
    pub dt: f64,
    /// Range of the mean pressure levels, absolute Pa, and the first level.
    pub mean_pa: (f64, f64, f64),
    /// Hold of a mean level, s.
    pub mean_hold_s: (f64, f64),
    /// Largest differential pressure, Pa.
    pub differential_pa: f64,
    /// Hold of a differential level, s.
    pub differential_hold_s: (f64, f64),
    /// Dither amplitude, V, and mean dwell, s.
    pub dither: (f64, f64),
}

impl Excitation {
    /// Draws the excitation of `shape` from `seed`.
    pub fn generate(shape: &ExcitationShape, seed: u64) -> Excitation {
        let mut rng = XorShiftRng::seed_from_u64(seed);
        let (n, dt) = (shape.samples, shape.dt);
        let (lo, hi, first) = shape.mean_pa;
        let mean_pa = steps(&mut rng, n, dt, (lo, hi), shape.mean_hold_s, first);
        let d = shape.differential_pa;
        let differential_pa = steps(&mut rng, n, dt, (-d, d), shape.differential_hold_s, 0.0);
        let (a, dwell) = shape.dither;
        let dither_v = [
            telegraph(&mut rng, n, dt, a, dwell),
            telegraph(&mut rng, n, dt, a, dwell),
        ];
        Excitation {
            mean_pa,
            differential_pa,
            dither_v,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_stay_in_range_hold_for_their_time_and_repeat_for_a_seed() {
        let shape = ExcitationShape {
            samples: 20_000,
            dt: 1e-3,
            mean_pa: (3e5, 5e5, 4e5),
            mean_hold_s: (2.0, 5.0),
            differential_pa: 2e5,
            differential_hold_s: (0.2, 1.0),
            dither: (0.4, 0.02),
        };
        let a = Excitation::generate(&shape, 7);
        assert_eq!(a, Excitation::generate(&shape, 7));
        assert_ne!(a, Excitation::generate(&shape, 8));
        assert!(a.mean_pa.iter().all(|p| (3e5..=5e5).contains(p)));
        assert!(a.differential_pa.iter().all(|p| p.abs() <= 2e5));
        // Runs of equal differential levels last 0.2-1.0 s (the first and last may be cut).
        let mut runs = vec![1usize];
        for w in a.differential_pa.windows(2) {
            if w[0] == w[1] {
                *runs.last_mut().unwrap() += 1;
            } else {
                runs.push(1);
            }
        }
        let inner = &runs[1..runs.len() - 1];
        assert!(
            inner.iter().all(|&r| (200..=1000).contains(&r)),
            "{inner:?}"
        );
        // The telegraph switches about every 20 samples.
        let switches = a.dither_v[0].windows(2).filter(|w| w[0] != w[1]).count();
        assert!((800..1200).contains(&switches), "{switches}");
        assert!(a.dither_v[0].iter().all(|d| d.abs() == 0.4));
    }
}
