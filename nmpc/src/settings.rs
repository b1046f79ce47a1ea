//! Settings of the NMPC, plain data with documented defaults, validated once at setup.

use serde::{Deserialize, Serialize};

/// How the regularisation `mu` of `S = J J^T + mu I` (seed 001 eq. 28) is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind", deny_unknown_fields)]
pub enum Regularisation {
    /// `mu = relative * max(diag S) + absolute`, every iteration.
    Fixed {
        /// Relative part. Default 1e-8: invisible on a well-conditioned `S`, enough to keep an
        /// exactly singular one (a muscle at zero force) factorable.
        relative: f64,
        /// Absolute part (units of the weighted error squared). Default 1e-12.
        absolute: f64,
    },
    /// Levenberg-Marquardt adaptation: `mu` shrinks by `decrease` after an accepted full step
    /// and grows by `increase` after a shortened or rejected one, within `[min, max]`
    /// (relative to `max(diag S)`).
    Adaptive {
        /// Starting relative value.
        initial: f64,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
        /// Factor applied after a full step (< 1).
        decrease: f64,
        /// Factor applied after a failed line search (> 1).
        increase: f64,
    },
}

impl Default for Regularisation {
    fn default() -> Self {
        Regularisation::Fixed {
            relative: 1e-8,
            absolute: 1e-12,
        }
    }
}

/// Armijo backtracking on the merit `1/2 ||e||^2` (seed 001 eq. 30). As JSON, a field left out
/// takes its default (an unknown one is an error naming it).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LineSearch {
    /// Off: always take the full Newton step (`eta = 1`). Default on.
    pub enabled: bool,
    /// Sufficient-decrease constant `c1`. Default 1e-4 (Nocedal & Wright's usual value).
    pub sufficient_decrease: f64,
    /// Backtracking factor. Default 0.5.
    pub backtrack: f64,
    /// Largest number of step halvings before the iteration is rejected. Default 6
    /// (smallest step 1/64).
    pub max_backtracks: u32,
}

impl Default for LineSearch {
    fn default() -> Self {
        LineSearch {
            enabled: true,
            sufficient_decrease: 1e-4,
            backtrack: 0.5,
            max_backtracks: 6,
        }
    }
}

impl LineSearch {
    /// Armijo backtracking from the merit `merit` with slope `slope` (< 0) along the step:
    /// `trial(eta)` evaluates the merit at step width `eta` (infinite if the prediction is not
    /// finite). Returns the accepted `(eta, merit)`, if any, and the evaluations made.
    pub(crate) fn search(
        &self,
        merit: f64,
        slope: f64,
        mut trial: impl FnMut(f64) -> f64,
    ) -> (Option<(f64, f64)>, u32) {
        let mut eta = 1.0;
        let mut evaluations = 0;
        for _ in 0..=self.max_backtracks {
            evaluations += 1;
            let trial_merit = trial(eta);
            if trial_merit.is_finite()
                && (!self.enabled || trial_merit <= merit + self.sufficient_decrease * eta * slope)
            {
                return (Some((eta, trial_merit)), evaluations);
            }
            if !self.enabled {
                break;
            }
            eta *= self.backtrack;
        }
        (None, evaluations)
    }
}

