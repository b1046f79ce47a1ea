//! Least squares with sign constraints `min ||Phi theta - y||^2, theta_j >= 0 (j in mask)`,
//! solved by Clarabel in residual form.
//!
//! 1. The columns are scaled to unit norm and `[Phi_s | y]` is QR-factorised (faer), so
//!    `||Phi_s u - y||^2 = ||R u - c||^2 + rho^2` with the `p x p` factor `R`: the sign-
//!    constrained problem on `N` samples becomes one on `p` rows, exactly.
//! 2. Clarabel solves it in residual form, `x = [u; e]`, `min 1/2 ||e||^2` subject to
//!    `R u - e = c` (zero cone) and `u_j >= 0` (nonnegative cone): the Hessian is `diag(0, I)`
//!    and the data enter the constraints, not a Gram matrix, so nothing is squared (the
//!    normal-equation form `1/2 u^T R^T R u - c^T R u` squares the condition number).
//! 3. Polish: the coefficients Clarabel puts on their bound are fixed at zero and the others
//!    are re-solved by plain least squares ([`least_squares`]), which also gives their standard
//!    errors; the polish is kept only if it stays feasible.
//! 4. The KKT conditions are checked on the original, uncompressed problem: with the gradient
//!    `g = Phi^T (Phi theta - y)`, scaled to `g_j / (|Phi_j| |y|)`: `theta_j >= 0`, `g_j >= 0`,
//!    `theta_j g_j = 0` on the mask, `g_j = 0` off it.

use crate::error::FitError;
use crate::least_squares::{least_squares, LsSettings};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use faer::{Mat, MatRef};
use serde::{Deserialize, Serialize};

/// How the sign-constrained solve ended (an algorithmic outcome, not an error).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NnlsStatus {
    /// Clarabel converged to its tolerances.
    Solved,
    /// Clarabel converged to its reduced tolerances.
    AlmostSolved,
    /// Clarabel hit its iteration limit; the best iterate is returned.
    MaxIterations,
    /// Clarabel failed numerically; the best iterate is returned.
    NumericalError,
}

/// The KKT residuals of a sign-constrained least-squares solution (dimensionless).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Kkt {
    /// Largest violation of `theta_j >= 0` (scaled coefficients).
    pub primal: f64,
    /// Largest violation of `g_j >= 0` on the mask and of `g_j = 0` off it.
    pub dual: f64,
    /// Largest `|theta_j g_j|` on the mask (scaled).
    pub complementarity: f64,
}

impl Kkt {
    /// All three residuals below `tol`.
    pub fn satisfied(&self, tol: f64) -> bool {
        self.primal <= tol && self.dual <= tol && self.complementarity <= tol
    }
}

/// A sign-constrained least-squares solution.
#[derive(Clone, Debug)]
pub struct Nnls {
    /// Coefficients.
    pub theta: Vec<f64>,
    /// Standard errors of the coefficients off their bound (NaN for those at zero).
    pub std_errors: Vec<f64>,
    /// Fitted values `Phi theta`.
    pub fitted: Vec<f64>,
    /// Residuals `y - Phi theta`.
    pub residuals: Vec<f64>,
    /// `true` for a constrained coefficient held at zero.
    pub at_bound: Vec<bool>,
    /// Clarabel's outcome.
    pub status: NnlsStatus,
    /// Clarabel iterations.
    pub iterations: u32,
    /// KKT residuals on the original problem.
    pub kkt: Kkt,
}

/// Settings of [`nnls`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NnlsSettings {
    /// Clarabel gap and feasibility tolerance: 1e-10 (Clarabel's default 1e-8 tightened; the
    /// compressed problem is small and well scaled, so it converges there in a few more steps).
    pub tolerance: f64,
    /// Clarabel iteration limit: 200 (Clarabel's default).
    pub max_iter: u32,
}

impl Default for NnlsSettings {
    fn default() -> Self {
        NnlsSettings {
            tolerance: 1e-10,
            max_iter: 200,
        }
    }
}

