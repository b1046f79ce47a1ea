//! What the QP did in one sample of the constrained NMPC (its status, counts, active bounds,
//! the infeasibility certificate's residual and whether the sequence was reset).

use crate::qp::QpStatus;

/// What the QP did in the last solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QpReport {
    /// Status of the last QP solved.
    pub status: QpStatus,
    /// QPs solved.
    pub qps: u32,
    /// QP iterations over all of them.
    pub qp_iterations: u32,
    /// Input bounds active at the last step.
    pub active_bounds: usize,
    /// Residual of the infeasibility certificate when the QP was infeasible (NaN otherwise).
    pub certificate_residual: f64,
    /// Whether this sample reset the sequence after repeated failures.
    pub reset: bool,
}

impl QpReport {
    /// The report before any QP: no QP solved, no bound active.
    pub const NONE: QpReport = QpReport {
        status: QpStatus::Solved,
        qps: 0,
        qp_iterations: 0,
        active_bounds: 0,
        certificate_residual: f64::NAN,
        reset: false,
    };
}
