//! One sample's iterations of the constrained NMPC (module docs of [`super`]): linearise, build
//! the condensed or stage-wise QP, solve it, project the step into the input bounds, then the
//! full step (RTI) or the Armijo line search on the merit `1/2 ||e||^2 + 1/2 ||r||^2` (SQP,
//! seed 001 eq. 30).

use super::{clamp, QpNmpc};
use crate::dynamics::DiscreteModel;
use crate::qp_assembly::{assemble, input_bounds, linearised, rate_merit};
use crate::qp_settings::QpMode;
use crate::sequence::after_failure;
use crate::stage_assembly::{assemble_stages, linearised_stages};
use crate::status::{SolveInfo, Status};
use crate::target::Target;
use nalgebra::SVector;
use std::time::Instant;

/// A step within this fraction of its bound range from a bound counts as active (an
/// interior-point solution approaches its active bounds to about its tolerance).
const ACTIVE_TOLERANCE: f64 = 1e-6;

impl<const N: usize, const M: usize, D: DiscreteModel<N, M>> QpNmpc<N, M, D> {
    fn merit(&mut self, target: &Target<'_, N, M>, trial: bool) -> f64 {
        let u = if trial {
            &self.inputs.trial
        } else {
            &self.inputs.current
        };
        self.work.error(&self.settings, target, u)
            + rate_merit(&self.qp_settings, u, &self.previous_input)
    }

    pub(super) fn iterate(
        &mut self,
        x: &SVector<f64, N>,
        target: &Target<'_, N, M>,
        started: Option<Instant>,
    ) -> SolveInfo {
        let mut info = SolveInfo::not_started(self.qp_settings.step_weight);
        if !self.inputs.can_start(x, target) {
            return info;
        }
        if self
            .work
            .predict(&self.model, x, &self.inputs.current, true)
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
                    &self.inputs.current,
                    self.work.horizon,
                    lower,
                    upper,
                );
                assemble_stages(
                    &self.work,
                    &self.settings,
                    &self.qp_settings,
                    &self.inputs.current,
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
                    &self.inputs.current,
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
                info.status = after_failure(improved, failed);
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
                for (i, u) in self.inputs.current.iter_mut().enumerate() {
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
            let (inputs, du) = (&mut self.inputs, &self.du);
            let (q, previous) = (&self.qp_settings, &self.previous_input);
            let (accepted, evaluations) = settings.line_search.search(merit, slope, |eta| {
                inputs.set_trial(eta, &scale, du, |u| clamp(settings, u));
                let trial = &inputs.trial;
                if work.predict(model, x, trial, false).is_ok() {
                    work.error(settings, target, trial) + rate_merit(q, trial, previous)
                } else {
                    f64::INFINITY
                }
            });
            info.trials += evaluations;
            let Some((eta, trial_merit)) = accepted else {
                info.status = after_failure(improved, Status::LineSearchFailed);
                break;
            };
            improved = true;
            self.inputs.accept_trial();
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
                    .predict(&self.model, x, &self.inputs.current, true)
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
