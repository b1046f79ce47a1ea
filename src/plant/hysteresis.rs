//! Asymmetric shifted Prandtl-Ishlinskii (ASPI) hysteresis (seed 003 eq. 6-10).
//!
//! Play operator `j` with threshold `r_j` and shift operator `l` with factor `c_l > 0`, on the
//! sampled input `z(k)`:
//!
//! ```text
//!   y_j(k) = max(z(k) - r_j, min(z(k) + r_j, y_j(k-1)))          (eq. 6)
//!   W_l(k) = max(c_l z(k), min(z(k), W_l(k-1)))                  (eq. 8)
//!   F_hys(k) = sum_j w_j y_j(k) + sum_l v_l W_l(k) + g(z(k))     (eq. 10)
//! ```
//!
//! with `g(z) = g_1 z` (the seed's Lipschitz function, here linear). Inside a continuous-time
//! plant the operators' memory `y_j(k-1)`, `W_l(k-1)` is held over one sample and the output is
//! the piecewise-linear function of the current input above; [`Aspi::commit`] advances the
//! memory at the end of each sample (exact for inputs monotone within a sample). The operators
//! themselves are `pamkit_identification::operators` (one implementation for the fits and the
//! plant); `pamkit fit aspi` identifies these parameters (`pamkit fit merge` writes them here).

use crate::error::{require_finite, require_non_negative, require_positive, Error};
use pamkit_identification::operators::{play, shift};
use pamkit_poly::Scalar;
use serde::{Deserialize, Serialize};

/// ASPI model parameters; the input unit is the caller's (m of contraction in the plants).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AspiParams {
    /// Play thresholds `r_j >= 0`, input units.
    pub play_thresholds: Vec<f64>,
    /// Play weights `w_j`, output per input unit.
    pub play_weights: Vec<f64>,
    /// Shift factors `c_l > 0`.
    pub shift_factors: Vec<f64>,
    /// Shift weights `v_l`, output per input unit.
    pub shift_weights: Vec<f64>,
    /// Slope `g_1` of `g(z) = g_1 z`, output per input unit.
    pub linear_weight: f64,
}

/// The operators' memory.
#[derive(Clone, Debug, PartialEq)]
pub struct AspiState {
    /// `y_j(k-1)`.
    pub play: Vec<f64>,
    /// `W_l(k-1)`.
    pub shift: Vec<f64>,
}

/// A validated ASPI model.
#[derive(Clone, Debug, PartialEq)]
pub struct Aspi {
    params: AspiParams,
}

impl Aspi {
    /// Validates lengths and signs.
    pub fn new(params: AspiParams) -> Result<Aspi, Error> {
        if params.play_thresholds.len() != params.play_weights.len() {
            return Err(Error::invalid(
                "play_weights",
                format!(
                    "has {} entries but play_thresholds has {}",
                    params.play_weights.len(),
                    params.play_thresholds.len()
                ),
            ));
        }
        if params.shift_factors.len() != params.shift_weights.len() {
            return Err(Error::invalid(
                "shift_weights",
                format!(
                    "has {} entries but shift_factors has {}",
                    params.shift_weights.len(),
                    params.shift_factors.len()
                ),
            ));
        }
        for (i, &r) in params.play_thresholds.iter().enumerate() {
            require_non_negative(&format!("play_thresholds[{i}]"), r)?;
        }
        for (i, &c) in params.shift_factors.iter().enumerate() {
            require_positive(&format!("shift_factors[{i}]"), c)?;
        }
        for (i, &w) in params.play_weights.iter().enumerate() {
            require_finite(&format!("play_weights[{i}]"), w)?;
        }
        for (i, &v) in params.shift_weights.iter().enumerate() {
            require_finite(&format!("shift_weights[{i}]"), v)?;
        }
        require_finite("linear_weight", params.linear_weight)?;
        Ok(Aspi { params })
    }

    /// The parameters.
    pub fn params(&self) -> &AspiParams {
        &self.params
    }

    /// Memory initialised at input `z0` with every operator at rest on it (eq. 7, 9 with
    /// `y_j0 = W_l0 = z0`).
    pub fn initial_state(&self, z0: f64) -> AspiState {
        AspiState {
            play: vec![z0; self.params.play_thresholds.len()],
            shift: self
                .params
                .shift_factors
                .iter()
                .map(|&c| shift(z0, c, z0))
                .collect(),
        }
    }

