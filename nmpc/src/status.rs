//! What one NMPC solve reports: a status for the outcome and the numbers behind it.

/// Outcome of one solve. Every outcome comes with an input to apply.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// The weighted error reached the tolerance.
    Converged,
    /// The configured number of iterations ran (the normal real-time case: one iteration per
    /// sample, seed 001 section 4).
    IterationLimit,
    /// The time limit stopped the iterations; the best iterate so far is applied.
    TimeLimit,
    /// No step width passed the Armijo test in this solve; the previous (shifted) sequence is
    /// kept. (A failure after an accepted step reports `IterationLimit`: the improved iterate is
    /// applied.)
    LineSearchFailed,
    /// `S` could not be factored even after raising the regularisation, or the step was not
    /// finite, before any step was accepted; the previous sequence is kept.
    FactorizationFailed,
    /// The state, the target or a prediction was NaN or infinite; the previous (shifted)
    /// sequence is applied as the fallback.
    NonFinite,
}

impl Status {
    /// Whether the applied input is the fallback (the previous shifted sequence) rather than an
    /// improved one.
    pub fn is_fallback(self) -> bool {
        matches!(
            self,
            Status::LineSearchFailed | Status::FactorizationFailed | Status::NonFinite
        )
    }
}

/// The result of one solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveInfo {
    /// Outcome.
    pub status: Status,
    /// Newton iterations performed.
    pub iterations: u32,
    /// `||e_w||` of the warm start.
    pub initial_error: f64,
    /// `||e_w||` of the returned sequence.
    pub final_error: f64,
    /// Regularisation `mu` used in the last iteration (absolute).
    pub regularisation: f64,
    /// Step width `eta` of the last accepted step (0 if none).
    pub step_width: f64,
    /// Input-constraint penalty rows active in the last iteration.
    pub active_penalties: usize,
    /// Line-search trial evaluations over all iterations (1 per iteration when every full
    /// step is accepted).
    pub trials: u32,
}
