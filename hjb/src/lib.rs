//! Riccati equations and power-series (Lukes) HJB synthesis for polynomial systems.
//!
//! The linear-quadratic part of the problem is the continuous algebraic Riccati equation
//! (CARE, [`care`]); the nonlinear feedback is Lukes' power series ([`synthesise`], seed 001
//! section 3, eq. 6-12); [`ScheduledTable`] holds one law per point of a 2-D grid of
//! scheduling variables (seed 001 section 3.1, eq. 13-15).
//!
//! # Power-series synthesis (seed 001 eq. 6-12; Lukes, SIAM J. Control 7 (1969))
//!
//! Problem ([`PolySystem`]): `x' = F(x, u) = A x + B u + f(x, u)` (eq. 6) with polynomial
//! `f` of degree `≥ 2`, and the running cost (eq. 8)
//!
//! ```text
//! L(x, u) = 1/2 x'Q x + x'N u + 1/2 u'R u + l(x, u),     J = ∫₀^∞ L dt,
//! ```
//!
//! `l` of degree `≥ 3`. This is the same convention as the CARE below: the `1/2` multiplies
//! the quadratic part, and the cross term is `x'N u` **outside** the `1/2` (equivalently
//! `2 x'N u` inside it). The value function `V` solves the HJB equation (eq. 9-12)
//!
//! ```text
//! H(x, u) = ∇V(x)·F(x, u) + L(x, u) = 0,     H_u = F_u(x, u)'∇V(x) + L_u(x, u) = 0.
//! ```
//!
//! Writing `V = V⁽²⁾ + V⁽³⁾ + …` and `u = u⁽¹⁾ + u⁽²⁾ + …` (superscripts are homogeneous
//! degrees), the lowest degree is the LQ problem: `V⁽²⁾ = 1/2 x'P x`, `u⁽¹⁾ = -K x` from the
//! CARE. For `d = 2, …, k`, with `V` known to degree `d` and `u` to degree `d - 1`:
//!
//! ```text
//! ∇V⁽ᵈ⁺¹⁾(x) · (A - B K) x = -[H(x, u⁽¹⁾ + … + u⁽ᵈ⁻¹⁾)]_(d+1)      (V to degree d)
//! u⁽ᵈ⁾ = -R⁻¹ [H_u(x, u⁽¹⁾ + … + u⁽ᵈ⁻¹⁾)]_d                       (V to degree d + 1)
//! ```
//!
//! where `[·]_j` is the homogeneous part of degree `j`. `u⁽ᵈ⁾` does not enter the first line
//! because the degree-1 part of `H_u` vanishes. The first line is linear in `V⁽ᵈ⁺¹⁾`, with the
//! closed-loop Kronecker-sum operator; it is solved through the real Schur form of `A - B K`
//! by a block-triangular sweep over the monomials (module `lukes::homogeneous`), never as a
//! dense `n^(d+1)`-square system. The result is the value to degree `k + 1` and the feedback
//! to degree `k`; the HJB residual of the truncated pair is `O(|x|^(k+2))`
//! ([`hjb_residual`], [`residual_check`]). [`Synthesis`] reports the spectral abscissa of
//! `A - B K` (the linear closed loop is Hurwitz by construction); an unstabilisable
//! linearisation is the error [`RiccatiError::NotStabilisable`] inside [`HjbError::Riccati`].
//!
//! Files: [`SystemFile`] is the polynomial-system JSON contract of DESIGN.md
//! (`x' = f(x) + g(x) u`, `J = 1/2 ∫ (x'Qx + u'Ru) dt`, plus optional `cross` and `l`);
//! [`Law`] is the law JSON contract `{"degree", "feedback", "value"}`.
//!
//! ```
//! use nalgebra::dmatrix;
//! use pamkit_hjb::{synthesise, PolySystem};
//! use pamkit_poly::Poly;
//!
//! // x' = x² + u (in the variables (x, u)), J = 1/2 ∫ x² + u² dt:
//! // V'(x) = x² + x sqrt(x² + 1), so u = -V' = -x - x² - x³/2 + …
//! let (x, u) = (Poly::variable(2, 0), Poly::variable(2, 1));
//! let sys = PolySystem::new(1, vec![&(&x * &x) + &u], dmatrix![1.0], dmatrix![1.0], None, None)
//!     .unwrap();
//! let law = synthesise(&sys, 3).unwrap().law;
//! for (e, c) in [(1, -1.0), (2, -1.0), (3, -0.5)] {
//!     assert!((law.feedback[0].coefficient(&[e]) - c).abs() < 1e-12);
//! }
//! ```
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
mod hjb_error;
pub mod limits;
mod lukes;
mod lyapunov;
mod riccati;
mod table;
mod util;

pub use error::RiccatiError;
pub use hjb_error::HjbError;
pub use lukes::{
    hjb_residual, residual_check, synthesise, Law, PolySystem, ResidualCheck, Synthesis, SystemFile,
};
pub use lyapunov::lyapunov;
pub use riccati::{care, care_newton_kleinman, care_sign_function, CareMethod, CareSolution};
pub use table::{GridAxis, ScheduledTable};
