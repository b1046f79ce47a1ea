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
//! Outcomes: the QP status maps one to one onto [`Status`] ([`Status::from_qp`]); an
//! infeasible, unbounded or failed QP keeps the previous (shifted) sequence, and after
//! `failures_before_reset` such samples in a row the sequence is reset to the target's tail
//! input and the QP warm start forgotten. With no active constraint and `R = mu I` the step
//! is the regularised Newton step `-J^T (J J^T + mu I)^-1 e` of eq. 27-29.

use crate::dynamics::DiscreteModel;
use crate::guess::InitialGuess;
use crate::qp::{
    BoxQp, ClarabelQp, CondensedQp, FixedDims, QpOutcome, QpSolver, QpStatus, RiccatiQp,
    SparseClarabelQp, StageQp,
};
use crate::qp_assembly::{assemble, general_rows, input_bounds, linearised, rate_merit};
use crate::qp_settings::{QpBackendKind, QpMode, QpSettings};
use crate::settings::{NmpcSettings, SettingsError};
use crate::solver::{check_target, shift_sequence, TargetError};
use crate::stage_assembly::{assemble_stages, linearised_stages, stage_shape};
use crate::status::{SolveInfo, Status};
use crate::target::Target;
use crate::workspace::Workspace;
use nalgebra::SVector;
use std::time::Instant;

/// A step within this fraction of its bound range from a bound counts as active (an
/// interior-point solution approaches its active bounds to about its tolerance).
const ACTIVE_TOLERANCE: f64 = 1e-6;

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

enum Backend<const N: usize, const M: usize> {
    Box(BoxQp),
    Clarabel(Box<ClarabelQp>),
    /// Without rate weights: compile-time stage dimensions.
    Riccati(Box<RiccatiQp<FixedDims<N, M>>>),
    /// With rate weights (augmented state of run-time size).
    RiccatiRate(Box<RiccatiQp>),
    ClarabelSparse(Box<SparseClarabelQp>),
}

impl<const N: usize, const M: usize> Backend<N, M> {
    fn new(
        kind: QpBackendKind,
        qp: &CondensedQp,
        stage: &StageQp,
        q: &QpSettings,
    ) -> Result<Backend<N, M>, SettingsError> {
        let clarabel = |e: &dyn std::fmt::Display| SettingsError {
            field: "clarabel".into(),
            reason: e.to_string(),
        };
        Ok(match kind {
            QpBackendKind::Box => Backend::Box(BoxQp::new(qp.n, q.box_max_iterations)),
            QpBackendKind::Clarabel => Backend::Clarabel(Box::new(
                ClarabelQp::new(qp, q.clarabel).map_err(|e| clarabel(&e))?,
            )),
            QpBackendKind::Riccati => match RiccatiQp::fixed(stage, q.box_max_iterations) {
                Some(r) => Backend::Riccati(Box::new(r)),
                None => Backend::RiccatiRate(Box::new(RiccatiQp::new(stage, q.box_max_iterations))),
            },
            QpBackendKind::ClarabelSparse => Backend::ClarabelSparse(Box::new(
                SparseClarabelQp::new(stage, q.clarabel).map_err(|e| clarabel(&e))?,
            )),
        })
    }

    fn solve(
        &mut self,
        qp: &CondensedQp,
        stage: &StageQp,
        du: &mut [f64],
        limit: f64,
    ) -> QpOutcome {
        match self {
            Backend::Box(b) => b.solve(qp, du, limit),
            Backend::Clarabel(c) => c.solve(qp, du, limit),
            Backend::Riccati(r) => r.solve(stage, du, limit),
            Backend::RiccatiRate(r) => r.solve(stage, du, limit),
            Backend::ClarabelSparse(c) => c.solve(stage, du, limit),
        }
    }

    fn shift(&mut self, m: usize) {
        match self {
            Backend::Box(b) => b.shift(m),
            Backend::Clarabel(c) => c.shift(m),
            Backend::Riccati(r) => r.shift(m),
            Backend::RiccatiRate(r) => r.shift(m),
            Backend::ClarabelSparse(c) => QpSolver::<StageQp>::shift(c.as_mut(), m),
        }
    }

    fn reset(&mut self) {
        match self {
            Backend::Box(b) => b.reset(),
            Backend::Clarabel(c) => c.reset(),
            Backend::Riccati(r) => r.reset(),
            Backend::RiccatiRate(r) => r.reset(),
            Backend::ClarabelSparse(c) => QpSolver::<StageQp>::reset(c.as_mut()),
        }
    }
}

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
    sequence: Vec<SVector<f64, M>>,
    trial: Vec<SVector<f64, M>>,
    previous_input: SVector<f64, M>,
    consecutive_failures: u32,
    fallbacks: u64,
    resets: u64,
    report: QpReport,
}

