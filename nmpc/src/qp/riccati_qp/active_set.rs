//! The primal active set over the Riccati subspace minimiser (module docs of [`super`]; the
//! logic of [`crate::qp::BoxQp`], Nocedal & Wright alg. 16.3 for bounds): step to the
//! minimiser until a bound blocks, then free the input with the most negative multiplier.

use super::{RiccatiQp, StageDims};
use crate::qp::RELATIVE_TOLERANCE;
use crate::qp::{
    bounds_cross, most_negative_multiplier, reset_working, shift_working, start_in_box, Bound,
    QpOutcome, QpSolver, QpStatus, StageQp,
};

impl<D: StageDims> QpSolver<StageQp> for RiccatiQp<D> {
    fn solve(&mut self, qp: &StageQp, x: &mut [f64], _time_limit_s: f64) -> QpOutcome {
        let (h, nu, na) = (self.horizon, self.dims.nu(), self.dims.na());
        let n = h * nu;
        let mut outcome = QpOutcome::FAILED;
        let rate_na = if qp.rate.is_empty() {
            qp.nx
        } else {
            qp.nx + qp.nu
        };
        if qp.horizon != h || qp.nu != nu || qp.nx != self.dims.nx() || rate_na != na {
            return outcome;
        }
        if qp.has_general_rows() || x.len() < n || !qp.is_finite() {
            return outcome;
        }
        if bounds_cross(&qp.lower[..n], &qp.upper[..n]) {
            outcome.status = QpStatus::PrimalInfeasible;
            outcome.certificate_residual = 0.0;
            return outcome;
        }
        start_in_box(
            &mut x[..n],
            &mut self.working[..n],
            &qp.lower[..n],
            &qp.upper[..n],
        );
        self.prepare(qp);
        self.pm[h * na * na..].copy_from_slice(&self.qa[h * na * na..]);
        self.pv[h * na..].copy_from_slice(&self.qv[h * na..]);
        self.valid_from = h;
        self.curvature = 0.0;
        for _ in 0..self.max_iterations {
            if !self.sweep(x) {
                return outcome;
            }
            self.minimiser();
            let mut step_norm: f64 = 0.0;
            let mut x_norm: f64 = 1.0;
            for ((xi, ti), wi) in x[..n].iter().zip(&self.trial).zip(&self.working) {
                x_norm = x_norm.max(xi.abs());
                if *wi == Bound::Free {
                    step_norm = step_norm.max((ti - xi).abs());
                }
            }
            if step_norm > RELATIVE_TOLERANCE * x_norm {
                let mut alpha = 1.0;
                let mut blocking = None;
                for i in (0..n).filter(|&i| self.working[i] == Bound::Free) {
                    let p = self.trial[i] - x[i];
                    let room = if p < 0.0 {
                        (qp.lower[i] - x[i]) / p
                    } else if p > 0.0 {
                        (qp.upper[i] - x[i]) / p
                    } else {
                        continue;
                    };
                    if room < alpha {
                        alpha = room.max(0.0);
                        blocking = Some((i, if p < 0.0 { Bound::Lower } else { Bound::Upper }));
                    }
                }
                for i in (0..n).filter(|&i| self.working[i] == Bound::Free) {
                    let p = self.trial[i] - x[i];
                    x[i] = (x[i] + alpha * p).clamp(qp.lower[i], qp.upper[i]);
                }
                outcome.iterations += 1;
                if let Some((i, bound)) = blocking {
                    x[i] = if bound == Bound::Lower {
                        qp.lower[i]
                    } else {
                        qp.upper[i]
                    };
                    self.working[i] = bound;
                    self.touch(i);
                    continue;
                }
            }
            // Subspace minimiser: multipliers of the fixed inputs (none fixed: optimal).
            if self.working.iter().all(|b| *b == Bound::Free) {
                outcome.status = QpStatus::Solved;
                return outcome;
            }
            self.gradient_at(x);
            let scale =
                1.0 + self.curvature + self.gradient.iter().fold(0.0f64, |m, g| m.max(g.abs()));
            let worst = most_negative_multiplier(
                &self.working[..n],
                &qp.lower[..n],
                &qp.upper[..n],
                &self.gradient,
                RELATIVE_TOLERANCE * scale,
            );
            let Some(i) = worst else {
                outcome.status = QpStatus::Solved;
                return outcome;
            };
            self.working[i] = Bound::Free;
            self.touch(i);
            outcome.iterations += 1;
        }
        outcome.status = QpStatus::MaxIterations;
        outcome
    }

    fn shift(&mut self, m: usize) {
        shift_working(&mut self.working, m);
    }

    fn reset(&mut self) {
        reset_working(&mut self.working);
    }
}
