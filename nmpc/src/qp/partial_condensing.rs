//! Partial condensing of a [`StageQp`] (the approach of acados / HPIPM's `ocp_qp` partial
//! condensing, Axehill 2015): the state steps of the stages no cost or constraint touches are
//! eliminated inside blocks, so the sparse QP keeps only the states at the block ends.
//!
//! The kept stages `k_0 = 0 < k_1 < .. < k_B = H` are `H`, every multiple of the block length
//! `b` (if `b > 0`), every stage with a cost (`StageQp::costed`) and, with state bounds, every
//! stage. Between two kept stages `s < k` the dynamics `dx_{i+1} = A_i dx_i + B_i du_i` give
//!
//! ```text
//!   dx_k = Phi dx_s + sum_{i=s}^{k-1} Gamma_i du_i,
//!   Phi = A_{k-1} .. A_s,   Gamma_i = A_{k-1} .. A_{i+1} B_i
//! ```
//!
//! by the backward recursion `G = I; Gamma_i = G B_i; G = G A_i` for `i = k-1 .. s`, which
//! costs `O(H n^2 (n + m))` for any block layout. With `b = 1` every state is kept and the
//! blocks are the multiple-shooting dynamics themselves (`Phi = A_{k-1}`, `Gamma = B_{k-1}`);
//! with `b = 0` only the costed and constrained states remain. The eliminated states carry
//! no cost and no row, so the QP in the remaining variables is the same QP: the same input
//! steps solve it.

use super::stage_qp::flag;
use super::StageQp;

/// The block layout of one QP shape and the condensed dynamics of its blocks.
#[derive(Clone, Debug)]
pub(crate) struct Blocks {
    /// The kept stages `k_1 < .. < k_B = H` (block `b` ends at `ends[b]`).
    pub ends: Vec<usize>,
    /// Whether stage `p` (`0..=H`) keeps its state (`p = 0` never: `dx_0 = 0`).
    pub kept: Vec<bool>,
    /// `Gamma_i`, `H` blocks `n x m`, row-major.
    pub gamma: Vec<f64>,
    /// `Phi` of every block, `n x n`, row-major (block 0 unused: `dx_0 = 0`).
    pub phi: Vec<f64>,
    g: Vec<f64>,
    next: Vec<f64>,
}

impl Blocks {
    /// The layout of `shape` with block length `block` (0: the whole horizon).
    pub fn new(shape: &StageQp, block: usize) -> Blocks {
        let h = shape.horizon;
        let (nx, nu) = (shape.nx, shape.nu);
        let all = !shape.bound_states.is_empty();
        let kept: Vec<bool> = (0..=h)
            .map(|p| {
                p > 0 && (p == h || all || (block > 0 && p % block == 0) || flag(&shape.costed, p))
            })
            .collect();
        let ends: Vec<usize> = (1..=h).filter(|&p| kept[p]).collect();
        Blocks {
            gamma: vec![0.0; h * nx * nu],
            phi: vec![0.0; ends.len() * nx * nx],
            g: vec![0.0; nx * nx],
            next: vec![0.0; nx * nx],
            ends,
            kept,
        }
    }

    /// The first stage of block `b` (`s`: its inputs are `du_s .. du_{k-1}`).
    pub fn start(&self, b: usize) -> usize {
        if b == 0 {
            0
        } else {
            self.ends[b - 1]
        }
    }

    /// `Gamma_i` and `Phi` of every block from the dynamics of `qp` (allocation-free).
    pub fn update(&mut self, qp: &StageQp) {
        let (nx, nu) = (qp.nx, qp.nu);
        for b in 0..self.ends.len() {
            let (s, k) = (self.start(b), self.ends[b]);
            self.g.iter_mut().for_each(|v| *v = 0.0);
            (0..nx).for_each(|r| self.g[r * nx + r] = 1.0);
            for i in (s..k).rev() {
                let (a, bi) = (qp.a_block(i), qp.b_block(i));
                let gamma = &mut self.gamma[i * nx * nu..(i + 1) * nx * nu];
                for r in 0..nx {
                    for j in 0..nu {
                        gamma[r * nu + j] =
                            (0..nx).map(|c| self.g[r * nx + c] * bi[c * nu + j]).sum();
                    }
                    for c in 0..nx {
                        self.next[r * nx + c] =
                            (0..nx).map(|t| self.g[r * nx + t] * a[t * nx + c]).sum();
                    }
                }
                std::mem::swap(&mut self.g, &mut self.next);
            }
            self.phi[b * nx * nx..(b + 1) * nx * nx].copy_from_slice(&self.g);
        }
    }

    /// Whether every eliminated stage of `qp` is free of cost, as the layout assumes.
    pub fn costs_on_kept_stages(&self, qp: &StageQp) -> bool {
        let nx = qp.nx;
        (1..=qp.horizon).filter(|&p| !self.kept[p]).all(|p| {
            qp.q_hess[p * nx * nx..(p + 1) * nx * nx]
                .iter()
                .chain(&qp.q_grad[p * nx..(p + 1) * nx])
                .all(|&v| v == 0.0)
        })
    }
}
