//! The constrained Gauss-Newton variant of the NMPC: the same prediction, error and
//! chain-rule Jacobian as the Newton-Raphson iteration of seed 001 (eq. 19-20, 34-37), but the
//! step solves the condensed QP of `qp_assembly` with hard input bounds (instead of
//! the penalty of eq. 38-39), optional rate limits, state bounds and terminal equalities:
//!
//! ```text
//!   RTI (default): one QP per sample, full step  u <- u + scale du
//!   SQP:           QPs until ||du||_inf <= tol or the cap, each step
//!                  u <- u + eta scale du,  eta by Armijo on
//!                  1/2 ||e||^2 + 1/2 ||r||^2  (slope g^T du < 0, since du = 0 is feasible)
//! ```
//!
//! Outcomes: the QP status maps one to one onto [`Status`](crate::Status)
//! ([`Status::from_qp`](crate::Status::from_qp)); an infeasible, unbounded or failed QP keeps
//! the previous (shifted) sequence, and after
//! `failures_before_reset` such samples in a row the sequence is reset to the target's tail
//! input and the QP warm start forgotten. With no active constraint and `R = mu I` the step
//! is the regularised Newton step `-J^T (J J^T + mu I)^-1 e` of eq. 27-29.

use crate::accessors::shared_accessors;
use crate::dynamics::DiscreteModel;
use crate::guess::InitialGuess;
use crate::qp::{CondensedQp, StageQp};
use crate::qp_assembly::general_rows;
use crate::qp_settings::{QpBackendKind, QpSettings};
use crate::sequence::InputSequence;
use crate::settings::{NmpcSettings, SettingsError};
use crate::solver::{check_target, TargetError};
use crate::stage_assembly::stage_shape;
use crate::status::SolveInfo;
use crate::target::Target;
use crate::workspace::Workspace;
use backend::Backend;
use nalgebra::SVector;
use std::time::Instant;

mod backend;
mod iteration;
mod report;

pub use report::QpReport;

/// The constrained NMPC: model, settings, workspace, QP and its back end, the sequence.
pub struct QpNmpc<const N: usize, const M: usize, D> {
    model: D,
    settings: NmpcSettings<N, M>,
    qp_settings: QpSettings,
    work: Workspace<N, M>,
    qp: CondensedQp,
    stage: StageQp,
    /// State steps of the stage-wise rollout, `(M + 1) n`.
    dx: Vec<f64>,
    sens: Vec<f64>,
    backend: Backend<N, M>,
    du: Vec<f64>,
    inputs: InputSequence<M>,
    previous_input: SVector<f64, M>,
    report: QpReport,
}

impl<const N: usize, const M: usize, D> std::fmt::Debug for QpNmpc<N, M, D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("QpNmpc")
            .field("qp_settings", &self.qp_settings)
            .field("fallbacks", &self.inputs.fallbacks())
            .field("resets", &self.inputs.resets())
            .finish_non_exhaustive()
    }
}

impl<const N: usize, const M: usize, D: DiscreteModel<N, M>> QpNmpc<N, M, D> {
    /// Validates both settings, builds the QP's structure and back end; the sequence starts at
    /// `initial_input` (clamped into the bounds) everywhere. The NMPC settings' penalty is not
    /// used (the bounds are hard), nor their regularisation (`step_weight` plays its part).
    pub fn new(
        model: D,
        mut settings: NmpcSettings<N, M>,
        qp_settings: QpSettings,
        initial_input: SVector<f64, M>,
    ) -> Result<QpNmpc<N, M, D>, SettingsError> {
        settings.validate()?;
        qp_settings.validate(N, M)?;
        if initial_input.iter().any(|v| !v.is_finite()) {
            return Err(SettingsError {
                field: "initial_input".into(),
                reason: "must be finite".into(),
            });
        }
        settings.penalty_weight = 0.0;
        let h = settings.horizon;
        let cols = h * M;
        let (rows, eq) = general_rows(&qp_settings, M, h);
        let kind = qp_settings.backend;
        let mut qp = if kind.is_stage_wise() {
            CondensedQp::bounds_only(cols)
        } else {
            CondensedQp::zeros(cols, rows, eq)
        };
        let stage = if kind.is_stage_wise() {
            stage_shape(&settings, &qp_settings)
        } else {
            StageQp::zeros(0, N, M, false, &[], &[], false)
        };
        if kind == QpBackendKind::Clarabel && qp_settings.clarabel.lift {
            // H = J^T J + H_rest: the error rows are the low-rank part; R is diagonal and the
            // rate weights couple u_i with u_{i-1} (offset M).
            let offsets: &[usize] = if qp_settings.rate_weights.is_empty() {
                &[0]
            } else {
                &[0, M]
            };
            qp = qp.with_lift(settings.base_error_rows(), offsets);
        }
        let backend = Backend::new(kind, &qp, &stage, &qp_settings)?;
        let needs_sens = !kind.is_stage_wise()
            && (!qp_settings.state_bounds.is_empty()
                || !qp_settings.terminal_equalities.is_empty());
        let u0 = clamp(&settings, initial_input);
        Ok(QpNmpc {
            work: Workspace::new(&settings),
            sens: vec![0.0; if needs_sens { (h + 1) * N * cols } else { 0 }],
            model,
            settings,
            qp_settings,
            qp,
            dx: vec![0.0; if kind.is_stage_wise() { (h + 1) * N } else { 0 }],
            stage,
            backend,
            du: vec![0.0; cols],
            inputs: InputSequence::new(u0, h),
            previous_input: u0,
            report: QpReport::NONE,
        })
    }

