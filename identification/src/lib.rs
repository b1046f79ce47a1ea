//! # pamkit-identification
//!
//! Fits the models of the seeds to measurements, by numerically sound least squares, with
//! uncertainties and metrics. Solver-side only: nothing here knows a rig.
//!
//! **Least squares** ([`least_squares`]): `min ||W^(1/2)(y - Phi theta)||^2 + lambda ||S theta||^2`
//! by a Householder QR (or a thin SVD) of the column-scaled design (faer), never the normal
//! equations; rank deficiency reported, covariance `sigma^2 (Phi^T W Phi)^-1` (ridge: the
//! sandwich), `sigma^2 = ||r||_W^2 / (N - p)`. **Sign constraints** ([`nnls`]): Clarabel in
//! residual form `x = [w; e]`, `Phi w - e = y` (after an exact QR compression), KKT-checked.
//!
//! **Models**:
//! - force `F(dl, p) = F1(dl) p - F2(dl)` (seed 001 eq. 4) and the double sum of seed 003 eq. 4,
//!   on the samples with `F > 0` ([`force`]);
//! - volume `V = (sum_j a_j dl^j)(sum_k b_k p^k)` (seed 001 eq. 2) by Gauss-Newton with step
//!   halving ([`gauss_newton`]: an argmin solver with a QR step), and the general bivariate
//!   polynomial ([`volume`]);
//! - Prandtl-Ishlinskii hysteresis with its exact inverse ([`hysteresis`]) and the asymmetric
//!   shifted PI model of seed 003 eq. 6-10 ([`aspi`]), on the play and shift operators of
//!   [`operators`];
//! - the PMA spring and damper `K(x)`, `B(x')` per inflation/deflation mode of seed 000 eq. 1-3
//!   from motion logs with Savitzky-Golay derivatives ([`pma`], [`savgol`]);
//! - the polytropic exponent of seed 001 eq. 3 from pressure logs ([`pressure`]);
//! - a dynamic hysteresis model: static cubic with knot hinges, plays and relaxation (Prony) states with poles
//!   `exp(-dt/tau_i)` in `(0, 1)` by construction, time constants by Nelder-Mead (argmin) on
//!   the variable-projection cost, and its per-sample inverse ([`dynamic`]);
//! - separable fits `y = G(beta) c` with one nonlinear parameter by variable projection, a
//!   grid then argmin's golden-section search ([`separable`]): the valve flow characteristic (ISO 6358 conductance `C`, critical ratio
//!   `b`) is fitted through it in the pamkit package, which owns the valve model.
//!
//! Metrics (the pamkit fit-report contract, DESIGN.md):
//! - NRMSE = RMSE / (max y - min y);
//! - fit% = 100 (1 - ||y - yhat|| / ||y - mean y||);
//! - R^2 = 1 - ||y - yhat||^2 / ||y - mean y||^2;
//! - residual autocorrelation `rho_k` ([`residual_autocorrelation`]).
//!
//! The iterative fits run on argmin (plain-vector backend) and report its termination reason
//! as a `termination` text (`"Solver converged"`, `"Maximum number of iterations reached"`, or
//! the solver's own reason).
//!
//! # Example
//!
//! The force characteristic of seed 001 eq. 4 with a linear `F1` and a quadratic `F2`,
//! recovered from noise-free samples of a known muscle:
//!
//! ```
//! use pamkit_identification::force::{fit_force, ForceForm};
//! use pamkit_identification::LsSettings;
//!
//! // F = (2000 - 1e4 dl) p - (50 + 3e3 dl + 1e5 dl^2), p in bar-scaled units.
//! let truth = |dl: f64, p: f64| (2000.0 - 1e4 * dl) * p - (50.0 + 3e3 * dl + 1e5 * dl * dl);
//! let (mut dl, mut p, mut f) = (vec![], vec![], vec![]);
//! for i in 0..10 {
//!     for j in 1..=6 {
//!         let (x, q) = (0.02 * i as f64, j as f64);
//!         dl.push(x);
//!         p.push(q);
//!         f.push(truth(x, q));
//!     }
//! }
//! let form = ForceForm::Separable { f1_degree: 1, f2_degree: 2 };
//! let fit = fit_force(&dl, &p, &f, form, &LsSettings::default())?;
//! // Basis order: p, dl p, 1, dl, dl^2 (`ForceForm::names`).
//! let expected = [2000.0, -1e4, -50.0, -3e3, -1e5];
//! for (c, e) in fit.coefficients().iter().zip(expected) {
//!     assert!((c - e).abs() <= 1e-8 * e.abs());
//! }
//! assert!(fit.metrics.fit_percent > 99.999_999);
//! # Ok::<(), pamkit_identification::FitError>(())
//! ```

pub mod aspi;
mod design;
pub mod dynamic;
mod error;
pub mod force;
pub mod gauss_newton;
pub mod hysteresis;
mod least_squares;
mod metrics;
mod nnls;
pub mod operators;
pub mod pma;
mod polynomial;
pub mod pressure;
pub mod savgol;
pub mod separable;
mod tsqr;
pub mod volume;

pub use error::FitError;
pub use least_squares::{least_squares, Factorization, LeastSquares, LsSettings};
pub use metrics::{residual_autocorrelation, train_count, FitMetrics, MetricsError};
pub use nnls::{kkt, nnls, Kkt, Nnls, NnlsSettings, NnlsStatus};
pub use polynomial::{check_columns, design_matrix, fit_polynomial, PolynomialFit};
