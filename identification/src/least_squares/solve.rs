//! The least-squares solve behind [`super::least_squares`] (module docs of [`super`]): one
//! streaming QR pass over a design produced block by block, or the thin SVD of the scaled
//! design, then coefficients, covariance and metrics.

use super::{column, first_non_finite, validate, Factorization, LeastSquares, LsSettings};
use crate::design::Design;
use crate::error::FitError;
use crate::tsqr::{Tsqr, BLOCK_ROWS};
use faer::prelude::{Reborrow, ReborrowMut};
use faer::{Mat, MatRef};

/// [`super::least_squares`] on a design produced block by block (see [`crate::design`]).
///
/// QR path (one pass over the rows): the streaming QR ([`Tsqr`]) of the weighted, unscaled
/// `[W^(1/2) Phi | W^(1/2) y]`. Householder QR is column-wise backward stable, so scaling
/// before or after the factorisation gives the same accuracy, and the column norms of the
/// design are those of `R` (`Q` is orthogonal): `R_s = R S^-1` is the factor of the scaled
/// design without a second pass. The ridge rows `sqrt(lambda) S` are folded in last. A second
/// pass computes the fitted values. The SVD path forms the scaled matrix.
pub(crate) fn solve<D: Design>(
    design: &D,
    y: &[f64],
    weights: Option<&[f64]>,
    settings: &LsSettings,
) -> Result<LeastSquares, FitError> {
    let (n, p) = (design.nrows(), design.ncols());
    validate(n, p, y, weights)?;
    if !(settings.ridge.is_finite() && settings.ridge >= 0.0) {
        return Err(FitError::InvalidSetting {
            field: "ridge",
            reason: format!("must be finite and >= 0, got {}", settings.ridge),
        });
    }
    let sqrt_w = |i: usize| weights.map_or(1.0, |w| w[i].sqrt());
    let lambda = settings.ridge;
    let extra = if lambda > 0.0 { p } else { 0 };
    let rows = n + extra;
    let tol_factor = settings
        .rank_tolerance
        .unwrap_or((rows.max(p) as f64) * f64::EPSILON);
    // Pass 1: the triangular factor of [W^(1/2) Phi | W^(1/2) y] (and, for the SVD, the whole).
    let block_rows = BLOCK_ROWS.min(n);
    let mut tsqr = Tsqr::new(p + 1, block_rows.max(p));
    let mut whole = match settings.factorization {
        Factorization::Qr => None,
        Factorization::Svd => Some(Mat::<f64>::zeros(rows, p + 1)),
    };
    for start in (0..n).step_by(block_rows) {
        let len = block_rows.min(n - start);
        let mut block = tsqr.block_mut(len);
        design.rows(start, block.rb_mut().subcols_mut(0, p));
        if let Some(index) =
            first_non_finite(block.rb().subcols(0, p), &y[start..start + len], start)
        {
            return Err(FitError::NonFinite { index });
        }
        if let Some(w) = weights {
            if let Some(i) = w[start..start + len]
                .iter()
                .position(|v| !(v.is_finite() && *v >= 0.0))
            {
                return Err(FitError::BadWeight { index: start + i });
            }
        }
        for i in 0..len {
            let sw = sqrt_w(start + i);
            block[(i, p)] = sw * y[start + i];
            if weights.is_some() {
                for j in 0..p {
                    block[(i, j)] *= sw;
                }
            }
        }
        if let Some(m) = whole.as_mut() {
            m.as_mut().subrows_mut(start, len).copy_from(block.rb());
        }
        tsqr.absorb(len);
    }
    let r = tsqr.r();
    let scales: Vec<f64> = (0..p)
        .map(|j| (0..=j).map(|i| r[(i, j)].powi(2)).sum::<f64>().sqrt())
        .collect();
    if let Some(column) = scales.iter().position(|&s| s == 0.0) {
        return Err(FitError::ZeroColumn { column });
    }
    let (theta_s, a_inv, sigma) = match whole {
        None => {
            // R_s = R S^-1, then the ridge rows sqrt(lambda) I on the scaled coefficients.
            let mut small = Tsqr::new(p + 1, p);
            small
                .block_mut(p)
                .copy_from(Mat::<f64>::from_fn(p, p + 1, |i, j| {
                    if j < p {
                        r[(i, j)] / scales[j]
                    } else {
                        r[(i, p)]
                    }
                }));
            small.absorb(p);
            if extra > 0 {
                let mut ridge = small.block_mut(p);
                ridge.fill(0.0);
                for j in 0..p {
                    ridge[(j, j)] = lambda.sqrt();
                }
                small.absorb(p);
            }
            solve_qr(small.r(), p)
        }
        Some(mut m) => {
            for j in 0..p {
                let inv = 1.0 / scales[j];
                for i in 0..n {
                    m[(i, j)] *= inv;
                }
                if extra > 0 {
                    m[(n + j, j)] = lambda.sqrt();
                }
            }
            solve_svd(m.get(.., ..p), m.get(.., p..))?
        }
    };
    let smax = sigma.iter().copied().fold(0.0, f64::max);
    let smin = sigma.iter().copied().fold(f64::INFINITY, f64::min);
    let condition = smax / smin;
    let rank = sigma.iter().filter(|&&s| s > tol_factor * smax).count();
    if rank < p {
        return Err(FitError::RankDeficient {
            rank,
            unknowns: p,
            condition,
        });
    }
    let theta: Vec<f64> = theta_s.iter().zip(&scales).map(|(t, s)| t / s).collect();
    // Pass 2: fitted values block by block.
    let mut fitted = vec![0.0; n];
    let mut block = Mat::<f64>::zeros(block_rows, p);
    for start in (0..n).step_by(block_rows) {
        let len = block_rows.min(n - start);
        design.rows(start, block.as_mut().subrows_mut(0, len));
        let f = &mut fitted[start..start + len];
        for (j, &t) in theta.iter().enumerate() {
            for (fi, a) in f.iter_mut().zip(&column(block.as_ref(), j)[..len]) {
                *fi += a * t;
            }
        }
    }
    let residuals: Vec<f64> = y.iter().zip(&fitted).map(|(a, b)| a - b).collect();
    let sse: f64 = residuals
        .iter()
        .enumerate()
        .map(|(i, r)| (sqrt_w(i) * r).powi(2))
        .sum();
    let dof = n - p;
    let sigma2 = if dof > 0 { sse / dof as f64 } else { 0.0 };
    // Cov(theta_s) = sigma^2 (A - lambda A^2); unscale to Cov(theta).
    let a2 = if lambda > 0.0 {
        &a_inv * &a_inv
    } else {
        Mat::zeros(p, p)
    };
    let covariance = Mat::<f64>::from_fn(p, p, |i, j| {
        sigma2 * (a_inv[(i, j)] - lambda * a2[(i, j)]) / (scales[i] * scales[j])
    });
    let std_errors = (0..p).map(|j| covariance[(j, j)].max(0.0).sqrt()).collect();
    Ok(LeastSquares {
        theta,
        std_errors,
        covariance,
        fitted,
        residuals,
        condition,
        rank,
        dof,
        sigma: sigma2.sqrt(),
    })
}

