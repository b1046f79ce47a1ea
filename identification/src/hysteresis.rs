//! Prandtl-Ishlinskii (PI) hysteresis `y = c + sum_j w_j P_rj[z]` (plays of seed 003 eq. 6-7,
//! weights `w_j >= 0`), its least-squares fit by [`nnls`], and its exact inverse.
//!
//! Default thresholds `r_j = j/N max|z|`, `j = 0..N-1`: `r_0 = 0` is the identity, the linear
//! part that makes the model invertible.
//!
//! **Inverse** (Kuhnen 2003, the reference of seed 003): for `0 = r_0 < r_1 < ... < r_(N-1)`,
//! `w_0 > 0`, `w_j >= 0`, the inverse of `z -> H[z]` is again a PI model with
//!
//! ```text
//!   r'_i = sum_(j<=i) w_j (r_i - r_j),   w'_0 = 1/w_0,
//!   w'_i = -w_i / ((sum_(j<=i) w_j) (sum_(j<i) w_j)),
//!   y'_i0 = (sum_(j<=i) w_j) y_i0 + sum_(j>i) w_j y_j0
//! ```
//!
//! and the offset is undone by the plays' translation property `P_r[v + c] = P_r[v] + c`
//! (memory shifted by `c`). Sampled input is exact too: between samples a piecewise-linear input
//! is monotone, so is every play and the output, and a play's end value on a monotone segment
//! depends only on its end points.

use crate::error::FitError;
use crate::metrics::FitMetrics;
use crate::nnls::{nnls, Nnls, NnlsSettings};
use crate::operators::{operator_columns, Operator};
use faer::Mat;
use serde::{Deserialize, Serialize};

/// A Prandtl-Ishlinskii model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PiModel {
    /// Play thresholds `r_j >= 0`, input units, ascending.
    pub thresholds: Vec<f64>,
    /// Play weights `w_j`, output per input unit.
    pub weights: Vec<f64>,
    /// Play memories `y_j0` before the first sample (eq. 7), input units.
    pub initial_memory: Vec<f64>,
    /// Constant output offset `c`, output units.
    pub offset: f64,
}

/// A fitted hysteresis model with its uncertainty and metrics.
#[derive(Clone, Debug)]
pub struct HysteresisFit<M> {
    /// The model.
    pub model: M,
    /// A name for each coefficient, in coefficient order.
    pub names: Vec<String>,
    /// The sign-constrained least-squares solution (coefficients, standard errors, KKT).
    pub solution: Nnls,
    /// Metrics on the fitting samples.
    pub metrics: FitMetrics,
    /// Condition number of the column-scaled regressor matrix.
    pub condition: f64,
}

/// Settings of [`fit_pi`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PiSettings {
    /// Number of plays `N`: 10 (the data README's baseline uses ten).
    pub operators: usize,
    /// Explicit thresholds (ascending, `>= 0`) instead of `j/N max|z|`.
    pub thresholds: Option<Vec<f64>>,
    /// Fit a constant offset `c` (default true: a muscle's force at zero gauge pressure is not
    /// zero).
    pub offset: bool,
    /// Constrain the play weights to `w_j >= 0` (default true: monotone, invertible models);
    /// false gives plain least squares (the data README's baselines).
    pub nonnegative: bool,
    /// The NNLS solver.
    pub nnls: NnlsSettings,
}

impl Default for PiSettings {
    fn default() -> Self {
        PiSettings {
            operators: 10,
            thresholds: None,
            offset: true,
            nonnegative: true,
            nnls: NnlsSettings::default(),
        }
    }
}

/// `r_j = (j + first) / denominator * max|input|` for `j = 0..count`.
pub fn spread_thresholds(
    input: &[f64],
    count: usize,
    first: usize,
    denominator: usize,
) -> Vec<f64> {
    let amax = input.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    (0..count)
        .map(|j| (j + first) as f64 / denominator as f64 * amax)
        .collect()
}

