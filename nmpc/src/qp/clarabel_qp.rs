//! [`CondensedQp`] through Clarabel 0.11 (interior point, conic form `A x + s = b`,
//! `s in K`):
//!
//! ```text
//!   rows             cone        b
//!   A_eq x           zero        a_lower (= a_upper)   equalities
//!   F x - y          zero        0                     lifted residuals (if any)
//!    x               nonneg      upper
//!   -x               nonneg      -lower
//!    A_in x          nonneg      a_upper
//!   -A_in x          nonneg      -a_lower
//! ```
//!
//! Without a low-rank form the variables are `x` and `P` is the dense upper triangle of `H`.
//! With one (`H = F^T F + H_rest`, `k` rows) the variables are `(x, y)`, `y = F x`, and
//! `P = blockdiag(H_rest, I_k)`, `q = (g - F^T r, r)`: the same QP, but a sparse KKT system
//! (`O(n k^2)` to factor instead of `O(n^3)`), which is the tuning that matters for the NMPC
//! (`k` = 3 error rows against `n` = 30 inputs on the linear axis).
//!
//! The CSC patterns are built once in [`ClarabelQp::new`], with a map from every stored
//! entry to the QP datum it holds; every solve overwrites the values (see
//! `clarabel_core`).

use super::clarabel_core::{ClarabelCore, ClarabelSetupError, Pattern};
use super::{CondensedQp, QpOutcome, QpSolver};
use serde::{Deserialize, Serialize};

/// Clarabel settings the NMPC exposes, with defaults tuned for the condensed NMPC QP. As JSON,
/// a field left out takes its default (an unknown one is an error naming it).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ClarabelTuning {
    /// Interior-point iteration cap. Default 30: the NMPC QPs of the linear axis solve in
    /// 8-15 iterations from Clarabel's cold start; the cap bounds the worst sample.
    pub max_iter: u32,
    /// Gap and feasibility tolerances (`tol_gap_abs`, `tol_gap_rel`, `tol_feas`). Default 1e-7:
    /// the step is applied once and re-linearised next sample, so Clarabel's 1e-8 buys nothing.
    pub tolerance: f64,
    /// Ruiz equilibration at setup. Default on (Clarabel's default): the rows mix bar and
    /// metres.
    pub equilibrate: bool,
    /// Iterative refinement of every KKT solve. Default off: the condensed KKT system is
    /// small and dense, its LDL solve is accurate without refinement, and each refinement
    /// step costs another solve.
    pub iterative_refinement: bool,
    /// Solve the lifted form `y = F x` when the QP has a low-rank objective (see the module
    /// docs). Default on: a sparse KKT system instead of a dense one.
    pub lift: bool,
}

impl Default for ClarabelTuning {
    fn default() -> Self {
        ClarabelTuning {
            max_iter: 30,
            tolerance: 1e-7,
            equilibrate: true,
            iterative_refinement: false,
            lift: true,
        }
    }
}

/// Where a stored entry of `P` or `A` comes from.
#[derive(Clone, Copy, Debug)]
enum Entry {
    /// `H[i][j]` (dense form).
    Hessian(usize, usize),
    /// `H[i][j] - (F^T F)[i][j]` (lifted form).
    Rest(usize, usize),
    /// A constant.
    Constant(f64),
    /// `sign * A[r][j]`.
    Row(usize, usize, f64),
    /// `F[t][j]`.
    Factor(usize, usize),
}

/// Clarabel on a QP of fixed shape.
pub struct ClarabelQp {
    core: ClarabelCore,
    n: usize,
    rows: usize,
    equalities: usize,
    lifted: usize,
    p_entries: Vec<Entry>,
    a_entries: Vec<Entry>,
}

impl std::fmt::Debug for ClarabelQp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ClarabelQp")
            .field("n", &self.n)
            .field("rows", &self.rows)
            .field("equalities", &self.equalities)
            .field("lifted", &self.lifted)
            .finish_non_exhaustive()
    }
}

