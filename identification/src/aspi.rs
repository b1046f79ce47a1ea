//! The asymmetric shifted Prandtl-Ishlinskii (ASPI) model of seed 003 eq. 6-10,
//!
//! ```text
//!   F(k) = sum_j w_j y_j(k) + sum_l v_l W_l(k) + g(z(k)),   g(z) = sum_(i<=d) g_i z^i
//! ```
//!
//! with plays `y_j` (eq. 6-7) and shifts `W_l` (eq. 8-9), and its fit with `w_j, v_l >= 0`
//! (monotone operators, as for the PI model; optionally free) and `g` free, by [`nnls`].
//!
//! Defaults: `N = 4` plays and `M = 3` shifts (seed 003 section 3); plays at
//! `r_j = j/(N+1) max|z|`, `j = 1..N` (no `r = 0` play: `g`'s linear term is that identity,
//! and a play at `max|z|` would never move); shift factors 0.5, 0.7, 0.9 (the high-speed-axis
//! rig's defaults: spread over `(0, 1)`, where a shift holds part of the way down); `g` cubic
//! (the static cubic of the data README's baselines).

use crate::error::FitError;
use crate::hysteresis::{
    check_series, check_thresholds, scaled_condition, spread_thresholds, HysteresisFit,
};
use crate::metrics::FitMetrics;
use crate::nnls::{nnls, NnlsSettings};
use crate::operators::{operator_columns, Operator};
use faer::Mat;
use serde::{Deserialize, Serialize};

/// An ASPI model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AspiModel {
    /// Play thresholds `r_j >= 0`, input units.
    pub play_thresholds: Vec<f64>,
    /// Play weights `w_j`.
    pub play_weights: Vec<f64>,
    /// Shift factors `c_l > 0`.
    pub shift_factors: Vec<f64>,
    /// Shift weights `v_l`.
    pub shift_weights: Vec<f64>,
    /// `g_0 .. g_d` of `g(z) = sum_i g_i z^i`.
    pub g: Vec<f64>,
    /// Memories `y_j0` then `W_l0` before the first sample (eq. 7, 9).
    pub initial_memory: Vec<f64>,
}

/// Settings of [`fit_aspi`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AspiSettings {
    /// Number of plays `N` (4, seed 003).
    pub plays: usize,
    /// Explicit play thresholds instead of `j/(N+1) max|z|`.
    pub thresholds: Option<Vec<f64>>,
    /// Shift factors `c_l > 0` (0.5, 0.7, 0.9: `M = 3`, seed 003).
    pub shift_factors: Vec<f64>,
    /// Degree `d` of `g` (3).
    pub g_degree: usize,
    /// Constrain the operator weights to `>= 0` (default true); false is plain least squares.
    pub nonnegative: bool,
    /// The NNLS solver.
    pub nnls: NnlsSettings,
}

impl Default for AspiSettings {
    fn default() -> Self {
        AspiSettings {
            plays: 4,
            thresholds: None,
            shift_factors: vec![0.5, 0.7, 0.9],
            g_degree: 3,
            nonnegative: true,
            nnls: NnlsSettings::default(),
        }
    }
}

impl AspiModel {
    fn operators(&self) -> Vec<Operator> {
        self.play_thresholds
            .iter()
            .map(|&r| Operator::Play(r))
            .chain(self.shift_factors.iter().map(|&c| Operator::Shift(c)))
            .collect()
    }

    /// Checks lengths, thresholds and factors.
    pub fn validate(&self) -> Result<(), FitError> {
        check_thresholds(&self.play_thresholds)?;
        if let Some(c) = self
            .shift_factors
            .iter()
            .find(|c| !(c.is_finite() && **c > 0.0))
        {
            return Err(FitError::InvalidSetting {
                field: "shift_factors",
                reason: format!("must be finite and > 0, got {c}"),
            });
        }
        let checks = [
            (
                "play_weights",
                self.play_weights.len(),
                self.play_thresholds.len(),
            ),
            (
                "shift_weights",
                self.shift_weights.len(),
                self.shift_factors.len(),
            ),
            (
                "initial_memory",
                self.initial_memory.len(),
                self.play_thresholds.len() + self.shift_factors.len(),
            ),
        ];
        for (what, found, expected) in checks {
            if found != expected {
                return Err(FitError::LengthMismatch {
                    what,
                    expected,
                    found,
                });
            }
        }
        Ok(())
    }

    /// `g(z)` by Horner's rule.
    pub fn g_at(&self, z: f64) -> f64 {
        self.g.iter().rev().fold(0.0, |acc, &c| acc * z + c)
    }

    /// The model's output for the input series.
    pub fn simulate(&self, input: &[f64]) -> Vec<f64> {
        let ops = self.operators();
        let weights: Vec<f64> = self
            .play_weights
            .iter()
            .chain(&self.shift_weights)
            .copied()
            .collect();
        let mut memory = self.initial_memory.clone();
        input
            .iter()
            .map(|&z| {
                let mut y = self.g_at(z);
                for ((m, op), &w) in memory.iter_mut().zip(&ops).zip(&weights) {
                    *m = op.step(z, *m);
                    y += w * *m;
                }
                y
            })
            .collect()
    }
}

/// Fits an ASPI model (module docs) with zero initial memories.
pub fn fit_aspi(
    input: &[f64],
    output: &[f64],
    settings: &AspiSettings,
) -> Result<HysteresisFit<AspiModel>, FitError> {
    let thresholds = match &settings.thresholds {
        Some(t) => t.clone(),
        None => spread_thresholds(input, settings.plays, 1, settings.plays + 1),
    };
    let mut model = AspiModel {
        initial_memory: vec![0.0; thresholds.len() + settings.shift_factors.len()],
        play_weights: vec![0.0; thresholds.len()],
        shift_weights: vec![0.0; settings.shift_factors.len()],
        play_thresholds: thresholds,
        shift_factors: settings.shift_factors.clone(),
        g: vec![0.0; settings.g_degree + 1],
    };
    model.validate()?;
    let n_ops = model.initial_memory.len();
    let unknowns = n_ops + settings.g_degree + 1;
    check_series(input, output, unknowns)?;
    if let Some(index) = input.iter().position(|v| !v.is_finite()) {
        return Err(FitError::NonFinite { index });
    }
    let cols = operator_columns(input, &model.operators(), &model.initial_memory);
    let phi = Mat::<f64>::from_fn(input.len(), unknowns, |i, j| {
        if j < n_ops {
            cols[(i, j)]
        } else {
            input[i].powi((j - n_ops) as i32)
        }
    });
    let mask: Vec<bool> = (0..unknowns)
        .map(|j| settings.nonnegative && j < n_ops)
        .collect();
    let solution = nnls(phi.as_ref(), output, &mask, &settings.nnls)?;
    let n_plays = model.play_thresholds.len();
    model.play_weights = solution.theta[..n_plays].to_vec();
    model.shift_weights = solution.theta[n_plays..n_ops].to_vec();
    model.g = solution.theta[n_ops..].to_vec();
    let names = model
        .play_thresholds
        .iter()
        .map(|r| format!("w_play(r={r:.6e})"))
        .chain(
            model
                .shift_factors
                .iter()
                .map(|c| format!("v_shift(c={c})")),
        )
        .chain((0..=settings.g_degree).map(|i| format!("g_{i}")))
        .collect();
    let metrics = FitMetrics::compute(output, &solution.fitted)?;
    Ok(HysteresisFit {
        condition: scaled_condition(&phi),
        model,
        names,
        solution,
        metrics,
    })
}