/// NMPC settings for a model with `N` states and `M` inputs. The weights and bounds have no
/// default of their own (the rig's controller sets them), so as JSON every field is named; a
/// file that names only what it changes is laid over a rig's defaults by the caller
/// (`pamkit::api::partial_settings`). The [`LineSearch`] inside may be partial; a
/// [`Regularisation`] names its `kind` and every field of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NmpcSettings<const N: usize, const M: usize> {
    /// Prediction horizon `M` in samples. Default 15 (seed 001 section 6: `T_p = 75 ms` at
    /// `t_s = 5 ms`; shorter horizons oscillated on the rig).
    pub horizon: usize,
    /// Newton iterations per sample. Default 1 (seed 001 section 4: "only one iteration is
    /// performed per time step").
    pub iterations: u32,
    /// Stop iterating once `||e_w|| <= tolerance` (weighted error). Default 0: always perform
    /// the configured iterations, as the seed does (and as a real-time loop should, so that the
    /// time per sample does not depend on how well the last one went).
    pub tolerance: f64,
    /// Wall-clock limit per solve, s; `None` for no limit. Default `None`.
    pub time_limit_s: Option<f64>,
    /// Weights of the end-point state error, per state (1 / acceptable error). No default
    /// meaning: the rig's controller sets them.
    #[serde(with = "serde_arrays")]
    pub state_weights: [f64; N],
    /// Intermediate points `M_i < M` whose state error joins the end-point error
    /// (seed 001 modification 1, eq. 40). Default none.
    pub intermediate_points: Vec<usize>,
    /// Linear input outputs `y = c . u` (e.g. the mean pressure `(p_l + p_r)/2`), each with a
    /// weight; their error is evaluated on the inputs of `output_steps`.
    pub input_outputs: Vec<InputOutput<M>>,
    /// Horizon steps whose input is scored by the input outputs. Default `[0]`: the input
    /// applied now.
    pub output_steps: Vec<usize>,
    /// Input bounds `[lower, upper]` per input (seed 001 eq. 38-39), in input units.
    #[serde(with = "serde_arrays")]
    pub input_lower: [f64; M],
    /// Upper input bounds.
    #[serde(with = "serde_arrays")]
    pub input_upper: [f64; M],
    /// Weight of the input-constraint penalty `h(u) = w (u - bound)` outside the bounds (per
    /// input unit).
    pub penalty_weight: f64,
    /// Scale of each input: the solver works on `u / scale`. Default 1.
    #[serde(with = "serde_arrays")]
    pub input_scale: [f64; M],
    /// Regularisation of `S`.
    pub regularisation: Regularisation,
    /// Step-width rule.
    pub line_search: LineSearch,
}

/// A linear output of the input, `y = coefficients . u`, with its weight.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputOutput<const M: usize> {
    /// `c` in `y = c . u`.
    #[serde(with = "serde_arrays")]
    pub coefficients: [f64; M],
    /// Weight of the error `y - y_d`.
    pub weight: f64,
}

mod serde_arrays {
    //! Serde for const-generic arrays as JSON lists.
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer, const K: usize>(a: &[f64; K], s: S) -> Result<S::Ok, S::Error> {
        a.as_slice().serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>, const K: usize>(
        d: D,
    ) -> Result<[f64; K], D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        v.try_into().map_err(|v: Vec<f64>| {
            serde::de::Error::invalid_length(v.len(), &"one value per channel")
        })
    }
}

/// A setting is out of range.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[error("invalid NMPC setting `{field}`: {reason}")]
pub struct SettingsError {
    /// The field.
    pub field: String,
    /// What is wrong.
    pub reason: String,
}

fn bad(field: impl Into<String>, reason: impl Into<String>) -> SettingsError {
    SettingsError {
        field: field.into(),
        reason: reason.into(),
    }
}

impl<const N: usize, const M: usize> NmpcSettings<N, M> {
    /// Settings with the documented defaults and the given weights and bounds.
    pub fn new(state_weights: [f64; N], input_lower: [f64; M], input_upper: [f64; M]) -> Self {
        NmpcSettings {
            horizon: 15,
            iterations: 1,
            tolerance: 0.0,
            time_limit_s: None,
            state_weights,
            intermediate_points: Vec::new(),
            input_outputs: Vec::new(),
            output_steps: vec![0],
            input_lower,
            input_upper,
            penalty_weight: 0.0,
            input_scale: [1.0; M],
            regularisation: Regularisation::default(),
            line_search: LineSearch::default(),
        }
    }

