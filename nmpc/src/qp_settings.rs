//! Settings of the constrained Gauss-Newton QP variant of the NMPC (see [`crate::qp_nmpc`]),
//! plain data with documented defaults, validated once at setup.

use crate::qp::ClarabelTuning;
use crate::settings::SettingsError;
use serde::{Deserialize, Serialize};

/// Which back end solves the QP.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum QpBackendKind {
    /// Dense primal active set, input bounds only (allocation-free).
    Box,
    /// Clarabel on the condensed QP: input bounds and every general constraint.
    Clarabel,
    /// Riccati recursion inside a primal active set on the stage-wise QP, input bounds only
    /// (linear in the horizon, allocation-free).
    Riccati,
    /// Clarabel on the stage-wise (sparse, multiple-shooting) QP: input bounds and every
    /// general constraint, a banded KKT system.
    ClarabelSparse,
}

impl QpBackendKind {
    /// Whether the back end solves the stage-wise QP ([`crate::qp::StageQp`]) instead of the
    /// condensed one.
    pub fn is_stage_wise(self) -> bool {
        matches!(self, QpBackendKind::Riccati | QpBackendKind::ClarabelSparse)
    }

    /// Whether the back end handles general rows (rate limits, state bounds, terminal
    /// equalities).
    pub fn has_general_rows(self) -> bool {
        matches!(
            self,
            QpBackendKind::Clarabel | QpBackendKind::ClarabelSparse
        )
    }

    /// The name of the `pamkit bench nmpc --variant` that uses it.
    pub fn variant_name(self) -> &'static str {
        match self {
            QpBackendKind::Box => "qp-box",
            QpBackendKind::Clarabel => "qp-clarabel",
            QpBackendKind::Riccati => "qp-riccati",
            QpBackendKind::ClarabelSparse => "qp-clarabel-sparse",
        }
    }

    /// Every back end.
    pub const ALL: [QpBackendKind; 4] = [
        QpBackendKind::Box,
        QpBackendKind::Clarabel,
        QpBackendKind::Riccati,
        QpBackendKind::ClarabelSparse,
    ];
}

/// How many QPs per sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind", deny_unknown_fields)]
pub enum QpMode {
    /// Real-time iteration: one QP per sample, full step (the seed's one iteration per
    /// sample, with hard bounds).
    Rti,
    /// Sequential QP: re-linearise and solve until `||du||_inf <= tolerance` (scaled inputs)
    /// or `iterations` QPs, each step shortened by Armijo backtracking on the merit with the
    /// NMPC's `line_search` settings.
    Sqp {
        /// QP iterations per sample at most.
        iterations: u32,
        /// Step tolerance, scaled input units.
        tolerance: f64,
    },
}

/// Bounds on one state along the whole horizon (steps 1..=M), linearised through the
/// prediction's sensitivities.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateBound {
    /// State index.
    pub state: usize,
    /// Lower bound, state units (finite).
    pub lower: f64,
    /// Upper bound, state units (finite).
    pub upper: f64,
}

/// Settings of the QP variant (the NMPC settings give horizon, weights, input bounds and scale,
/// time limit; their penalty is not used: the bounds are hard). As JSON, a field left out takes
/// its default ([`QpSettings::default`], the one documented on each field; the nested
/// [`ClarabelTuning`] too), and an unknown one is an error naming it. A [`QpMode`] names its
/// `kind` and every field of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct QpSettings {
    /// Back end. Default [`QpBackendKind::Box`].
    pub backend: QpBackendKind,
    /// Mode. Default [`QpMode::Rti`].
    pub mode: QpMode,
    /// `R = step_weight I` in `1/2 ||du||^2_R` (scaled input units). Default 1e-3: with the
    /// linear axis' weights `J^T J` has diagonal entries of order 1-100 per bar^2, so the
    /// step is damped only in directions the error does not see (Levenberg-Marquardt
    /// damping; `R > 0` also makes the condensed Hessian positive definite, which the
    /// horizon's `M m` inputs against `n + 1` error rows would not).
    pub step_weight: f64,
    /// Weights of the input rates `u_i - u_{i-1}` (per input unit, one per input; empty for
    /// none; `u_{-1}` is the input applied last). Default none.
    pub rate_weights: Vec<f64>,
    /// Hard limits `|u_i - u_{i-1}| <= rate_limit` per sample (input units, one per input;
    /// empty for none). Default none. Needs a Clarabel back end.
    pub rate_limit: Vec<f64>,
    /// State bounds along the horizon. Default none. Needs a Clarabel back end.
    pub state_bounds: Vec<StateBound>,
    /// States whose end-of-horizon value must equal the target's (linearised terminal
    /// equalities). Default none. Needs a Clarabel back end.
    pub terminal_equalities: Vec<usize>,
    /// Consecutive failed samples after which the sequence is reset to the target's tail
    /// input and the warm start forgotten. Default 3 (15 ms at the seed's 5 ms: long enough
    /// to ride out one bad measurement, short enough that a stale sequence does not drive the
    /// rig for long).
    pub failures_before_reset: u32,
    /// Working-set changes per QP of the active-set back ends (box and Riccati) at most.
    /// Default 200 (the QP has `M m` = 30 variables at the seed's horizon; a cold start needs
    /// at most about one change per variable).
    pub box_max_iterations: u32,
    /// Clarabel settings.
    pub clarabel: ClarabelTuning,
    /// Stages per block of the partial condensing of the `clarabel-sparse` back end: the
    /// states of stages without cost or constraint are eliminated inside blocks of at most
    /// this many stages (1: every state is a variable, multiple shooting; 0: the whole
    /// horizon, only the costed and constrained states remain). Default
    /// [`DEFAULT_CONDENSING_BLOCK`].
    pub condensing_block: usize,
}