impl ClarabelQp {
    /// Builds the CSC structure for the shape of `shape` (its values are not used) and the
    /// solver.
    pub fn new(
        shape: &CondensedQp,
        tuning: ClarabelTuning,
    ) -> Result<ClarabelQp, ClarabelSetupError> {
        let k = if tuning.lift { shape.lifted } else { 0 };
        let (n, rows, eq) = (shape.n, shape.rows, shape.equalities);
        let ineq = rows - eq;
        let nv = n + k;
        let zero_rows = eq + k;
        let m = zero_rows + 2 * n + 2 * ineq;
        let mut p = Pattern::new();
        let mut offsets = shape.rest_offsets.clone();
        offsets.sort_unstable_by(|a, b| b.cmp(a));
        offsets.dedup();
        for j in 0..n {
            if k == 0 {
                (0..=j).for_each(|i| p.push(i, Entry::Hessian(i, j)));
            } else {
                for &off in offsets.iter().filter(|&&o| o <= j) {
                    p.push(j - off, Entry::Rest(j - off, j));
                }
            }
            p.end_column();
        }
        for t in 0..k {
            p.push(n + t, Entry::Constant(1.0));
            p.end_column();
        }
        let mut a = Pattern::new();
        for j in 0..n {
            (0..eq).for_each(|r| a.push(r, Entry::Row(r, j, 1.0)));
            (0..k).for_each(|t| a.push(eq + t, Entry::Factor(t, j)));
            a.push(zero_rows + j, Entry::Constant(1.0));
            a.push(zero_rows + n + j, Entry::Constant(-1.0));
            for r in 0..ineq {
                a.push(zero_rows + 2 * n + r, Entry::Row(eq + r, j, 1.0));
            }
            for r in 0..ineq {
                a.push(zero_rows + 2 * n + ineq + r, Entry::Row(eq + r, j, -1.0));
            }
            a.end_column();
        }
        for t in 0..k {
            a.push(eq + t, Entry::Constant(-1.0));
            a.end_column();
        }
        let core = ClarabelCore::new(&p, &a, nv, m, zero_rows, tuning)?;
        Ok(ClarabelQp {
            core,
            n,
            rows,
            equalities: eq,
            lifted: k,
            p_entries: p.entries,
            a_entries: a.entries,
        })
    }

    fn value(qp: &CondensedQp, k: usize, entry: Entry) -> f64 {
        let n = qp.n;
        match entry {
            Entry::Hessian(i, j) => qp.hessian[i * n + j],
            Entry::Rest(i, j) => {
                qp.hessian[i * n + j]
                    - (0..k)
                        .map(|t| qp.factor[t * n + i] * qp.factor[t * n + j])
                        .sum::<f64>()
            }
            Entry::Constant(c) => c,
            Entry::Row(r, j, sign) => sign * qp.a[r * n + j],
            Entry::Factor(t, j) => qp.factor[t * n + j],
        }
    }

    fn fill(&mut self, qp: &CondensedQp) {
        let (n, eq, rows, k) = (self.n, self.equalities, self.rows, self.lifted);
        let c = &mut self.core;
        for (v, e) in c.p_values.iter_mut().zip(&self.p_entries) {
            *v = Self::value(qp, k, *e);
        }
        for (v, e) in c.a_values.iter_mut().zip(&self.a_entries) {
            *v = Self::value(qp, k, *e);
        }
        for j in 0..n {
            let lifted: f64 = (0..k)
                .map(|t| qp.factor[t * n + j] * qp.factor_residual[t])
                .sum();
            c.q[j] = qp.gradient[j] - lifted;
        }
        c.q[n..].copy_from_slice(&qp.factor_residual[..k]);
        let ineq = rows - eq;
        let zero_rows = eq + k;
        c.b[..eq].copy_from_slice(&qp.a_lower[..eq]);
        c.b[eq..zero_rows].iter_mut().for_each(|v| *v = 0.0);
        for j in 0..n {
            c.b[zero_rows + j] = qp.upper[j];
            c.b[zero_rows + n + j] = -qp.lower[j];
        }
        for r in 0..ineq {
            c.b[zero_rows + 2 * n + r] = qp.a_upper[eq + r];
            c.b[zero_rows + 2 * n + ineq + r] = -qp.a_lower[eq + r];
        }
    }
}

impl QpSolver for ClarabelQp {
    fn solve(&mut self, qp: &CondensedQp, x: &mut [f64], time_limit_s: f64) -> QpOutcome {
        if qp.n != self.n
            || qp.rows != self.rows
            || qp.equalities != self.equalities
            || (self.lifted > 0 && qp.lifted != self.lifted)
        {
            return QpOutcome::FAILED;
        }
        self.fill(qp);
        let outcome = self.core.solve(time_limit_s);
        x[..self.n].copy_from_slice(&self.core.primal()[..self.n]);
        outcome
    }
}
