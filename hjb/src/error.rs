//! The error type shared by the Riccati and Lyapunov solvers.

/// Why a Riccati or Lyapunov solve failed.
#[derive(Debug, thiserror::Error)]
pub enum RiccatiError {
    /// Matrix dimensions are inconsistent; `what` names the matrices and their shapes.
    #[error("dimension mismatch: {what}")]
    DimensionMismatch {
        /// Human-readable description naming the offending matrices.
        what: String,
    },
    /// A matrix that must be symmetric is not (relative asymmetry above `1e-12`).
    #[error("matrix {which} is not symmetric")]
    NotSymmetric {
        /// Name of the offending matrix (`"q"`, `"r"`).
        which: &'static str,
    },
    /// The control weight `R` is not symmetric positive definite (Cholesky failed).
    #[error("matrix r is not positive definite")]
    RNotPositiveDefinite,
    /// No stabilising solution exists or it cannot be computed reliably: `(A, B)` is not
    /// stabilisable, the Hamiltonian has eigenvalues on or near the imaginary axis, or a
    /// matrix that must be Hurwitz (the initial closed loop `A - B K₀`, the Lyapunov `A`) is not.
    #[error("no stabilising solution: the pair is not stabilisable, the Hamiltonian has eigenvalues on or near the imaginary axis, or a required Hurwitz matrix is not Hurwitz")]
    NotStabilisable,
    /// An iteration did not reach its tolerance.
    #[error("{method} did not converge in {iterations} iterations (residual {residual:e})")]
    NoConvergence {
        /// The iteration that failed (`"sign function"`, `"Newton-Kleinman"`).
        method: &'static str,
        /// Iterations performed.
        iterations: usize,
        /// Last convergence measure (relative change or relative CARE residual).
        residual: f64,
    },
    /// An input (or an intermediate result) contains NaN or infinity.
    #[error("matrix {which} contains non-finite entries")]
    NonFinite {
        /// Name of the offending matrix.
        which: &'static str,
    },
}