/// Checks thresholds: finite, `>= 0`, strictly ascending.
pub fn check_thresholds(thresholds: &[f64]) -> Result<(), FitError> {
    if thresholds.iter().any(|r| !(r.is_finite() && *r >= 0.0))
        || thresholds.windows(2).any(|w| w[1] <= w[0])
    {
        return Err(FitError::InvalidSetting {
            field: "thresholds",
            reason: format!("must be finite, >= 0 and strictly ascending, got {thresholds:?}"),
        });
    }
    Ok(())
}

/// Checks that `input` and `output` are equally long and have at least `unknowns` samples.
pub fn check_series(input: &[f64], output: &[f64], unknowns: usize) -> Result<(), FitError> {
    if input.len() != output.len() {
        return Err(FitError::LengthMismatch {
            what: "output",
            expected: input.len(),
            found: output.len(),
        });
    }
    if input.len() < unknowns.max(1) {
        return Err(FitError::TooFewSamples {
            samples: input.len(),
            unknowns,
        });
    }
    Ok(())
}

/// Condition number of the column-scaled matrix (from its singular values).
pub(crate) fn scaled_condition(phi: &Mat<f64>) -> f64 {
    let p = phi.ncols();
    let norms: Vec<f64> = (0..p).map(|j| phi.col(j).norm_l2()).collect();
    let scaled = Mat::<f64>::from_fn(phi.nrows(), p, |i, j| {
        if norms[j] > 0.0 {
            phi[(i, j)] / norms[j]
        } else {
            0.0
        }
    });
    match scaled.as_ref().singular_values() {
        Ok(s) if !s.is_empty() => s[0] / s[s.len() - 1],
        _ => f64::INFINITY,
    }
}

impl PiModel {
    /// Checks lengths and thresholds.
    pub fn validate(&self) -> Result<(), FitError> {
        check_thresholds(&self.thresholds)?;
        for (what, v) in [
            ("weights", &self.weights),
            ("initial_memory", &self.initial_memory),
        ] {
            if v.len() != self.thresholds.len() {
                return Err(FitError::LengthMismatch {
                    what,
                    expected: self.thresholds.len(),
                    found: v.len(),
                });
            }
        }
        Ok(())
    }

    /// The model's output for the input series.
    pub fn simulate(&self, input: &[f64]) -> Vec<f64> {
        let mut memory = self.initial_memory.clone();
        input
            .iter()
            .map(|&z| {
                let mut y = self.offset;
                for ((m, &r), &w) in memory.iter_mut().zip(&self.thresholds).zip(&self.weights) {
                    *m = crate::operators::play(z, r, *m);
                    y += w * *m;
                }
                y
            })
            .collect()
    }

    /// The exact inverse (module docs); needs `r_0 = 0`, `w_0 > 0` and `w_j >= 0`.
    pub fn inverse(&self) -> Result<PiModel, FitError> {
        self.validate()?;
        let w = &self.weights;
        let r = &self.thresholds;
        let not = |reason: String| FitError::NotInvertible { reason };
        if r.first() != Some(&0.0) {
            return Err(not("the first threshold must be 0 (the linear part)".into()));
        }
        if w[0].is_nan() || w[0] <= 0.0 {
            return Err(not(format!(
                "the weight of the r = 0 play must be > 0, got {}",
                w[0]
            )));
        }
        if let Some(j) = w.iter().position(|v| v.is_nan() || *v < 0.0) {
            return Err(not(format!("weight {j} must be >= 0, got {}", w[j])));
        }
        let n = r.len();
        let mut partial = vec![0.0; n + 1]; // partial[i] = sum_{j<i} w_j
        for i in 0..n {
            partial[i + 1] = partial[i] + w[i];
        }
        let m0 = &self.initial_memory;
        let c = self.offset;
        let mut thresholds = Vec::with_capacity(n);
        let mut weights = Vec::with_capacity(n);
        let mut memory = Vec::with_capacity(n);
        for i in 0..n {
            thresholds.push((0..=i).map(|j| w[j] * (r[i] - r[j])).sum());
            weights.push(if i == 0 {
                1.0 / w[0]
            } else {
                -w[i] / (partial[i + 1] * partial[i])
            });
            let tail: f64 = (i + 1..n).map(|j| w[j] * m0[j]).sum();
            memory.push(partial[i + 1] * m0[i] + tail + c);
        }
        let wsum: f64 = weights.iter().sum();
        Ok(PiModel {
            thresholds,
            weights,
            initial_memory: memory,
            offset: -c * wsum,
        })
    }
}

