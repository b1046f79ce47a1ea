//! OpEn's PANOC as the linear axis's outer-loop solver, the peer of pamkit's NMPC in
//! `crate::cascade::outer_loop` and `pamkit bench nmpc`.

use crate::control::linear_axis_nmpc::{linear_axis_nmpc, outer_loop_settings, LinearAxisNmpc};
use crate::control::open_peer::{OpenPeer, OpenPeerSettings};
use crate::error::Error;
use crate::plant::linear_axis::LinearAxisParams;
use nalgebra::SVector;
use pamkit_nmpc::NmpcSettings;
use std::cell::RefCell;

/// OpEn PANOC on the outer-loop problem: pamkit's merit `1/2 ||e_w||^2` and its chain-rule
/// gradient (from an NMPC instance used only as the evaluator, penalties off), the pressure
/// bounds as a box, the shifted sequence as the warm start.
pub struct OpenOuterSolver {
    open: OpenPeer,
    evaluator: RefCell<LinearAxisNmpc>,
    /// Flat scaled sequence (warm start).
    sequence: Vec<f64>,
    scale: [f64; 2],
}

impl OpenOuterSolver {
    /// Sets up the peer for the outer-loop settings of `params` with horizon `horizon`,
    /// starting from the steady state at `x0_m`, `p_mean_pa`.
    pub fn new(
        params: &LinearAxisParams,
        horizon: usize,
        settings: OpenPeerSettings,
        x0_m: f64,
        p_mean_pa: f64,
    ) -> Result<OpenOuterSolver, Error> {
        let nmpc_settings = outer_loop_settings(params, horizon);
        OpenOuterSolver::with_settings(params, &nmpc_settings, settings, x0_m, p_mean_pa)
    }

    /// Sets up the peer for the given NMPC settings: the same weights and horizon, penalties
    /// off, the input bounds as the box.
    pub fn with_settings(
        params: &LinearAxisParams,
        nmpc_settings: &NmpcSettings<2, 2>,
        settings: OpenPeerSettings,
        x0_m: f64,
        p_mean_pa: f64,
    ) -> Result<OpenOuterSolver, Error> {
        let horizon = nmpc_settings.horizon;
        let mut evaluator_settings = nmpc_settings.clone();
        evaluator_settings.penalty_weight = 0.0;
        let scale = evaluator_settings.input_scale;
        let (lower, upper) = (
            evaluator_settings.input_lower,
            evaluator_settings.input_upper,
        );
        let evaluator = linear_axis_nmpc(params, evaluator_settings, x0_m, p_mean_pa)?;
        let lo: Vec<f64> = (0..2 * horizon)
            .map(|c| lower[c % 2] / scale[c % 2])
            .collect();
        let hi: Vec<f64> = (0..2 * horizon)
            .map(|c| upper[c % 2] / scale[c % 2])
            .collect();
        let open =
            OpenPeer::new(lo, hi, settings).map_err(|e| Error::invalid("peer", e.to_string()))?;
        let u0 = evaluator.sequence()[0].component_div(&SVector::from(scale));
        Ok(OpenOuterSolver {
            open,
            evaluator: RefCell::new(evaluator),
            sequence: (0..horizon).flat_map(|_| [u0[0], u0[1]]).collect(),
            scale,
        })
    }

    /// Replaces the warm start by `sequence` (physical units), e.g. the Newton solver's.
    pub fn set_sequence(&mut self, sequence: &[SVector<f64, 2>]) {
        for (k, u) in sequence.iter().enumerate() {
            self.sequence[2 * k] = u[0] / self.scale[0];
            self.sequence[2 * k + 1] = u[1] / self.scale[1];
        }
    }

    /// One sample: solves from the shifted sequence, returns the pressures to apply, whether
    /// OpEn converged and whether it iterated, and shifts the sequence with the target's tail
    /// input.
    pub fn solve(
        &mut self,
        x: &SVector<f64, 2>,
        target: &pamkit_nmpc::Target<'_, 2, 2>,
    ) -> (SVector<f64, 2>, bool, bool) {
        let ev = &self.evaluator;
        let outcome = self.open.solve(
            &mut self.sequence,
            |u| {
                ev.borrow_mut()
                    .merit(x, target, u, None)
                    .unwrap_or(f64::NAN)
            },
            |u, grad| {
                if ev.borrow_mut().merit(x, target, u, Some(grad)).is_none() {
                    grad.iter_mut().for_each(|g| *g = f64::NAN);
                }
            },
        );
        let ok = matches!(outcome, Ok(o) if o.converged);
        let iterated = matches!(outcome, Ok(o) if o.iterations > 0);
        let scale = self.scale;
        let applied = SVector::from([self.sequence[0] * scale[0], self.sequence[1] * scale[1]]);
        self.sequence.rotate_left(2);
        let n = self.sequence.len();
        self.sequence[n - 2] = target.tail_input[0] / scale[0];
        self.sequence[n - 1] = target.tail_input[1] / scale[1];
        (applied, ok, iterated)
    }
}