    /// Output for the current input `z` given the memory (generic for differentiation).
    #[inline]
    pub fn output<T: Scalar>(&self, state: &AspiState, z: T) -> T {
        let p = &self.params;
        let mut f = z * p.linear_weight;
        for ((&r, &w), &prev) in p
            .play_thresholds
            .iter()
            .zip(&p.play_weights)
            .zip(&state.play)
        {
            f += play(z, r, prev) * w;
        }
        for ((&c, &v), &prev) in p
            .shift_factors
            .iter()
            .zip(&p.shift_weights)
            .zip(&state.shift)
        {
            f += shift(z, c, prev) * v;
        }
        f
    }

    /// Output and its slope `dF/dz` (for analytic Jacobians).
    #[inline]
    pub fn output_and_slope(&self, state: &AspiState, z: f64) -> (f64, f64) {
        let d = self.output(state, num_dual::Dual64::from(z).derivative());
        (d.re, d.eps)
    }

    /// Advances the memory to input `z` (end of a sample).
    pub fn commit(&self, state: &mut AspiState, z: f64) {
        let p = &self.params;
        for (y, &r) in state.play.iter_mut().zip(&p.play_thresholds) {
            *y = play(z, r, *y);
        }
        for (w, &c) in state.shift.iter_mut().zip(&p.shift_factors) {
            *w = shift(z, c, *w);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn single_play(r: f64) -> Aspi {
        Aspi::new(AspiParams {
            play_thresholds: vec![r],
            play_weights: vec![1.0],
            shift_factors: vec![],
            shift_weights: vec![],
            linear_weight: 0.0,
        })
        .unwrap()
    }

    #[test]
    fn play_operator_traces_its_parallelogram() {
        // Input 0 -> 1 -> 0 with threshold 0.25: rising branch z - r, then hold, then z + r.
        let m = single_play(0.25);
        let mut s = m.initial_state(0.0);
        let mut out = Vec::new();
        for z in (0..=10)
            .map(|i| 0.1 * i as f64)
            .chain((0..10).rev().map(|i| 0.1 * i as f64))
        {
            out.push(m.output(&s, z));
            m.commit(&mut s, z);
        }
        assert_relative_eq!(out[2], 0.0); // z = 0.2 < r: held at 0
        assert_relative_eq!(out[10], 0.75, epsilon = 1e-12); // z = 1: z - r
        assert_relative_eq!(out[13], 0.75, epsilon = 1e-12); // z = 0.8 coming down: held
        assert_relative_eq!(out[20], 0.25, epsilon = 1e-12); // z = 0 coming down: z + r
                                                             // Loop width at z = 0.5: rising 0.25, falling 0.75 = 2 r.
        assert_relative_eq!(out[15] - out[5], 0.5, epsilon = 1e-12);
    }

    #[test]
    fn shift_operator_is_asymmetric() {
        let m = Aspi::new(AspiParams {
            play_thresholds: vec![],
            play_weights: vec![],
            shift_factors: vec![0.5],
            shift_weights: vec![1.0],
            linear_weight: 0.0,
        })
        .unwrap();
        let mut s = m.initial_state(1.0);
        assert_relative_eq!(s.shift[0], 1.0);
        // Falling from 1 to 0.8: min(z, prev) = 0.8 > c z = 0.4, so W = z.
        m.commit(&mut s, 0.8);
        assert_relative_eq!(s.shift[0], 0.8);
        // Rising to 1.2: min(1.2, 0.8) = 0.8 > 0.6: held.
        assert_relative_eq!(m.output(&s, 1.2), 0.8);
        // Rising to 2: c z = 1.0 > 0.8: follows c z.
        assert_relative_eq!(m.output(&s, 2.0), 1.0);
    }

    #[test]
    fn slope_matches_finite_differences_away_from_corners() {
        let m = Aspi::new(AspiParams {
            play_thresholds: vec![0.0, 0.1, 0.3],
            play_weights: vec![2.0, 1.0, 0.5],
            shift_factors: vec![0.7],
            shift_weights: vec![0.3],
            linear_weight: -1.0,
        })
        .unwrap();
        let mut s = m.initial_state(0.0);
        m.commit(&mut s, 0.5);
        for &z in &[0.55, 0.33, 0.05, -0.4] {
            let (f, slope) = m.output_and_slope(&s, z);
            let h = 1e-6;
            let fd = (m.output(&s, z + h) - m.output(&s, z - h)) / (2.0 * h);
            assert_relative_eq!(f, m.output(&s, z));
            assert_relative_eq!(slope, fd, epsilon = 1e-8);
        }
    }

    #[test]
    fn mismatched_lengths_name_the_field() {
        let e = Aspi::new(AspiParams {
            play_thresholds: vec![0.1],
            play_weights: vec![],
            shift_factors: vec![],
            shift_weights: vec![],
            linear_weight: 0.0,
        })
        .unwrap_err();
        assert!(e.to_string().contains("play_weights"));
    }
}
