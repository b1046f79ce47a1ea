//! The error type of power-series synthesis, its file contracts and scheduled tables.

use crate::RiccatiError;

/// Why a synthesis, a file or a table was rejected.
#[derive(Debug, thiserror::Error)]
pub enum HjbError {
    /// A field of a problem, law or table is invalid; `field` names it (e.g. `g[1][0]`, `r`).
    #[error("invalid `{field}`: {reason}")]
    Invalid {
        /// Dotted or indexed path of the offending field.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The linear-quadratic part failed (non-PD `r`, unstabilisable linearisation, ...).
    #[error("linear-quadratic part: {0}")]
    Riccati(#[from] RiccatiError),
    /// The degree-`degree` equation of the series could not be solved (its closed-loop
    /// Kronecker-sum operator is numerically singular).
    #[error("degree {degree} of the value function: {reason}")]
    Singular {
        /// Degree of the value-function term being solved.
        degree: u32,
        /// What failed.
        reason: String,
    },
    /// A JSON text is malformed (the message names the field, line and column).
    #[error("JSON: {0}")]
    Json(String),
    /// A grid point of a scheduled table failed; `source` says why.
    #[error("grid point ({i}, {j}) at ({s0}, {s1}): {source}")]
    GridPoint {
        /// Index along the first scheduling axis.
        i: usize,
        /// Index along the second scheduling axis.
        j: usize,
        /// First scheduling variable there.
        s0: f64,
        /// Second scheduling variable there.
        s1: f64,
        /// The point's error.
        source: Box<HjbError>,
    },
}

impl HjbError {
    /// Shorthand for [`HjbError::Invalid`].
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> HjbError {
        HjbError::Invalid {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// Wraps a serde_json error (its message names the field, line and column).
    pub fn json(e: &serde_json::Error) -> HjbError {
        HjbError::Json(e.to_string())
    }
}
