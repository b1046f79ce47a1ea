//! What the two Clarabel back ends share: a CSC pattern with a map from every stored entry to
//! the datum it holds, the solver built once on that pattern, and one solve that writes the
//! sample's values in place (`update_P/q/A/b`, presolve off, structural zeros kept, so the
//! updates are allowed) with Clarabel's time limit set to what remains of the budget.

use super::{ClarabelTuning, QpOutcome, QpStatus};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Clarabel refused the problem at setup.
#[derive(Debug, thiserror::Error)]
#[error("Clarabel setup failed: {0}")]
pub struct ClarabelSetupError(pub String);

/// CSC pattern and entry map, column by column (rows ascending within a column).
pub(crate) struct Pattern<E> {
    pub colptr: Vec<usize>,
    pub rowval: Vec<usize>,
    pub entries: Vec<E>,
}

impl<E> Pattern<E> {
    pub fn new() -> Pattern<E> {
        Pattern {
            colptr: vec![0],
            rowval: Vec::new(),
            entries: Vec::new(),
        }
    }
    pub fn push(&mut self, row: usize, entry: E) {
        self.rowval.push(row);
        self.entries.push(entry);
    }
    pub fn end_column(&mut self) {
        self.colptr.push(self.rowval.len());
    }
    fn matrix(&self, m: usize, n: usize) -> CscMatrix<f64> {
        let values = vec![1.0; self.rowval.len()];
        CscMatrix::new(m, n, self.colptr.clone(), self.rowval.clone(), values)
    }
}

/// The solver and the value buffers of one fixed conic problem
/// `min 1/2 z^T P z + q^T z, A z + s = b, s in (zero cone, nonnegative cone)`.
pub(crate) struct ClarabelCore {
    solver: DefaultSolver<f64>,
    settings: DefaultSettings<f64>,
    a_colptr: Vec<usize>,
    a_rowval: Vec<usize>,
    /// Values of the stored entries of `P` (upper triangle), in pattern order.
    pub p_values: Vec<f64>,
    /// Values of the stored entries of `A`, in pattern order.
    pub a_values: Vec<f64>,
    /// `q`.
    pub q: Vec<f64>,
    /// `b`.
    pub b: Vec<f64>,
    dual: Vec<f64>,
}

impl ClarabelCore {
    /// The solver on the patterns of `P` (`nv x nv`) and `A` (`rows x nv`), the first
    /// `zero_rows` rows equalities and the rest nonnegative.
    pub fn new<E, F>(
        p: &Pattern<E>,
        a: &Pattern<F>,
        nv: usize,
        rows: usize,
        zero_rows: usize,
        tuning: ClarabelTuning,
    ) -> Result<ClarabelCore, ClarabelSetupError> {
        let mut cones = Vec::new();
        if zero_rows > 0 {
            cones.push(SupportedConeT::ZeroConeT(zero_rows));
        }
        cones.push(SupportedConeT::NonnegativeConeT(rows - zero_rows));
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
        let b = vec![1.0; rows];
        let solver = DefaultSolver::new(
            &p.matrix(nv, nv),
            &q,
            &a.matrix(rows, nv),
            &b,
            &cones,
            settings.clone(),
        )
        .map_err(|e| ClarabelSetupError(e.to_string()))?;
        Ok(ClarabelCore {
            solver,
            settings,
            a_colptr: a.colptr.clone(),
            a_rowval: a.rowval.clone(),
            p_values: vec![0.0; p.entries.len()],
            a_values: vec![0.0; a.entries.len()],
            q,
            b,
            dual: vec![0.0; rows],
        })
    }

    /// Solves with the values in the buffers, within `time_limit_s`; the point is then
    /// [`ClarabelCore::primal`].
    pub fn solve(&mut self, time_limit_s: f64) -> QpOutcome {
        let mut outcome = QpOutcome::FAILED;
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
        self.dual.copy_from_slice(&solution.z);
        if matches!(
            outcome.status,
            QpStatus::PrimalInfeasible | QpStatus::AlmostPrimalInfeasible
        ) {
            outcome.certificate_residual = self.certificate_residual();
        }
        outcome
    }

    /// The primal point of the last solve.
    pub fn primal(&self) -> &[f64] {
        &self.solver.solution.x
    }

    /// `||A^T z||_inf / |b^T z|` for the conic data and the duals of the last solve.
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