/// The default of [`QpSettings::condensing_block`]: 0, the whole horizon. Measured on the
/// seed 001 outer loop (docs/nmpc-sparse.md, `pamkit bench nmpc-scaling --horizons 15,60,120
/// --variants qp-clarabel,qp-clarabel-sparse --qp-settings F`, one run per block length at a
/// load average of 7): the median solve at M = 60 / 120 was 744 / 1676 us with blocks of 1
/// stage, 482 / 1100 with 5, 451 / 957 with 20 and 424 / 925 with the whole horizon, against
/// 468-518 / 1077-1175 us for the condensed Clarabel in the same runs. Fewer kept states mean
/// a smaller KKT system (`3 M m + 2 n` rows with input bounds only, against `3 M m + 2 M n`
/// for multiple shooting), and Clarabel's cost per iteration grows with its size.
pub const DEFAULT_CONDENSING_BLOCK: usize = 0;

impl Default for QpSettings {
    fn default() -> Self {
        QpSettings {
            backend: QpBackendKind::Box,
            mode: QpMode::Rti,
            step_weight: 1e-3,
            rate_weights: Vec::new(),
            rate_limit: Vec::new(),
            state_bounds: Vec::new(),
            terminal_equalities: Vec::new(),
            failures_before_reset: 3,
            box_max_iterations: 200,
            clarabel: ClarabelTuning::default(),
            condensing_block: DEFAULT_CONDENSING_BLOCK,
        }
    }
}

fn bad(field: impl Into<String>, reason: impl Into<String>) -> SettingsError {
    SettingsError {
        field: field.into(),
        reason: reason.into(),
    }
}

impl QpSettings {
    /// Whether the QP has general rows (rate limits, state bounds, terminal equalities).
    pub fn has_general_rows(&self) -> bool {
        !self.rate_limit.is_empty()
            || !self.state_bounds.is_empty()
            || !self.terminal_equalities.is_empty()
    }

    /// Checks every field for a model with `n` states and `m` inputs; the message names the
    /// offending one.
    pub fn validate(&self, n: usize, m: usize) -> Result<(), SettingsError> {
        {
            use crate::limits::{check, ITERATIONS, QP_ITERATIONS, QP_STATE_ROWS};
            check(&QP_STATE_ROWS, "state_bounds", self.state_bounds.len())?;
            check(
                &QP_STATE_ROWS,
                "terminal_equalities",
                self.terminal_equalities.len(),
            )?;
            if let QpMode::Sqp { iterations, .. } = self.mode {
                check(&ITERATIONS, "mode.iterations", iterations)?;
            }
            check(
                &QP_ITERATIONS,
                "box_max_iterations",
                self.box_max_iterations,
            )?;
            check(&QP_ITERATIONS, "clarabel.max_iter", self.clarabel.max_iter)?;
        }
        if !(self.step_weight > 0.0 && self.step_weight.is_finite()) {
            return Err(bad("step_weight", "must be finite and > 0"));
        }
        for (name, v) in [
            ("rate_weights", &self.rate_weights),
            ("rate_limit", &self.rate_limit),
        ] {
            if !v.is_empty() && v.len() != m {
                return Err(bad(
                    name,
                    format!("needs {m} entries (one per input) or none"),
                ));
            }
            if let Some(i) = v.iter().position(|w| !(w.is_finite() && *w >= 0.0)) {
                return Err(bad(format!("{name}[{i}]"), "must be finite and >= 0"));
            }
        }
        for (k, b) in self.state_bounds.iter().enumerate() {
            if b.state >= n {
                return Err(bad(
                    format!("state_bounds[{k}].state"),
                    format!("must be < {n}"),
                ));
            }
            if !(b.lower.is_finite() && b.upper.is_finite() && b.lower <= b.upper) {
                return Err(bad(
                    format!("state_bounds[{k}]"),
                    "need finite lower <= upper",
                ));
            }
        }
        if let Some(k) = self.terminal_equalities.iter().position(|&s| s >= n) {
            return Err(bad(
                format!("terminal_equalities[{k}]"),
                format!("must be < {n}"),
            ));
        }
        if !self.backend.has_general_rows() && self.has_general_rows() {
            return Err(bad(
                "backend",
                "the box and riccati back ends handle input bounds only; rate limits, state \
                 bounds and terminal equalities need `clarabel` or `clarabel-sparse`",
            ));
        }
        if let QpMode::Sqp {
            iterations,
            tolerance,
        } = self.mode
        {
            if iterations == 0 {
                return Err(bad("mode.iterations", "must be at least 1"));
            }
            if !(tolerance >= 0.0 && tolerance.is_finite()) {
                return Err(bad("mode.tolerance", "must be finite and >= 0"));
            }
        }
        if self.box_max_iterations == 0 {
            return Err(bad("box_max_iterations", "must be at least 1"));
        }
        let c = &self.clarabel;
        if c.max_iter == 0 {
            return Err(bad("clarabel.max_iter", "must be at least 1"));
        }
        if !(c.tolerance > 0.0 && c.tolerance < 1.0) {
            return Err(bad("clarabel.tolerance", "must lie in (0, 1)"));
        }
        Ok(())
    }
}