    /// The NMPC settings (penalty set to 0).
    pub fn settings(&self) -> &NmpcSettings<N, M> {
        &self.settings
    }

    /// The QP settings.
    pub fn qp_settings(&self) -> &QpSettings {
        &self.qp_settings
    }

    shared_accessors!();

    /// The states predicted along the sequence by the last linearisation.
    pub fn predicted_states(&self) -> &[SVector<f64, N>] {
        &self.work.states
    }

    /// Resets after repeated failures so far.
    pub fn resets(&self) -> u64 {
        self.inputs.resets()
    }

    /// What the QP did in the last solve.
    pub fn last_qp(&self) -> &QpReport {
        &self.report
    }

    /// The condensed QP of the last linearisation (diagnostics and tests); with a stage-wise
    /// back end only its gradient and bounds are filled.
    pub fn last_problem(&self) -> &CondensedQp {
        &self.qp
    }

    /// The stage-wise QP of the last linearisation with a stage-wise back end (`None` with a
    /// condensed one).
    pub fn last_stage_problem(&self) -> Option<&StageQp> {
        self.qp_settings
            .backend
            .is_stage_wise()
            .then_some(&self.stage)
    }

    /// The scaled step `du` of the last QP (diagnostics and tests).
    pub fn last_step(&self) -> &[f64] {
        &self.du
    }

    /// Replaces the sequence (and the input applied last, the rates' reference) and forgets
    /// the QP warm start; refused (`false`) if a length or value is wrong.
    pub fn set_sequence(
        &mut self,
        sequence: &[SVector<f64, M>],
        previous: SVector<f64, M>,
    ) -> bool {
        let settings = &self.settings;
        if !previous.iter().all(|v| v.is_finite())
            || !self.inputs.replace(sequence, |u| clamp(settings, u))
        {
            return false;
        }
        self.previous_input = previous;
        self.backend.reset();
        true
    }

    /// Sets every element of the sequence to `u` (clamped into the bounds) and forgets the
    /// warm start (refused, `false`, if `u` is not finite).
    pub fn reset(&mut self, u: SVector<f64, M>) -> bool {
        let settings = &self.settings;
        let done = self.inputs.reset(u, |u| clamp(settings, u));
        if done {
            self.backend.reset();
        }
        done
    }

    /// The QP form's inputs are clamped into the hard bounds.
    fn project(settings: &NmpcSettings<N, M>, u: SVector<f64, M>) -> SVector<f64, M> {
        clamp(settings, u)
    }

    /// One sample: improves the sequence from state `x`, returns the input to apply and what
    /// happened, and shifts the sequence with `target.tail_input` (clamped) at its end.
    /// Allocates nothing with the box back end. A target whose slices do not match the
    /// settings is misuse: an error, with the sequence untouched.
    pub fn solve(
        &mut self,
        x: &SVector<f64, N>,
        target: &Target<'_, N, M>,
    ) -> Result<(SVector<f64, M>, SolveInfo), TargetError> {
        check_target(&self.settings, target)?;
        let started = self.settings.time_limit_s.map(|_| Instant::now());
        self.report = QpReport::NONE;
        let info = self.iterate(x, target, started);
        let (settings, reset_after) = (&self.settings, self.qp_settings.failures_before_reset);
        let done = self
            .inputs
            .finish(info.status, target.tail_input, Some(reset_after), |u| {
                clamp(settings, u)
            });
        if done.reset {
            // Repeated failures: the QP warm start is forgotten with the sequence.
            self.backend.reset();
            self.report.reset = true;
        }
        self.previous_input = done.applied;
        self.backend.shift(M);
        Ok((done.applied, info))
    }
}

/// `u` clamped into the settings' input bounds.
fn clamp<const N: usize, const M: usize>(
    s: &NmpcSettings<N, M>,
    u: SVector<f64, M>,
) -> SVector<f64, M> {
    SVector::from(std::array::from_fn(|j| {
        u[j].clamp(s.input_lower[j], s.input_upper[j])
    }))
}
