//! Linear least squares `min ||W^(1/2) (y - Phi theta)||^2 + lambda ||S theta||^2` by a
//! Householder QR (default) or a thin SVD of the column-scaled design (faer), never through
//! the normal equations.
//!
//! The columns of `W^(1/2) Phi` are scaled to unit Euclidean norm (`S = diag(norms)`), so the
//! badly scaled columns of physical units (metres against pascals, `x^5` against `x^0`) do not
//! spoil the factorisation; the scaling is undone in the returned coefficients. The ridge
//! `lambda` (dimensionless, default 0) acts on the scaled coefficients, i.e. relative to
//! unit-norm columns, and enters as `p` extra rows `sqrt(lambda) I`.
//!
//! Covariance: with `A = (Phi_s^T Phi_s + lambda I)^-1` from the triangular factor (`R^-1 R^-T`)
//! or the SVD (`V diag(1/s^2) V^T`), `Cov(theta_s) = sigma^2 (A - lambda A^2)` (the sandwich
//! `A Phi_s^T Phi_s A`, exact also with ridge), `sigma^2 = ||W^(1/2) r||^2 / (N - p)`.

use crate::error::FitError;
use faer::{Mat, MatRef};
use serde::{Deserialize, Serialize};

mod solve;

pub(crate) use solve::solve;

/// The factorisation that solves the least-squares problem.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Factorization {
    /// Householder QR of the scaled design (faster; the default).
    #[default]
    Qr,
    /// Thin SVD of the scaled design (the reference; a little slower).
    Svd,
}

/// Settings of [`least_squares`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LsSettings {
    /// QR (default) or SVD.
    pub factorization: Factorization,
    /// Ridge `lambda >= 0` on the column-scaled coefficients; 0 (default) is plain least squares.
    pub ridge: f64,
    /// Singular values of the scaled design below `rank_tolerance * s_max` count as zero; `None`
    /// (default) uses `max(N, p) eps`, the LAPACK convention for numerical rank.
    pub rank_tolerance: Option<f64>,
}

/// The solution of a least-squares problem with its uncertainty.
#[derive(Clone, Debug)]
pub struct LeastSquares {
    /// Estimated coefficients.
    pub theta: Vec<f64>,
    /// Standard errors of the coefficients (zero when `N == p`).
    pub std_errors: Vec<f64>,
    /// Parameter covariance `p x p`.
    pub covariance: Mat<f64>,
    /// Fitted values `Phi theta`.
    pub fitted: Vec<f64>,
    /// Residuals `y - Phi theta` (unweighted).
    pub residuals: Vec<f64>,
    /// Condition number of the column-scaled (weighted) design.
    pub condition: f64,
    /// Numerical rank of the scaled design (equal to `p` on success).
    pub rank: usize,
    /// Residual degrees of freedom `N - p`.
    pub dof: usize,
    /// Residual standard deviation `sigma` (weighted).
    pub sigma: f64,
}

/// Column `j` of a column-major matrix as a slice.
pub(crate) fn column(phi: MatRef<'_, f64>, j: usize) -> &[f64] {
    phi.col(j)
        .try_as_col_major()
        .expect("the caller made the matrix column-major")
        .as_slice()
}

/// Checks the shapes of a problem and the weights.
fn validate(n: usize, p: usize, y: &[f64], weights: Option<&[f64]>) -> Result<(), FitError> {
    if y.len() != n {
        return Err(FitError::LengthMismatch {
            what: "outputs",
            expected: n,
            found: y.len(),
        });
    }
    if n < p || n == 0 || p == 0 {
        return Err(FitError::TooFewSamples {
            samples: n,
            unknowns: p,
        });
    }
    if let Some(w) = weights {
        if w.len() != n {
            return Err(FitError::LengthMismatch {
                what: "weights",
                expected: n,
                found: w.len(),
            });
        }
    }
    Ok(())
}

/// The first row of a block (offset by `start`) with a non-finite design entry or output.
fn first_non_finite(block: MatRef<'_, f64>, y: &[f64], start: usize) -> Option<usize> {
    (0..block.ncols())
        .filter_map(|j| column(block, j).iter().position(|v| !v.is_finite()))
        .chain(y.iter().position(|v| !v.is_finite()))
        .min()
        .map(|i| start + i)
}

