//! CARE by the matrix sign function of the Hamiltonian (Roberts 1971, Denman-Beavers 1976).

use nalgebra::DMatrix;

use super::problem::Problem;
use super::{CareMethod, CareSolution};
use crate::util::converged;
use crate::RiccatiError;

/// Iteration cap of the Newton sign iteration (scaled Newton needs ~10 for sane problems).
const MAX_ITERATIONS: usize = 100;
/// Relative-change tolerance of the sign iteration.
const TOL: f64 = 1e-14;
/// Below this reciprocal condition number of `[W12; W22 + I]` the stable subspace is taken
/// not to be a graph `[I; P]` (unstabilisable pair or imaginary-axis eigenvalues).
const RCOND_MIN: f64 = 1e-10;
/// Once the relative change drops below this, determinant scaling is switched off so the
/// iteration converges quadratically.
const SCALING_OFF: f64 = 1e-2;

/// Solves the CARE via the matrix sign function of its Hamiltonian.
///
/// With `Ã = A - B R⁻¹ N'`, `Q̃ = Q - N R⁻¹ N'` and `G = B R⁻¹ B'`, forms the Hamiltonian
/// `H = [[Ã, -G], [-Q̃, -Ã']]` and computes `W = sign(H)` by the Newton iteration
/// `Z ← (c Z + (c Z)⁻¹)/2`, `Z₀ = H`, with determinant scaling `c = |det Z|^(-1/2n)` (switched
/// off near convergence); the iteration is run on the symmetric `J Z` so that every iterate stays
/// exactly Hamiltonian. The stable invariant subspace is `ker(W + I) = range [I; P]`, so `P`
/// is the least-squares solution of `[W12; W22 + I] P = -[W11 + I; W21]`, then symmetrised.
/// `iterations` counts Newton sign steps. Accuracy is typically `1e-12`–`1e-10` relative;
/// [`care`](crate::care) adds Newton-Kleinman refinement.
///
/// # Errors
/// Input errors as in [`care`](crate::care); [`RiccatiError::NotStabilisable`] if an iterate is
/// singular or the iteration does not settle (Hamiltonian eigenvalues on or near the imaginary
/// axis), if the subspace is not a graph (unstabilisable pair), or if `A - BK` is not Hurwitz.
pub fn care_sign_function(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: Option<&DMatrix<f64>>,
) -> Result<CareSolution, RiccatiError> {
    solve(&Problem::new(a, b, q, r, n)?)
}

/// The sign-function solve on a validated problem.
pub(crate) fn solve(prob: &Problem) -> Result<CareSolution, RiccatiError> {
    let n = prob.nstates();
    if n == 0 {
        return prob.finish(DMatrix::zeros(0, 0), 0, CareMethod::SignFunction);
    }
    let (w, iterations) = sign(&hamiltonian(prob))?;
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&w.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(w.view((n, n), (n, n)) + &eye));
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(w.view((0, 0), (n, n)) + &eye)));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-w.view((n, 0), (n, n))));
    let svd = lhs.svd(true, true);
    let smax = svd.singular_values.max();
    let smin = svd.singular_values.min();
    if smax.is_nan() || smax <= 0.0 || smin < RCOND_MIN * smax {
        return Err(RiccatiError::NotStabilisable);
    }
    let p = svd
        .solve(&rhs, 0.0)
        .map_err(|_| RiccatiError::NotStabilisable)?;
    let p = (&p + p.transpose()) * 0.5;
    prob.finish(p, iterations, CareMethod::SignFunction)
}

/// `H = [[Ã, -G], [-Q̃, -Ã']]`.
fn hamiltonian(prob: &Problem) -> DMatrix<f64> {
    let n = prob.nstates();
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(&prob.a_t);
    h.view_mut((0, n), (n, n)).copy_from(&(-&prob.g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-&prob.q_t));
    h.view_mut((n, n), (n, n))
        .copy_from(&(-prob.a_t.transpose()));
    h
}

/// `J = [[0, I], [-I, 0]]` of size `2n`.
fn symplectic_j(n: usize) -> DMatrix<f64> {
    let mut j = DMatrix::<f64>::zeros(2 * n, 2 * n);
    for i in 0..n {
        j[(i, n + i)] = 1.0;
        j[(n + i, i)] = -1.0;
    }
    j
}

/// Scaled Newton iteration for `sign(h)`; returns the sign and the number of steps.
///
/// `h` is Hamiltonian (`J h` symmetric) and so is every iterate, so the iteration runs on the
/// symmetric `Y = J Z`: `Y ← (c Y + J Y⁻¹ J / c)/2`, symmetrised each step (structure
/// preservation improves accuracy); `det Z = det Y` and `Z = -J Y`.
fn sign(h: &DMatrix<f64>) -> Result<(DMatrix<f64>, usize), RiccatiError> {
    let dim = h.nrows();
    let j = symplectic_j(dim / 2);
    let mut y = &j * h;
    y = (&y + y.transpose()) * 0.5;
    let mut scaling = true;
    let mut previous_change = f64::INFINITY;
    let mut change = f64::INFINITY;
    for it in 1..=MAX_ITERATIONS {
        let lu = y.clone().lu();
        let c = if scaling {
            // |det Y|^(-1/dim) via log|det Y| = Σ log|U_ii| (avoids overflow).
            let logdet: f64 = lu.u().diagonal().iter().map(|u| u.abs().ln()).sum();
            let c = (-logdet / dim as f64).exp();
            if c.is_finite() && c > 0.0 {
                c
            } else {
                1.0
            }
        } else {
            1.0
        };
        let yinv = lu.try_inverse().ok_or(RiccatiError::NotStabilisable)?;
        let ynew = (&y * c + &j * yinv * &j / c) * 0.5;
        let ynew = (&ynew + ynew.transpose()) * 0.5;
        if ynew.iter().any(|v| !v.is_finite()) {
            return Err(RiccatiError::NotStabilisable);
        }
        change = (&ynew - &y).norm() / ynew.norm();
        y = ynew;
        if change < SCALING_OFF {
            scaling = false;
        }
        if !scaling && converged(change, previous_change, TOL) {
            return Ok((-&j * y, it));
        }
        previous_change = change;
    }
    let z = -&j * y;
    // A sign iteration that does not settle means eigenvalues on or near the imaginary axis,
    // unless the iterate is already (nearly) an involution and only the tolerance was missed.
    let eye = DMatrix::<f64>::identity(z.nrows(), z.ncols());
    let involution_defect = (&z * &z - &eye).norm() / eye.norm();
    if involution_defect > 1e-6 {
        Err(RiccatiError::NotStabilisable)
    } else {
        Err(RiccatiError::NoConvergence {
            method: "sign function",
            iterations: MAX_ITERATIONS,
            residual: change,
        })
    }
}
