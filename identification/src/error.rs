//! Why a fit failed (bad input or misuse; solver outcomes are statuses, not errors).

use crate::metrics::MetricsError;
use pamkit_poly::PolyError;

/// Why a fit failed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum FitError {
    /// Fewer samples than unknowns.
    #[error("{samples} samples cannot determine {unknowns} coefficients")]
    TooFewSamples {
        /// Number of samples.
        samples: usize,
        /// Number of coefficients.
        unknowns: usize,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} is not finite")]
    NonFinite {
        /// Index of the offending sample.
        index: usize,
    },
    /// Two series that must have equal length do not.
    #[error("{what} has {found} entries, expected {expected}")]
    LengthMismatch {
        /// Which series.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Found length.
        found: usize,
    },
    /// A weight is negative or not finite.
    #[error("weight {index} must be finite and >= 0")]
    BadWeight {
        /// Index of the offending weight.
        index: usize,
    },
    /// A setting is out of range.
    #[error("invalid setting `{field}`: {reason}")]
    InvalidSetting {
        /// The setting.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The design matrix is rank deficient: the data do not excite every basis function.
    #[error("design matrix is rank deficient (rank {rank} of {unknowns}; condition number {condition:.3e})")]
    RankDeficient {
        /// Numerical rank.
        rank: usize,
        /// Number of coefficients.
        unknowns: usize,
        /// Ratio of largest to smallest singular value of the scaled design.
        condition: f64,
    },
    /// A column of the design matrix is identically zero.
    #[error("basis function {column} is zero on every sample")]
    ZeroColumn {
        /// Index of the zero column.
        column: usize,
    },
    /// A dense factorisation did not converge (faer's SVD iteration limit).
    #[error("{what} did not converge")]
    NoConvergence {
        /// Which factorisation.
        what: &'static str,
    },
    /// The model cannot be inverted (see the inverse's documentation for the condition).
    #[error("model is not invertible: {reason}")]
    NotInvertible {
        /// Why.
        reason: String,
    },
    /// Metric computation failed.
    #[error(transparent)]
    Metrics(#[from] MetricsError),
    /// Building the fitted polynomial failed.
    #[error(transparent)]
    Poly(#[from] PolyError),
}