/// Scaled coefficients, `A = (Phi_s^T Phi_s + lambda I)^-1`, singular values of the design.
type Solved = (Vec<f64>, Mat<f64>, Vec<f64>);

/// QR path on the `(p + 1) x (p + 1)` factor of `[Phi_s | y_s]`: scaled coefficients from
/// `R theta_s = (Q^T y)_(1..p)`, `(R^T R)^-1`, and the singular values of `R` (those of the
/// scaled design) for the rank and condition number.
fn solve_qr(aug_r: Mat<f64>, p: usize) -> Solved {
    let r = Mat::<f64>::from_fn(p, p, |i, j| aug_r[(i, j)]);
    let sigma = r
        .as_ref()
        .singular_values()
        .unwrap_or_else(|_| vec![0.0; p]);
    let mut theta = Mat::<f64>::from_fn(p, 1, |i, _| aug_r[(i, p)]);
    r.as_ref().solve_upper_triangular_in_place(theta.as_mut());
    // R^-1 by back substitution against the identity; A = R^-1 R^-T.
    let mut r_inv = Mat::<f64>::identity(p, p);
    r.as_ref().solve_upper_triangular_in_place(r_inv.as_mut());
    let a = &r_inv * r_inv.transpose();
    ((0..p).map(|j| theta[(j, 0)]).collect(), a, sigma)
}

/// SVD path: `theta_s = V diag(1/s) U^T y`, `A = V diag(1/s^2) V^T`.
fn solve_svd(scaled: MatRef<'_, f64>, rhs: MatRef<'_, f64>) -> Result<Solved, FitError> {
    let p = scaled.ncols();
    let svd = scaled
        .thin_svd()
        .map_err(|_| FitError::NoConvergence { what: "thin SVD" })?;
    let (u, v) = (svd.U(), svd.V());
    let s: Vec<f64> = (0..p).map(|k| svd.S()[k]).collect();
    let uty = u.transpose() * rhs;
    let inv = |k: usize| if s[k] > 0.0 { 1.0 / s[k] } else { 0.0 };
    let theta = (0..p)
        .map(|j| (0..p).map(|k| v[(j, k)] * uty[(k, 0)] * inv(k)).sum())
        .collect();
    let a = Mat::<f64>::from_fn(p, p, |i, j| {
        (0..p)
            .map(|k| v[(i, k)] * v[(j, k)] * inv(k) * inv(k))
            .sum()
    });
    Ok((theta, a, s))
}
