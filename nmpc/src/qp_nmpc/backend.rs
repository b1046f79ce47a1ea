//! The QP back ends of the constrained NMPC behind one type: the dense box active set and
//! Clarabel on the condensed QP, the Riccati active set and Clarabel on the stage-wise QP.

use crate::qp::{
    BoxQp, ClarabelQp, CondensedQp, FixedDims, QpOutcome, QpSolver, RiccatiQp, SparseClarabelQp,
    StageQp,
};
use crate::qp_settings::{QpBackendKind, QpSettings};
use crate::settings::SettingsError;

pub(super) enum Backend<const N: usize, const M: usize> {
    Box(BoxQp),
    Clarabel(Box<ClarabelQp>),
    /// Without rate weights: compile-time stage dimensions.
    Riccati(Box<RiccatiQp<FixedDims<N, M>>>),
    /// With rate weights (augmented state of run-time size).
    RiccatiRate(Box<RiccatiQp>),
    ClarabelSparse(Box<SparseClarabelQp>),
}

impl<const N: usize, const M: usize> Backend<N, M> {
    pub(super) fn new(
        kind: QpBackendKind,
        qp: &CondensedQp,
        stage: &StageQp,
        q: &QpSettings,
    ) -> Result<Backend<N, M>, SettingsError> {
        let clarabel = |e: &dyn std::fmt::Display| SettingsError {
            field: "clarabel".into(),
            reason: e.to_string(),
        };
        Ok(match kind {
            QpBackendKind::Box => Backend::Box(BoxQp::new(qp.n, q.box_max_iterations)),
            QpBackendKind::Clarabel => Backend::Clarabel(Box::new(
                ClarabelQp::new(qp, q.clarabel).map_err(|e| clarabel(&e))?,
            )),
            QpBackendKind::Riccati => match RiccatiQp::fixed(stage, q.box_max_iterations) {
                Some(r) => Backend::Riccati(Box::new(r)),
                None => Backend::RiccatiRate(Box::new(RiccatiQp::new(stage, q.box_max_iterations))),
            },
            QpBackendKind::ClarabelSparse => Backend::ClarabelSparse(Box::new(
                SparseClarabelQp::new(stage, q.clarabel, q.condensing_block)
                    .map_err(|e| clarabel(&e))?,
            )),
        })
    }

    pub(super) fn solve(
        &mut self,
        qp: &CondensedQp,
        stage: &StageQp,
        du: &mut [f64],
        limit: f64,
    ) -> QpOutcome {
        match self {
            Backend::Box(b) => b.solve(qp, du, limit),
            Backend::Clarabel(c) => c.solve(qp, du, limit),
            Backend::Riccati(r) => r.solve(stage, du, limit),
            Backend::RiccatiRate(r) => r.solve(stage, du, limit),
            Backend::ClarabelSparse(c) => c.solve(stage, du, limit),
        }
    }

    pub(super) fn shift(&mut self, m: usize) {
        match self {
            Backend::Box(b) => b.shift(m),
            Backend::Clarabel(c) => c.shift(m),
            Backend::Riccati(r) => r.shift(m),
            Backend::RiccatiRate(r) => r.shift(m),
            Backend::ClarabelSparse(c) => QpSolver::<StageQp>::shift(c.as_mut(), m),
        }
    }

    pub(super) fn reset(&mut self) {
        match self {
            Backend::Box(b) => b.reset(),
            Backend::Clarabel(c) => c.reset(),
            Backend::Riccati(r) => r.reset(),
            Backend::RiccatiRate(r) => r.reset(),
            Backend::ClarabelSparse(c) => QpSolver::<StageQp>::reset(c.as_mut()),
        }
    }
}
