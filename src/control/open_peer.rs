//! OpEn PANOC as a benchmark peer for pamkit's NMPC.
//!
//! PANOC minimises a smooth cost over a set that is easy to project onto: each iteration
//! takes a projected-gradient (forward-backward) step and blends it, by a line search on
//! the forward-backward envelope, with an L-BFGS quasi-Newton step, so it needs only the
//! cost, its gradient and the projection. Here the set is the box `lo <= u <= hi` (OpEn's
//! `constraints::Rectangle`); `J(u)` and `∇J(u)` come from the caller's closures.
//!
//! The tolerance is OpEn's fixed-point-residual test: a solve stops once
//! `||u - Π(u - γ ∇J(u))||_2 < tolerance`, with `Π` the projection onto the box and `γ`
//! PANOC's step size (about 0.95 / L for a local Lipschitz estimate `L` of `∇J`). That is
//! `γ` times the fixed-point residual, not a gradient-norm tolerance.
//!
//! As OpEn intends, the `PANOCCache` (all work vectors and the L-BFGS memory) is built once
//! in [`OpenPeer::new`] and reused by every [`OpenPeer::solve`]; the optimiser is a cheap
//! wrapper around `&mut cache` built per solve.

use optimization_engine::constraints::Rectangle;
use optimization_engine::panoc::{PANOCCache, PANOCOptimizer};
use optimization_engine::{Problem, SolverError};

/// Settings of the OpEn PANOC peer, with documented defaults.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpenPeerSettings {
    /// Tolerance on OpEn's fixed-point residual `||u - Π(u - γ∇J(u))||_2`, see the module
    /// docs. Must be finite and positive. Default `1e-6`.
    pub tolerance: f64,
    /// Number of L-BFGS correction pairs kept. Must be at least 1. Default `10`.
    pub lbfgs_memory: usize,
    /// Maximum number of PANOC iterations per solve. Must be at least 1. Default `500`.
    pub max_iterations: usize,
}

impl Default for OpenPeerSettings {
    fn default() -> Self {
        OpenPeerSettings {
            tolerance: 1e-6,
            lbfgs_memory: 10,
            max_iterations: 500,
        }
    }
}

/// Outcome of one peer solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpenPeerOutcome {
    /// Whether OpEn reports convergence (residual below tolerance before the iteration cap).
    pub converged: bool,
    /// PANOC iterations taken (0 when the warm start already met the tolerance).
    pub iterations: usize,
    /// Cost `J` at the returned point.
    pub cost: f64,
    /// OpEn's fixed-point residual `||u_k - Π(u_k - γ∇J(u_k))||_2` of the iterate whose
    /// projected step is returned (the smallest seen). OpEn 0.12 always reports it, so it is
    /// never NaN here; NaN would mean "not reported".
    pub residual_norm: f64,
}

/// Errors from building or running the OpEn peer.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OpenPeerError {
    /// The decision vector has length 0.
    #[error("problem dimension is 0")]
    EmptyProblem,
    /// The bound vectors differ in length: `(lower.len(), upper.len())`.
    #[error("bound length mismatch: lower has {0} entries, upper has {1}")]
    BoundLengthMismatch(usize, usize),
    /// `(index, lower, upper)`: a bound is NaN, or the lower one is +inf, or the upper -inf.
    #[error("invalid bound at index {0}: lower {1}, upper {2} (NaN or wrong-signed infinity)")]
    InvalidBound(usize, f64, f64),
    /// `(index, lower, upper)` with `lower > upper`.
    #[error("lower bound exceeds upper bound at index {0}: {1} > {2}")]
    LowerAboveUpper(usize, f64, f64),
    /// `(field, reason)`: a settings field is out of range.
    #[error("invalid setting `{0}`: {1}")]
    InvalidSetting(&'static str, &'static str),
    /// `(expected, found)`: the warm start passed to `solve` has the wrong length.
    #[error("warm start has length {1}, the peer has dimension {0}")]
    WarmStartLength(usize, usize),
    /// The warm start holds a NaN or infinite entry at this index.
    #[error("warm start is not finite at index {0}")]
    NonFiniteWarmStart(usize),
    /// An error reported by OpEn, kept whole (`Cost`, `NotFiniteComputation`,
    /// `ProjectionFailed`, ...). A NaN or infinite value from the caller's cost or gradient
    /// is reported as `SolverError::NotFiniteComputation`.
    #[error("OpEn solver error: {0}")]
    Solver(#[from] SolverError),
}

