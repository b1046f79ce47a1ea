//! Muscle volume characteristics `V(dl, p)` (contraction in m, gauge pressure in Pa).
//!
//! **Product form** (seed 001 eq. 2): `V = (sum_(j<=J) a_j dl^j)(sum_(k<=K) b_k p^k)`; the
//! product's scale is fixed by `b_0 = 1`. The model is separable nonlinear (bilinear in `a`
//! and `b`); it is fitted by Gauss-Newton with step halving ([`crate::gauss_newton`], an argmin
//! solver), each step a least-squares solve ([`least_squares`], QR of the column-scaled
//! Jacobian `[dl^j B(p) | A(dl) p^k]`), started from `b = 0` with `a` the least-squares fit of
//! `V` alone. The standard errors come from the Jacobian at the solution. Default `J = 3`,
//! `K = 1` (seed 001 eq. 2).
//!
//! **General bivariate**: `V = sum_(j<=J, k<=K) c_jk dl^j p^k`, linear ([`fit_polynomial`]).

use crate::error::FitError;
use crate::gauss_newton::{gauss_newton, Residuals, STALLED};
use crate::least_squares::{least_squares, LeastSquares, LsSettings};
use crate::metrics::FitMetrics;
use crate::polynomial::{check_columns, fit_polynomial, PolynomialFit};
use argmin::core::TerminationReason;
use faer::Mat;
use pamkit_poly::Poly;
use serde::{Deserialize, Serialize};

/// How the Gauss-Newton iteration ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GaussNewtonStatus {
    /// The relative step fell below the tolerance.
    Converged,
    /// The iteration limit was reached; the best iterate is returned.
    MaxIterations,
    /// No step halving reduced the residual (a stationary point to working precision).
    Stalled,
}

/// A fitted product-form volume characteristic.
#[derive(Clone, Debug)]
pub struct ProductVolumeFit {
    /// `a_0 .. a_J`.
    pub a: Vec<f64>,
    /// `b_0 = 1, b_1 .. b_K`.
    pub b: Vec<f64>,
    /// The expanded polynomial in `(dl_m, p_gauge_pa)`.
    pub poly: Poly,
    /// Least squares of the last Gauss-Newton step: covariance and standard errors of
    /// `[a_0..a_J, b_1..b_K]`.
    pub ls: LeastSquares,
    /// Metrics on the fitting samples.
    pub metrics: FitMetrics,
    /// How the iteration ended.
    pub status: GaussNewtonStatus,
    /// Gauss-Newton iterations taken.
    pub iterations: usize,
    /// argmin's termination reason, as it words it (`"Solver converged"`, `"Maximum number of
    /// iterations reached"`, or [`STALLED`]).
    pub termination: String,
}

fn horner(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &v| acc * x + v)
}

/// The product form on the samples: `theta = [a_0..a_J, b_1..b_K]`.
struct ProductVolume<'a> {
    dl_m: &'a [f64],
    p_gauge_pa: &'a [f64],
    volume_m3: &'a [f64],
    /// `J + 1`.
    na: usize,
    /// `K`.
    nb: usize,
}

impl ProductVolume<'_> {
    fn model(&self, t: &[f64], i: usize) -> f64 {
        let p = self.p_gauge_pa[i];
        horner(&t[..self.na], self.dl_m[i]) * (1.0 + p * horner(&t[self.na..], p))
    }
}

impl Residuals for ProductVolume<'_> {
    fn residuals(&self, t: &[f64]) -> Vec<f64> {
        (0..self.volume_m3.len())
            .map(|i| self.volume_m3[i] - self.model(t, i))
            .collect()
    }

    fn jacobian(&self, t: &[f64]) -> Mat<f64> {
        let na = self.na;
        Mat::<f64>::from_fn(self.volume_m3.len(), na + self.nb, |i, j| {
            let (dl, p) = (self.dl_m[i], self.p_gauge_pa[i]);
            if j < na {
                dl.powi(j as i32) * (1.0 + p * horner(&t[na..], p))
            } else {
                horner(&t[..na], dl) * p.powi((j - na + 1) as i32)
            }
        })
    }
}

