//! What one NMPC solve reports: a status for the outcome and the numbers behind it.

use crate::qp::QpStatus;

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
    /// QP variant: the QP was solved to reduced accuracy; its step is applied.
    AlmostSolved,
    /// QP variant: the constraints contradict each other (primal infeasible QP, with the
    /// certificate's residual in the QP report); the previous (shifted) sequence is applied.
    Infeasible,
    /// QP variant: infeasible to reduced accuracy; fallback as for `Infeasible`.
    AlmostInfeasible,
    /// QP variant: the QP is unbounded below (dual infeasible; cannot happen with a positive
    /// step weight); fallback.
    Unbounded,
    /// QP variant: unbounded to reduced accuracy; fallback.
    AlmostUnbounded,
    /// QP variant: the QP solver's iteration cap stopped it; its iterate (projected into the
    /// input bounds) is applied.
    QpIterationLimit,
    /// QP variant: the QP solver reported a numerical error; fallback.
    NumericalError,
    /// QP variant: the interior-point method stopped making progress; fallback.
    InsufficientProgress,
}

impl Status {
    /// Every status, in declaration order (a status's position here is its code in logs).
    pub const ALL: [Status; 14] = [
        Status::Converged,
        Status::IterationLimit,
        Status::TimeLimit,
        Status::LineSearchFailed,
        Status::FactorizationFailed,
        Status::NonFinite,
        Status::AlmostSolved,
        Status::Infeasible,
        Status::AlmostInfeasible,
        Status::Unbounded,
        Status::AlmostUnbounded,
        Status::QpIterationLimit,
        Status::NumericalError,
        Status::InsufficientProgress,
    ];

    /// Whether the applied input is the fallback (the previous shifted sequence) rather than an
    /// improved one.
    pub fn is_fallback(self) -> bool {
        matches!(
            self,
            Status::LineSearchFailed
                | Status::FactorizationFailed
                | Status::NonFinite
                | Status::Infeasible
                | Status::AlmostInfeasible
                | Status::Unbounded
                | Status::AlmostUnbounded
                | Status::NumericalError
                | Status::InsufficientProgress
        )
    }
}

impl Status {
    /// The NMPC status of a QP outcome, one to one: `Solved` maps to `solved` (what the
    /// iteration itself reached, `IterationLimit` or `Converged`), `MaxTime` to `TimeLimit`,
    /// every other QP status to its own variant.
    pub fn from_qp(qp: QpStatus, solved: Status) -> Status {
        match qp {
            QpStatus::Solved => solved,
            QpStatus::AlmostSolved => Status::AlmostSolved,
            QpStatus::PrimalInfeasible => Status::Infeasible,
            QpStatus::DualInfeasible => Status::Unbounded,
            QpStatus::AlmostPrimalInfeasible => Status::AlmostInfeasible,
            QpStatus::AlmostDualInfeasible => Status::AlmostUnbounded,
            QpStatus::MaxIterations => Status::QpIterationLimit,
            QpStatus::MaxTime => Status::TimeLimit,
            QpStatus::NumericalError => Status::NumericalError,
            QpStatus::InsufficientProgress => Status::InsufficientProgress,
        }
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

impl SolveInfo {
    /// The report of a solve that has not evaluated anything yet: status
    /// [`Status::NonFinite`] (what it stays if the state, target or prediction is not finite),
    /// no iteration, NaN errors, regularisation `regularisation`.
    pub(crate) fn not_started(regularisation: f64) -> SolveInfo {
        SolveInfo {
            status: Status::NonFinite,
            iterations: 0,
            initial_error: f64::NAN,
            final_error: f64::NAN,
            regularisation,
            step_width: 0.0,
            active_penalties: 0,
            trials: 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An exhaustive match: adding a variant without listing it in `ALL` fails to compile
    /// here, and a repeated entry fails the count.
    fn index(s: Status) -> usize {
        match s {
            Status::Converged => 0,
            Status::IterationLimit => 1,
            Status::TimeLimit => 2,
            Status::LineSearchFailed => 3,
            Status::FactorizationFailed => 4,
            Status::NonFinite => 5,
            Status::AlmostSolved => 6,
            Status::Infeasible => 7,
            Status::AlmostInfeasible => 8,
            Status::Unbounded => 9,
            Status::AlmostUnbounded => 10,
            Status::QpIterationLimit => 11,
            Status::NumericalError => 12,
            Status::InsufficientProgress => 13,
        }
    }

    #[test]
    fn all_lists_every_status_once_in_order() {
        for (i, s) in Status::ALL.iter().enumerate() {
            assert_eq!(index(*s), i);
        }
    }
}