/// OpEn PANOC with a cache built once for a fixed dimension and box.
#[derive(Debug)]
pub struct OpenPeer {
    cache: PANOCCache<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    settings: OpenPeerSettings,
}

impl OpenPeer {
    /// Validates the box and settings and builds OpEn's cache for dimension `lower.len()`.
    /// Infinite bounds (`-inf` below, `+inf` above) are allowed; NaN bounds are not.
    pub fn new(
        lower: Vec<f64>,
        upper: Vec<f64>,
        settings: OpenPeerSettings,
    ) -> Result<OpenPeer, OpenPeerError> {
        use OpenPeerError::*;
        if lower.len() != upper.len() {
            return Err(BoundLengthMismatch(lower.len(), upper.len()));
        }
        if lower.is_empty() {
            return Err(EmptyProblem);
        }
        for (i, (&lo, &hi)) in lower.iter().zip(&upper).enumerate() {
            if lo.is_nan() || hi.is_nan() || lo == f64::INFINITY || hi == f64::NEG_INFINITY {
                return Err(InvalidBound(i, lo, hi));
            }
            if lo > hi {
                return Err(LowerAboveUpper(i, lo, hi));
            }
        }
        if !(settings.tolerance.is_finite() && settings.tolerance > 0.0) {
            return Err(InvalidSetting("tolerance", "must be finite and > 0"));
        }
        if settings.lbfgs_memory == 0 {
            return Err(InvalidSetting("lbfgs_memory", "must be >= 1"));
        }
        if settings.max_iterations == 0 {
            return Err(InvalidSetting("max_iterations", "must be >= 1"));
        }
        let cache = PANOCCache::new(lower.len(), settings.tolerance, settings.lbfgs_memory);
        Ok(OpenPeer {
            cache,
            lower,
            upper,
            settings,
        })
    }

    /// Dimension `n` of the decision vector.
    pub fn dim(&self) -> usize {
        self.lower.len()
    }

