//! [`StageQp`] through Clarabel in its natural sparse form: the variables are the stages'
//! input steps and the state steps of the kept stages of a partial condensing
//! (`partial_condensing`: blocks of at most `b` stages, block `j` from stage `s_j` to `k_j`),
//! interleaved `z = (du_{s_1}, .., du_{k_1 - 1}, dx_{k_1}, du_{k_1}, .., dx_H)`, so that the
//! KKT matrix is banded and Clarabel's sparse LDL costs `O(H)` per iteration instead of
//! growing with the square of the horizon. With `b = 1` these are all the stages' states
//! (multiple shooting); with `b = 0` only the costed and constrained ones.
//!
//! ```text
//!   P (upper triangle)   R_i + C^2 (+ C^2 of rate i+1) on du_i,  -C^2 between du_{i-1}, du_i,
//!                        Q_k on dx_k
//!   q                    r_i + C rho_i - C rho_{i+1} on du_i,  q_k on dx_k
//!   rows             cone        b
//!   dx_k - Phi_j dx_s - sum Gamma_i du_i   zero   0          block dynamics (dx_0 = 0)
//!   dx_H[s]                          zero     gap_s          terminal equalities
//!    du / -du                        nonneg   upper / -lower
//!    dx_p[s_k] / -dx_p[s_k]          nonneg   state upper / -state lower
//!    S (du_i - du_{i-1}) / negated   nonneg   rate upper / -rate lower
//! ```
//!
//! The patterns are built once in [`SparseClarabelQp::new`]; every solve writes the values
//! in place (see `clarabel_core`).

use super::clarabel_core::{ClarabelCore, ClarabelSetupError, Pattern};
use super::partial_condensing::Blocks;
use super::stage_qp::flag;
use super::{ClarabelTuning, QpOutcome, QpSolver, StageQp};

/// Where a stored entry of `P` or `A` comes from.
#[derive(Clone, Copy, Debug)]
enum Entry {
    /// A constant.
    Constant(f64),
    /// `R_i[l][j]`, plus the rate curvature on the diagonal.
    Input(usize, usize, usize),
    /// `-C_j^2` between `du_{i-1,j}` and `du_{i,j}`.
    Coupling(usize),
    /// `Q_p[r][c]`.
    State(usize, usize, usize),
    /// `-Phi_j[r][c]` of block `j`.
    NegPhi(usize, usize, usize),
    /// `-Gamma_i[r][j]`.
    NegGamma(usize, usize, usize),
    /// `sign * S_j`.
    RateScale(usize, f64),
}

/// Clarabel on a [`StageQp`] of fixed shape.
pub struct SparseClarabelQp {
    core: ClarabelCore,
    shape: (usize, usize, usize),
    blocks: Blocks,
    /// `StageQp::coupled` of the shape (the stages whose `R_i` is stored in full).
    coupled: Vec<bool>,
    /// The column of `du_i` (`u_col[i] + j`) and of each block's end state.
    u_col: Vec<usize>,
    x_col: Vec<usize>,
    p_entries: Vec<Entry>,
    a_entries: Vec<Entry>,
}

impl std::fmt::Debug for SparseClarabelQp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SparseClarabelQp")
            .field("horizon, nx, nu", &self.shape)
            .field("blocks", &self.blocks.ends.len())
            .finish_non_exhaustive()
    }
}

/// Row offsets of the constraint blocks.
struct Rows {
    terminal: usize,
    upper: usize,
    lower: usize,
    state_upper: usize,
    state_lower: usize,
    rate_upper: usize,
    rate_lower: usize,
    total: usize,
}

impl Rows {
    fn of(qp: &StageQp, blocks: usize) -> Rows {
        let (h, nx, nu) = (qp.horizon, qp.nx, qp.nu);
        let terminal = blocks * nx;
        let upper = terminal + qp.terminal_states.len();
        let lower = upper + h * nu;
        let state_upper = lower + h * nu;
        let nb = h * qp.bound_states.len();
        let state_lower = state_upper + nb;
        let rate_upper = state_lower + nb;
        let nr = if qp.rate_scale.is_empty() { 0 } else { h * nu };
        let rate_lower = rate_upper + nr;
        Rows {
            terminal,
            upper,
            lower,
            state_upper,
            state_lower,
            rate_upper,
            rate_lower,
            total: rate_lower + nr,
        }
    }
}

