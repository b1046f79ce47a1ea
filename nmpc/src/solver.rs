//! The Newton-Raphson NMPC iteration of seed 001, section 4:
//!
//! ```text
//!   e   = phi_M(x_k, u_{k,M}) - x_d  (+ intermediate points, input outputs, penalties)
//!   J   = d e / d u_{k,M}                                      (chain rule, eq. 34-37)
//!   S   = J J^T + mu I,  lambda = S^-1 e  (Cholesky)          (eq. 27-28)
//!   du  = -J^T lambda  (the minimum-norm Newton step)         (eq. 29)
//!   v   = u + eta du,  eta by Armijo on 1/2 ||e||^2           (eq. 30)
//!   u_k = first m elements of v (one input);  shift v, insert u_d at the tail  (eq. 31-33)
//! ```

use crate::accessors::shared_accessors;
use crate::cholesky::solve;
use crate::dynamics::DiscreteModel;
use crate::guess::InitialGuess;
use crate::sequence::{after_failure, InputSequence};
use crate::settings::{NmpcSettings, Regularisation, SettingsError};
use crate::status::{SolveInfo, Status};
use crate::target::Target;
use crate::workspace::Workspace;
use nalgebra::SVector;
use regularisation::{adapt_mu, factor_regularised};
use std::time::Instant;

mod diagnostics;
mod regularisation;

pub use diagnostics::Linearisation;

/// The NMPC controller: model, settings, workspace and the current input sequence.
#[derive(Clone, Debug)]
pub struct Nmpc<const N: usize, const M: usize, D> {
    model: D,
    settings: NmpcSettings<N, M>,
    work: Workspace<N, M>,
    inputs: InputSequence<M>,
    mu_relative: f64,
}

/// A target does not match the settings (a slice of the wrong length).
#[derive(Debug, thiserror::Error, Clone, PartialEq, Eq)]
#[error("target.{field} has {found} entries, the settings need {expected}")]
pub struct TargetError {
    /// The target field.
    pub field: &'static str,
    /// Entries the settings need.
    pub expected: usize,
    /// Entries given.
    pub found: usize,
}

/// A weighted error below this is rounding noise (weights make one unit the resolution that
/// matters, e.g. 1 mm): no Newton step can improve it, and the Armijo test would only
/// compare rounding errors.
const ROUNDING_FLOOR: f64 = 1e-12;