/// Fits a PI model `output = c + sum_j w_j P_rj[input]`, `w_j >= 0`, with zero initial memory.
pub fn fit_pi(
    input: &[f64],
    output: &[f64],
    settings: &PiSettings,
) -> Result<HysteresisFit<PiModel>, FitError> {
    let thresholds = match &settings.thresholds {
        Some(t) => t.clone(),
        None => spread_thresholds(input, settings.operators, 0, settings.operators),
    };
    check_thresholds(&thresholds)?;
    let n_ops = thresholds.len();
    let unknowns = n_ops + usize::from(settings.offset);
    check_series(input, output, unknowns)?;
    if let Some(index) = input.iter().position(|v| !v.is_finite()) {
        return Err(FitError::NonFinite { index });
    }
    let ops: Vec<Operator> = thresholds.iter().map(|&r| Operator::Play(r)).collect();
    let plays = operator_columns(input, &ops, &vec![0.0; n_ops]);
    let phi = Mat::<f64>::from_fn(input.len(), unknowns, |i, j| {
        if j < n_ops {
            plays[(i, j)]
        } else {
            1.0
        }
    });
    let mask: Vec<bool> = (0..unknowns)
        .map(|j| settings.nonnegative && j < n_ops)
        .collect();
    let solution = nnls(phi.as_ref(), output, &mask, &settings.nnls)?;
    let mut names: Vec<String> = thresholds
        .iter()
        .map(|r| format!("w_play(r={r:.6e})"))
        .collect();
    if settings.offset {
        names.push("offset".into());
    }
    let model = PiModel {
        weights: solution.theta[..n_ops].to_vec(),
        offset: if settings.offset {
            solution.theta[n_ops]
        } else {
            0.0
        },
        initial_memory: vec![0.0; n_ops],
        thresholds,
    };
    let metrics = FitMetrics::compute(output, &solution.fitted)?;
    Ok(HysteresisFit {
        condition: scaled_condition(&phi),
        model,
        names,
        solution,
        metrics,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_single_play_inverse_is_the_play_of_the_scaled_threshold() {
        // y = 2 z + P_0.5[z]: the inverse's corner is where the output has moved
        // r'_1 = w_0 (r_1 - r_0) = 1 (slope 2 until the play engages), its slopes 1/2, 1/3.
        let m = PiModel {
            thresholds: vec![0.0, 0.5],
            weights: vec![2.0, 1.0],
            initial_memory: vec![0.0, 0.0],
            offset: 0.0,
        };
        let inv = m.inverse().unwrap();
        assert_relative_eq!(inv.thresholds[1], 1.0);
        assert_relative_eq!(inv.weights[0], 0.5);
        assert_relative_eq!(inv.weights[1], -1.0 / 6.0);
        let z = [0.0, 1.0, 2.0, 1.0, -1.0, 0.5];
        let back = inv.simulate(&m.simulate(&z));
        for (a, b) in z.iter().zip(&back) {
            assert_relative_eq!(a, b, epsilon = 1e-12);
        }
    }

    #[test]
    fn non_invertible_models_say_why() {
        let m = PiModel {
            thresholds: vec![0.1, 0.5],
            weights: vec![2.0, 1.0],
            initial_memory: vec![0.0, 0.0],
            offset: 0.0,
        };
        assert!(m
            .inverse()
            .unwrap_err()
            .to_string()
            .contains("first threshold"));
        let m = PiModel {
            thresholds: vec![0.0, 0.5],
            weights: vec![0.0, 1.0],
            ..m
        };
        assert!(m.inverse().unwrap_err().to_string().contains("r = 0 play"));
    }
}
