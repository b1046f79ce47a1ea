//! The condensed Gauss-Newton QP of one linearisation, in the scaled input step `du`
//! (`u = u_0 + diag(scale) du`, `M m` unknowns), from the NMPC workspace's prediction, error
//! `e` and chain-rule Jacobian `J` (seed 001 eq. 19-20, 34-37):
//!
//! ```text
//!   min 1/2 ||e + J du||^2 + 1/2 ||du||^2_R + 1/2 ||r + D du||^2
//!     H = J^T J + R + D^T D,   g = J^T e + D^T r
//!   s.t.  lower - u_0 <= scale du <= upper - u_0                    (input bounds)
//!         x_H + S_H du = x_d              (terminal equalities, selected states)
//!         |u_i - u_{i-1}| <= rate limit    (rate rows, u_{-1} the input applied last)
//!         lower <= x_p + S_p du <= upper   (state bounds, p = 1..M)
//! ```
//!
//! `r` are the weighted input rates `w_j (u_{i,j} - u_{i-1,j})` and `D` their (bidiagonal)
//! derivative; `S_p = d x_p / d du` are the state sensitivities, by the forward recursion
//! `S_{p+1} = A_p S_p + B_p E_p` (`E_p` selects step `p`'s inputs, scaled), `O(M^2 n^2 m)`.
//! The weights `W` are inside `e` and `J` already.

use crate::qp::CondensedQp;
use crate::qp_settings::QpSettings;
use crate::settings::NmpcSettings;
use crate::target::Target;
use crate::workspace::Workspace;
use nalgebra::SVector;

/// Number of general rows and of equalities among them.
pub(crate) fn general_rows(q: &QpSettings, m: usize, horizon: usize) -> (usize, usize) {
    let eq = q.terminal_equalities.len();
    let rate = if q.rate_limit.is_empty() {
        0
    } else {
        horizon * m
    };
    (eq + rate + horizon * q.state_bounds.len(), eq)
}

/// `1/2 ||r||^2` of the weighted input rates of `u` after `previous`.
pub(crate) fn rate_merit<const M: usize>(
    q: &QpSettings,
    u: &[SVector<f64, M>],
    previous: &SVector<f64, M>,
) -> f64 {
    if q.rate_weights.is_empty() {
        return 0.0;
    }
    let mut before = previous;
    let mut sum = 0.0;
    for ui in u {
        for j in 0..M {
            sum += (q.rate_weights[j] * (ui[j] - before[j])).powi(2);
        }
        before = ui;
    }
    0.5 * sum
}

/// `u_{i,j} - u_{i-1,j}`, the change of input `j` at step `i` (`u_{-1}` the input applied
/// last).
pub(crate) fn input_change<const M: usize>(
    u: &[SVector<f64, M>],
    previous: &SVector<f64, M>,
    i: usize,
    j: usize,
) -> f64 {
    let before = if i == 0 { previous[j] } else { u[i - 1][j] };
    u[i][j] - before
}