impl<const N: usize, const M: usize, D: DiscreteModel<N, M>> Nmpc<N, M, D> {
    /// Validates the settings and allocates the workspace; the input sequence starts at
    /// `initial_input` everywhere.
    pub fn new(
        model: D,
        settings: NmpcSettings<N, M>,
        initial_input: SVector<f64, M>,
    ) -> Result<Nmpc<N, M, D>, SettingsError> {
        settings.validate()?;
        if initial_input.iter().any(|v| !v.is_finite()) {
            return Err(SettingsError {
                field: "initial_input".into(),
                reason: "must be finite".into(),
            });
        }
        let h = settings.horizon;
        let mu_relative = match settings.regularisation {
            Regularisation::Fixed { relative, .. } => relative,
            Regularisation::Adaptive { initial, .. } => initial,
        };
        Ok(Nmpc {
            work: Workspace::new(&settings),
            model,
            settings,
            inputs: InputSequence::new(initial_input, h),
            mu_relative,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &NmpcSettings<N, M> {
        &self.settings
    }

    shared_accessors!();

    /// The states predicted along the sequence by the last solve's final evaluation.
    pub fn predicted_states(&self) -> &[SVector<f64, N>] {
        &self.work.states
    }

    /// Sets every element of the sequence to `u` (refused, returning `false`, if `u` is not
    /// finite).
    pub fn reset(&mut self, u: SVector<f64, M>) -> bool {
        self.inputs.reset(u, |u| u)
    }

    /// The penalty form keeps inputs as they are (the bounds are penalties, eq. 38-39).
    fn project(_settings: &NmpcSettings<N, M>, u: SVector<f64, M>) -> SVector<f64, M> {
        u
    }

    /// One NMPC sample: improves the sequence from state `x`, returns the input to apply now
    /// and what happened, and shifts the sequence for the next sample with `target.tail_input`
    /// at its end (the previous last input is repeated if the tail is not finite). Allocates
    /// nothing. A target whose slices do not match the settings is misuse: an error, with the
    /// sequence untouched.
    pub fn solve(
        &mut self,
        x: &SVector<f64, N>,
        target: &Target<'_, N, M>,
    ) -> Result<(SVector<f64, M>, SolveInfo), TargetError> {
        self.check_target(target)?;
        let started = self.settings.time_limit_s.map(|_| Instant::now());
        let info = self.iterate(x, target, started);
        let done = self
            .inputs
            .finish(info.status, target.tail_input, None, |u| u);
        Ok((done.applied, info))
    }

    fn check_target(&self, target: &Target<'_, N, M>) -> Result<(), TargetError> {
        check_target(&self.settings, target)
    }

    fn iterate(
        &mut self,
        x: &SVector<f64, N>,
        target: &Target<'_, N, M>,
        started: Option<Instant>,
    ) -> SolveInfo {
        let mut info = SolveInfo::not_started(0.0);
        // Inputs: the sequence is checked here once; trials stay finite because the step is
        // checked before the line search.
        if !self.inputs.can_start(x, target) {
            return info;
        }
        let (s, w, inputs) = (&self.settings, &mut self.work, &mut self.inputs);
        if w.predict(&self.model, x, &inputs.current, true).is_err() {
            return info;
        }
        let mut merit = w.error(s, target, &inputs.current);
        info.initial_error = (2.0 * merit).sqrt();
        info.final_error = info.initial_error;
        info.status = Status::IterationLimit;
        // Whether the workspace holds the evaluation of `sequence`.
        let mut current = true;
        // Whether any step was accepted (a later failure then still returns an improvement).
        let mut improved = false;
        let tolerance = s.tolerance.max(ROUNDING_FLOOR);
        for iteration in 0..s.iterations {
            if info.final_error <= tolerance {
                info.status = Status::Converged;
                break;
            }
            if let (Some(t0), Some(limit)) = (started, s.time_limit_s) {
                if iteration > 0 && t0.elapsed().as_secs_f64() >= limit {
                    info.status = Status::TimeLimit;
                    break;
                }
            }
            info.iterations = iteration + 1;
            info.active_penalties = w.penalties.len();
            // Newton direction (eq. 27-29).
            w.jacobian(s);
            let Some(mu) = factor_regularised(w, s, self.mu_relative) else {
                info.status = after_failure(improved, Status::FactorizationFailed);
                break;
            };
            info.regularisation = mu;
            let rows = w.rows;
            w.lambda[..rows].copy_from_slice(&w.err[..rows]);
            solve(&w.s, rows, w.max_rows, &mut w.lambda);
            let lambda = std::mem::take(&mut w.lambda);
            let mut step = std::mem::take(&mut w.step);
            w.transpose_times(&lambda, &mut step);
            step.iter_mut().for_each(|v| *v = -*v);
            // Directional derivative of the merit: e^T J du.
            let mut slope = 0.0;
            let cols = w.cols();
            for a in 0..rows {
                let ra = &w.jac[a * cols..(a + 1) * cols];
                slope += w.err[a] * ra.iter().zip(&step).map(|(j, d)| j * d).sum::<f64>();
            }
            w.lambda = lambda;
            w.step = step;
            if !slope.is_finite() || w.step.iter().any(|v| !v.is_finite()) {
                info.status = after_failure(improved, Status::FactorizationFailed);
                break;
            }
            // Step width (eq. 30).
            current = false;
            let (accepted, evaluations) = s.line_search.search(merit, slope, |eta| {
                inputs.set_trial(eta, &s.input_scale, &w.step, |u| u);
                if w.predict(&self.model, x, &inputs.trial, false).is_ok() {
                    w.error(s, target, &inputs.trial)
                } else {
                    f64::INFINITY
                }
            });
            info.trials += evaluations;
            let Some((eta, trial_merit)) = accepted else {
                adapt_mu(&s.regularisation, &mut self.mu_relative, false);
                info.status = after_failure(improved, Status::LineSearchFailed);
                break;
            };
            improved = true;
            adapt_mu(&s.regularisation, &mut self.mu_relative, eta == 1.0);
            inputs.accept_trial();
            current = true;
            merit = trial_merit;
            info.step_width = eta;
            info.final_error = (2.0 * merit).sqrt();
            if iteration + 1 < s.iterations {
                // Re-linearise at the new sequence for the next iteration.
                if w.predict(&self.model, x, &inputs.current, true).is_err() {
                    info.status = Status::NonFinite;
                    break;
                }
                merit = w.error(s, target, &inputs.current);
            }
            if info.final_error <= tolerance {
                info.status = Status::Converged;
            }
        }
        // `sequence` is the best iterate (OpEn's rule): it changes only by accepted steps, which
        // lower the merit. Leave the workspace describing it (after a failed line search it
        // holds the last trial).
        if !current && w.predict(&self.model, x, &inputs.current, false).is_ok() {
            w.error(s, target, &inputs.current);
        }
        info
    }
}

/// Checks that the target's slices match the settings.
pub(crate) fn check_target<const N: usize, const M: usize>(
    s: &NmpcSettings<N, M>,
    target: &Target<'_, N, M>,
) -> Result<(), TargetError> {
    if target.intermediate_states.len() != s.intermediate_points.len() {
        return Err(TargetError {
            field: "intermediate_states",
            expected: s.intermediate_points.len(),
            found: target.intermediate_states.len(),
        });
    }
    if target.outputs.len() != s.input_outputs.len() {
        return Err(TargetError {
            field: "outputs",
            expected: s.input_outputs.len(),
            found: target.outputs.len(),
        });
    }
    Ok(())
}
