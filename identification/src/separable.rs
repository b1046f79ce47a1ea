//! Separable nonlinear least squares with one nonlinear parameter: `y ≈ G(beta) c`, linear in
//! the `q` coefficients `c` for fixed `beta`, with `beta` in an open interval `(lo, hi)`.
//!
//! Variable projection (Golub and Pereyra, SIAM J. Numer. Anal. 10, 1973) reduced to one
//! dimension: for each trial `beta` the coefficients are the linear least-squares solution
//! ([`least_squares`], QR of the column-scaled `G(beta)`) and the projected residual
//! `S(beta) = ||y - G(beta) c(beta)||^2` is searched over `beta`:
//!
//! 1. a grid of `grid_points` cell centres over `(lo, hi)` (guards against local minima);
//! 2. golden-section refinement (argmin's [`GoldenSectionSearch`], started at the best grid
//!    point) on the two cells around it, until the bracket is at most `tolerance (hi - lo)`
//!    wide. argmin's stopping rule is relative to the iterates' magnitude,
//!    `x3 - x0 <= tol (|x1| + |x2|)`; the search runs in `s = 1 + (beta - a) / (b - a)` on the
//!    bracket `[a, b]`, where `|x1| + |x2|` lies in `[2, 4]`, with `tol` a quarter of the
//!    relative target width, so the final bracket is between half and all of it.
//!
//! Uncertainty: the Jacobian of the full model in `(c, beta)` at the solution is
//! `J = [G | (dG/dbeta) c]`; `Cov = sigma^2 (J^T J)^-1` with `sigma^2 = S / (N - q - 1)`. It is
//! obtained as the least-squares regression of the residual on `J` (at the minimum the
//! residual is orthogonal to `J`, so that regression returns the same residual and its
//! covariance is exactly this).

use crate::error::FitError;
use crate::gauss_newton::argmin_failure;
use crate::least_squares::{least_squares, LeastSquares, LsSettings};
use crate::metrics::FitMetrics;
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::goldensectionsearch::GoldenSectionSearch;
use faer::{Mat, MatRef};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;

/// Settings of [`fit_separable`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SeparableSettings {
    /// Grid cells over `(lo, hi)` before the refinement: 64 (resolves minima wider than 1/32
    /// of the interval; a coarse search is cheap next to one pass over a long log).
    pub grid_points: usize,
    /// Final bracket width relative to `hi - lo`: 1e-10 (well below any standard error the
    /// fitted parameter can have, above the square-root-of-epsilon limit of a 1-D minimum).
    pub tolerance: f64,
}

impl Default for SeparableSettings {
    fn default() -> Self {
        SeparableSettings {
            grid_points: 64,
            tolerance: 1e-10,
        }
    }
}

/// Where the minimum was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SeparableStatus {
    /// An interior minimum, refined to the tolerance.
    Converged,
    /// The best grid point is a first or last cell: the minimum may lie at (or beyond) the
    /// interval's end; the returned `beta` is the best point found.
    AtBound,
}

/// A separable fit.
#[derive(Clone, Debug)]
pub struct SeparableFit {
    /// The linear coefficients `c`.
    pub linear: Vec<f64>,
    /// The nonlinear parameter `beta`.
    pub beta: f64,
    /// `theta = [c..., beta]` with standard errors and covariance from the full Jacobian;
    /// `fitted`/`residuals` are those of the model `G(beta) c`.
    pub ls: LeastSquares,
    /// Metrics of `G(beta) c` against `y`.
    pub metrics: FitMetrics,
    /// Where the minimum was found.
    pub status: SeparableStatus,
    /// Evaluations of `S(beta)`.
    pub evaluations: usize,
    /// argmin's termination reason of the golden-section refinement, as it words it
    /// (`"Solver converged"` or `"Maximum number of iterations reached"`).
    pub termination: String,
}

/// Golden-section iterations at most: 200 (each shrinks the bracket by 0.618, so 200 reach
/// 1e-41 of it, far below any tolerance the settings accept).
const GOLDEN_ITERATIONS: u64 = 200;

/// `S` on the bracket `[a, a + width]` in the coordinate `s = 1 + (beta - a) / width` (module
/// docs); a `beta` where the least squares fail costs infinity.
struct Refinement<F> {
    sse: RefCell<F>,
    a: f64,
    width: f64,
}