/// Solves the weighted, optionally ridge-regularised least-squares problem (module docs).
///
/// A numerically rank-deficient scaled design is reported as [`FitError::RankDeficient`]
/// (with the rank and condition number) rather than silently regularised; pass a ridge to
/// regularise on purpose.
pub fn least_squares(
    phi: MatRef<'_, f64>,
    y: &[f64],
    weights: Option<&[f64]>,
    settings: &LsSettings,
) -> Result<LeastSquares, FitError> {
    solve(&phi, y, weights, settings)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn line(x: &[f64]) -> Mat<f64> {
        Mat::from_fn(x.len(), 2, |i, j| if j == 0 { 1.0 } else { x[i] })
    }

    #[test]
    fn straight_line_standard_errors_match_the_textbook_formula() {
        // Simple regression: se(slope) = sigma / sqrt(Sxx), both factorisations.
        let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let y = [0.1, 0.9, 2.2, 2.8, 4.1, 5.0];
        let xm = x.iter().sum::<f64>() / 6.0;
        let ym = y.iter().sum::<f64>() / 6.0;
        let sxx: f64 = x.iter().map(|v| (v - xm).powi(2)).sum();
        let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - xm) * (b - ym)).sum();
        let slope = sxy / sxx;
        let intercept = ym - slope * xm;
        let sse: f64 = x
            .iter()
            .zip(&y)
            .map(|(a, b)| (b - intercept - slope * a).powi(2))
            .sum();
        let sigma = (sse / 4.0).sqrt();
        for factorization in [Factorization::Qr, Factorization::Svd] {
            let settings = LsSettings {
                factorization,
                ..LsSettings::default()
            };
            let ls = least_squares(line(&x).as_ref(), &y, None, &settings).unwrap();
            assert_relative_eq!(ls.theta[1], slope, max_relative = 1e-12);
            assert_relative_eq!(ls.theta[0], intercept, max_relative = 1e-12);
            assert_relative_eq!(ls.std_errors[1], sigma / sxx.sqrt(), max_relative = 1e-10);
            let se0 = sigma * (1.0 / 6.0 + xm * xm / sxx).sqrt();
            assert_relative_eq!(ls.std_errors[0], se0, max_relative = 1e-10);
            assert_eq!(ls.dof, 4);
        }
    }

    #[test]
    fn weights_equal_repeated_samples_and_ridge_matches_its_closed_form() {
        // Weight 2 on a sample = that sample twice (same estimate).
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = [0.3, 1.1, 1.9, 3.4];
        let w = [1.0, 2.0, 1.0, 1.0];
        let s = LsSettings::default();
        let weighted = least_squares(line(&x).as_ref(), &y, Some(&w), &s).unwrap();
        let xr = [0.0, 1.0, 1.0, 2.0, 3.0];
        let yr = [0.3, 1.1, 1.1, 1.9, 3.4];
        let repeated = least_squares(line(&xr).as_ref(), &yr, None, &s).unwrap();
        for j in 0..2 {
            assert_relative_eq!(weighted.theta[j], repeated.theta[j], max_relative = 1e-12);
        }
        // Ridge on one unit-norm column: theta_s = (c^T y) / (1 + lambda).
        let phi = Mat::from_fn(4, 1, |i, _| x[i] + 1.0);
        let norm = (1.0f64 + 4.0 + 9.0 + 16.0).sqrt();
        let cty: f64 = (0..4).map(|i| (x[i] + 1.0) / norm * y[i]).sum();
        let ridge = LsSettings {
            ridge: 0.5,
            ..LsSettings::default()
        };
        let ls = least_squares(phi.as_ref(), &y, None, &ridge).unwrap();
        assert_relative_eq!(ls.theta[0], cty / 1.5 / norm, max_relative = 1e-12);
    }

    #[test]
    fn rank_deficiency_and_bad_samples_are_reported() {
        let phi = Mat::from_fn(4, 2, |i, _| i as f64 + 1.0);
        let y = [1.0; 4];
        let s = LsSettings::default();
        assert!(matches!(
            least_squares(phi.as_ref(), &y, None, &s),
            Err(FitError::RankDeficient { rank: 1, .. })
        ));
        let phi_ok = Mat::from_fn(4, 2, |i, j| (i as f64).powi(j as i32));
        let y_nan = [1.0, 1.0, f64::NAN, 1.0];
        assert_eq!(
            least_squares(phi_ok.as_ref(), &y_nan, None, &s).unwrap_err(),
            FitError::NonFinite { index: 2 }
        );
        assert!(matches!(
            least_squares(Mat::<f64>::zeros(1, 2).as_ref(), &[0.0], None, &s),
            Err(FitError::TooFewSamples { .. })
        ));
        assert_eq!(
            least_squares(phi_ok.as_ref(), &y, Some(&[1.0, -1.0, 1.0, 1.0]), &s).unwrap_err(),
            FitError::BadWeight { index: 1 }
        );
    }
}