impl SparseClarabelQp {
    /// Builds the CSC structure for the shape of `shape` (its values are not used) and the
    /// solver, with blocks of at most `condensing_block` stages (0: the whole horizon; see
    /// `partial_condensing`).
    pub fn new(
        shape: &StageQp,
        tuning: ClarabelTuning,
        condensing_block: usize,
    ) -> Result<SparseClarabelQp, ClarabelSetupError> {
        let (h, nx, nu) = (shape.horizon, shape.nx, shape.nu);
        let blocks = Blocks::new(shape, condensing_block);
        let nb = blocks.ends.len();
        let (mut u_col, mut x_col) = (Vec::with_capacity(h), Vec::with_capacity(nb));
        for (j, &k) in blocks.ends.iter().enumerate() {
            let first = x_col.last().map_or(0, |c| c + nx);
            (blocks.start(j)..k).for_each(|i| u_col.push(first + (i - blocks.start(j)) * nu));
            x_col.push(first + (k - blocks.start(j)) * nu);
        }
        let rows = Rows::of(shape, nb);
        let nk = shape.bound_states.len();
        let rate_rows = !shape.rate_scale.is_empty();
        let mut p = Pattern::new();
        let mut a = Pattern::new();
        for (bj, &k) in blocks.ends.iter().enumerate() {
            for i in blocks.start(bj)..k {
                for j in 0..nu {
                    if i > 0 && !shape.rate.is_empty() {
                        p.push(u_col[i - 1] + j, Entry::Coupling(j));
                    }
                    let first = if flag(&shape.coupled, i) { 0 } else { j };
                    (first..=j).for_each(|l| p.push(u_col[i] + l, Entry::Input(i, l, j)));
                    p.end_column();
                    (0..nx).for_each(|r| a.push(bj * nx + r, Entry::NegGamma(i, r, j)));
                    a.push(rows.upper + i * nu + j, Entry::Constant(1.0));
                    a.push(rows.lower + i * nu + j, Entry::Constant(-1.0));
                    if rate_rows {
                        for (base, sign) in [(rows.rate_upper, 1.0), (rows.rate_lower, -1.0)] {
                            a.push(base + i * nu + j, Entry::RateScale(j, sign));
                            if i + 1 < h {
                                a.push(base + (i + 1) * nu + j, Entry::RateScale(j, -sign));
                            }
                        }
                    }
                    a.end_column();
                }
            }
            for r in 0..nx {
                (0..=r).for_each(|c| p.push(x_col[bj] + c, Entry::State(k, c, r)));
                p.end_column();
                a.push(bj * nx + r, Entry::Constant(1.0));
                if bj + 1 < nb {
                    (0..nx).for_each(|c| a.push((bj + 1) * nx + c, Entry::NegPhi(bj + 1, c, r)));
                }
                if k == h {
                    for (t, _) in shape
                        .terminal_states
                        .iter()
                        .enumerate()
                        .filter(|(_, &s)| s == r)
                    {
                        a.push(rows.terminal + t, Entry::Constant(1.0));
                    }
                }
                // With state bounds every stage is kept, so block `bj` ends at stage `bj + 1`.
                for (base, sign) in [(rows.state_upper, 1.0), (rows.state_lower, -1.0)] {
                    for (kk, _) in shape
                        .bound_states
                        .iter()
                        .enumerate()
                        .filter(|(_, &s)| s == r)
                    {
                        a.push(base + (k - 1) * nk + kk, Entry::Constant(sign));
                    }
                }
                a.end_column();
            }
        }
        let nv = h * nu + nb * nx;
        let core = ClarabelCore::new(&p, &a, nv, rows.total, rows.upper, tuning)?;
        Ok(SparseClarabelQp {
            core,
            shape: (h, nx, nu),
            blocks,
            coupled: shape.coupled.clone(),
            u_col,
            x_col,
            p_entries: p.entries,
            a_entries: a.entries,
        })
    }