impl<F: FnMut(f64) -> Result<f64, FitError>> CostFunction for Refinement<F> {
    type Param = f64;
    type Output = f64;

    fn cost(&self, s: &f64) -> Result<f64, argmin::core::Error> {
        let beta = self.a + (s - 1.0) * self.width;
        Ok((self.sse.borrow_mut())(beta).unwrap_or(f64::INFINITY))
    }
}

/// A column-major `n x q` slice as a matrix view.
fn as_mat(m: &[f64], n: usize, q: usize) -> MatRef<'_, f64> {
    MatRef::from_column_major_slice(m, n, q)
}

/// Fits `y ≈ G(beta) c` (module docs). `model(beta, g, dg)` fills the `N x q` matrices `G(beta)`
/// and `dG/dbeta`, column-major (`g[i + N j]` is sample `i`, column `j`), zeroed before each
/// call.
pub fn fit_separable<F>(
    y: &[f64],
    q: usize,
    bounds: (f64, f64),
    mut model: F,
    settings: &SeparableSettings,
) -> Result<SeparableFit, FitError>
where
    F: FnMut(f64, &mut [f64], &mut [f64]),
{
    let (lo, hi) = bounds;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(FitError::InvalidSetting {
            field: "bounds",
            reason: format!("need finite lo < hi, got ({lo}, {hi})"),
        });
    }
    if settings.grid_points < 3 || !(settings.tolerance > 0.0 && settings.tolerance < 1.0) {
        return Err(FitError::InvalidSetting {
            field: "separable settings",
            reason: "grid_points >= 3 and 0 < tolerance < 1".into(),
        });
    }
    let n = y.len();
    let ls_settings = LsSettings::default();
    let (mut g, mut dg) = (vec![0.0; n * q], vec![0.0; n * q]);
    let mut evaluations = 0;
    let mut sse = |beta: f64, g: &mut [f64], dg: &mut [f64]| -> Result<f64, FitError> {
        evaluations += 1;
        g.fill(0.0);
        dg.fill(0.0);
        model(beta, g, dg);
        let ls = least_squares(as_mat(g, n, q), y, None, &ls_settings)?;
        Ok(ls.residuals.iter().map(|r| r * r).sum())
    };
    let width = (hi - lo) / settings.grid_points as f64;
    let centre = |k: usize| lo + (k as f64 + 0.5) * width;
    let mut best = (0, f64::INFINITY);
    let mut first_error = None;
    for k in 0..settings.grid_points {
        match sse(centre(k), &mut g, &mut dg) {
            Ok(s) if s < best.1 => best = (k, s),
            Ok(_) => {}
            // A trial beta where G is rank deficient (no sample excites it) is skipped.
            Err(e) => first_error = first_error.or(Some(e)),
        }
    }
    if !best.1.is_finite() {
        return Err(first_error.unwrap_or(FitError::TooFewSamples {
            samples: n,
            unknowns: q + 1,
        }));
    }
    let k = best.0;
    let status = if k == 0 || k + 1 == settings.grid_points {
        SeparableStatus::AtBound
    } else {
        SeparableStatus::Converged
    };
    // Golden section on [centre(k-1), centre(k+1)] (clamped into the open interval).
    let (a, b) = (
        (centre(k) - width).max(lo + 0.5 * width * settings.tolerance),
        (centre(k) + width).min(hi - 0.5 * width * settings.tolerance),
    );
    let relative_width = settings.tolerance * (hi - lo) / (b - a);
    let golden = GoldenSectionSearch::new(1.0, 2.0)
        .and_then(|g| g.with_tolerance(0.25 * relative_width))
        .map_err(argmin_failure("separable settings"))?;
    let refinement = Refinement {
        sse: RefCell::new(|beta: f64| sse(beta, &mut g, &mut dg)),
        a,
        width: b - a,
    };
    let run = Executor::new(refinement, golden)
        .configure(|st| {
            // The golden point 1 + (1 - ratio): argmin then places its second point at
            // 1 + ratio, the classical symmetric start.
            st.param(2.0 - (5f64.sqrt() - 1.0) / 2.0)
                .max_iters(GOLDEN_ITERATIONS)
        })
        .run()
        .map_err(argmin_failure("golden section"))?;
    let state = run.state();
    let termination = state
        .get_termination_reason()
        .map_or("undefined", |r| r.text())
        .to_string();
    let refined = state.get_best_param().map(|s| a + (s - 1.0) * (b - a));
    let beta = match refined {
        Some(beta) if state.get_best_cost() <= best.1 => beta,
        _ => centre(k),
    };
    drop(run);
    g.fill(0.0);
    dg.fill(0.0);
    model(beta, &mut g, &mut dg);
    let inner = least_squares(as_mat(&g, n, q), y, None, &ls_settings)?;
    let c = inner.theta.clone();
    let jac = Mat::<f64>::from_fn(n, q + 1, |i, j| {
        if j < q {
            g[i + n * j]
        } else {
            (0..q).map(|l| dg[i + n * l] * c[l]).sum()
        }
    });
    let mut ls = least_squares(jac.as_ref(), &inner.residuals, None, &ls_settings)?;
    ls.theta = c.iter().copied().chain([beta]).collect();
    ls.fitted = inner.fitted;
    ls.residuals = inner.residuals;
    let metrics = FitMetrics::compute(y, &ls.fitted)?;
    Ok(SeparableFit {
        linear: c,
        beta,
        ls,
        metrics,
        status,
        evaluations,
        termination,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y = c exp(-beta x): G = exp(-beta x), dG/dbeta = -x exp(-beta x).
    fn exponential(x: &[f64]) -> impl FnMut(f64, &mut [f64], &mut [f64]) + '_ {
        move |beta, g, dg| {
            for (i, &xi) in x.iter().enumerate() {
                g[i] = (-beta * xi).exp();
                dg[i] = -xi * g[i];
            }
        }
    }

    #[test]
    fn exact_data_give_the_parameters_back() {
        let x: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let y: Vec<f64> = x.iter().map(|v| 2.5 * (-0.7 * v).exp()).collect();
        let fit = fit_separable(&y, 1, (0.0, 5.0), exponential(&x), &Default::default()).unwrap();
        assert!((fit.beta - 0.7).abs() < 1e-8, "{}", fit.beta);
        assert!((fit.linear[0] - 2.5).abs() < 1e-8);
        assert_eq!(fit.status, SeparableStatus::Converged);
        assert_eq!(fit.termination, "Solver converged");
    }

    #[test]
    fn standard_errors_match_the_linearised_closed_form() {
        // Perturbed data: the covariance must equal sigma^2 (J^T J)^-1 formed directly.
        let x: Vec<f64> = (0..40).map(|i| i as f64 * 0.1).collect();
        let y: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(i, v)| 2.0 * (-0.5 * v).exp() + 0.01 * ((i * 7919) % 13) as f64 / 13.0 - 0.005)
            .collect();
        let fit = fit_separable(&y, 1, (0.0, 3.0), exponential(&x), &Default::default()).unwrap();
        let (c, b) = (fit.linear[0], fit.beta);
        let (mut s11, mut s12, mut s22, mut sse) = (0.0, 0.0, 0.0, 0.0);
        for (xi, yi) in x.iter().zip(&y) {
            let e = (-b * xi).exp();
            let (j1, j2) = (e, -c * xi * e);
            s11 += j1 * j1;
            s12 += j1 * j2;
            s22 += j2 * j2;
            sse += (yi - c * e).powi(2);
        }
        let sigma2 = sse / 38.0;
        let det = s11 * s22 - s12 * s12;
        let (se_c, se_b) = ((sigma2 * s22 / det).sqrt(), (sigma2 * s11 / det).sqrt());
        assert!((fit.ls.std_errors[0] / se_c - 1.0).abs() < 1e-6);
        assert!((fit.ls.std_errors[1] / se_b - 1.0).abs() < 1e-6);
    }

    #[test]
    fn bad_bounds_are_errors_and_edge_minima_are_flagged() {
        let x = [0.0, 1.0, 2.0];
        let e = fit_separable(
            &[1.0; 3],
            1,
            (1.0, 1.0),
            exponential(&x),
            &Default::default(),
        );
        assert!(matches!(e, Err(FitError::InvalidSetting { .. })));
        // True beta = 0.7 outside (1, 2): the fit ends at the lower end.
        let y: Vec<f64> = x.iter().map(|v| (-0.7 * v).exp()).collect();
        let fit = fit_separable(&y, 1, (1.0, 2.0), exponential(&x), &Default::default()).unwrap();
        assert_eq!(fit.status, SeparableStatus::AtBound);
        assert!(fit.beta < 1.0 + 1e-3);
    }
}
