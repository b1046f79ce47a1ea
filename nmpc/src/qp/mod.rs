//! The condensed quadratic program of one Gauss-Newton step and the solvers behind one trait.
//!
//! ```text
//!   min_x  1/2 x^T H x + g^T x
//!   s.t.   lower <= x <= upper                       (variable bounds)
//!          a_lower <= A x <= a_upper                 (general rows; the first `equalities`
//!                                                     rows have a_lower = a_upper)
//! ```
//!
//! Two back ends implement [`QpSolver`] on it: [`BoxQp`] (variable bounds only: a primal
//! active-set method on the dense Hessian with Cholesky up/down-dates, warm-started from the
//! previous working set, allocation-free) and [`ClarabelQp`] (general rows: Clarabel's
//! interior-point method on a CSC structure built once and updated in place).
//!
//! The same QP before condensing, stage by stage ([`StageQp`], the multiple-shooting form
//! whose size grows linearly with the horizon), has two more: [`RiccatiQp`] (input bounds: a
//! primal active set whose equality-constrained subproblems are solved by the backward
//! Riccati sweep and forward rollout, `O(M)` per working-set change, allocation-free) and
//! [`SparseClarabelQp`] (every constraint: Clarabel on the banded KKT system of the stage
//! variables).

mod box_qp;
mod clarabel_core;
mod clarabel_qp;
mod partial_condensing;
mod riccati_qp;
mod sparse_clarabel_qp;
mod stage_qp;

pub use box_qp::BoxQp;
pub use clarabel_qp::{ClarabelQp, ClarabelTuning};
pub use riccati_qp::{DynDims, FixedDims, RiccatiQp, StageDims};
pub use sparse_clarabel_qp::SparseClarabelQp;
pub use stage_qp::StageQp;

/// Where a variable of an active-set method stands (its working-set entry).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Bound {
    Free,
    Lower,
    Upper,
}

/// A multiplier or step below this (relative to the problem's scale) is zero in the
/// active-set methods (a few hundred rounding errors of a well-scaled problem).
pub(crate) const RELATIVE_TOLERANCE: f64 = 1e-12;

/// Shifts a working set with the horizon by `m` entries; the new tail is free.
pub(crate) fn shift_working(working: &mut [Bound], m: usize) {
    let n = working.len();
    if m <= n {
        working.rotate_left(m);
        working[n - m..].iter_mut().for_each(|b| *b = Bound::Free);
    }
}

/// Whether some variable's bounds cross (`lower_i > upper_i`): the box is empty, with the
/// certificate `z = (+1 on x_i <= upper_i, +1 on -x_i <= -lower_i)`, for which `A^T z = 0`
/// exactly and `b^T z = upper_i - lower_i < 0`.
pub(crate) fn bounds_cross(lower: &[f64], upper: &[f64]) -> bool {
    lower.iter().zip(upper).any(|(lo, hi)| lo > hi)
}

/// The active-set start: variables in the working set on their bound (a fixed variable,
/// `lower_i == upper_i`, enters it at its lower bound), every other one clamped into the box.
pub(crate) fn start_in_box(x: &mut [f64], working: &mut [Bound], lower: &[f64], upper: &[f64]) {
    for (i, xi) in x.iter_mut().enumerate() {
        let (lo, hi) = (lower[i], upper[i]);
        if lo == hi {
            working[i] = Bound::Lower;
        }
        *xi = match working[i] {
            Bound::Lower => lo,
            Bound::Upper => hi,
            Bound::Free => xi.clamp(lo, hi),
        };
    }
}

/// The variable of the working set to free at a subspace minimiser (Nocedal & Wright,
/// alg. 16.3): the one whose multiplier (the gradient at a lower bound, minus it at an upper
/// one) is most negative and below `-threshold`; `None` if there is none (optimality).
/// Variables with equal bounds stay fixed.
pub(crate) fn most_negative_multiplier(
    working: &[Bound],
    lower: &[f64],
    upper: &[f64],
    gradient: &[f64],
    threshold: f64,
) -> Option<usize> {
    let mut worst = None;
    let mut most_negative = -threshold;
    for (i, bound) in working.iter().enumerate() {
        let multiplier = match bound {
            Bound::Free => continue,
            _ if lower[i] == upper[i] => continue,
            Bound::Lower => gradient[i],
            Bound::Upper => -gradient[i],
        };
        if multiplier < most_negative {
            most_negative = multiplier;
            worst = Some(i);
        }
    }
    worst
}

/// Frees every variable of a working set.
pub(crate) fn reset_working(working: &mut [Bound]) {
    working.iter_mut().for_each(|b| *b = Bound::Free);
}

/// A dense QP of fixed dimensions; the values change every sample, the shape never.
#[derive(Clone, Debug, PartialEq)]
pub struct CondensedQp {
    /// Number of variables.
    pub n: usize,
    /// `H`, row-major `n x n`, symmetric (both triangles filled).
    pub hessian: Vec<f64>,
    /// `g`.
    pub gradient: Vec<f64>,
    /// Variable lower bounds (finite).
    pub lower: Vec<f64>,
    /// Variable upper bounds (finite).
    pub upper: Vec<f64>,
    /// Number of general rows.
    pub rows: usize,
    /// How many of the general rows (the first ones) are equalities.
    pub equalities: usize,
    /// `A`, row-major `rows x n`.
    pub a: Vec<f64>,
    /// Lower bounds of `A x` (finite).
    pub a_lower: Vec<f64>,
    /// Upper bounds of `A x` (finite; equal to `a_lower` on equality rows).
    pub a_upper: Vec<f64>,
    /// Rows `k` of an optional low-rank form of the objective, `H = F^T F + H_rest`,
    /// `g = F^T r + g_rest` (a Gauss-Newton Hessian of few residual rows); 0 for none. A back
    /// end may lift it (`y = F x`), which keeps its Hessian sparse.
    pub lifted: usize,
    /// `F`, row-major `lifted x n`.
    pub factor: Vec<f64>,
    /// `r`, `lifted` entries.
    pub factor_residual: Vec<f64>,
    /// Diagonal offsets (0 = main) outside which `H_rest` is zero.
    pub rest_offsets: Vec<usize>,
}