/// Fits the product form (module docs) with `J = a_degree`, `K = b_degree`.
pub fn fit_volume_product(
    dl_m: &[f64],
    p_gauge_pa: &[f64],
    volume_m3: &[f64],
    a_degree: u32,
    b_degree: u32,
) -> Result<ProductVolumeFit, FitError> {
    let n = check_columns(&[dl_m, p_gauge_pa, volume_m3])?;
    let (na, nb) = (a_degree as usize + 1, b_degree as usize);
    let settings = LsSettings::default();
    let a0 = fit_polynomial(
        &[dl_m],
        volume_m3,
        &(0..=a_degree).map(|j| vec![j]).collect::<Vec<_>>(),
        &settings,
    )?;
    let mut theta0: Vec<f64> = a0.ls.theta.clone();
    theta0.extend(std::iter::repeat_n(0.0, nb));
    let problem = ProductVolume {
        dl_m,
        p_gauge_pa,
        volume_m3,
        na,
        nb,
    };
    // Gauss-Newton: 100 iterations and a 1e-12 relative step are far beyond what a bilinear
    // model needs (it converges in a handful of steps from the b = 0 start).
    let run = gauss_newton(&problem, theta0, 100, 1e-12)?;
    let status = match &run.termination {
        TerminationReason::SolverConverged => GaussNewtonStatus::Converged,
        TerminationReason::SolverExit(why) if why == STALLED => GaussNewtonStatus::Stalled,
        _ => GaussNewtonStatus::MaxIterations,
    };
    let theta = run.theta;
    // Covariance from the Jacobian at the solution.
    let r = problem.residuals(&theta);
    let mut ls = least_squares(problem.jacobian(&theta).as_ref(), &r, None, &settings)?;
    ls.theta.clone_from(&theta);
    ls.fitted = (0..n).map(|i| problem.model(&theta, i)).collect();
    ls.residuals = r;
    let a = theta[..na].to_vec();
    let b: Vec<f64> = std::iter::once(1.0)
        .chain(theta[na..].iter().copied())
        .collect();
    let terms = (0..na).flat_map(|j| {
        let a = &a;
        b.iter()
            .enumerate()
            .map(move |(k, bk)| (vec![j as u32, k as u32], a[j] * bk))
    });
    let poly = Poly::from_terms(2, terms.collect::<Vec<_>>())?;
    let metrics = FitMetrics::compute(volume_m3, &ls.fitted)?;
    Ok(ProductVolumeFit {
        a,
        b,
        poly,
        ls,
        metrics,
        status,
        iterations: run.iterations,
        termination: run.termination.text().to_string(),
    })
}

/// Fits the general bivariate polynomial `sum_(j<=J, k<=K) c_jk dl^j p^k`.
pub fn fit_volume_bivariate(
    dl_m: &[f64],
    p_gauge_pa: &[f64],
    volume_m3: &[f64],
    dl_degree: u32,
    p_degree: u32,
) -> Result<PolynomialFit, FitError> {
    let basis: Vec<Vec<u32>> = (0..=p_degree)
        .flat_map(|k| (0..=dl_degree).map(move |j| vec![j, k]))
        .collect();
    fit_polynomial(
        &[dl_m, p_gauge_pa],
        volume_m3,
        &basis,
        &LsSettings::default(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn an_exact_product_is_recovered() {
        // V = (1e-4 + 2e-3 dl - 5e-2 dl^2)(1 + 2e-7 p) on a grid.
        let (mut dl, mut p, mut v) = (Vec::new(), Vec::new(), Vec::new());
        for i in 0..10 {
            for k in 0..6 {
                let (d, q) = (0.02 * i as f64, 1e5 * k as f64);
                dl.push(d);
                p.push(q);
                v.push((1e-4 + 2e-3 * d - 5e-2 * d * d) * (1.0 + 2e-7 * q));
            }
        }
        let fit = fit_volume_product(&dl, &p, &v, 2, 1).unwrap();
        assert_eq!(fit.status, GaussNewtonStatus::Converged);
        assert_eq!(fit.termination, "Solver converged");
        assert_relative_eq!(fit.a[0], 1e-4, max_relative = 1e-9);
        assert_relative_eq!(fit.a[2], -5e-2, max_relative = 1e-9);
        assert_relative_eq!(fit.b[1], 2e-7, max_relative = 1e-9);
        assert_relative_eq!(
            fit.poly.eval(&[0.1, 3e5]),
            v[5 * 6 + 3],
            max_relative = 1e-9
        );
    }
}
