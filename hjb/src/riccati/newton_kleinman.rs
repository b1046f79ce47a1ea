//! CARE by Kleinman's Newton iteration (Kleinman 1968).

use nalgebra::DMatrix;

use super::problem::Problem;
use super::{CareMethod, CareSolution};
use crate::lyapunov::lyapunov_unchecked;
use crate::util::{check_finite, check_shape, converged, spectral_abscissa};
use crate::RiccatiError;

/// Iteration cap (from a stabilising start Newton-Kleinman usually needs < 20 steps).
const MAX_ITERATIONS: usize = 100;
/// Relative-change tolerance `‖P_{k+1} - P_k‖_F ≤ TOL · max(1, ‖P_{k+1}‖_F)`.
const TOL: f64 = 1e-14;
/// A run that hits the iteration cap is still accepted if its relative residual is below this.
const ACCEPT_RESIDUAL: f64 = 1e-10;

/// Solves the CARE by Newton-Kleinman iteration from the stabilising gain `k0` (`m×n`).
///
/// In the cross-term-free form (`Ã = A - B R⁻¹ N'`, `Q̃ = Q - N R⁻¹ N'`, gain
/// `K̃ = K - R⁻¹ N'`) step `k` solves the [`lyapunov`](crate::lyapunov) equation
///
/// ```text
/// (Ã - B K̃_k)' P_k + P_k (Ã - B K̃_k) + Q̃ + K̃_k' R K̃_k = 0,   K̃_{k+1} = R⁻¹ B' P_k,
/// ```
///
/// equivalently `(A - B K_k)' P_k + P_k (A - B K_k) + Q - N K_k - K_k' N' + K_k' R K_k = 0` and
/// `K_{k+1} = R⁻¹ (B' P_k + N')`. Every `A - B K_k` is Hurwitz and `P_k` decreases
/// monotonically to the stabilising solution, quadratically near it. It stops when the relative
/// change of `P` is below `1e-14` or has stagnated at the rounding floor. `iterations` counts
/// Lyapunov solves. Each step costs one Kronecker Lyapunov solve (`O(n⁶)`), so this is meant
/// for `n ≤ 10`.
///
/// # Errors
/// Input errors as in [`care`](crate::care) (plus `k0` of the wrong shape or non-finite);
/// [`RiccatiError::NotStabilisable`] if `A - B k0` (or a later iterate) is not Hurwitz;
/// [`RiccatiError::NoConvergence`] if the cap of 100 steps is reached with a relative
/// residual above `1e-10`.
pub fn care_newton_kleinman(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: Option<&DMatrix<f64>>,
    k0: &DMatrix<f64>,
) -> Result<CareSolution, RiccatiError> {
    let prob = Problem::new(a, b, q, r, n)?;
    check_shape(
        k0,
        "k0",
        b.ncols(),
        a.nrows(),
        "k0 must have the shape of b'",
    )?;
    check_finite(k0, "k0")?;
    solve(&prob, k0)
}

/// The Newton-Kleinman iteration on a validated problem from the (original-form) gain `k0`.
pub(crate) fn solve(prob: &Problem, k0: &DMatrix<f64>) -> Result<CareSolution, RiccatiError> {
    let ns = prob.nstates();
    if ns == 0 {
        return prob.finish(DMatrix::zeros(0, 0), 0, CareMethod::NewtonKleinman);
    }
    let cross = prob.cross_gain();
    // Work with the transformed gain K̃ = K - R⁻¹N'; then A - BK = Ã - BK̃.
    let mut kt = k0 - &cross;
    let mut p_old: Option<DMatrix<f64>> = None;
    let mut previous_change = f64::INFINITY;
    for it in 1..=MAX_ITERATIONS {
        let acl = &prob.a_t - &prob.b * &kt;
        if spectral_abscissa(&acl) >= 0.0 {
            return Err(RiccatiError::NotStabilisable);
        }
        let rhs = &prob.q_t + kt.transpose() * &prob.r * &kt;
        let rhs = (&rhs + rhs.transpose()) * 0.5;
        let p = lyapunov_unchecked(&acl, &rhs)?;
        kt = prob.gain(&p) - &cross;
        if let Some(p_old) = p_old.as_ref() {
            let change = (&p - p_old).norm() / p.norm().max(1.0);
            if converged(change, previous_change, TOL) {
                return prob.finish(p, it, CareMethod::NewtonKleinman);
            }
            previous_change = change;
        }
        p_old = Some(p);
    }
    let p = p_old.expect("at least one iteration ran");
    let residual = prob.residual(&p);
    if residual <= ACCEPT_RESIDUAL {
        prob.finish(p, MAX_ITERATIONS, CareMethod::NewtonKleinman)
    } else {
        Err(RiccatiError::NoConvergence {
            method: "Newton-Kleinman",
            iterations: MAX_ITERATIONS,
            residual,
        })
    }
}