    /// Checks every field; the message names the offending one.
    pub fn validate(&self) -> Result<(), SettingsError> {
        if self.horizon == 0 {
            return Err(bad("horizon", "must be at least 1"));
        }
        if self.iterations == 0 {
            return Err(bad("iterations", "must be at least 1"));
        }
        self.validate_sizes()?;
        if self.tolerance.is_nan() || self.tolerance < 0.0 {
            return Err(bad("tolerance", "must be >= 0"));
        }
        if let Some(t) = self.time_limit_s {
            if !(t > 0.0 && t.is_finite()) {
                return Err(bad(
                    "time_limit_s",
                    format!("must be finite and > 0, got {t}"),
                ));
            }
        }
        for (i, w) in self.state_weights.iter().enumerate() {
            if !(w.is_finite() && *w >= 0.0) {
                return Err(bad(
                    format!("state_weights[{i}]"),
                    "must be finite and >= 0",
                ));
            }
        }
        for (i, &p) in self.intermediate_points.iter().enumerate() {
            if p == 0 || p >= self.horizon {
                return Err(bad(
                    format!("intermediate_points[{i}]"),
                    format!("{p} must lie in 1..horizon ({})", self.horizon),
                ));
            }
        }
        for (i, &s) in self.output_steps.iter().enumerate() {
            if s >= self.horizon {
                return Err(bad(
                    format!("output_steps[{i}]"),
                    format!("{s} must be < horizon"),
                ));
            }
        }
        for (k, o) in self.input_outputs.iter().enumerate() {
            if !(o.weight.is_finite() && o.weight >= 0.0)
                || o.coefficients.iter().any(|c| !c.is_finite())
            {
                return Err(bad(
                    format!("input_outputs[{k}]"),
                    "weight and coefficients must be finite",
                ));
            }
        }
        for j in 0..M {
            let (lo, hi) = (self.input_lower[j], self.input_upper[j]);
            if lo.is_nan() || hi.is_nan() || lo >= hi {
                return Err(bad(
                    format!("input_lower[{j}]"),
                    format!("need lower < upper, got [{lo}, {hi}]"),
                ));
            }
            let s = self.input_scale[j];
            if !(s > 0.0 && s.is_finite()) {
                return Err(bad(format!("input_scale[{j}]"), "must be finite and > 0"));
            }
        }
        if !(self.penalty_weight.is_finite() && self.penalty_weight >= 0.0) {
            return Err(bad("penalty_weight", "must be finite and >= 0"));
        }
        match self.regularisation {
            Regularisation::Fixed { relative, absolute } => {
                if !(relative >= 0.0 && absolute >= 0.0 && relative + absolute > 0.0) {
                    return Err(bad(
                        "regularisation",
                        "relative and absolute must be >= 0, not both 0",
                    ));
                }
            }
            Regularisation::Adaptive {
                initial,
                min,
                max,
                decrease,
                increase,
            } => {
                if !(min > 0.0
                    && min <= initial
                    && initial <= max
                    && decrease > 0.0
                    && decrease < 1.0
                    && increase > 1.0)
                {
                    return Err(bad(
                        "regularisation",
                        "need 0 < min <= initial <= max, 0 < decrease < 1 < increase",
                    ));
                }
            }
        }
        let ls = &self.line_search;
        if !(ls.sufficient_decrease > 0.0 && ls.sufficient_decrease < 1.0) {
            return Err(bad("line_search.sufficient_decrease", "must lie in (0, 1)"));
        }
        if !(ls.backtrack > 0.0 && ls.backtrack < 1.0) {
            return Err(bad("line_search.backtrack", "must lie in (0, 1)"));
        }
        Ok(())
    }

    /// The bounds of [`crate::limits`] on the horizon, the iterations and the error rows,
    /// checked before any of them sizes an allocation.
    fn validate_sizes(&self) -> Result<(), SettingsError> {
        use crate::limits::{check, error_rows, ERROR_ROWS, HORIZON, ITERATIONS, MAX_BACKTRACKS};
        check(&HORIZON, "horizon", self.horizon)?;
        check(&ITERATIONS, "iterations", self.iterations)?;
        check(
            &MAX_BACKTRACKS,
            "line_search.max_backtracks",
            self.line_search.max_backtracks,
        )?;
        let rows = error_rows(
            N,
            M,
            self.horizon,
            self.intermediate_points.len(),
            self.input_outputs.len(),
            self.output_steps.len(),
        );
        match pamkit_poly::limits::exceeded(&ERROR_ROWS, rows) {
            Some(reason) => Err(bad(
                ERROR_ROWS.field,
                format!(
                    "{} intermediate points, {} input outputs x {} output steps, horizon {}: \
                     {reason}",
                    self.intermediate_points.len(),
                    self.input_outputs.len(),
                    self.output_steps.len(),
                    self.horizon
                ),
            )),
            None => Ok(()),
        }
    }

    /// Rows of the weighted error vector without penalties.
    pub fn base_error_rows(&self) -> usize {
        N * (1 + self.intermediate_points.len())
            + self.input_outputs.len() * self.output_steps.len()
    }
}
