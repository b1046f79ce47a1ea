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
//! entry to the QP datum it holds; every solve overwrites the values with `update_P/q/A/b`
//! (presolve off, structural zeros kept, so the updates are allowed), and Clarabel's time
//! limit is set to what remains of the sample's budget.

use super::{CondensedQp, QpOutcome, QpSolver, QpStatus};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use serde::{Deserialize, Serialize};

/// Clarabel settings the NMPC exposes, with defaults tuned for the condensed NMPC QP.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
    solver: DefaultSolver<f64>,
    settings: DefaultSettings<f64>,
    n: usize,
    rows: usize,
    equalities: usize,
    lifted: usize,
    p_entries: Vec<Entry>,
    a_entries: Vec<Entry>,
    a_colptr: Vec<usize>,
    a_rowval: Vec<usize>,
    p_values: Vec<f64>,
    a_values: Vec<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    dual: Vec<f64>,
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

/// Clarabel refused the problem at setup.
#[derive(Debug, thiserror::Error)]
#[error("Clarabel setup failed: {0}")]
pub struct ClarabelSetupError(pub String);

/// CSC pattern and entry map, column by column.
struct Pattern {
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    entries: Vec<Entry>,
}

impl Pattern {
    fn new() -> Pattern {
        Pattern {
            colptr: vec![0],
            rowval: Vec::new(),
            entries: Vec::new(),
        }
    }
    fn push(&mut self, row: usize, entry: Entry) {
        self.rowval.push(row);
        self.entries.push(entry);
    }
    fn end_column(&mut self) {
        self.colptr.push(self.rowval.len());
    }
    fn matrix(&self, m: usize, n: usize) -> CscMatrix<f64> {
        let values = vec![1.0; self.rowval.len()];
        CscMatrix::new(m, n, self.colptr.clone(), self.rowval.clone(), values)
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
        let mut cones = Vec::new();
        if zero_rows > 0 {
            cones.push(SupportedConeT::ZeroConeT(zero_rows));
        }
        cones.push(SupportedConeT::NonnegativeConeT(2 * n + 2 * ineq));
        let settings = DefaultSettings {
            max_iter: tuning.max_iter,
            tol_gap_abs: tuning.tolerance,
            tol_gap_rel: tuning.tolerance,
            tol_feas: tuning.tolerance,
            equilibrate_enable: tuning.equilibrate,
            iterative_refinement_enable: tuning.iterative_refinement,
            presolve_enable: false,
            input_sparse_dropzeros: false,
            verbose: false,
            ..DefaultSettings::default()
        };
        let q = vec![0.0; nv];
        let b = vec![1.0; m];
        let solver = DefaultSolver::new(
            &p.matrix(nv, nv),
            &q,
            &a.matrix(m, nv),
            &b,
            &cones,
            settings.clone(),
        )
        .map_err(|e| ClarabelSetupError(e.to_string()))?;
        Ok(ClarabelQp {
            solver,
            settings,
            n,
            rows,
            equalities: eq,
            lifted: k,
            p_values: vec![0.0; p.entries.len()],
            a_values: vec![0.0; a.entries.len()],
            p_entries: p.entries,
            a_entries: a.entries,
            a_colptr: a.colptr,
            a_rowval: a.rowval,
            q,
            b,
            dual: vec![0.0; m],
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
        for (v, e) in self.p_values.iter_mut().zip(&self.p_entries) {
            *v = Self::value(qp, k, *e);
        }
        for (v, e) in self.a_values.iter_mut().zip(&self.a_entries) {
            *v = Self::value(qp, k, *e);
        }
        for j in 0..n {
            let lifted: f64 = (0..k)
                .map(|t| qp.factor[t * n + j] * qp.factor_residual[t])
                .sum();
            self.q[j] = qp.gradient[j] - lifted;
        }
        self.q[n..].copy_from_slice(&qp.factor_residual[..k]);
        let ineq = rows - eq;
        let zero_rows = eq + k;
        self.b[..eq].copy_from_slice(&qp.a_lower[..eq]);
        self.b[eq..zero_rows].iter_mut().for_each(|v| *v = 0.0);
        for j in 0..n {
            self.b[zero_rows + j] = qp.upper[j];
            self.b[zero_rows + n + j] = -qp.lower[j];
        }
        for r in 0..ineq {
            self.b[zero_rows + 2 * n + r] = qp.a_upper[eq + r];
            self.b[zero_rows + 2 * n + ineq + r] = -qp.a_lower[eq + r];
        }
    }

    /// `||A^T z||_inf / |b^T z|` for the stacked conic data and the duals of the last solve.
    fn certificate_residual(&self) -> f64 {
        let mut worst: f64 = 0.0;
        for c in 0..self.a_colptr.len() - 1 {
            let range = self.a_colptr[c]..self.a_colptr[c + 1];
            let v: f64 = range
                .map(|e| self.a_values[e] * self.dual[self.a_rowval[e]])
                .sum();
            worst = worst.max(v.abs());
        }
        let btz: f64 = self.b.iter().zip(&self.dual).map(|(b, z)| b * z).sum();
        worst / btz.abs().max(f64::MIN_POSITIVE)
    }
}

/// Clarabel's status, one to one.
fn map_status(s: SolverStatus) -> QpStatus {
    match s {
        SolverStatus::Solved => QpStatus::Solved,
        SolverStatus::AlmostSolved => QpStatus::AlmostSolved,
        SolverStatus::PrimalInfeasible => QpStatus::PrimalInfeasible,
        SolverStatus::DualInfeasible => QpStatus::DualInfeasible,
        SolverStatus::AlmostPrimalInfeasible => QpStatus::AlmostPrimalInfeasible,
        SolverStatus::AlmostDualInfeasible => QpStatus::AlmostDualInfeasible,
        SolverStatus::MaxIterations => QpStatus::MaxIterations,
        SolverStatus::MaxTime => QpStatus::MaxTime,
        SolverStatus::InsufficientProgress => QpStatus::InsufficientProgress,
        SolverStatus::NumericalError
        | SolverStatus::Unsolved
        | SolverStatus::CallbackTerminated => QpStatus::NumericalError,
    }
}

impl QpSolver for ClarabelQp {
    fn solve(&mut self, qp: &CondensedQp, x: &mut [f64], time_limit_s: f64) -> QpOutcome {
        let mut outcome = QpOutcome {
            status: QpStatus::NumericalError,
            iterations: 0,
            certificate_residual: f64::NAN,
        };
        if qp.n != self.n
            || qp.rows != self.rows
            || qp.equalities != self.equalities
            || (self.lifted > 0 && qp.lifted != self.lifted)
        {
            return outcome;
        }
        self.fill(qp);
        let finite = |v: &[f64]| v.iter().all(|a| a.is_finite());
        if !(finite(&self.p_values) && finite(&self.a_values) && finite(&self.b) && finite(&self.q))
        {
            return outcome;
        }
        let updated = self
            .solver
            .update_P(&self.p_values)
            .and_then(|_| self.solver.update_q(&self.q))
            .and_then(|_| self.solver.update_A(&self.a_values))
            .and_then(|_| self.solver.update_b(&self.b));
        if updated.is_err() {
            return outcome;
        }
        let limit = if time_limit_s > 0.0 {
            time_limit_s
        } else {
            0.0
        };
        if self.settings.time_limit != limit {
            self.settings.time_limit = limit;
            if self.solver.update_settings(self.settings.clone()).is_err() {
                return outcome;
            }
        }
        self.solver.solve();
        let solution = &self.solver.solution;
        outcome.status = map_status(solution.status);
        outcome.iterations = solution.iterations;
        x[..self.n].copy_from_slice(&solution.x[..self.n]);
        self.dual.copy_from_slice(&solution.z);
        if matches!(
            outcome.status,
            QpStatus::PrimalInfeasible | QpStatus::AlmostPrimalInfeasible
        ) {
            outcome.certificate_residual = self.certificate_residual();
        }
        outcome
    }
}