/// Fills `qp` from the workspace (after `predict(.., true)`, `error` and `jacobian` at `u`).
/// `sens` holds `(M + 1) n` rows of `M m` columns when state rows exist.
#[allow(clippy::too_many_arguments)]
pub(crate) fn assemble<const N: usize, const M: usize>(
    w: &Workspace<N, M>,
    s: &NmpcSettings<N, M>,
    q: &QpSettings,
    u: &[SVector<f64, M>],
    previous: &SVector<f64, M>,
    target: &Target<'_, N, M>,
    sens: &mut [f64],
    qp: &mut CondensedQp,
) {
    let (cols, rows, h) = (w.cols(), w.rows, w.horizon);
    let scale = s.input_scale;
    // g = J^T e; H = J^T J + R (only in the condensed form: a stage-wise back end reads the
    // gradient and the bounds alone).
    let dense = !qp.hessian.is_empty();
    for i in 0..cols {
        qp.gradient[i] = (0..rows).map(|r| w.jac[r * cols + i] * w.err[r]).sum();
        if !dense {
            continue;
        }
        for j in 0..=i {
            let mut v = 0.0;
            for r in 0..rows {
                v += w.jac[r * cols + i] * w.jac[r * cols + j];
            }
            qp.hessian[i * cols + j] = v;
            qp.hessian[j * cols + i] = v;
        }
        qp.hessian[i * cols + i] += q.step_weight;
    }
    // Rate weights: r_{i,j} = w_j (u_{i,j} - u_{i-1,j}), dr/ddu_{i,j} = c_j, dr/ddu_{i-1,j} = -c_j.
    if !q.rate_weights.is_empty() {
        for i in 0..h {
            for j in 0..M {
                let c = q.rate_weights[j] * s.input_scale[j];
                let r = q.rate_weights[j] * input_change(u, previous, i, j);
                let a = i * M + j;
                qp.gradient[a] += c * r;
                if i > 0 {
                    qp.gradient[a - M] -= c * r;
                }
                if !dense {
                    continue;
                }
                qp.hessian[a * cols + a] += c * c;
                if i > 0 {
                    let b = a - M;
                    qp.hessian[b * cols + b] += c * c;
                    qp.hessian[a * cols + b] -= c * c;
                    qp.hessian[b * cols + a] -= c * c;
                }
            }
        }
    }
    if qp.lifted > 0 {
        debug_assert_eq!(qp.lifted, rows, "the error rows are the low-rank part");
        qp.factor[..rows * cols].copy_from_slice(&w.jac[..rows * cols]);
        qp.factor_residual[..rows].copy_from_slice(&w.err[..rows]);
    }
    input_bounds(s, u, h, &mut qp.lower, &mut qp.upper);
    if qp.rows == 0 {
        return;
    }
    if !q.state_bounds.is_empty() || !q.terminal_equalities.is_empty() {
        sensitivities(w, &scale, sens);
    }
    qp.a[..qp.rows * cols].iter_mut().for_each(|v| *v = 0.0);
    let mut row = 0;
    let sens_row =
        |p: usize, state: usize| &sens[(p * N + state) * cols..(p * N + state + 1) * cols];
    for &state in &q.terminal_equalities {
        qp.a[row * cols..(row + 1) * cols].copy_from_slice(sens_row(h, state));
        let gap = target.end_state[state] - w.states[h][state];
        (qp.a_lower[row], qp.a_upper[row]) = (gap, gap);
        row += 1;
    }
    if !q.rate_limit.is_empty() {
        for i in 0..h {
            for j in 0..M {
                let a = i * M + j;
                qp.a[row * cols + a] = s.input_scale[j];
                if i > 0 {
                    qp.a[row * cols + a - M] = -s.input_scale[j];
                }
                let d = input_change(u, previous, i, j);
                qp.a_lower[row] = -q.rate_limit[j] - d;
                qp.a_upper[row] = q.rate_limit[j] - d;
                row += 1;
            }
        }
    }
    for p in 1..=h {
        for b in &q.state_bounds {
            qp.a[row * cols..(row + 1) * cols].copy_from_slice(sens_row(p, b.state));
            let x = w.states[p][b.state];
            qp.a_lower[row] = b.lower - x;
            qp.a_upper[row] = b.upper - x;
            row += 1;
        }
    }
    debug_assert_eq!(row, qp.rows);
}

/// The bounds of the scaled input steps, `(bound - u) / scale`.
pub(crate) fn input_bounds<const N: usize, const M: usize>(
    s: &NmpcSettings<N, M>,
    u: &[SVector<f64, M>],
    horizon: usize,
    lower: &mut [f64],
    upper: &mut [f64],
) {
    for (i, ui) in u.iter().enumerate().take(horizon) {
        for j in 0..M {
            lower[i * M + j] = (s.input_lower[j] - ui[j]) / s.input_scale[j];
            upper[i * M + j] = (s.input_upper[j] - ui[j]) / s.input_scale[j];
        }
    }
}

/// `S_p = d x_p / d du` for p = 0..=M into `sens` (row `p n + r`, `M m` columns).
fn sensitivities<const N: usize, const M: usize>(
    w: &Workspace<N, M>,
    scale: &[f64; M],
    sens: &mut [f64],
) {
    let cols = w.cols();
    sens[..N * cols].iter_mut().for_each(|v| *v = 0.0);
    for p in 0..w.horizon {
        let (done, rest) = sens.split_at_mut((p + 1) * N * cols);
        let current = &done[p * N * cols..];
        let next = &mut rest[..N * cols];
        let a = &w.a[p];
        for r in 0..N {
            for c in 0..cols {
                next[r * cols + c] = (0..N).map(|k| a[(r, k)] * current[k * cols + c]).sum();
            }
            for j in 0..M {
                next[r * cols + p * M + j] = w.b[p][(r, j)] * scale[j];
            }
        }
    }
}

/// `(||e + J du||^2, g^T du)`: the squared linearised error after the step `du` and the
/// merit's slope along it.
pub(crate) fn linearised<const N: usize, const M: usize>(
    w: &Workspace<N, M>,
    qp: &CondensedQp,
    du: &[f64],
) -> (f64, f64) {
    let cols = w.cols();
    let error: f64 = (0..w.rows)
        .map(|r| {
            let row = &w.jac[r * cols..(r + 1) * cols];
            let jd: f64 = row.iter().zip(du).map(|(j, d)| j * d).sum();
            (w.err[r] + jd).powi(2)
        })
        .sum();
    let slope = qp.gradient.iter().zip(du).map(|(g, d)| g * d).sum();
    (error, slope)
}