    /// Solves from the warm start in `u` (overwritten with the solution, projected into the box first).
    ///
    /// `cost(u)` returns `J(u)`; `gradient(u, g)` writes `∇J(u)` into `g` (length `dim`).
    /// A NaN or infinite cost or gradient value stops the solve with
    /// `Solver(SolverError::NotFiniteComputation(_))`; on any error `u` holds an
    /// intermediate point. OpEn's initial Lipschitz estimate nudges the start by
    /// `h_i = max(1e-6 u_i, 1e-12)`, so an already optimal start comes back moved about that
    /// much (with 0 iterations).
    pub fn solve<F, G>(
        &mut self,
        u: &mut [f64],
        cost: F,
        gradient: G,
    ) -> Result<OpenPeerOutcome, OpenPeerError>
    where
        F: Fn(&[f64]) -> f64,
        G: Fn(&[f64], &mut [f64]),
    {
        if u.len() != self.dim() {
            return Err(OpenPeerError::WarmStartLength(self.dim(), u.len()));
        }
        if let Some(index) = u.iter().position(|x| !x.is_finite()) {
            return Err(OpenPeerError::NonFiniteWarmStart(index));
        }
        for ((x, &lo), &hi) in u.iter_mut().zip(&self.lower).zip(&self.upper) {
            *x = x.clamp(lo, hi);
        }
        // OpEn wants `Fn(&[f64], &mut f64) -> Result<(), SolverError>` and
        // `Fn(&[f64], &mut [f64]) -> Result<(), SolverError>`; adapt, and stop on non-finite
        // values here, before they reach OpEn's internals.
        let finite = |ok: bool, why| {
            ok.then_some(())
                .ok_or(SolverError::NotFiniteComputation(why))
        };
        let cost_fn = |x: &[f64], c: &mut f64| {
            *c = cost(x);
            finite(c.is_finite(), "cost returned a non-finite value")
        };
        let grad_fn = |x: &[f64], g: &mut [f64]| {
            gradient(x, g);
            let ok = g.iter().all(|v| v.is_finite());
            finite(ok, "gradient returned a non-finite value")
        };
        // None of these allocate (checked in the OpEn 0.12 source): Rectangle keeps two
        // slice references, Problem keeps the closures, PANOCOptimizer::new wraps them with
        // `&mut self.cache`. Inside `solve`, OpEn resets the cache in place, and only its
        // initial Lipschitz estimate allocates (one n-vector workspace in
        // `LipschitzEstimator::new`). The iterations themselves use only the cache.
        let rect = Rectangle::new(Some(&self.lower), Some(&self.upper));
        let problem = Problem::new(&rect, grad_fn, cost_fn);
        let mut optimizer = PANOCOptimizer::new(problem, &mut self.cache)
            .with_max_iter(self.settings.max_iterations);
        let status = optimizer.solve(u)?;
        Ok(OpenPeerOutcome {
            converged: status.has_converged(),
            iterations: status.iterations(),
            cost: status.cost_value(),
            residual_norm: status.norm_fpr(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    const A: [[f64; 3]; 4] = [[2., 0., 1.], [1., 3., 0.], [0., 1., 4.], [1., 1., 1.]];
    const B: [f64; 4] = [1.0, 2.0, 3.0, 4.0];

    fn resid(b: &[f64; 4], u: &[f64]) -> [f64; 4] {
        std::array::from_fn(|i| A[i].iter().zip(u).map(|(a, x)| a * x).sum::<f64>() - b[i])
    }

    fn ls_cost(b: &[f64; 4]) -> impl Fn(&[f64]) -> f64 + '_ {
        move |u| 0.5 * resid(b, u).iter().map(|r| r * r).sum::<f64>()
    }

    /// grad = A^T (A u - b)
    fn ls_grad(b: &[f64; 4]) -> impl Fn(&[f64], &mut [f64]) + '_ {
        move |u, g| {
            let r = resid(b, u);
            (0..3).for_each(|j| g[j] = (0..4).map(|i| A[i][j] * r[i]).sum());
        }
    }

    /// Unconstrained minimiser by Cramer's rule on the normal equations A^T A x = A^T b:
    /// `m(i, j)` is entry (i, j) of [A^T A | A^T b]; x_k = det(column k := rhs) / det.
    fn normal_solution(b: &[f64; 4]) -> [f64; 3] {
        let aug = |i: usize, j: usize| -> f64 {
            (0..4)
                .map(|k| A[k][i] * if j < 3 { A[k][j] } else { b[k] })
                .sum()
        };
        let det = |c: [usize; 3]| {
            let m = |i, j: usize| aug(i, c[j]);
            m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1))
                - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0))
                + m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0))
        };
        std::array::from_fn(|k| {
            let mut c = [0, 1, 2];
            c[k] = 3;
            det(c) / det([0, 1, 2])
        })
    }

    fn rosen(u: &[f64]) -> f64 {
        (1.0 - u[0]).powi(2) + 100.0 * (u[1] - u[0] * u[0]).powi(2)
    }

    fn rosen_grad(u: &[f64], g: &mut [f64]) {
        g[0] = -2.0 * (1.0 - u[0]) - 400.0 * u[0] * (u[1] - u[0] * u[0]);
        g[1] = 200.0 * (u[1] - u[0] * u[0]);
    }

    fn peer(lo: f64, hi: f64, n: usize) -> OpenPeer {
        OpenPeer::new(vec![lo; n], vec![hi; n], OpenPeerSettings::default()).unwrap()
    }

    #[test]
    fn interior_least_squares_matches_normal_equations_and_warm_start_is_free() {
        let (mut p, mut u) = (peer(-10.0, 10.0, 3), [0.0; 3]);
        let out = p.solve(&mut u, ls_cost(&B), ls_grad(&B)).unwrap();
        assert!(out.converged && out.residual_norm < 1e-6, "{out:?}");
        let x = normal_solution(&B);
        (0..3).for_each(|i| assert_abs_diff_eq!(u[i], x[i], epsilon = 1e-5));
        assert_abs_diff_eq!(out.cost, ls_cost(&B)(&u), epsilon = 1e-12);
        // Warm start from the solution: at most a couple of iterations, same point.
        let first = u;
        let out = p.solve(&mut u, ls_cost(&B), ls_grad(&B)).unwrap();
        assert!(out.converged && out.iterations <= 2, "warm: {out:?}");
        (0..3).for_each(|i| assert_abs_diff_eq!(u[i], first[i], epsilon = 1e-5));
    }

    #[test]
    fn cut_box_solution_satisfies_kkt() {
        let (lo, hi) = ([0.0, -1.0, 0.7], [0.4, 1.0, 1.0]);
        let mut p = OpenPeer::new(lo.to_vec(), hi.to_vec(), OpenPeerSettings::default()).unwrap();
        let mut u = [5.0, -5.0, 5.0]; // outside the box: projected first
        assert!(p.solve(&mut u, ls_cost(&B), ls_grad(&B)).unwrap().converged);
        let (mut g, tol) = ([0.0; 3], 1e-4);
        ls_grad(&B)(&u, &mut g);
        for i in 0..3 {
            assert!(lo[i] <= u[i] && u[i] <= hi[i]);
            let kkt = if u[i] == hi[i] {
                g[i] <= tol
            } else if u[i] == lo[i] {
                g[i] >= -tol
            } else {
                g[i].abs() < tol
            };
            assert!(kkt, "KKT fails at {i}: u={u:?} g={g:?}");
        }
        assert!(
            (0..3).any(|i| u[i] == lo[i] || u[i] == hi[i]),
            "no bound active: {u:?}"
        );
    }

    #[test]
    fn rosenbrock_reaches_one_one_and_cap_is_reported() {
        let (mut p, mut u) = (peer(-2.0, 2.0, 2), [-1.2, 1.0]);
        assert!(p.solve(&mut u, rosen, rosen_grad).unwrap().converged);
        assert_abs_diff_eq!(u[0], 1.0, epsilon = 1e-4);
        assert_abs_diff_eq!(u[1], 1.0, epsilon = 1e-4);
        let capped = OpenPeerSettings {
            max_iterations: 2,
            ..Default::default()
        };
        let mut p = OpenPeer::new(vec![-2.0; 2], vec![2.0; 2], capped).unwrap();
        let out = p.solve(&mut [-1.2, 1.0], rosen, rosen_grad).unwrap();
        assert!(!out.converged && out.iterations == 2, "capped: {out:?}");
    }

    #[test]
    fn hundred_shifting_solves_reuse_the_cache() {
        let (mut p, mut u) = (peer(-10.0, 10.0, 3), [0.0; 3]);
        for k in 0..100 {
            let t = 0.01 * k as f64;
            let b = [1.0 + t, 2.0 - t, 3.0 + 0.5 * t, 4.0 + 0.2 * t];
            let out = p.solve(&mut u, ls_cost(&b), ls_grad(&b)).unwrap();
            assert!(out.converged, "solve {k}: {out:?}");
            let x = normal_solution(&b);
            (0..3).for_each(|i| assert_abs_diff_eq!(u[i], x[i], epsilon = 1e-5));
        }
    }

    #[test]
    fn bad_input_is_reported() {
        use OpenPeerError::*;
        let s = OpenPeerSettings::default();
        let e = OpenPeer::new(vec![0.0; 4], vec![1.0, 1.0, -1.0, 1.0], s).unwrap_err();
        assert_eq!(e, LowerAboveUpper(2, 0.0, -1.0));
        assert!(e.to_string().contains("index 2"), "{e}");
        let e = OpenPeer::new(vec![0.0, f64::NAN], vec![1.0; 2], s).unwrap_err();
        assert!(matches!(e, InvalidBound(1, ..)), "{e}");
        let e = OpenPeer::new(vec![0.0; 3], vec![1.0; 2], s).unwrap_err();
        assert_eq!(e, BoundLengthMismatch(3, 2));
        assert_eq!(OpenPeer::new(vec![], vec![], s).unwrap_err(), EmptyProblem);
        let mut bad = [s; 4];
        (bad[0].tolerance, bad[1].tolerance) = (0.0, f64::NAN);
        (bad[2].lbfgs_memory, bad[3].max_iterations) = (0, 0);
        let fields = ["tolerance", "tolerance", "lbfgs_memory", "max_iterations"];
        for (b, field) in bad.into_iter().zip(fields) {
            let e = OpenPeer::new(vec![0.0; 2], vec![1.0; 2], b).unwrap_err();
            assert!(e.to_string().contains(field), "{e}");
        }
        let mut p = peer(-1.0, 1.0, 2);
        let e = p.solve(&mut [0.0; 3], rosen, rosen_grad).unwrap_err();
        assert_eq!(e, WarmStartLength(2, 3));
        let e = p.solve(&mut [0.0, f64::NAN], rosen, rosen_grad);
        assert_eq!(e, Err(NonFiniteWarmStart(1)));
    }

    #[test]
    fn nan_cost_or_gradient_is_an_error_not_a_panic() {
        use SolverError::NotFiniteComputation;
        let mut p = peer(-1.0, 1.0, 2);
        let not_finite =
            |r: &Result<_, _>| matches!(r, Err(OpenPeerError::Solver(NotFiniteComputation(_))));
        let r = p.solve(&mut [0.5, 0.5], |_| f64::NAN, rosen_grad);
        assert!(not_finite(&r), "{r:?}");
        let r = p.solve(&mut [0.5, 0.5], rosen, |_, g| g.fill(f64::NAN));
        assert!(not_finite(&r), "{r:?}");
        let r = p.solve(&mut [0.0, 0.0], rosen, rosen_grad); // still usable afterwards
        assert!(r.unwrap().converged);
    }
}
