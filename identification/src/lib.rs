//! # pamkit-identification
//!
//! Least squares on polynomial bases and the fit metrics every pamkit fit reports.
//!
//! A model `y = sum_j theta_j phi_j(x)` with monomial basis functions `phi_j(x) = x^alpha_j`
//! (the graded basis of [`pamkit_poly`]) is fitted by minimising `||y - Phi theta||_2`.
//! The design matrix `Phi` is column-scaled to unit norm and solved by a thin SVD, so the
//! badly scaled columns of physical units (metres against pascals) do not spoil the
//! conditioning; the scaling is undone in the returned coefficients. Standard errors follow
//! from `sigma^2 (Phi^T Phi)^{-1}` with `sigma^2 = ||r||^2 / (N - p)`.
//!
//! Metrics (the pamkit fit-report contract, DESIGN.md):
//! - NRMSE = RMSE / (max y - min y);
//! - fit% = 100 (1 - ||y - yhat|| / ||y - mean y||);
//! - R^2 = 1 - ||y - yhat||^2 / ||y - mean y||^2.

mod least_squares;
mod metrics;

pub use least_squares::{fit_polynomial, least_squares, FitError, LeastSquares, PolynomialFit};
pub use metrics::{FitMetrics, MetricsError};
