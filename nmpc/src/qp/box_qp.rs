//! Dense box QP `min 1/2 x^T H x + g^T x, lower <= x <= upper` (`H` positive definite) by a
//! primal active-set method (Nocedal & Wright, Numerical Optimization, 2nd ed., alg. 16.3,
//! specialised to bounds):
//!
//! - the working set `W` fixes variables at a bound; the free ones `F` solve
//!   `H_FF p = -(H x + g)_F` with a Cholesky factor `L L^T = H_FF` kept in the order the
//!   variables were freed;
//! - a step blocked by a bound adds that variable to `W`: its row and column leave the factor
//!   (the row is deleted, the rest made triangular again by Givens rotations, `O(k^2)`);
//! - at the subspace minimiser the multipliers are the gradient entries of the fixed
//!   variables (signed by the bound); the most negative one leaves `W` and its row joins the
//!   factor (one triangular solve, `O(k^2)`); none negative is optimality.
//!
//! The working set of the last solve is the warm start of the next (shifted with the
//! horizon by [`QpSolver::shift`]). Every buffer is allocated in [`BoxQp::new`].

use super::{
    bounds_cross, most_negative_multiplier, reset_working, shift_working, start_in_box, Bound,
    CondensedQp, QpOutcome, QpSolver, QpStatus,
};
use crate::cholesky::{dot, factor, solve};

/// The active-set solver for up to `capacity` variables.
#[derive(Clone, Debug)]
pub struct BoxQp {
    capacity: usize,
    max_iterations: u32,
    working: Vec<Bound>,
    /// Free variables in factor order.
    order: Vec<usize>,
    /// Lower Cholesky factor of `H_FF`, row-major, leading dimension `capacity`.
    l: Vec<f64>,
    gradient: Vec<f64>,
    step: Vec<f64>,
}

use super::RELATIVE_TOLERANCE;

impl BoxQp {
    /// A solver for QPs with at most `capacity` variables and no general rows, stopping after
    /// `max_iterations` working-set changes (the feasible iterate is returned then).
    pub fn new(capacity: usize, max_iterations: u32) -> BoxQp {
        BoxQp {
            capacity,
            max_iterations,
            working: vec![Bound::Free; capacity],
            order: Vec::with_capacity(capacity),
            l: vec![0.0; capacity * capacity],
            gradient: vec![0.0; capacity],
            step: vec![0.0; capacity],
        }
    }

    /// Number of variables at a bound after the last solve.
    pub fn active_bounds(&self) -> usize {
        self.working.iter().filter(|b| **b != Bound::Free).count()
    }

    fn refactor(&mut self, h: &[f64], n: usize) -> bool {
        let ld = self.capacity;
        self.order.clear();
        self.order
            .extend((0..n).filter(|&i| self.working[i] == Bound::Free));
        for (a, &i) in self.order.iter().enumerate() {
            for (b, &j) in self.order.iter().enumerate().take(a + 1) {
                self.l[a * ld + b] = h[i * n + j];
            }
        }
        factor(&mut self.l, self.order.len(), ld).is_ok()
    }

    /// Appends variable `j` to the factor; `false` if its pivot is not positive.
    fn add(&mut self, h: &[f64], n: usize, j: usize) -> bool {
        let (ld, k) = (self.capacity, self.order.len());
        // Row k of L: L_{0..k,0..k} y = H[order, j], pivot sqrt(H_jj - y.y).
        for a in 0..k {
            let mut s = h[self.order[a] * n + j];
            for b in 0..a {
                s -= self.l[a * ld + b] * self.l[k * ld + b];
            }
            self.l[k * ld + a] = s / self.l[a * ld + a];
        }
        let d = h[j * n + j] - (0..k).map(|b| self.l[k * ld + b].powi(2)).sum::<f64>();
        if !(d > RELATIVE_TOLERANCE * h[j * n + j].abs() && d.is_finite()) {
            return false;
        }
        self.l[k * ld + k] = d.sqrt();
        self.order.push(j);
        true
    }

    /// Removes factor position `q`: deletes its row and restores the triangle by Givens
    /// rotations on columns `(r, r + 1)`.
    fn remove(&mut self, q: usize) {
        let (ld, k) = (self.capacity, self.order.len());
        for r in q..k - 1 {
            for c in 0..=r + 1 {
                self.l[r * ld + c] = self.l[(r + 1) * ld + c];
            }
        }
        for r in q..k - 1 {
            let (a, b) = (self.l[r * ld + r], self.l[r * ld + r + 1]);
            let h = a.hypot(b);
            let (c, s) = if h > 0.0 { (a / h, b / h) } else { (1.0, 0.0) };
            for t in r..k - 1 {
                let (x, y) = (self.l[t * ld + r], self.l[t * ld + r + 1]);
                self.l[t * ld + r] = c * x + s * y;
                self.l[t * ld + r + 1] = -s * x + c * y;
            }
            self.l[r * ld + r] = h;
            self.l[r * ld + r + 1] = 0.0;
        }
        self.order.remove(q);
    }

