//! The error type of pamkit's edges: bad input files, invalid parameters, misuse.
//!
//! Algorithmic outcomes (a solver that did not converge) are not errors; they are statuses
//! returned with the best iterate. Everything here names the offending file, line or field.

use std::path::PathBuf;

/// Everything that can go wrong at pamkit's edges.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A parameter is out of its physical range.
    #[error("invalid parameter `{field}`: {reason}")]
    InvalidParameter {
        /// Dotted path of the field, e.g. `muscle.nominal_length_m`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A JSON file is malformed or has unknown/missing fields.
    #[error("{}: line {line}, column {column}: {message}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message (names the field).
        message: String,
    },
    /// A CSV file is malformed.
    #[error("{}: line {line}: {message}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// 1-based line (the header is line 1).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A MAT-file, or one of its variables, cannot be read as asked.
    #[error("{}{}: {message}", path.display(), variable.as_ref().map_or(String::new(), |v| format!(": variable `{v}`")))]
    Mat {
        /// The file.
        path: PathBuf,
        /// The variable, when the error is about one.
        variable: Option<String>,
        /// What is wrong.
        message: String,
    },
    /// An unknown name was given (rig, input kind, column).
    #[error("unknown {what} `{name}`; valid: {valid}")]
    UnknownName {
        /// What kind of name.
        what: &'static str,
        /// The name given.
        name: String,
        /// The valid names, comma separated.
        valid: String,
    },
    /// A SIGTERM or SIGINT stopped the simulation (`crate::interrupt`).
    #[error("interrupted by a signal at t = {t_s} s; the log holds every sample before it")]
    Interrupted {
        /// Time of the first sample not simulated.
        t_s: f64,
    },
    /// A simulation produced a non-finite state.
    #[error("simulation diverged at t = {t_s} s: state is not finite ({detail})")]
    Diverged {
        /// Time of the failure.
        t_s: f64,
        /// Which state.
        detail: String,
    },
    /// The reference asks for more than the rig can do.
    #[error("the rig cannot follow the reference at t = {t_s} s: {detail}")]
    Infeasible {
        /// Time of the first infeasible point.
        t_s: f64,
        /// The quantity, the value it would need and its limit.
        detail: String,
    },
    /// A plot could not be drawn.
    #[error("plot {}: {message}", path.display())]
    Plot {
        /// The output file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// A polynomial is malformed.
    #[error(transparent)]
    Poly(#[from] pamkit_poly::PolyError),
    /// A fit failed.
    #[error(transparent)]
    Fit(#[from] pamkit_identification::FitError),
    /// An HJB synthesis, law or scheduled table was rejected.
    #[error(transparent)]
    Hjb(#[from] pamkit_hjb::HjbError),
}

impl Error {
    /// Builds an [`Error::InvalidParameter`].
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Error {
        Error::InvalidParameter {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// Wraps a serde_json error with the file it came from.
    pub fn json(path: impl Into<PathBuf>, e: &serde_json::Error) -> Error {
        Error::Json {
            path: path.into(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        }
    }

    /// Wraps an I/O error with the file it concerns.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Error {
        Error::Io {
            path: path.into(),
            source,
        }
    }

    /// Prefixes the field of an [`Error::InvalidParameter`] with `prefix.`.
    pub fn within(self, prefix: &str) -> Error {
        match self {
            Error::InvalidParameter { field, reason } => Error::InvalidParameter {
                field: format!("{prefix}.{field}"),
                reason,
            },
            other => other,
        }
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn require_positive(field: &str, value: f64) -> Result<(), Error> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("must be finite and > 0, got {value}"),
        ))
    }
}

/// Checks that `value` is finite and not negative.
pub fn require_non_negative(field: &str, value: f64) -> Result<(), Error> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("must be finite and >= 0, got {value}"),
        ))
    }
}

/// Checks that `value` is finite.
pub fn require_finite(field: &str, value: f64) -> Result<(), Error> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("must be finite, got {value}"),
        ))
    }
}

/// Checks that `value` (field `field`) lies in `[lo, hi]`, the bounds named `lo_name` and
/// `hi_name` in the message (e.g. an initial pressure between the valve's exhaust and supply).
pub fn require_within(
    field: &str,
    value: f64,
    (lo_name, lo): (&str, f64),
    (hi_name, hi): (&str, f64),
) -> Result<(), Error> {
    if value >= lo && value <= hi {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("must lie in [{lo_name} = {lo}, {hi_name} = {hi}], got {value}"),
        ))
    }
}
