//! The multivariate normal `N(mu, Sigma)` of a fit's coefficients, sampled as
//! `theta = mu + L z` with `z ~ N(0, I)` and `L L^T = Sigma`.
//!
//! `L` comes from a Cholesky factorisation that also accepts positive *semi*-definite
//! matrices (a zero pivot gives a zero column), computed on the correlation matrix
//! `R = D^-1/2 Sigma D^-1/2` so that the tolerances are scale-free (a force fit's
//! coefficients span ten orders of magnitude): `L = D^1/2 L_R`. A matrix that is not square
//! of the mean's size, not finite, not symmetric or not positive semi-definite is an error
//! naming where it came from (for the last, with the correlation matrix's smallest
//! eigenvalue).
//!
//! The factorisation is hand-written because the maintained ones do not take a semi-definite
//! matrix: nalgebra's `Cholesky::new` refuses a zero pivot (a coefficient held fixed has a
//! zero row and column), and `rand_distr` has no multivariate normal. The standard normals
//! `z` come from `rand_distr` (`crate::robustness::rng`).

use crate::error::Error;

/// Relative asymmetry `|S_ij - S_ji| / sqrt(S_ii S_jj)` accepted as rounding (a covariance
/// computed as `sigma^2 (Phi^T Phi)^-1` is symmetric to about `1e-12` relative).
pub const SYMMETRY_TOLERANCE: f64 = 1e-8;

/// Pivot of the correlation matrix's factorisation below which the matrix counts as
/// singular there: `-1e-10` to `1e-10` is rounding of a unit diagonal; below `-1e-10` it is
/// indefinite.
pub const PIVOT_TOLERANCE: f64 = 1e-10;

/// A sampleable multivariate normal.
#[derive(Clone, Debug, PartialEq)]
pub struct MultivariateNormal {
    mean: Vec<f64>,
    /// Lower-triangular factor, row-major `n x n`.
    factor: Vec<f64>,
}

impl MultivariateNormal {
    /// `N(mean, covariance)`; `origin` names the source (file and field) in errors.
    pub fn new(
        mean: Vec<f64>,
        covariance: &[Vec<f64>],
        origin: &str,
    ) -> Result<MultivariateNormal, Error> {
        let n = mean.len();
        let bad = |reason: String| Error::invalid(origin, reason);
        if covariance.len() != n || covariance.iter().any(|r| r.len() != n) {
            let cols = covariance.iter().map(Vec::len).max().unwrap_or(0);
            return Err(bad(format!(
                "must be {n} x {n} (one row and column per coefficient), got {} rows of up to {cols}",
                covariance.len()
            )));
        }
        if let Some(i) = mean.iter().position(|v| !v.is_finite()) {
            return Err(bad(format!("mean entry {i} is not finite")));
        }
        let scale: Vec<f64> = (0..n).map(|i| covariance[i][i]).collect();
        for i in 0..n {
            if !(scale[i] >= 0.0 && scale[i].is_finite()) {
                return Err(bad(format!(
                    "diagonal entry ({i}, {i}) = {} must be finite and >= 0",
                    scale[i]
                )));
            }
            for j in 0..i {
                let (a, b) = (covariance[i][j], covariance[j][i]);
                let size = (scale[i] * scale[j]).sqrt();
                if !(a.is_finite() && b.is_finite()) || (a - b).abs() > SYMMETRY_TOLERANCE * size {
                    return Err(bad(format!(
                        "not symmetric: ({i}, {j}) = {a}, ({j}, {i}) = {b}"
                    )));
                }
            }
        }
        let sd: Vec<f64> = scale.iter().map(|v| v.sqrt()).collect();
        let corr = |i: usize, j: usize| {
            if sd[i] == 0.0 || sd[j] == 0.0 {
                if i == j {
                    0.0
                } else {
                    covariance[i][j]
                }
            } else {
                0.5 * (covariance[i][j] + covariance[j][i]) / (sd[i] * sd[j])
            }
        };
        let l = semidefinite_cholesky(n, corr).map_err(|_| {
            bad(format!(
                "not positive semi-definite: its correlation matrix has the eigenvalue {:.3e}",
                smallest_eigenvalue(n, corr)
            ))
        })?;
        let factor = (0..n * n).map(|k| l[k] * sd[k / n]).collect();
        Ok(MultivariateNormal { mean, factor })
    }

