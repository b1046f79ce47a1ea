//! Polynomial fits `y = sum_j c_j x^alpha_j` on a monomial basis, samples given by columns.

use crate::design::{Design, Monomials};
use crate::error::FitError;
use crate::least_squares::{solve, LeastSquares, LsSettings};
use crate::metrics::FitMetrics;
use faer::Mat;
use pamkit_poly::Poly;

/// A polynomial fitted to samples, with its uncertainty and metrics on the fitting data.
#[derive(Clone, Debug)]
pub struct PolynomialFit {
    /// The fitted polynomial.
    pub poly: Poly,
    /// The basis (exponent vectors), in coefficient order.
    pub basis: Vec<Vec<u32>>,
    /// The least-squares solution (coefficients, standard errors, covariance, residuals).
    pub ls: LeastSquares,
    /// Metrics on the fitting samples.
    pub metrics: FitMetrics,
}

impl PolynomialFit {
    /// Coefficients in basis order.
    pub fn coefficients(&self) -> &[f64] {
        &self.ls.theta
    }

    /// Standard errors in basis order.
    pub fn std_errors(&self) -> &[f64] {
        &self.ls.std_errors
    }
}

/// Checks that every input column has `n` finite samples; returns `n`.
pub fn check_columns(columns: &[&[f64]]) -> Result<usize, FitError> {
    let n = columns.first().map_or(0, |c| c.len());
    for c in columns {
        if c.len() != n {
            return Err(FitError::LengthMismatch {
                what: "input column",
                expected: n,
                found: c.len(),
            });
        }
        if let Some(index) = c.iter().position(|v| !v.is_finite()) {
            return Err(FitError::NonFinite { index });
        }
    }
    Ok(n)
}

/// The design matrix `Phi[i][j] = prod_v columns[v][i]^basis[j][v]`.
pub fn design_matrix(columns: &[&[f64]], basis: &[Vec<u32>]) -> Result<Mat<f64>, FitError> {
    let design = Monomials::new(columns, basis)?;
    let mut phi = Mat::<f64>::zeros(design.nrows(), design.ncols());
    design.rows(0, phi.as_mut());
    Ok(phi)
}

/// Fits `y = sum_j c_j x^{basis_j}` by least squares (QR of the column-scaled design unless
/// `settings` say otherwise). `columns[v]` holds variable `v` of every sample.
pub fn fit_polynomial(
    columns: &[&[f64]],
    outputs: &[f64],
    basis: &[Vec<u32>],
    settings: &LsSettings,
) -> Result<PolynomialFit, FitError> {
    // The design is evaluated block by block inside the solver, never held whole.
    let ls = solve(&Monomials::new(columns, basis)?, outputs, None, settings)?;
    let poly = Poly::from_terms(
        columns.len(),
        basis.iter().cloned().zip(ls.theta.iter().copied()),
    )?;
    let metrics = FitMetrics::compute(outputs, &ls.fitted)?;
    Ok(PolynomialFit {
        poly,
        basis: basis.to_vec(),
        ls,
        metrics,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn recovers_an_exact_polynomial_with_badly_scaled_columns() {
        // y = 3 - 2e-5 p + 4e-4 dl p on dl in metres, p in pascals: exact data.
        let (mut dl, mut p, mut ys) = (Vec::new(), Vec::new(), Vec::new());
        for i in 0..7 {
            for j in 0..5 {
                dl.push(0.01 * i as f64);
                p.push(1e5 * j as f64);
                ys.push(3.0 - 2e-5 * p[p.len() - 1] + 4e-4 * dl[dl.len() - 1] * p[p.len() - 1]);
            }
        }
        let basis = vec![vec![0, 0], vec![0, 1], vec![1, 1]];
        let fit = fit_polynomial(&[&dl, &p], &ys, &basis, &LsSettings::default()).unwrap();
        assert_relative_eq!(fit.coefficients()[0], 3.0, max_relative = 1e-10);
        assert_relative_eq!(fit.coefficients()[1], -2e-5, max_relative = 1e-10);
        assert_relative_eq!(fit.coefficients()[2], 4e-4, max_relative = 1e-10);
        assert!(fit.metrics.nrmse < 1e-12);
        assert_relative_eq!(
            fit.poly.eval(&[0.02, 3e5]),
            3.0 - 6.0 + 2.4,
            max_relative = 1e-10
        );
    }

    #[test]
    fn mismatched_columns_are_errors() {
        let e = design_matrix(&[&[1.0, 2.0], &[1.0]], &[vec![1, 0]]).unwrap_err();
        assert!(matches!(e, FitError::LengthMismatch { .. }));
        let e = design_matrix(&[&[1.0, 2.0]], &[vec![1, 0]]).unwrap_err();
        assert!(matches!(e, FitError::InvalidSetting { .. }));
    }
}
