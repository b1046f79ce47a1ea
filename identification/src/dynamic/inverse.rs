//! The model sample by sample, and its inverse: the input (pressure) that gives a desired
//! output (force) at the next sample, for a force-to-pressure step of a cascade.
//!
//! At sample `k`, with the states of `k - 1` fixed, the output is a continuous function of
//! the new input alone:
//!
//! ```text
//!   F_k(z) = g(z) + sum_l h_l max(z - c_l, 0) + sum_j w_j play(z, r_j, y_j(k-1))
//!          + sum_i b_i (a_i x_i(k-1) + z - z(k-1))
//! ```
//!
//! (the plays are continuous in `z`, piecewise linear), and with the force lag the output is
//! `a F(k-1) + (1 - a) F_k(z)`, as continuous. [`DynamicHysteresisModel::inverse`]
//! solves `F_k(z) = F_d` on the admissible input interval: a scan of
//! [`INVERSE_GRID`] points brackets every sign change of `F_k(z) - F_d`, the bracket nearest the
//! previous input is refined by bisection to the float resolution of `z` (a fitted model need
//! not be monotone, so the first bracket need not be the one a controller wants); when no
//! bracket exists the desired force is out of reach and the input of the scan's closest force is
//! returned, flagged. Nothing here allocates: a controller calls it every sample.

use super::columns::pole;
use super::model::DynamicHysteresisModel;
use crate::operators::play;

/// Points of the bracketing scan over the input interval (64: a bracket per 1.6 % of the
/// range, finer than the default knot spacing (5.6 %) and play spacing (10 %), so that
/// a local extremum of the fitted curve between two points is unlikely to hide a root pair).
pub const INVERSE_GRID: usize = 64;

/// Relative output error taken as exact at a scan point (about 4500 ulps: the rounding of a
/// sum of a dozen terms of a few hundred newtons each).
const ROUNDING: f64 = 1e-12;

/// The states of the model after a sample: the previous input (scaled), the plays' outputs
/// and the relaxation states.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicState {
    /// `z(k-1) = input(k-1) / s`.
    pub z_prev: f64,
    /// `y_j(k-1)`, one per play.
    pub plays: Vec<f64>,
    /// `x_i(k-1)`, one per relaxation state.
    pub relaxation: Vec<f64>,
    /// `F(k-1)`, the force lag's state (the previous output; unused without the lag).
    pub output: f64,
}

/// What [`DynamicHysteresisModel::inverse`] found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseStep {
    /// The input (input units) to apply at this sample.
    pub input: f64,
    /// The output the model gives at that input.
    pub output: f64,
    /// `false` when the desired output is out of reach on the input interval (then `input`
    /// is the scan point whose output is closest to it).
    pub exact: bool,
}

impl DynamicHysteresisModel {
    /// The states at rest at the first input `input0` (as [`DynamicHysteresisModel::simulate`]
    /// starts: plays at the input, relaxation states 0).
    pub fn initial_state(&self, input0: f64) -> DynamicState {
        let z = input0 / self.input_scale;
        let mut state = DynamicState {
            z_prev: z,
            plays: vec![z; self.play_thresholds.len()],
            relaxation: vec![0.0; self.time_constants_s.len()],
            output: 0.0,
        };
        state.output = self.without_lag(&state, input0);
        state
    }

    /// The output if `input` is applied at the next sample (the state is not changed).
    pub fn output_at(&self, state: &DynamicState, input: f64) -> f64 {
        let h = self.without_lag(state, input);
        match self.force_pole() {
            Some(a) => a * state.output + (1.0 - a) * h,
            None => h,
        }
    }

    /// `H(k)`: the output before the force lag.
    fn without_lag(&self, state: &DynamicState, input: f64) -> f64 {
        let z = input / self.input_scale;
        let g: f64 = self.g.iter().rev().fold(0.0, |acc, c| acc * z + c);
        let hinges: f64 = self
            .knots
            .iter()
            .zip(&self.knot_weights)
            .map(|(c, h)| h * (z - c).max(0.0))
            .sum();
        let plays: f64 = self
            .play_thresholds
            .iter()
            .zip(&self.play_weights)
            .zip(&state.plays)
            .map(|((r, w), y)| w * play(z, *r, *y))
            .sum();
        let relax: f64 = self
            .time_constants_s
            .iter()
            .zip(&self.relaxation_weights)
            .zip(&state.relaxation)
            .map(|((tau, b), x)| b * (pole(self.dt_s, *tau) * x + z - state.z_prev))
            .sum();
        g + hinges + plays + relax
    }

    /// Applies `input` for one sample: advances the state, returns the output.
    pub fn advance(&self, state: &mut DynamicState, input: f64) -> f64 {
        let out = self.output_at(state, input);
        let z = input / self.input_scale;
        for (y, r) in state.plays.iter_mut().zip(&self.play_thresholds) {
            *y = play(z, *r, *y);
        }
        for (x, tau) in state.relaxation.iter_mut().zip(&self.time_constants_s) {
            *x = pole(self.dt_s, *tau) * *x + z - state.z_prev;
        }
        state.z_prev = z;
        state.output = out;
        out
    }

    /// The input in `[input_min, input_max]` at which the next output is `desired` (module
    /// docs); the state is not changed (apply the result with
    /// [`DynamicHysteresisModel::advance`]).
    pub fn inverse(
        &self,
        state: &DynamicState,
        desired: f64,
        (input_min, input_max): (f64, f64),
    ) -> InverseStep {
        let at = |u: f64| self.output_at(state, u) - desired;
        let previous = state.z_prev * self.input_scale;
        let step = (input_max - input_min) / (INVERSE_GRID - 1) as f64;
        let point = |i: usize| {
            if i + 1 == INVERSE_GRID {
                input_max
            } else {
                input_min + step * i as f64
            }
        };
        let (mut best, mut closest) = (None::<(f64, f64)>, (input_min, at(input_min)));
        let mut lo = (input_min, closest.1);
        for i in 1..INVERSE_GRID {
            let hi = (point(i), at(point(i)));
            if hi.1.abs() < closest.1.abs() {
                closest = hi;
            }
            if lo.1 == 0.0 || lo.1.signum() != hi.1.signum() {
                let mid = 0.5 * (lo.0 + hi.0);
                let nearer = best
                    .is_none_or(|(a, b)| (mid - previous).abs() < (0.5 * (a + b) - previous).abs());
                if nearer {
                    best = Some((lo.0, hi.0));
                }
            }
            lo = hi;
        }
        // A root at a scan point, also one rounding puts on the wrong side at an end of the
        // interval: exact to the output's rounding.
        if closest.1.abs() <= ROUNDING * desired.abs().max(1.0) {
            return InverseStep {
                input: closest.0,
                output: self.output_at(state, closest.0),
                exact: true,
            };
        }
        let Some((mut a, mut b)) = best else {
            return InverseStep {
                input: closest.0,
                output: self.output_at(state, closest.0),
                exact: false,
            };
        };
        let fa = at(a);
        // Bisection until the bracket cannot shrink in floating point.
        while b - a > f64::EPSILON * a.abs().max(b.abs()).max(f64::MIN_POSITIVE) {
            let m = 0.5 * (a + b);
            if m <= a || m >= b {
                break;
            }
            let fm = at(m);
            if fm != 0.0 && (fm > 0.0) == (fa > 0.0) {
                a = m;
            } else {
                b = m;
            }
        }
        let input = if at(a).abs() <= at(b).abs() { a } else { b };
        InverseStep {
            input,
            output: self.output_at(state, input),
            exact: true,
        }
    }
}