    /// The dimension.
    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    /// The mean.
    pub fn mean(&self) -> &[f64] {
        &self.mean
    }

    /// `mean + L z` into `out` (both of length [`MultivariateNormal::dim`]).
    pub fn transform(&self, z: &[f64], out: &mut [f64]) {
        let n = self.dim();
        for (i, o) in out.iter_mut().enumerate().take(n) {
            let row = &self.factor[i * n..i * n + i + 1];
            *o = self.mean[i] + row.iter().zip(z).map(|(l, z)| l * z).sum::<f64>();
        }
    }
}

/// Lower Cholesky factor (row-major) of the symmetric `n x n` matrix `a(i, j)` with a unit or
/// zero diagonal; a pivot within [`PIVOT_TOLERANCE`] of zero gives a zero column, provided
/// the rest of that column is zero too (otherwise the matrix is indefinite: `Err`).
fn semidefinite_cholesky(n: usize, a: impl Fn(usize, usize) -> f64) -> Result<Vec<f64>, ()> {
    let mut l = vec![0.0; n * n];
    for j in 0..n {
        let d = a(j, j) - (0..j).map(|k| l[j * n + k] * l[j * n + k]).sum::<f64>();
        if d < -PIVOT_TOLERANCE {
            return Err(());
        }
        let pivot = if d > PIVOT_TOLERANCE { d.sqrt() } else { 0.0 };
        l[j * n + j] = pivot;
        for i in j + 1..n {
            let r = a(i, j) - (0..j).map(|k| l[i * n + k] * l[j * n + k]).sum::<f64>();
            if pivot > 0.0 {
                l[i * n + j] = r / pivot;
            } else if r.abs() > PIVOT_TOLERANCE.sqrt() {
                // |r| <= sqrt(d_j d_i) for a PSD remainder; d_j is zero here.
                return Err(());
            }
        }
    }
    Ok(l)
}

/// Smallest eigenvalue of the symmetric matrix `a(i, j)` (for the error message).
fn smallest_eigenvalue(n: usize, a: impl Fn(usize, usize) -> f64) -> f64 {
    let m = nalgebra::DMatrix::from_fn(n, n, a);
    m.symmetric_eigenvalues().min()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factor_reproduces_the_covariance_also_when_singular() {
        // Rank 2 in 3 dimensions: the third variable is the sum of the first two.
        let c = vec![
            vec![4.0, 1.0, 5.0],
            vec![1.0, 9.0, 10.0],
            vec![5.0, 10.0, 15.0],
        ];
        let mvn = MultivariateNormal::new(vec![0.0; 3], &c, "c").unwrap();
        let n = 3;
        for (i, row) in c.iter().enumerate() {
            for (j, cij) in row.iter().enumerate() {
                let llt: f64 = (0..n)
                    .map(|k| mvn.factor[i * n + k] * mvn.factor[j * n + k])
                    .sum();
                assert!((llt - cij).abs() < 1e-9 * 15.0, "{i} {j} {llt}");
            }
        }
    }

    #[test]
    fn indefinite_asymmetric_and_wrong_sized_matrices_are_errors_naming_the_origin() {
        let e = |c: Vec<Vec<f64>>| {
            MultivariateNormal::new(vec![0.0; 2], &c, "r.json: covariance")
                .unwrap_err()
                .to_string()
        };
        let indefinite = e(vec![vec![1.0, 2.0], vec![2.0, 1.0]]);
        assert!(indefinite.contains("r.json: covariance"), "{indefinite}");
        // The correlation matrix [[1, 2], [2, 1]] has eigenvalues 3 and -1.
        assert!(indefinite.contains("-1.000e0"), "{indefinite}");
        assert!(e(vec![vec![1.0, 0.5], vec![0.4, 1.0]]).contains("symmetric"));
        assert!(e(vec![vec![1.0, 0.0]]).contains("2 x 2"));
        assert!(e(vec![vec![-1.0, 0.0], vec![0.0, 1.0]]).contains(">= 0"));
        assert!(e(vec![vec![f64::NAN, 0.0], vec![0.0, 1.0]]).contains("finite"));
        // A zero variance with a nonzero covariance is indefinite.
        assert!(e(vec![vec![0.0, 0.1], vec![0.1, 1.0]]).contains("semi-definite"));
    }
}
