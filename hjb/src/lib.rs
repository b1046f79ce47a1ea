//! Riccati equations for the linear-quadratic part of HJB synthesis.
//!
//! This crate is the linear-quadratic foundation of power-series (Lukes) HJB synthesis: the
//! quadratic term of the value function and the linear term of the feedback are given by the
//! continuous algebraic Riccati equation (CARE). Only the CARE and the Lyapunov equation are
//! implemented so far.
//!
//! # Cost and equation convention
//!
//! For the dynamics `x' = A x + B u` (`A` is `n×n`, `B` is `n×m`) the cost is
//!
//! ```text
//! J = 1/2 ∫₀^∞ ( x'Q x + 2 x'N u + u'R u ) dt
//! ```
//!
//! with `Q` (`n×n`) symmetric, `R` (`m×m`) symmetric positive definite and an optional cross
//! weight `N` (`n×m`). The single factor `1/2` multiplies the whole integrand, and the cross
//! term enters as `2 x'N u` **inside** it, so `N` appears undoubled in the equation below.
//! (Published tools differ: some write the cost without the `1/2`, some write the cross term
//! as `x'N u`, which halves `N`. With this convention the equation and gain agree with
//! MATLAB's `care`/`lqr` and SciPy's `solve_continuous_are(a, b, q, r, s=N)`.) The optimal
//! value is `V(x) = 1/2 x'P x` where `P` is the stabilising solution of
//!
//! ```text
//! A'P + P A - (P B + N) R⁻¹ (B'P + N') + Q = 0,
//! ```
//!
//! and the optimal feedback is `u = -K x` with `K = R⁻¹ (B'P + N')`. "Stabilising" means
//! that `A - B K` is Hurwitz (all eigenvalues in the open left half plane); it exists and is
//! unique when `(A, B)` is stabilisable and the Hamiltonian matrix has no eigenvalues on the
//! imaginary axis (e.g. `Q - N R⁻¹ N' ⪰ 0` with the corresponding observability condition).
//!
//! The cross term is removed by the standard transformation
//! `Ã = A - B R⁻¹ N'`, `Q̃ = Q - N R⁻¹ N'`: `P` solves the CARE of `(Ã, B, Q̃, R)` without cross
//! term, and `K = K̃ + R⁻¹ N'`.
//!
//! # Methods
//!
//! * [`care_sign_function`]: the matrix sign function of the Hamiltonian
//!   `H = [[Ã, -B R⁻¹ B'], [-Q̃, -Ã']]`, computed by the Newton iteration
//!   `Z ← (c Z + (c Z)⁻¹) / 2` with determinant scaling `c = |det Z|^(-1/2n)`
//!   (J. D. Roberts, "Linear model reduction and solution of the algebraic Riccati equation by
//!   use of the sign function", 1971, reprinted Int. J. Control 32 (1980); E. D. Denman and
//!   A. N. Beavers, "The matrix sign function and computations in systems", Appl. Math.
//!   Comput. 2 (1976); scaling after R. Byers, Linear Algebra Appl. 85 (1987)). `P` is read off
//!   the stable invariant subspace `ker(sign H + I) = range [I; P]` by a least-squares solve.
//! * [`care_newton_kleinman`]: Newton's method on the CARE from a stabilising gain `K₀`; each
//!   step solves one [`lyapunov`] equation (D. L. Kleinman, "On an iterative technique for
//!   Riccati equation computations", IEEE Trans. Autom. Control 13 (1968)). Every iterate is
//!   stabilising and the convergence is quadratic.
//! * [`care`]: the sign function followed by Newton-Kleinman refinement started from its gain;
//!   this is the recommended entry point.
//!
//! # Example
//!
//! The double integrator with `Q = I`, `R = 1` has `P = [[√3, 1], [1, √3]]`, `K = [1, √3]`:
//!
//! ```
//! use nalgebra::{dmatrix, DMatrix};
//! use pamkit_hjb::care;
//!
//! let a = dmatrix![0.0, 1.0; 0.0, 0.0];
//! let b = dmatrix![0.0; 1.0];
//! let sol = care(&a, &b, &DMatrix::identity(2, 2), &dmatrix![1.0], None).unwrap();
//! let s3 = 3f64.sqrt();
//! assert!((&sol.p - dmatrix![s3, 1.0; 1.0, s3]).norm() < 1e-12);
//! assert!((&sol.k - dmatrix![1.0, s3]).norm() < 1e-12);
//! assert!(sol.residual < 1e-12 && sol.closed_loop_spectral_abscissa < 0.0);
//! ```
//!
//! # Input checking
//!
//! All entry points check dimensions, finiteness, symmetry of `Q` and `R` (relative tolerance
//! `1e-12` in the Frobenius norm; accepted matrices are then symmetrised as `(M + M')/2`) and
//! positive definiteness of `R` (Cholesky). Errors ([`RiccatiError`]) name the offending matrix.

#![warn(missing_docs)]

mod error;
mod lyapunov;
mod riccati;
mod util;

pub use error::RiccatiError;
pub use lyapunov::lyapunov;
pub use riccati::{care, care_newton_kleinman, care_sign_function, CareMethod, CareSolution};
