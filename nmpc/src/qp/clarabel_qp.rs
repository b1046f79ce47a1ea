//! [`CondensedQp`] through Clarabel 0.11 (interior point, conic form `A x + s = b`,
//! `s in K`):
//!
//! ```text
//!   rows             cone        b
//!   A_eq x           zero        a_lower (= a_upper)   equalities
//!    x               nonneg      upper
//!   -x               nonneg      -lower
//!    A_in x          nonneg      a_upper
//!   -A_in x          nonneg      -a_lower
//! ```
//!
//! `P` (the upper triangle of `H`) and `A` are dense CSC patterns built once in
//! [`ClarabelQp::new`]; every solve overwrites their values with `update_P/q/A/b` (presolve
//! off, structural zeros kept, so the updates are allowed), and Clarabel's time limit is set to
//! what remains of the sample's budget.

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
}

impl Default for ClarabelTuning {
    fn default() -> Self {
        ClarabelTuning {
            max_iter: 30,
            tolerance: 1e-7,
            equilibrate: true,
        }
    }
}

/// Clarabel on a QP of fixed shape.
pub struct ClarabelQp {
    solver: DefaultSolver<f64>,
    settings: DefaultSettings<f64>,
    n: usize,
    rows: usize,
    equalities: usize,
    p_values: Vec<f64>,
    a_values: Vec<f64>,
    b: Vec<f64>,
    /// Last duals (`z`), for the certificate residual.
    pub(crate) dual: Vec<f64>,
}

impl std::fmt::Debug for ClarabelQp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ClarabelQp")
            .field("n", &self.n)
            .field("rows", &self.rows)
            .field("equalities", &self.equalities)
            .finish_non_exhaustive()
    }
}

/// Clarabel refused the problem at setup.
#[derive(Debug, thiserror::Error)]
#[error("Clarabel setup failed: {0}")]
pub struct ClarabelSetupError(pub String);

impl ClarabelQp {
    /// Builds the CSC structure for the shape of `shape` (its values are not used) and the
    /// solver.
    pub fn new(
        shape: &CondensedQp,
        tuning: ClarabelTuning,
    ) -> Result<ClarabelQp, ClarabelSetupError> {
        let (n, rows, eq) = (shape.n, shape.rows, shape.equalities);
        let ineq = rows - eq;
        let m = eq + 2 * n + 2 * ineq;
        // P: upper triangle, column j holds rows 0..=j.
        let mut colptr = vec![0];
        let mut rowval = Vec::new();
        for j in 0..n {
            rowval.extend(0..=j);
            colptr.push(rowval.len());
        }
        let p_values = vec![1.0; rowval.len()];
        let p = CscMatrix::new(n, n, colptr, rowval, p_values.clone());
        // A: column j holds every equality row, its two bound rows and every inequality row
        // twice, in row order.
        let mut colptr = vec![0];
        let mut rowval = Vec::new();
        for j in 0..n {
            rowval.extend(0..eq);
            rowval.push(eq + j);
            rowval.push(eq + n + j);
            rowval.extend(eq + 2 * n..m);
            colptr.push(rowval.len());
        }
        let a_values = vec![1.0; rowval.len()];
        let a = CscMatrix::new(m, n, colptr, rowval, a_values.clone());
        let mut cones = Vec::new();
        if eq > 0 {
            cones.push(SupportedConeT::ZeroConeT(eq));
        }
        cones.push(SupportedConeT::NonnegativeConeT(2 * n + 2 * ineq));
        let settings = DefaultSettings {
            max_iter: tuning.max_iter,
            tol_gap_abs: tuning.tolerance,
            tol_gap_rel: tuning.tolerance,
            tol_feas: tuning.tolerance,
            equilibrate_enable: tuning.equilibrate,
            presolve_enable: false,
            input_sparse_dropzeros: false,
            verbose: false,
            ..DefaultSettings::default()
        };
        let q = vec![0.0; n];
        let b = vec![1.0; m];
        let solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings.clone())
            .map_err(|e| ClarabelSetupError(e.to_string()))?;
        Ok(ClarabelQp {
            solver,
            settings,
            n,
            rows,
            equalities: eq,
            p_values,
            a_values,
            b,
            dual: vec![0.0; m],
        })
    }

    fn fill(&mut self, qp: &CondensedQp) {
        let (n, eq, rows) = (self.n, self.equalities, self.rows);
        let mut k = 0;
        for j in 0..n {
            for i in 0..=j {
                self.p_values[k] = qp.hessian[i * n + j];
                k += 1;
            }
        }
        let mut k = 0;
        for j in 0..n {
            for r in 0..eq {
                self.a_values[k] = qp.a[r * n + j];
                k += 1;
            }
            self.a_values[k] = 1.0;
            self.a_values[k + 1] = -1.0;
            k += 2;
            for r in eq..rows {
                self.a_values[k] = qp.a[r * n + j];
                k += 1;
            }
            for r in eq..rows {
                self.a_values[k] = -qp.a[r * n + j];
                k += 1;
            }
        }
        let ineq = rows - eq;
        self.b[..eq].copy_from_slice(&qp.a_lower[..eq]);
        for j in 0..n {
            self.b[eq + j] = qp.upper[j];
            self.b[eq + n + j] = -qp.lower[j];
        }
        for r in 0..ineq {
            self.b[eq + 2 * n + r] = qp.a_upper[eq + r];
            self.b[eq + 2 * n + ineq + r] = -qp.a_lower[eq + r];
        }
    }

    /// `||A^T z||_inf / |b^T z|` for the stacked conic data and the duals of the last solve.
    fn certificate_residual(&self, qp: &CondensedQp) -> f64 {
        let (n, eq, rows) = (self.n, self.equalities, self.rows);
        let ineq = rows - eq;
        let z = &self.dual;
        let mut worst: f64 = 0.0;
        for j in 0..n {
            let mut v = z[eq + j] - z[eq + n + j];
            for r in 0..eq {
                v += qp.a[r * n + j] * z[r];
            }
            for r in 0..ineq {
                v += qp.a[(eq + r) * n + j] * (z[eq + 2 * n + r] - z[eq + 2 * n + ineq + r]);
            }
            worst = worst.max(v.abs());
        }
        let btz: f64 = self.b.iter().zip(z).map(|(b, z)| b * z).sum();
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
        if qp.n != self.n || qp.rows != self.rows || qp.equalities != self.equalities {
            return outcome;
        }
        self.fill(qp);
        let finite = |v: &[f64]| v.iter().all(|a| a.is_finite());
        if !(finite(&self.p_values) && finite(&self.a_values) && finite(&self.b))
            || !finite(&qp.gradient)
        {
            return outcome;
        }
        let updated = self
            .solver
            .update_P(&self.p_values)
            .and_then(|_| self.solver.update_q(&qp.gradient))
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
            outcome.certificate_residual = self.certificate_residual(qp);
        }
        outcome
    }
}