/// Solves `min ||Phi theta - y||` subject to `theta_j >= 0` where `nonnegative[j]` (module docs).
pub fn nnls(
    phi: MatRef<'_, f64>,
    y: &[f64],
    nonnegative: &[bool],
    settings: &NnlsSettings,
) -> Result<Nnls, FitError> {
    let (n, p) = (phi.nrows(), phi.ncols());
    if nonnegative.len() != p {
        return Err(FitError::LengthMismatch {
            what: "nonnegative mask",
            expected: p,
            found: nonnegative.len(),
        });
    }
    // The unconstrained solve validates the data, and is the answer when it is feasible.
    let free = least_squares(phi, y, None, &LsSettings::default())?;
    let scales: Vec<f64> = (0..p).map(|j| phi.col(j).norm_l2()).collect();
    if free
        .theta
        .iter()
        .zip(nonnegative)
        .all(|(t, &nn)| !nn || *t >= 0.0)
    {
        let kkt = kkt(phi, y, &free.theta, nonnegative, &scales);
        return Ok(Nnls {
            at_bound: vec![false; p],
            theta: free.theta,
            std_errors: free.std_errors,
            fitted: free.fitted,
            residuals: free.residuals,
            status: NnlsStatus::Solved,
            iterations: 0,
            kkt,
        });
    }
    // Compress: QR of [Phi_s | y].
    let aug = Mat::<f64>::from_fn(
        n,
        p + 1,
        |i, j| {
            if j < p {
                phi[(i, j)] / scales[j]
            } else {
                y[i]
            }
        },
    );
    let qr = aug.qr();
    let r = qr.thin_R();
    let k = r.nrows().min(p);
    let masked: Vec<usize> = (0..p).filter(|&j| nonnegative[j]).collect();
    let m = masked.len();
    // Variables [u (p); e (k)]; rows: k equalities, m sign constraints.
    let mut a_rows = vec![vec![0.0; p + k]; k + m];
    for (i, row) in a_rows.iter_mut().take(k).enumerate() {
        for (j, v) in row.iter_mut().take(p).enumerate() {
            *v = if j >= i { r[(i, j)] } else { 0.0 };
        }
        row[p + i] = -1.0;
    }
    for (row, &j) in a_rows[k..].iter_mut().zip(&masked) {
        row[j] = -1.0;
    }
    let b: Vec<f64> = (0..k)
        .map(|i| r[(i, p)])
        .chain(std::iter::repeat_n(0.0, m))
        .collect();
    let mut p_rows = vec![vec![0.0; p + k]; p + k];
    for (i, row) in p_rows.iter_mut().enumerate().skip(p) {
        row[i] = 1.0;
    }
    let a_mat = CscMatrix::from(&a_rows);
    let p_mat = CscMatrix::from(&p_rows);
    let q = vec![0.0; p + k];
    let cones = [
        SupportedConeT::ZeroConeT(k),
        SupportedConeT::NonnegativeConeT(m),
    ];
    let clarabel_settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(settings.max_iter)
        .tol_gap_abs(settings.tolerance)
        .tol_gap_rel(settings.tolerance)
        .tol_feas(settings.tolerance)
        .build()
        .map_err(|e| FitError::InvalidSetting {
            field: "nnls",
            reason: e.to_string(),
        })?;
    let mut solver = DefaultSolver::new(&p_mat, &q, &a_mat, &b, &cones, clarabel_settings)
        .map_err(|e| FitError::InvalidSetting {
            field: "nnls",
            reason: e.to_string(),
        })?;
    solver.solve();
    let sol = &solver.solution;
    let status = match sol.status {
        SolverStatus::Solved => NnlsStatus::Solved,
        SolverStatus::AlmostSolved => NnlsStatus::AlmostSolved,
        SolverStatus::MaxIterations | SolverStatus::MaxTime => NnlsStatus::MaxIterations,
        _ => NnlsStatus::NumericalError,
    };
    let u: Vec<f64> = (0..p)
        .map(|j| {
            let v = sol.x[j];
            if v.is_finite() {
                if nonnegative[j] {
                    v.max(0.0)
                } else {
                    v
                }
            } else {
                0.0
            }
        })
        .collect();
    // Bound detection relative to the largest scaled coefficient.
    let umax = u
        .iter()
        .fold(0.0f64, |a, v| a.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let at_bound: Vec<bool> = (0..p)
        .map(|j| nonnegative[j] && u[j] <= 1e-7 * umax)
        .collect();
    let clarabel_theta: Vec<f64> = u.iter().zip(&scales).map(|(v, s)| v / s).collect();
    let mut best = (clarabel_theta, vec![f64::NAN; p]);
    let keep: Vec<usize> = (0..p).filter(|&j| !at_bound[j]).collect();
    if !keep.is_empty() {
        let sub = Mat::<f64>::from_fn(n, keep.len(), |i, c| phi[(i, keep[c])]);
        if let Ok(polished) = least_squares(sub.as_ref(), y, None, &LsSettings::default()) {
            let feasible = keep
                .iter()
                .zip(&polished.theta)
                .all(|(&j, t)| !nonnegative[j] || *t >= 0.0);
            if feasible {
                let mut theta = vec![0.0; p];
                let mut se = vec![f64::NAN; p];
                for (c, &j) in keep.iter().enumerate() {
                    theta[j] = polished.theta[c];
                    se[j] = polished.std_errors[c];
                }
                let polished_kkt = kkt(phi, y, &theta, nonnegative, &scales);
                let raw_kkt = kkt(phi, y, &best.0, nonnegative, &scales);
                if polished_kkt.dual <= raw_kkt.dual.max(1e-9) {
                    best = (theta, se);
                }
            }
        }
    }
    let (theta, std_errors) = best;
    let fitted: Vec<f64> = (0..n)
        .map(|i| (0..p).map(|j| phi[(i, j)] * theta[j]).sum())
        .collect();
    let residuals = y.iter().zip(&fitted).map(|(a, b)| a - b).collect();
    let kkt = kkt(phi, y, &theta, nonnegative, &scales);
    Ok(Nnls {
        theta,
        std_errors,
        fitted,
        residuals,
        at_bound,
        status,
        iterations: sol.iterations,
        kkt,
    })
}

/// KKT residuals of `theta` on the original problem (module docs, item 4).
pub fn kkt(
    phi: MatRef<'_, f64>,
    y: &[f64],
    theta: &[f64],
    nonnegative: &[bool],
    scales: &[f64],
) -> Kkt {
    let (n, p) = (phi.nrows(), phi.ncols());
    let ynorm = y
        .iter()
        .map(|v| v * v)
        .sum::<f64>()
        .sqrt()
        .max(f64::MIN_POSITIVE);
    let mut r = vec![0.0; n];
    for (i, ri) in r.iter_mut().enumerate() {
        *ri = (0..p).map(|j| phi[(i, j)] * theta[j]).sum::<f64>() - y[i];
    }
    let mut out = Kkt {
        primal: 0.0,
        dual: 0.0,
        complementarity: 0.0,
    };
    let umax = theta
        .iter()
        .zip(scales)
        .fold(0.0f64, |a, (t, s)| a.max((t * s).abs()))
        .max(ynorm);
    for j in 0..p {
        let g = (0..n).map(|i| phi[(i, j)] * r[i]).sum::<f64>() / (scales[j] * ynorm);
        let u = theta[j] * scales[j] / umax;
        if nonnegative[j] {
            out.primal = out.primal.max(-u);
            out.dual = out.dual.max(-g);
            out.complementarity = out.complementarity.max((u * g).abs());
        } else {
            out.dual = out.dual.max(g.abs());
        }
    }
    out
}
