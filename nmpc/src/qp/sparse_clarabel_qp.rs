//! [`StageQp`] through Clarabel in its natural sparse form: the variables are the stages'
//! input and state steps, interleaved `z = (du_0, dx_1, du_1, dx_2, ..., du_{H-1}, dx_H)`, so
//! that the KKT matrix is banded (block width `n + m`) and Clarabel's sparse LDL costs
//! `O(H (n + m)^3)` per iteration instead of growing with the square of the horizon.
//!
//! ```text
//!   P (upper triangle)   R_i + C^2 (+ C^2 of rate i+1) on du_i,  -C^2 between du_{i-1}, du_i,
//!                        Q_p on dx_p
//!   q                    r_i + C rho_i - C rho_{i+1} on du_i,  q_p on dx_p
//!   rows             cone        b
//!   dx_{p+1} - A_p dx_p - B_p du_p   zero     0              dynamics (dx_0 = 0)
//!   dx_H[s]                          zero     gap_s          terminal equalities
//!    du / -du                        nonneg   upper / -lower
//!    dx_p[s_k] / -dx_p[s_k]          nonneg   state upper / -state lower
//!    S (du_i - du_{i-1}) / negated   nonneg   rate upper / -rate lower
//! ```
//!
//! The patterns are built once in [`SparseClarabelQp::new`]; every solve writes the values
//! in place (see `clarabel_core`).

use super::clarabel_core::{ClarabelCore, ClarabelSetupError, Pattern};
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
    /// `-A_p[r][c]`.
    NegA(usize, usize, usize),
    /// `-B_i[r][j]`.
    NegB(usize, usize, usize),
    /// `sign * S_j`.
    RateScale(usize, f64),
}

/// Clarabel on a [`StageQp`] of fixed shape.
pub struct SparseClarabelQp {
    core: ClarabelCore,
    shape: (usize, usize, usize),
    p_entries: Vec<Entry>,
    a_entries: Vec<Entry>,
}

impl std::fmt::Debug for SparseClarabelQp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SparseClarabelQp")
            .field("horizon, nx, nu", &self.shape)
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
    fn of(qp: &StageQp) -> Rows {
        let (h, nx, nu) = (qp.horizon, qp.nx, qp.nu);
        let terminal = h * nx;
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
    /// solver.
    pub fn new(
        shape: &StageQp,
        tuning: ClarabelTuning,
    ) -> Result<SparseClarabelQp, ClarabelSetupError> {
        let (h, nx, nu) = (shape.horizon, shape.nx, shape.nu);
        let w = nx + nu;
        let u_col = |i: usize, j: usize| i * w + j;
        let x_col = |p: usize, r: usize| (p - 1) * w + nu + r;
        let rows = Rows::of(shape);
        let nk = shape.bound_states.len();
        let rate_rows = !shape.rate_scale.is_empty();
        let mut p = Pattern::new();
        let mut a = Pattern::new();
        for i in 0..h {
            for j in 0..nu {
                if i > 0 && !shape.rate.is_empty() {
                    p.push(u_col(i - 1, j), Entry::Coupling(j));
                }
                (0..=j).for_each(|l| p.push(u_col(i, l), Entry::Input(i, l, j)));
                p.end_column();
                (0..nx).for_each(|r| a.push(i * nx + r, Entry::NegB(i, r, j)));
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
            let stage = i + 1;
            for r in 0..nx {
                (0..=r).for_each(|c| p.push(x_col(stage, c), Entry::State(stage, c, r)));
                p.end_column();
                a.push(i * nx + r, Entry::Constant(1.0));
                if stage < h {
                    (0..nx).for_each(|c| a.push(stage * nx + c, Entry::NegA(stage, c, r)));
                }
                if stage == h {
                    for (t, _) in shape
                        .terminal_states
                        .iter()
                        .enumerate()
                        .filter(|(_, &s)| s == r)
                    {
                        a.push(rows.terminal + t, Entry::Constant(1.0));
                    }
                }
                for (base, sign) in [(rows.state_upper, 1.0), (rows.state_lower, -1.0)] {
                    for (k, _) in shape
                        .bound_states
                        .iter()
                        .enumerate()
                        .filter(|(_, &s)| s == r)
                    {
                        a.push(base + i * nk + k, Entry::Constant(sign));
                    }
                }
                a.end_column();
            }
        }
        let core = ClarabelCore::new(&p, &a, h * w, rows.total, rows.upper, tuning)?;
        Ok(SparseClarabelQp {
            core,
            shape: (h, nx, nu),
            p_entries: p.entries,
            a_entries: a.entries,
        })
    }

    fn value(qp: &StageQp, entry: Entry) -> f64 {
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
            Entry::NegA(p, r, c) => -qp.a[p * nx * nx + r * nx + c],
            Entry::NegB(i, r, j) => -qp.b[i * nx * nu + r * nu + j],
            Entry::RateScale(j, sign) => sign * qp.rate_scale[j],
        }
    }

    fn fill(&mut self, qp: &StageQp) {
        let (h, nx, nu) = self.shape;
        let w = nx + nu;
        let c = &mut self.core;
        for (v, e) in c.p_values.iter_mut().zip(&self.p_entries) {
            *v = Self::value(qp, *e);
        }
        for (v, e) in c.a_values.iter_mut().zip(&self.a_entries) {
            *v = Self::value(qp, *e);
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
                c.q[i * w + j] = g;
            }
            for r in 0..nx {
                c.q[i * w + nu + r] = qp.q_grad[(i + 1) * nx + r];
            }
        }
        let rows = Rows::of(qp);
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
        let (h, nx, nu) = self.shape;
        if (qp.horizon, qp.nx, qp.nu) != self.shape
            || Rows::of(qp).total != self.core.b.len()
            || x.len() < h * nu
        {
            return QpOutcome::FAILED;
        }
        self.fill(qp);
        let outcome = self.core.solve(time_limit_s);
        let z = self.core.primal();
        for i in 0..h {
            x[i * nu..(i + 1) * nu].copy_from_slice(&z[i * (nx + nu)..i * (nx + nu) + nu]);
        }
        outcome
    }
}
