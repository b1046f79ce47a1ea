//! Linear least squares by a column-scaled thin SVD, and polynomial fits on monomial bases.

use crate::metrics::{FitMetrics, MetricsError};
use nalgebra::{DMatrix, DVector};
use pamkit_poly::{Poly, PolyError};

/// Why a fit failed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum FitError {
    /// Fewer samples than unknowns.
    #[error("{samples} samples cannot determine {unknowns} coefficients")]
    TooFewSamples {
        /// Number of samples.
        samples: usize,
        /// Number of coefficients.
        unknowns: usize,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} is not finite")]
    NonFinite {
        /// Index of the offending sample.
        index: usize,
    },
    /// A sample has the wrong number of regressor values.
    #[error("sample {index} has {found} regressors, expected {expected}")]
    WrongArity {
        /// Index of the offending sample.
        index: usize,
        /// Expected number of regressors.
        expected: usize,
        /// Found number of regressors.
        found: usize,
    },
    /// The design matrix is rank deficient: the data do not excite every basis function.
    #[error("design matrix is rank deficient (rank {rank} of {unknowns}; condition number {condition:.3e})")]
    RankDeficient {
        /// Numerical rank.
        rank: usize,
        /// Number of coefficients.
        unknowns: usize,
        /// Ratio of largest to smallest singular value of the scaled design.
        condition: f64,
    },
    /// A column of the design matrix is identically zero.
    #[error("basis function {column} is zero on every sample")]
    ZeroColumn {
        /// Index of the zero column.
        column: usize,
    },
    /// Metric computation failed.
    #[error(transparent)]
    Metrics(#[from] MetricsError),
    /// Building the fitted polynomial failed.
    #[error(transparent)]
    Poly(#[from] PolyError),
}

/// The solution of `min ||y - Phi theta||`.
#[derive(Clone, Debug)]
pub struct LeastSquares {
    /// Estimated coefficients.
    pub theta: DVector<f64>,
    /// Standard errors of the coefficients (`NaN`-free; zero when `N == p`).
    pub std_errors: DVector<f64>,
    /// Fitted values `Phi theta`.
    pub fitted: DVector<f64>,
    /// Condition number of the column-scaled design matrix.
    pub condition: f64,
}

/// Solves the linear least-squares problem `min ||y - phi theta||_2`.
///
/// Columns are scaled to unit Euclidean norm before a thin SVD; a singular value below
/// `max(N, p) * eps * sigma_max` is treated as zero and reported as [`FitError::RankDeficient`]
/// rather than silently regularised.
pub fn least_squares(phi: &DMatrix<f64>, y: &DVector<f64>) -> Result<LeastSquares, FitError> {
    let (n, p) = phi.shape();
    if n < p || n == 0 {
        return Err(FitError::TooFewSamples {
            samples: n,
            unknowns: p,
        });
    }
    if let Some(index) =
        (0..n).find(|&i| !y[i].is_finite() || phi.row(i).iter().any(|v| !v.is_finite()))
    {
        return Err(FitError::NonFinite { index });
    }
    let scales: Vec<f64> = (0..p).map(|j| phi.column(j).norm()).collect();
    if let Some(column) = scales.iter().position(|&s| s == 0.0) {
        return Err(FitError::ZeroColumn { column });
    }
    let mut scaled = phi.clone();
    for (j, s) in scales.iter().enumerate() {
        scaled.column_mut(j).scale_mut(1.0 / s);
    }
    let svd = scaled.svd(true, true);
    let sigma = &svd.singular_values;
    let smax = sigma.max();
    let smin = sigma.min();
    let condition = smax / smin;
    let tol = (n.max(p) as f64) * f64::EPSILON * smax;
    let rank = sigma.iter().filter(|&&s| s > tol).count();
    if rank < p {
        return Err(FitError::RankDeficient {
            rank,
            unknowns: p,
            condition,
        });
    }
    let (Some(u), Some(v_t)) = (svd.u.as_ref(), svd.v_t.as_ref()) else {
        unreachable!("SVD was asked for U and V^T");
    };
    // theta_scaled = V diag(1/sigma) U^T y
    let uty = u.transpose() * y;
    let w = DVector::from_iterator(p, uty.iter().zip(sigma.iter()).map(|(a, s)| a / s));
    let theta_scaled = v_t.transpose() * w;
    let theta = DVector::from_iterator(p, theta_scaled.iter().zip(&scales).map(|(t, s)| t / s));
    let fitted = phi * &theta;
    let sse = (y - &fitted).norm_squared();
    let dof = n - p;
    let sigma2 = if dof > 0 { sse / dof as f64 } else { 0.0 };
    // Cov(theta_scaled) = sigma^2 V diag(1/sigma^2) V^T; diagonal only.
    let std_errors = DVector::from_iterator(
        p,
        (0..p).map(|j| {
            let var: f64 = (0..p).map(|k| (v_t[(k, j)] / sigma[k]).powi(2)).sum();
            (sigma2 * var).sqrt() / scales[j]
        }),
    );
    Ok(LeastSquares {
        theta,
        std_errors,
        fitted,
        condition,
    })
}

/// A polynomial fitted to samples, with its metrics on the fitting data.
#[derive(Clone, Debug)]
pub struct PolynomialFit {
    /// The fitted polynomial.
    pub poly: Poly,
    /// Coefficients in the order of the basis that was asked for.
    pub coefficients: Vec<f64>,
    /// Standard errors, same order.
    pub std_errors: Vec<f64>,
    /// Metrics on the fitting samples.
    pub metrics: FitMetrics,
    /// Condition number of the column-scaled design matrix.
    pub condition: f64,
}

/// Fits `y = sum_j c_j x^{basis_j}` to samples `(x_i, y_i)` by least squares.
///
/// `basis` lists exponent vectors (each of length `x_i.len()`), for example from
/// [`pamkit_poly::monomial_basis`] or a structured subset of it.
pub fn fit_polynomial(
    inputs: &[Vec<f64>],
    outputs: &[f64],
    basis: &[Vec<u32>],
) -> Result<PolynomialFit, FitError> {
    let nvars = basis.first().map_or(0, Vec::len);
    if inputs.len() != outputs.len() {
        return Err(FitError::Metrics(MetricsError::LengthMismatch {
            measured: outputs.len(),
            predicted: inputs.len(),
        }));
    }
    if let Some((index, x)) = inputs.iter().enumerate().find(|(_, x)| x.len() != nvars) {
        return Err(FitError::WrongArity {
            index,
            expected: nvars,
            found: x.len(),
        });
    }
    let phi = DMatrix::from_fn(inputs.len(), basis.len(), |i, j| {
        inputs[i]
            .iter()
            .zip(&basis[j])
            .map(|(x, &e)| x.powi(e as i32))
            .product()
    });
    let y = DVector::from_column_slice(outputs);
    let ls = least_squares(&phi, &y)?;
    let poly = Poly::from_terms(nvars, basis.iter().cloned().zip(ls.theta.iter().copied()))?;
    let metrics = FitMetrics::compute(outputs, ls.fitted.as_slice())?;
    Ok(PolynomialFit {
        poly,
        coefficients: ls.theta.iter().copied().collect(),
        std_errors: ls.std_errors.iter().copied().collect(),
        metrics,
        condition: ls.condition,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn recovers_an_exact_polynomial_with_badly_scaled_columns() {
        // y = 3 - 2e-5 p + 40 dl p*1e-5 on dl in metres, p in pascals: exact data.
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        for i in 0..7 {
            for j in 0..5 {
                let dl = 0.01 * i as f64;
                let p = 1e5 * j as f64;
                xs.push(vec![dl, p]);
                ys.push(3.0 - 2e-5 * p + 4e-4 * dl * p);
            }
        }
        let basis = vec![vec![0, 0], vec![0, 1], vec![1, 1]];
        let fit = fit_polynomial(&xs, &ys, &basis).unwrap();
        assert_relative_eq!(fit.coefficients[0], 3.0, max_relative = 1e-10);
        assert_relative_eq!(fit.coefficients[1], -2e-5, max_relative = 1e-10);
        assert_relative_eq!(fit.coefficients[2], 4e-4, max_relative = 1e-10);
        assert!(fit.metrics.nrmse < 1e-12);
        assert_relative_eq!(
            fit.poly.eval(&[0.02, 3e5]),
            3.0 - 6.0 + 2.4,
            max_relative = 1e-10
        );
    }

    #[test]
    fn straight_line_standard_errors_match_the_textbook_formula() {
        // Simple regression: se(slope) = sigma / sqrt(Sxx).
        let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let y = [0.1, 0.9, 2.2, 2.8, 4.1, 5.0];
        let phi = DMatrix::from_fn(6, 2, |i, j| if j == 0 { 1.0 } else { x[i] });
        let ls = least_squares(&phi, &DVector::from_column_slice(&y)).unwrap();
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
        assert_relative_eq!(ls.theta[1], slope, max_relative = 1e-12);
        assert_relative_eq!(ls.theta[0], intercept, max_relative = 1e-12);
        assert_relative_eq!(ls.std_errors[1], sigma / sxx.sqrt(), max_relative = 1e-10);
        let se0 = sigma * (1.0 / 6.0 + xm * xm / sxx).sqrt();
        assert_relative_eq!(ls.std_errors[0], se0, max_relative = 1e-10);
    }

    #[test]
    fn rank_deficiency_and_bad_samples_are_reported() {
        let phi = DMatrix::from_fn(4, 2, |i, _| i as f64 + 1.0);
        let y = DVector::from_element(4, 1.0);
        assert!(matches!(
            least_squares(&phi, &y),
            Err(FitError::RankDeficient { rank: 1, .. })
        ));
        let mut y_nan = y.clone();
        y_nan[2] = f64::NAN;
        let phi_ok = DMatrix::from_fn(4, 2, |i, j| (i as f64).powi(j as i32));
        assert_eq!(
            least_squares(&phi_ok, &y_nan).unwrap_err(),
            FitError::NonFinite { index: 2 }
        );
        assert!(matches!(
            least_squares(&DMatrix::zeros(1, 2), &DVector::zeros(1)),
            Err(FitError::TooFewSamples { .. })
        ));
    }
}