impl<const N: usize, const M: usize, D> std::fmt::Debug for QpNmpc<N, M, D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("QpNmpc")
            .field("qp_settings", &self.qp_settings)
            .field("fallbacks", &self.fallbacks)
            .field("resets", &self.resets)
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
            sequence: vec![u0; h],
            trial: vec![u0; h],
            previous_input: u0,
            consecutive_failures: 0,
            fallbacks: 0,
            resets: 0,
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

    /// The model.
    pub fn model(&self) -> &D {
        &self.model
    }

    /// The model, mutable (e.g. to update a disturbance estimate it carries).
    pub fn model_mut(&mut self) -> &mut D {
        &mut self.model
    }

    /// The current (already shifted) input sequence.
    pub fn sequence(&self) -> &[SVector<f64, M>] {
        &self.sequence
    }

    /// The states predicted along the sequence by the last linearisation.
    pub fn predicted_states(&self) -> &[SVector<f64, N>] {
        &self.work.states
    }

    /// Samples that fell back to the previous sequence so far.
    pub fn fallbacks(&self) -> u64 {
        self.fallbacks
    }

    /// Resets after repeated failures so far.
    pub fn resets(&self) -> u64 {
        self.resets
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
        let finite = |u: &SVector<f64, M>| u.iter().all(|v| v.is_finite());
        if sequence.len() != self.sequence.len()
            || !sequence.iter().all(finite)
            || !finite(&previous)
        {
            return false;
        }
        for (s, u) in self.sequence.iter_mut().zip(sequence) {
            *s = clamp(&self.settings, *u);
        }
        self.previous_input = previous;
        self.backend.reset();
        true
    }

    /// Sets every element of the sequence to `u` (clamped into the bounds) and forgets the
    /// warm start (refused, `false`, if `u` is not finite).
    pub fn reset(&mut self, u: SVector<f64, M>) -> bool {
        if !u.iter().all(|v| v.is_finite()) {
            return false;
        }
        let u = clamp(&self.settings, u);
        self.sequence.iter_mut().for_each(|s| *s = u);
        self.backend.reset();
        true
    }

    /// Replaces the sequence by an inverse-model guess (seed 001 modification 2), clamped into
    /// the bounds; a guess with a non-finite entry is refused and `false` returned.
    pub fn warm_start(
        &mut self,
        guess: &dyn InitialGuess<M>,
        t_s: f64,
        sample_time_s: f64,
    ) -> bool {
        guess.fill(t_s, sample_time_s, &mut self.trial);
        if !self.trial.iter().all(|u| u.iter().all(|v| v.is_finite())) {
            return false;
        }
        for (s, u) in self.sequence.iter_mut().zip(&self.trial) {
            *s = clamp(&self.settings, *u);
        }
        true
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
        if info.status.is_fallback() {
            self.fallbacks += 1;
            self.consecutive_failures += 1;
            if self.consecutive_failures >= self.qp_settings.failures_before_reset
                && self.reset(target.tail_input)
            {
                self.resets += 1;
                self.consecutive_failures = 0;
                self.report.reset = true;
            }
        } else {
            self.consecutive_failures = 0;
        }
        let applied = self.sequence[0];
        self.previous_input = applied;
        let tail = clamp(&self.settings, target.tail_input);
        shift_sequence(&mut self.sequence, tail);
        self.backend.shift(M);
        Ok((applied, info))
    }

    fn merit(&mut self, target: &Target<'_, N, M>, trial: bool) -> f64 {
        let u = if trial { &self.trial } else { &self.sequence };
        self.work.error(&self.settings, target, u)
            + rate_merit(&self.qp_settings, u, &self.previous_input)
    }

    fn iterate(
        &mut self,
        x: &SVector<f64, N>,
        target: &Target<'_, N, M>,
        started: Option<Instant>,
    ) -> SolveInfo {
        let mut info = SolveInfo {
            status: Status::NonFinite,
            iterations: 0,
            initial_error: f64::NAN,
            final_error: f64::NAN,
            regularisation: self.qp_settings.step_weight,
            step_width: 0.0,
            active_penalties: 0,
            trials: 0,
        };
        let finite_inputs = self
            .sequence
            .iter()
            .all(|u| u.iter().all(|v| v.is_finite()));
        if !x.iter().all(|v| v.is_finite()) || !target.is_finite() || !finite_inputs {
            return info;
        }
        if self
            .work
            .predict(&self.model, x, &self.sequence, true)
            .is_err()
        {
            return info;
        }
        let mut merit = self.merit(target, false);
        info.initial_error = (2.0 * merit).sqrt();
        info.final_error = info.initial_error;
        info.status = Status::IterationLimit;
        let (iterations, tolerance) = match self.qp_settings.mode {
            QpMode::Rti => (1, 0.0),
            QpMode::Sqp {
                iterations,
                tolerance,
            } => (iterations, tolerance),
        };
        let limit = self.settings.time_limit_s.unwrap_or(f64::INFINITY);
        let elapsed = || started.map_or(0.0, |t| t.elapsed().as_secs_f64());
        let scale = self.settings.input_scale;
        let mut improved = false;
        for iteration in 0..iterations {
            if iteration > 0 && elapsed() >= limit {
                info.status = Status::TimeLimit;
                break;
            }
            info.iterations = iteration + 1;
            let stage_wise = self.qp_settings.backend.is_stage_wise();
            if stage_wise {
                // The stage-wise form needs no chain-rule Jacobian; the condensed QP keeps
                // the bounds only.
                let (lower, upper) = (&mut self.qp.lower, &mut self.qp.upper);
                input_bounds(
                    &self.settings,
                    &self.sequence,
                    self.work.horizon,
                    lower,
                    upper,
                );
                assemble_stages(
                    &self.work,
                    &self.settings,
                    &self.qp_settings,
                    &self.sequence,
                    &self.previous_input,
                    target,
                    &mut self.stage,
                );
            } else {
                self.work.jacobian(&self.settings);
                assemble(
                    &self.work,
                    &self.settings,
                    &self.qp_settings,
                    &self.sequence,
                    &self.previous_input,
                    target,
                    &mut self.sens,
                    &mut self.qp,
                );
            }
            self.du.iter_mut().for_each(|v| *v = 0.0);
            let outcome =
                self.backend
                    .solve(&self.qp, &self.stage, &mut self.du, limit - elapsed());
            let r = &mut self.report;
            r.status = outcome.status;
            r.qps += 1;
            r.qp_iterations += outcome.iterations;
            r.certificate_residual = outcome.certificate_residual;
            let finite_step = self.du.iter().all(|v| v.is_finite());
            if !outcome.status.is_usable() || !finite_step {
                let failed = if finite_step {
                    Status::from_qp(outcome.status, Status::IterationLimit)
                } else {
                    Status::NumericalError
                };
                info.status = if improved {
                    Status::IterationLimit
                } else {
                    failed
                };
                break;
            }
            let qp = &self.qp;
            for (d, (lo, hi)) in self.du.iter_mut().zip(qp.lower.iter().zip(&qp.upper)) {
                *d = d.clamp(*lo, *hi);
            }
            r.active_bounds = self
                .du
                .iter()
                .zip(qp.lower.iter().zip(&qp.upper))
                .filter(|(d, (lo, hi))| {
                    let near = ACTIVE_TOLERANCE * (**hi - **lo);
                    **d - **lo <= near || **hi - **d <= near
                })
                .count();
            let (linearised, slope) = if stage_wise {
                linearised_stages(
                    &self.work,
                    &self.settings,
                    &self.stage,
                    &self.du,
                    &mut self.dx,
                )
            } else {
                linearised(&self.work, qp, &self.du)
            };
            let step_norm = self.du.iter().fold(0.0f64, |m, d| m.max(d.abs()));
            let qp_status = Status::from_qp(outcome.status, Status::IterationLimit);
            if self.qp_settings.mode == QpMode::Rti {
                for (i, u) in self.sequence.iter_mut().enumerate() {
                    for j in 0..M {
                        u[j] += scale[j] * self.du[i * M + j];
                    }
                    *u = clamp(&self.settings, *u);
                }
                // The linearised error ||e + J du|| (no second prediction in RTI).
                info.final_error = linearised.sqrt();
                info.step_width = 1.0;
                info.status = qp_status;
                break;
            }
            // SQP: Armijo on the merit (seed 001 eq. 30).
            let (work, model, settings) = (&mut self.work, &self.model, &self.settings);
            let (trial, sequence, du) = (&mut self.trial, &self.sequence, &self.du);
            let (q, previous) = (&self.qp_settings, &self.previous_input);
            let (accepted, evaluations) = settings.line_search.search(merit, slope, |eta| {
                for (i, (t, u)) in trial.iter_mut().zip(sequence).enumerate() {
                    for j in 0..M {
                        t[j] = u[j] + eta * scale[j] * du[i * M + j];
                    }
                    *t = clamp(settings, *t);
                }
                if work.predict(model, x, trial, false).is_ok() {
                    work.error(settings, target, trial) + rate_merit(q, trial, previous)
                } else {
                    f64::INFINITY
                }
            });
            info.trials += evaluations;
            let Some((eta, trial_merit)) = accepted else {
                info.status = if improved {
                    Status::IterationLimit
                } else {
                    Status::LineSearchFailed
                };
                break;
            };
            improved = true;
            std::mem::swap(&mut self.sequence, &mut self.trial);
            merit = trial_merit;
            info.step_width = eta;
            info.final_error = (2.0 * merit).sqrt();
            info.status = qp_status;
            if step_norm * eta <= tolerance {
                if qp_status == Status::IterationLimit {
                    info.status = Status::Converged;
                }
                break;
            }
            if iteration + 1 < iterations {
                if self
                    .work
                    .predict(&self.model, x, &self.sequence, true)
                    .is_err()
                {
                    info.status = Status::NonFinite;
                    break;
                }
                merit = self.merit(target, false);
            }
        }
        info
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