    fn fixed_gradient_at(&mut self, qp: &CondensedQp, x: &[f64]) {
        let n = qp.n;
        for i in (0..n).filter(|&i| self.working[i] != Bound::Free) {
            let row = &qp.hessian[i * n..(i + 1) * n];
            self.gradient[i] = qp.gradient[i] + dot(row, &x[..n]);
        }
    }

    fn gradient_at(&mut self, qp: &CondensedQp, x: &[f64]) {
        let n = qp.n;
        for i in 0..n {
            let row = &qp.hessian[i * n..(i + 1) * n];
            self.gradient[i] = qp.gradient[i] + dot(row, &x[..n]);
        }
    }
}

impl QpSolver for BoxQp {
    fn solve(&mut self, qp: &CondensedQp, x: &mut [f64], _time_limit_s: f64) -> QpOutcome {
        let n = qp.n;
        let mut outcome = QpOutcome {
            status: QpStatus::NumericalError,
            iterations: 0,
            certificate_residual: f64::NAN,
        };
        if n > self.capacity || qp.rows > 0 || x.len() < n {
            return outcome;
        }
        let finite = |v: &[f64]| v.iter().all(|a| a.is_finite());
        if !(finite(&qp.hessian[..n * n])
            && finite(&qp.gradient[..n])
            && finite(&qp.lower[..n])
            && finite(&qp.upper[..n]))
        {
            return outcome;
        }
        if bounds_cross(&qp.lower[..n], &qp.upper[..n]) {
            outcome.status = QpStatus::PrimalInfeasible;
            outcome.certificate_residual = 0.0;
            return outcome;
        }
        // Start: the previous working set, everything else clamped into the box.
        start_in_box(
            &mut x[..n],
            &mut self.working[..n],
            &qp.lower[..n],
            &qp.upper[..n],
        );
        if !self.refactor(&qp.hessian, n) {
            // A degenerate warm start cannot make H_FF singular (H > 0): H itself is not
            // positive definite.
            return outcome;
        }
        // H > 0: its largest entry is on the diagonal.
        let scale = 1.0
            + (0..n)
                .map(|i| qp.hessian[i * n + i].abs().max(qp.gradient[i].abs()))
                .fold(0.0f64, f64::max);
        let dual_tolerance = RELATIVE_TOLERANCE * scale;
        let ld = self.capacity;
        for _ in 0..self.max_iterations {
            self.gradient_at(qp, x);
            let k = self.order.len();
            for (a, &i) in self.order.iter().enumerate() {
                self.step[a] = -self.gradient[i];
            }
            solve(&self.l, k, ld, &mut self.step);
            let step_norm = self.step[..k].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let x_norm = x[..n].iter().fold(1.0f64, |m, v| m.max(v.abs()));
            if step_norm > RELATIVE_TOLERANCE * x_norm {
                // Ratio test along p.
                let mut alpha = 1.0;
                let mut blocking = None;
                for (a, &i) in self.order.iter().enumerate() {
                    let p = self.step[a];
                    let room = if p < 0.0 {
                        (qp.lower[i] - x[i]) / p
                    } else if p > 0.0 {
                        (qp.upper[i] - x[i]) / p
                    } else {
                        continue;
                    };
                    if room < alpha {
                        alpha = room.max(0.0);
                        blocking = Some((a, if p < 0.0 { Bound::Lower } else { Bound::Upper }));
                    }
                }
                for (a, &i) in self.order.iter().enumerate() {
                    x[i] = (x[i] + alpha * self.step[a]).clamp(qp.lower[i], qp.upper[i]);
                }
                outcome.iterations += 1;
                if let Some((a, bound)) = blocking {
                    let i = self.order[a];
                    x[i] = if bound == Bound::Lower {
                        qp.lower[i]
                    } else {
                        qp.upper[i]
                    };
                    self.working[i] = bound;
                    self.remove(a);
                    continue;
                }
                // The multipliers need the gradient of the fixed variables only.
                self.fixed_gradient_at(qp, x);
            }
            // Subspace minimiser: multipliers of the fixed variables.
            let worst = most_negative_multiplier(
                &self.working[..n],
                &qp.lower[..n],
                &qp.upper[..n],
                &self.gradient,
                dual_tolerance,
            );
            let Some(i) = worst else {
                outcome.status = QpStatus::Solved;
                return outcome;
            };
            self.working[i] = Bound::Free;
            if !self.add(&qp.hessian, n, i) && !self.refactor(&qp.hessian, n) {
                return outcome;
            }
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