    fn value(qp: &StageQp, blocks: &Blocks, entry: Entry) -> f64 {
        let (h, nx, nu) = (qp.horizon, qp.nx, qp.nu);
        let c2 = |j: usize| qp.rate.get(j).map_or(0.0, |c| c * c);
        match entry {
            Entry::Constant(c) => c,
            Entry::Input(i, l, j) => {
                let mut v = qp.r_hess[i * nu * nu + l * nu + j];
                if l == j {
                    v += c2(j) * if i + 1 < h { 2.0 } else { 1.0 };
                }
                v
            }
            Entry::Coupling(j) => -c2(j),
            Entry::State(p, r, c) => qp.q_hess[p * nx * nx + r * nx + c],
            Entry::NegPhi(b, r, c) => -blocks.phi[b * nx * nx + r * nx + c],
            Entry::NegGamma(i, r, j) => -blocks.gamma[i * nx * nu + r * nu + j],
            Entry::RateScale(j, sign) => sign * qp.rate_scale[j],
        }
    }

    fn fill(&mut self, qp: &StageQp) {
        let (h, nx, nu) = self.shape;
        self.blocks.update(qp);
        let c = &mut self.core;
        for (v, e) in c.p_values.iter_mut().zip(&self.p_entries) {
            *v = Self::value(qp, &self.blocks, *e);
        }
        for (v, e) in c.a_values.iter_mut().zip(&self.a_entries) {
            *v = Self::value(qp, &self.blocks, *e);
        }
        let rate = !qp.rate.is_empty();
        for i in 0..h {
            for j in 0..nu {
                let mut g = qp.r_grad[i * nu + j];
                if rate {
                    g += qp.rate[j] * qp.rate_residual[i * nu + j];
                    if i + 1 < h {
                        g -= qp.rate[j] * qp.rate_residual[(i + 1) * nu + j];
                    }
                }
                c.q[self.u_col[i] + j] = g;
            }
        }
        for (&col, &k) in self.x_col.iter().zip(&self.blocks.ends) {
            c.q[col..col + nx].copy_from_slice(&qp.q_grad[k * nx..(k + 1) * nx]);
        }
        let rows = Rows::of(qp, self.x_col.len());
        c.b[..rows.terminal].iter_mut().for_each(|v| *v = 0.0);
        c.b[rows.terminal..rows.upper].copy_from_slice(&qp.terminal_gap);
        let pairs = [
            (rows.upper, &qp.upper, 1.0),
            (rows.lower, &qp.lower, -1.0),
            (rows.state_upper, &qp.state_upper, 1.0),
            (rows.state_lower, &qp.state_lower, -1.0),
            (rows.rate_upper, &qp.rate_upper, 1.0),
            (rows.rate_lower, &qp.rate_lower, -1.0),
        ];
        for (base, values, sign) in pairs {
            for (t, v) in values.iter().enumerate() {
                c.b[base + t] = sign * v;
            }
        }
    }
}

impl QpSolver<StageQp> for SparseClarabelQp {
    fn solve(&mut self, qp: &StageQp, x: &mut [f64], time_limit_s: f64) -> QpOutcome {
        let (h, _, nu) = self.shape;
        if (qp.horizon, qp.nx, qp.nu) != self.shape
            || Rows::of(qp, self.x_col.len()).total != self.core.b.len()
            || x.len() < h * nu
            || !self.blocks.costs_on_kept_stages(qp)
            || !diagonal_where_uncoupled(qp, &self.coupled)
        {
            return QpOutcome::FAILED;
        }
        self.fill(qp);
        let outcome = self.core.solve(time_limit_s);
        let z = self.core.primal();
        for (i, &col) in self.u_col.iter().enumerate() {
            x[i * nu..(i + 1) * nu].copy_from_slice(&z[col..col + nu]);
        }
        outcome
    }
}

/// Whether `R_i` of `qp` is diagonal on every stage the pattern stores only the diagonal of.
fn diagonal_where_uncoupled(qp: &StageQp, coupled: &[bool]) -> bool {
    let nu = qp.nu;
    (0..qp.horizon).filter(|&i| !flag(coupled, i)).all(|i| {
        let r = &qp.r_hess[i * nu * nu..(i + 1) * nu * nu];
        (0..nu).all(|l| (0..nu).all(|j| l == j || r[l * nu + j] == 0.0))
    })
}
