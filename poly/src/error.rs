//! The crate's error type.

/// Errors from the fallible constructors and operations of [`crate::Poly`].
///
/// Every message names the offending term (by index in the input), argument or field.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum PolyError {
    /// An exponent vector does not have one entry per variable.
    #[error("term {term}: exp has {found} entries, nvars is {expected}")]
    ExponentArity {
        /// Index of the term in the input.
        term: usize,
        /// The polynomial's number of variables.
        expected: usize,
        /// The length of the exponent vector given.
        found: usize,
    },
    /// A coefficient is NaN or infinite.
    #[error("term {term}: coef {value} is not finite")]
    NonFiniteCoefficient {
        /// Index of the term in the input.
        term: usize,
        /// The offending value.
        value: f64,
    },
    /// The exponents of a term add up to more than `u32::MAX`.
    #[error("term {term}: total degree exceeds u32::MAX")]
    DegreeOverflow {
        /// Index of the term in the input.
        term: usize,
    },
    /// A slice argument has the wrong number of entries.
    #[error("{argument} has {found} entries, expected {expected} (one per variable)")]
    WrongArity {
        /// Name of the argument (`"subs"`, `"x0"`).
        argument: &'static str,
        /// Number of entries required (the polynomial's `nvars`).
        expected: usize,
        /// Number of entries given.
        found: usize,
    },
    /// The substitutions given to a composition do not share one number of variables.
    #[error("subs[{index}] has nvars {found}, but subs[0] has nvars {expected}")]
    MismatchedNvars {
        /// Index of the offending substitution.
        index: usize,
        /// `nvars` of `subs[0]`.
        expected: usize,
        /// `nvars` of `subs[index]`.
        found: usize,
    },
    /// An entry of a numeric argument is NaN or infinite.
    #[error("{argument}[{index}] = {value} is not finite")]
    NonFiniteInput {
        /// Name of the argument (`"x0"`).
        argument: &'static str,
        /// Index of the offending entry.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The constant term is zero, so `1/p` has no power series about the origin.
    #[error("constant term is zero: 1/p has no power series about the origin")]
    ZeroConstantTerm,
    /// The constant term is NaN or infinite, so `1/p` cannot be expanded.
    #[error("constant term {value} is not finite: cannot expand 1/p")]
    NonFiniteConstantTerm {
        /// The constant term.
        value: f64,
    },
    /// JSON (de)serialization failed; the message names the term or field at fault.
    #[error("json: {0}")]
    Json(String),
}