impl CondensedQp {
    /// A zero QP with `n` variables and `rows` general rows, the first `equalities` of them
    /// equalities.
    pub fn zeros(n: usize, rows: usize, equalities: usize) -> CondensedQp {
        CondensedQp {
            n,
            hessian: vec![0.0; n * n],
            gradient: vec![0.0; n],
            lower: vec![0.0; n],
            upper: vec![0.0; n],
            rows,
            equalities: equalities.min(rows),
            a: vec![0.0; rows * n],
            a_lower: vec![0.0; rows],
            a_upper: vec![0.0; rows],
            lifted: 0,
            factor: Vec::new(),
            factor_residual: Vec::new(),
            rest_offsets: vec![0],
        }
    }

    /// The gradient and bounds of `n` variables only (no Hessian, no general rows): the part of
    /// the condensed form the NMPC keeps when a stage-wise back end solves the QP.
    pub fn bounds_only(n: usize) -> CondensedQp {
        CondensedQp {
            n,
            gradient: vec![0.0; n],
            lower: vec![0.0; n],
            upper: vec![0.0; n],
            ..CondensedQp::zeros(0, 0, 0)
        }
    }

    /// Declares a low-rank form with `k` residual rows and `H_rest` on the diagonals
    /// `rest_offsets` (the values are filled per sample).
    pub fn with_lift(mut self, k: usize, rest_offsets: &[usize]) -> CondensedQp {
        self.lifted = k;
        self.factor = vec![0.0; k * self.n];
        self.factor_residual = vec![0.0; k];
        self.rest_offsets = rest_offsets.to_vec();
        self
    }

    /// `1/2 x^T H x + g^T x`.
    pub fn objective(&self, x: &[f64]) -> f64 {
        let n = self.n;
        let mut v = 0.0;
        for i in 0..n {
            let hx: f64 = (0..n).map(|j| self.hessian[i * n + j] * x[j]).sum();
            v += x[i] * (0.5 * hx + self.gradient[i]);
        }
        v
    }
}

/// Outcome of one QP solve, one to one with Clarabel's statuses (the box back end uses the
/// subset that can happen to it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum QpStatus {
    /// Optimal to the solver's tolerances.
    Solved,
    /// Optimal to reduced tolerances.
    AlmostSolved,
    /// The constraints contradict each other; the certificate's residual is reported.
    PrimalInfeasible,
    /// The objective is unbounded below on the feasible set (impossible with `H > 0`).
    DualInfeasible,
    /// Infeasible to reduced tolerances.
    AlmostPrimalInfeasible,
    /// Unbounded to reduced tolerances.
    AlmostDualInfeasible,
    /// The iteration cap stopped the solver; its last iterate is returned.
    MaxIterations,
    /// The time limit stopped the solver; its last iterate is returned.
    MaxTime,
    /// A factorisation failed or a number was not finite (also Clarabel's `Unsolved` and
    /// `CallbackTerminated`, which cannot happen here: no callback is set).
    NumericalError,
    /// The interior-point method stopped making progress.
    InsufficientProgress,
}

impl QpStatus {
    /// Whether the returned point may be applied (optimal, nearly so, or a capped iterate,
    /// which the caller projects into the variable bounds).
    pub fn is_usable(self) -> bool {
        matches!(
            self,
            QpStatus::Solved | QpStatus::AlmostSolved | QpStatus::MaxIterations | QpStatus::MaxTime
        )
    }
}

/// What a QP solve reports with its point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QpOutcome {
    /// Outcome.
    pub status: QpStatus,
    /// Iterations (active-set changes, or interior-point iterations).
    pub iterations: u32,
    /// For an infeasible QP: `||A^T z||_inf / |b^T z|` of the Farkas certificate `z`
    /// (0 for an exact one, such as a variable with `lower > upper`); NaN otherwise.
    pub certificate_residual: f64,
}

impl QpOutcome {
    /// A solve that failed before any iteration (bad shape, non-finite data).
    pub const FAILED: QpOutcome = QpOutcome {
        status: QpStatus::NumericalError,
        iterations: 0,
        certificate_residual: f64::NAN,
    };
}

/// A QP back end: solves a QP of form `P` ([`CondensedQp`] or [`StageQp`]) from the start
/// point in `x` (overwritten with the solution; for a [`StageQp`] the inputs `du`, stage after
/// stage), within `time_limit_s` seconds (infinite for no limit).
pub trait QpSolver<P = CondensedQp> {
    /// Solves `qp`.
    fn solve(&mut self, qp: &P, x: &mut [f64], time_limit_s: f64) -> QpOutcome;
    /// Called after the controller shifted its sequence by one step of `m` inputs: a back end
    /// with a working set shifts it the same way (the default does nothing).
    fn shift(&mut self, _m: usize) {}
    /// Forgets any warm-start information.
    fn reset(&mut self) {}
}
