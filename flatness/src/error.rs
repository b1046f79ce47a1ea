//! Errors of the trajectory constructors.

/// Invalid trajectory parameters; each names the offending item.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum FlatnessError {
    /// The smoothness is outside the supported range.
    #[error("smoothness C^{0} is outside the supported range C^1 to C^{max}", max = crate::transition::MAX_SMOOTHNESS)]
    Smoothness(u32),
    /// A motion bound is not positive and finite.
    #[error("{name} bound must be positive and finite, got {value}")]
    Bound {
        /// `velocity`, `acceleration` or `jerk`.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A value is NaN or infinite.
    #[error("{0} must be finite")]
    NotFinite(&'static str),
    /// A move is shorter than its bounds allow.
    #[error("duration {duration_s} s is shorter than the {shortest_s:.6} s the bounds allow")]
    TooShort {
        /// The requested duration, s.
        duration_s: f64,
        /// The time-optimal duration, s.
        shortest_s: f64,
    },
    /// A list has the wrong length.
    #[error("{what} has {got} entries, expected {expected}")]
    Dimension {
        /// What was counted.
        what: &'static str,
        /// Entries needed.
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// One move of a list is invalid.
    #[error("moves[{index}]: {reason}")]
    Move {
        /// Index in the list (0 = the initial values).
        index: usize,
        /// What is wrong.
        reason: String,
    },
}
