//! The continuous algebraic Riccati equation (CARE); see the crate docs for the convention.

mod newton_kleinman;
mod problem;
mod sign_function;

use nalgebra::DMatrix;

use crate::RiccatiError;

pub use newton_kleinman::care_newton_kleinman;
pub use sign_function::care_sign_function;

use problem::Problem;

/// Which algorithm produced a [`CareSolution`] (for [`care`], the last stage that ran).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CareMethod {
    /// Newton iteration for the matrix sign function of the Hamiltonian ([`care_sign_function`]).
    SignFunction,
    /// Kleinman's Newton iteration on the CARE ([`care_newton_kleinman`], or the refinement
    /// stage of [`care`]).
    NewtonKleinman,
}

/// The stabilising solution of the CARE together with diagnostics.
#[derive(Debug, Clone)]
pub struct CareSolution {
    /// The symmetric stabilising solution `P` (value function `V(x) = 1/2 x'P x`).
    pub p: DMatrix<f64>,
    /// The optimal gain `K = R⁻¹ (B'P + N')` (`m×n`), control `u = -K x`.
    pub k: DMatrix<f64>,
    /// Relative residual `‖A'P + PA - (PB + N)R⁻¹(B'P + N') + Q‖_F / max(1, ‖Q‖_F)`,
    /// evaluated on the returned `P` in the original (untransformed) form.
    pub residual: f64,
    /// `max Re λ(A - B K)`; negative for a stabilising solution.
    pub closed_loop_spectral_abscissa: f64,
    /// Iterations performed (for [`care`]: sign-function iterations plus Newton-Kleinman steps).
    pub iterations: usize,
    /// The algorithm that produced the solution.
    pub method: CareMethod,
}

/// Solves the CARE `A'P + PA - (PB + N)R⁻¹(B'P + N') + Q = 0` for its stabilising solution.
///
/// Runs [`care_sign_function`] and then refines with [`care_newton_kleinman`] started from the
/// sign-function gain; the reported `residual` is that of the final `P`, `method` is
/// [`CareMethod::NewtonKleinman`] and `iterations` counts both stages. `n` is the optional
/// cross weight `N` (`n×m`) of the cost `1/2 ∫ x'Qx + 2x'Nu + u'Ru dt`.
///
/// # Errors
/// Input errors ([`RiccatiError::DimensionMismatch`], [`RiccatiError::NonFinite`],
/// [`RiccatiError::NotSymmetric`], [`RiccatiError::RNotPositiveDefinite`]) and
/// [`RiccatiError::NotStabilisable`] when no stabilising solution exists (unstabilisable pair,
/// Hamiltonian eigenvalues on or near the imaginary axis), or [`RiccatiError::NoConvergence`].
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: Option<&DMatrix<f64>>,
) -> Result<CareSolution, RiccatiError> {
    let prob = Problem::new(a, b, q, r, n)?;
    let coarse = sign_function::solve(&prob)?;
    let mut refined = newton_kleinman::solve(&prob, &coarse.k)?;
    refined.iterations += coarse.iterations;
    // Refinement never makes things worse in exact arithmetic; guard against rounding anyway.
    if coarse.residual < refined.residual {
        let iterations = refined.iterations;
        refined = coarse;
        refined.iterations = iterations;
        refined.method = CareMethod::NewtonKleinman;
    }
    Ok(refined)
}
