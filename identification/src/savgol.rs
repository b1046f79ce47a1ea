//! Savitzky-Golay smoothing and differentiation of uniformly sampled signals: at every sample
//! a polynomial of degree `q` is fitted by least squares to the `2m + 1` samples of the window
//! around it (shifted inwards at the ends) and evaluated, or differentiated, there.
//!
//! The window fit is a fixed linear map, the pseudo-inverse of the window's Vandermonde matrix
//! on offsets scaled to `[-1, 1]` (faer thin SVD), computed once per settings.

use crate::error::FitError;
use faer::Mat;
use serde::{Deserialize, Serialize};

/// Largest half window (issue 22): the filter keeps `(2 m + 1)^2` coefficients, 8 MB at 500
/// (a million, the bound before, asked for 32 TB and aborted); a 1001-sample window is 1 s at
/// 1 kHz, far longer than a derivative filter needs (the default is 10).
pub const MAX_HALF_WINDOW: usize = 500;
/// Window and degree of the Savitzky-Golay filter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SavGolSettings {
    /// Half window `m` in samples: 10 (a 21-sample window, 21 ms at the seeds' 1 ms sampling:
    /// short against the 0.1-1 Hz motions of the rigs, long enough to average sensor noise).
    pub half_window: usize,
    /// Polynomial degree `q`: 3 (exact on cubic motion; keeps the second derivative's bias low).
    pub degree: usize,
}

impl Default for SavGolSettings {
    fn default() -> Self {
        SavGolSettings {
            half_window: 10,
            degree: 3,
        }
    }
}

/// The filter's coefficients for one derivative order.
#[derive(Clone, Debug)]
pub struct SavGol {
    m: usize,
    /// `coef[tau + m][i]`: weight of window sample `i` for evaluation at offset `tau`.
    coef: Vec<Vec<f64>>,
    order: u32,
}

impl SavGol {
    /// Coefficients for the `order`-th derivative (0 = smoothing).
    pub fn new(settings: SavGolSettings, order: u32) -> Result<SavGol, FitError> {
        SavGol::shifted(settings, order, 0.0)
    }

    /// As [`SavGol::new`], evaluated `shift` samples after each sample (e.g. 0.5: midway to the
    /// next one).
    pub fn shifted(settings: SavGolSettings, order: u32, shift: f64) -> Result<SavGol, FitError> {
        let m = settings.half_window;
        let q = settings.degree;
        if m == 0 || m > MAX_HALF_WINDOW || q > 2 * m || order as usize > q {
            return Err(FitError::InvalidSetting {
                field: "savgol",
                reason: format!(
                    "need 1 <= half_window <= {MAX_HALF_WINDOW}, degree < 2 half_window + 1 and derivative <= degree \
                     (got {m}, {q}, {order})"
                ),
            });
        }
        let w = 2 * m + 1;
        let s = |i: usize| (i as f64 - m as f64) / m as f64;
        let v = Mat::<f64>::from_fn(w, q + 1, |i, k| s(i).powi(k as i32));
        let pinv = v
            .thin_svd()
            .map_err(|_| FitError::NoConvergence { what: "thin SVD" })?
            .pseudoinverse();
        let d = order as usize;
        let coef = (0..w)
            .map(|t| {
                let tau = s(t) + shift / m as f64;
                (0..w)
                    .map(|i| {
                        (d..=q)
                            .map(|k| {
                                let falling: f64 = ((k - d + 1)..=k).map(|f| f as f64).product();
                                falling * tau.powi((k - d) as i32) * pinv[(k, i)]
                            })
                            .sum::<f64>()
                            / (m as f64).powi(d as i32)
                    })
                    .collect()
            })
            .collect();
        Ok(SavGol { m, coef, order })
    }

    /// Filters `y` sampled every `dt` seconds (derivatives per second^order).
    pub fn apply(&self, y: &[f64], dt: f64) -> Result<Vec<f64>, FitError> {
        let w = 2 * self.m + 1;
        if y.len() < w {
            return Err(FitError::TooFewSamples {
                samples: y.len(),
                unknowns: w,
            });
        }
        let scale = dt.powi(-(self.order as i32));
        Ok((0..y.len())
            .map(|t| {
                let start = t.saturating_sub(self.m).min(y.len() - w);
                let c = &self.coef[t - start];
                c.iter()
                    .zip(&y[start..start + w])
                    .map(|(a, b)| a * b)
                    .sum::<f64>()
                    * scale
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_huge_half_window_is_an_error_not_an_overflow() {
        // Regression: `2 * half_window` overflowed for user-given windows near usize::MAX.
        let settings = SavGolSettings {
            half_window: usize::MAX / 2 + 1,
            ..SavGolSettings::default()
        };
        assert!(SavGol::shifted(settings, 1, 0.0).is_err());
    }

    #[test]
    fn cubic_signals_are_differentiated_exactly_including_the_ends() {
        let dt = 1e-3;
        let y: Vec<f64> = (0..50)
            .map(|k| {
                let t = k as f64 * dt;
                1.0 + 2.0 * t - 30.0 * t * t + 400.0 * t * t * t
            })
            .collect();
        let s = SavGolSettings::default();
        let d1 = SavGol::new(s, 1).unwrap().apply(&y, dt).unwrap();
        let d2 = SavGol::new(s, 2).unwrap().apply(&y, dt).unwrap();
        let sm = SavGol::new(s, 0).unwrap().apply(&y, dt).unwrap();
        for k in [0, 3, 25, 49] {
            let t = k as f64 * dt;
            assert_relative_eq!(d1[k], 2.0 - 60.0 * t + 1200.0 * t * t, epsilon = 1e-8);
            assert_relative_eq!(d2[k], -60.0 + 2400.0 * t, epsilon = 1e-5);
            assert_relative_eq!(sm[k], y[k], epsilon = 1e-12);
        }
        // Half a sample later: the cubic's value between samples.
        let half = SavGol::shifted(s, 0, 0.5).unwrap().apply(&y, dt).unwrap();
        let t = 3.5 * dt;
        assert_relative_eq!(
            half[3],
            1.0 + 2.0 * t - 30.0 * t * t + 400.0 * t * t * t,
            epsilon = 1e-12
        );
    }
}
