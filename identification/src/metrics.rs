//! Goodness-of-fit metrics: NRMSE, fit percentage and R^2.

use serde::{Deserialize, Serialize};

/// The metrics of a fit, as written into fit reports.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FitMetrics {
    /// Number of samples scored.
    pub samples: usize,
    /// Root-mean-square error, in the units of `y`.
    pub rmse: f64,
    /// RMSE divided by the range `max y - min y`.
    pub nrmse: f64,
    /// `100 (1 - ||y - yhat|| / ||y - mean y||)`.
    pub fit_percent: f64,
    /// Coefficient of determination `1 - SSE / SST`.
    pub r2: f64,
}

/// Why metrics could not be computed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum MetricsError {
    /// The measured and predicted series differ in length.
    #[error("measured and predicted series differ in length ({measured} vs {predicted})")]
    LengthMismatch {
        /// Length of the measured series.
        measured: usize,
        /// Length of the predicted series.
        predicted: usize,
    },
    /// No samples.
    #[error("no samples to score")]
    Empty,
    /// A value is NaN or infinite.
    #[error("sample {index} is not finite")]
    NonFinite {
        /// Index of the offending sample.
        index: usize,
    },
}

impl FitMetrics {
    /// Scores predictions `predicted` against measurements `measured`.
    ///
    /// A constant measurement (zero range or zero variance) gives NRMSE and fit% of
    /// infinity/NaN-free sentinels: NRMSE = +inf unless the fit is exact (then 0), and
    /// fit% / R^2 = 100 / 1 for an exact fit, -inf otherwise.
    pub fn compute(measured: &[f64], predicted: &[f64]) -> Result<FitMetrics, MetricsError> {
        if measured.len() != predicted.len() {
            return Err(MetricsError::LengthMismatch {
                measured: measured.len(),
                predicted: predicted.len(),
            });
        }
        if measured.is_empty() {
            return Err(MetricsError::Empty);
        }
        if let Some(index) = measured
            .iter()
            .zip(predicted)
            .position(|(y, p)| !y.is_finite() || !p.is_finite())
        {
            return Err(MetricsError::NonFinite { index });
        }
        let n = measured.len() as f64;
        let mean = measured.iter().sum::<f64>() / n;
        let sse: f64 = measured
            .iter()
            .zip(predicted)
            .map(|(y, p)| (y - p).powi(2))
            .sum();
        let sst: f64 = measured.iter().map(|y| (y - mean).powi(2)).sum();
        let (lo, hi) = measured
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &y| {
                (lo.min(y), hi.max(y))
            });
        let rmse = (sse / n).sqrt();
        let ratio = |num: f64, den: f64| {
            if den > 0.0 {
                num / den
            } else if num == 0.0 {
                0.0
            } else {
                f64::INFINITY
            }
        };
        let nrmse = ratio(rmse, hi - lo);
        let rel = ratio(sse.sqrt(), sst.sqrt());
        Ok(FitMetrics {
            samples: measured.len(),
            rmse,
            nrmse,
            fit_percent: 100.0 * (1.0 - rel),
            r2: 1.0 - rel * rel,
        })
    }
}

/// Normalised residual autocorrelation `rho_k = sum_t e_t e_(t+k) / sum_t e_t^2` for lags
/// `k = 1..=max_lag` (mean removed first). White residuals give `|rho_k| < 1.96 / sqrt(N)` at
/// 95 %; a larger value says the model leaves structure (dynamics, hysteresis) unexplained.
pub fn residual_autocorrelation(residuals: &[f64], max_lag: usize) -> Vec<f64> {
    let n = residuals.len();
    if n == 0 {
        return Vec::new();
    }
    let mean = residuals.iter().sum::<f64>() / n as f64;
    let e: Vec<f64> = residuals.iter().map(|r| r - mean).collect();
    let c0: f64 = e.iter().map(|v| v * v).sum();
    (1..=max_lag.min(n.saturating_sub(1)))
        .map(|k| {
            if c0 > 0.0 {
                e[..n - k]
                    .iter()
                    .zip(&e[k..])
                    .map(|(a, b)| a * b)
                    .sum::<f64>()
                    / c0
            } else {
                0.0
            }
        })
        .collect()
}

/// Splits `n` samples into a leading training part of `fraction` of them and the trailing
/// rest for validation (contiguous, since hysteresis and dynamics need their history);
/// returns the number of training samples.
pub fn train_count(n: usize, fraction: f64) -> usize {
    ((n as f64) * fraction.clamp(0.0, 1.0)).round() as usize
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn metrics_of_a_hand_computed_example() {
        // y = [0, 1, 2, 3], yhat = [0, 1, 2, 2]: SSE = 1, SST = 5, range 3.
        let m = FitMetrics::compute(&[0.0, 1.0, 2.0, 3.0], &[0.0, 1.0, 2.0, 2.0]).unwrap();
        assert_relative_eq!(m.rmse, 0.5);
        assert_relative_eq!(m.nrmse, 0.5 / 3.0);
        assert_relative_eq!(m.fit_percent, 100.0 * (1.0 - 1.0 / 5f64.sqrt()));
        assert_relative_eq!(m.r2, 0.8);
    }

    #[test]
    fn autocorrelation_of_an_alternating_and_a_constant_series() {
        // e = +1, -1, +1, -1: rho_1 = -3/4, rho_2 = 2/4.
        let r = residual_autocorrelation(&[1.0, -1.0, 1.0, -1.0], 2);
        assert_relative_eq!(r[0], -0.75);
        assert_relative_eq!(r[1], 0.5);
        assert_eq!(residual_autocorrelation(&[2.0; 5], 3), vec![0.0; 3]);
        assert_eq!(train_count(10, 0.75), 8);
    }

    #[test]
    fn bad_series_are_errors() {
        assert!(matches!(
            FitMetrics::compute(&[1.0], &[1.0, 2.0]),
            Err(MetricsError::LengthMismatch { .. })
        ));
        assert_eq!(FitMetrics::compute(&[], &[]), Err(MetricsError::Empty));
        assert_eq!(
            FitMetrics::compute(&[1.0, f64::NAN], &[1.0, 2.0]),
            Err(MetricsError::NonFinite { index: 1 })
        );
    }
}
