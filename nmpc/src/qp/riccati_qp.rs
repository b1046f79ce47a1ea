//! Input-bounded [`StageQp`] by a primal active-set method whose subproblems are solved by a
//! Riccati recursion: `O(H)` per working-set change instead of the `O((H m)^2)` of the dense
//! factor updates of [`super::BoxQp`] (and no condensed Hessian to form).
//!
//! The rate term couples `du_i` with `du_{i-1}`; it is made stage-local by the augmented
//! state `s_i = (dx_i, du_{i-1})`, `s_0 = 0`:
//!
//! ```text
//!   s_{i+1} = [A_i 0; 0 0] s_i + [B_i; I] du_i
//!   stage i: 1/2 s^T [Q_i 0; 0 C^2] s + du^T [0  -C^2] s + 1/2 du^T (R_i + C^2) du
//!            + [q_i; -C rho_i]^T s + (r_i + C rho_i)^T du          (+ a constant)
//! ```
//!
//! (without rate weights `s = dx`). Working set `W`: inputs fixed at a bound, the others free
//! (`F`). The subspace minimiser for `W` is the LQ problem with `du_W` known, by the backward
//! sweep (Rawlings, Mayne & Diehl, Model Predictive Control, 2nd ed., sec. 1.3.3, with the
//! fixed inputs as known terms), from `P_H = Q_H`, `p_H = q_H`:
//!
//! ```text
//!   H_uu = R + B^T P B,  H_us = S + B^T P A,  H_ss = Q + A^T P A,
//!   h_u = r + B^T p,     h_s = q + A^T p
//!   h_F <- h_F + H_uu[F, W] du_W,  h_s <- h_s + H_us[W, :]^T du_W
//!   K_F = -H_FF^-1 H_us[F, :],  k_F = -H_FF^-1 h_F       (du_W: K = 0, k = du_W)
//!   P <- H_ss + H_us[F, :]^T K_F,  p <- h_s + H_us[F, :]^T k_F
//! ```
//!
//! then the rollout `du_i = K_i s_i + k_i`. The multipliers of the fixed inputs are the
//! gradient of the objective (dynamics eliminated) by the adjoint recursion
//! `lambda_H = Q_H s_H + q_H`, `g_i = R_i du_i + S_i s_i + r_i + B_i^T lambda_{i+1}`,
//! `lambda_i = Q_i s_i + S_i^T du_i + q_i + A_i^T lambda_{i+1}`. The active-set logic is that of
//! [`super::BoxQp`] (Nocedal & Wright, alg. 16.3 for bounds): a step to the subspace minimiser
//! blocked by a bound fixes that input; at the minimiser the most negative multiplier frees
//! its input; none negative is optimality. A change at stage `i` leaves `P_j, p_j` of the
//! stages `j > i` as they were, so the next sweep starts at `i`. Every buffer is allocated in
//! [`RiccatiQp::new`].

use super::{Bound, StageQp};

mod active_set;
mod fixed_stage;
mod stage_dims;
mod sweep;

pub use stage_dims::{DynDims, FixedDims, StageDims};

/// The Riccati active-set solver for a fixed shape.
#[derive(Clone, Debug)]
pub struct RiccatiQp<D: StageDims = DynDims> {
    horizon: usize,
    dims: D,
    max_iterations: u32,
    working: Vec<Bound>,
    // Augmented stage data.
    aa: Vec<f64>,
    ba: Vec<f64>,
    qa: Vec<f64>,
    sa: Vec<f64>,
    ra: Vec<f64>,
    qv: Vec<f64>,
    rv: Vec<f64>,
    // The sweep: P_i, p_i (H + 1 of them), gains, states, the subspace minimiser, gradient.
    pm: Vec<f64>,
    pv: Vec<f64>,
    gain: Vec<f64>,
    feed: Vec<f64>,
    states: Vec<f64>,
    trial: Vec<f64>,
    gradient: Vec<f64>,
    lambda: Vec<f64>,
    lambda_next: Vec<f64>,
    // Per-stage scratch.
    pb: Vec<f64>,
    pa: Vec<f64>,
    huu: Vec<f64>,
    hus: Vec<f64>,
    hu: Vec<f64>,
    chol: Vec<f64>,
    rhs: Vec<f64>,
    free: Vec<usize>,
    /// Stages `>=` this one have a valid `P`, `p` for the current working set.
    valid_from: usize,
    curvature: f64,
}

impl RiccatiQp {
    /// A solver for `shape`'s dimensions (its values are not used), stopping after
    /// `max_iterations` working-set changes (the feasible iterate is returned then).
    pub fn new(shape: &StageQp, max_iterations: u32) -> RiccatiQp {
        let (nx, nu) = (shape.nx, shape.nu);
        let na = if shape.rate.is_empty() { nx } else { nx + nu };
        RiccatiQp::build(shape, max_iterations, DynDims { nx, nu, na })
    }
}

impl<const NX: usize, const NU: usize> RiccatiQp<FixedDims<NX, NU>> {
    /// [`RiccatiQp::new`] with compile-time dimensions; `None` unless `shape` has `NX`
    /// states, `NU` inputs and no rate weights.
    pub fn fixed(shape: &StageQp, max_iterations: u32) -> Option<RiccatiQp<FixedDims<NX, NU>>> {
        (shape.nx == NX && shape.nu == NU && shape.rate.is_empty())
            .then(|| RiccatiQp::build(shape, max_iterations, FixedDims))
    }
}

impl<D: StageDims> RiccatiQp<D> {
    fn build(shape: &StageQp, max_iterations: u32, dims: D) -> RiccatiQp<D> {
        let h = shape.horizon;
        let (nu, na) = (dims.nu(), dims.na());
        RiccatiQp {
            horizon: h,
            dims,
            max_iterations,
            working: vec![Bound::Free; h * nu],
            aa: vec![0.0; h * na * na],
            ba: vec![0.0; h * na * nu],
            qa: vec![0.0; (h + 1) * na * na],
            sa: vec![0.0; h * nu * na],
            ra: vec![0.0; h * nu * nu],
            qv: vec![0.0; (h + 1) * na],
            rv: vec![0.0; h * nu],
            pm: vec![0.0; (h + 1) * na * na],
            pv: vec![0.0; (h + 1) * na],
            gain: vec![0.0; h * nu * na],
            feed: vec![0.0; h * nu],
            states: vec![0.0; (h + 1) * na],
            trial: vec![0.0; h * nu],
            gradient: vec![0.0; h * nu],
            lambda: vec![0.0; na],
            lambda_next: vec![0.0; na],
            pb: vec![0.0; na * nu],
            pa: vec![0.0; na * na],
            huu: vec![0.0; nu * nu],
            hus: vec![0.0; nu * na],
            hu: vec![0.0; nu],
            chol: vec![0.0; nu * nu],
            rhs: vec![0.0; nu * (na + 1)],
            free: Vec::with_capacity(nu),
            valid_from: 0,
            curvature: 0.0,
        }
    }

    /// Number of inputs at a bound after the last solve.
    pub fn active_bounds(&self) -> usize {
        self.working.iter().filter(|b| **b != Bound::Free).count()
    }
}
