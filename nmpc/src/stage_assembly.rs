//! The multiple-shooting Gauss-Newton QP ([`crate::qp::StageQp`]) of one linearisation, from
//! the NMPC workspace's prediction, sensitivities `A_i`, `B_i` (seed 001 eq. 35-36) and weighted
//! error `e` (eq. 20, 40): the same QP as the condensed one of `qp_assembly`, without the
//! chain rule of eq. 34/37. Every error row belongs to one stage:
//!
//! ```text
//!   end point / intermediate point p:  e_r + w_r dx_p[r]     ->  Q_p += diag(w^2), q_p += w e
//!   input output o at step s:          e + w_o c^T S du_s    ->  R_s += v v^T, r_s += e v,
//!                                                                v = w_o S c
//!   step weight:                       R_i += step_weight I
//!   rate weights:                      C = diag(w_j S_j), rho_i = w (u_i - u_{i-1})
//! ```
//!
//! `O(H (n^2 + n m + m^2))`, linear in the horizon. The NMPC's penalty rows are not part of
//! the QP (the QP variant sets the penalty weight to 0: the bounds are hard).

use crate::qp::StageQp;
use crate::qp_assembly::{input_bounds, input_change};
use crate::qp_settings::QpSettings;
use crate::settings::NmpcSettings;
use crate::target::Target;
use crate::workspace::Workspace;
use nalgebra::SVector;

/// An empty [`StageQp`] of the shape the settings give.
pub(crate) fn stage_shape<const N: usize, const M: usize>(
    s: &NmpcSettings<N, M>,
    q: &QpSettings,
) -> StageQp {
    let bound_states: Vec<usize> = q.state_bounds.iter().map(|b| b.state).collect();
    let mut shape = StageQp::zeros(
        s.horizon,
        N,
        M,
        !q.rate_weights.is_empty(),
        &q.terminal_equalities,
        &bound_states,
        !q.rate_limit.is_empty(),
    );
    // The state cost sits at the end point and the intermediate points only.
    shape.costed.iter_mut().for_each(|c| *c = false);
    for p in std::iter::once(s.horizon).chain(s.intermediate_points.iter().copied()) {
        shape.costed[p] = true;
    }
    // R_i is the step weight's diagonal plus v v^T of the input outputs at their steps.
    shape.coupled.iter_mut().for_each(|c| *c = false);
    if !s.input_outputs.is_empty() {
        s.output_steps.iter().for_each(|&i| shape.coupled[i] = true);
    }
    shape
}

/// Fills `sq` from the workspace (after `predict(.., true)` and `error` at `u`).
pub(crate) fn assemble_stages<const N: usize, const M: usize>(
    w: &Workspace<N, M>,
    s: &NmpcSettings<N, M>,
    q: &QpSettings,
    u: &[SVector<f64, M>],
    previous: &SVector<f64, M>,
    target: &Target<'_, N, M>,
    sq: &mut StageQp,
) {
    let h = w.horizon;
    let scale = s.input_scale;
    let (nn, nm, mm) = (N * N, N * M, M * M);
    for i in 0..h {
        for r in 0..N {
            for c in 0..N {
                sq.a[i * nn + r * N + c] = w.a[i][(r, c)];
            }
            for j in 0..M {
                sq.b[i * nm + r * M + j] = w.b[i][(r, j)] * s.input_scale[j];
            }
        }
    }
    sq.q_hess.iter_mut().for_each(|v| *v = 0.0);
    sq.q_grad.iter_mut().for_each(|v| *v = 0.0);
    let mut row = 0;
    let points = std::iter::once(h).chain(s.intermediate_points.iter().copied());
    for p in points {
        for r in 0..N {
            let wr = s.state_weights[r];
            sq.q_hess[p * nn + r * N + r] += wr * wr;
            sq.q_grad[p * N + r] += wr * w.err[row];
            row += 1;
        }
    }
    sq.r_hess.iter_mut().for_each(|v| *v = 0.0);
    sq.r_grad.iter_mut().for_each(|v| *v = 0.0);
    for i in 0..h {
        for j in 0..M {
            sq.r_hess[i * mm + j * M + j] = q.step_weight;
        }
    }
    for out in &s.input_outputs {
        for &step in &s.output_steps {
            let v = |j: usize| out.weight * out.coefficients[j] * scale[j];
            for j in 0..M {
                for l in 0..M {
                    sq.r_hess[step * mm + j * M + l] += v(j) * v(l);
                }
                sq.r_grad[step * M + j] += w.err[row] * v(j);
            }
            row += 1;
        }
    }
    debug_assert_eq!(
        row, w.rows,
        "every error row belongs to one stage (no penalty rows)"
    );
    if !sq.rate.is_empty() {
        for j in 0..M {
            sq.rate[j] = q.rate_weights[j] * s.input_scale[j];
        }
        for i in 0..h {
            for j in 0..M {
                sq.rate_residual[i * M + j] = q.rate_weights[j] * input_change(u, previous, i, j);
            }
        }
    }
    input_bounds(s, u, h, &mut sq.lower, &mut sq.upper);
    for (t, &state) in q.terminal_equalities.iter().enumerate() {
        sq.terminal_gap[t] = target.end_state[state] - w.states[h][state];
    }
    let nk = q.state_bounds.len();
    for p in 1..=h {
        for (k, b) in q.state_bounds.iter().enumerate() {
            let x = w.states[p][b.state];
            sq.state_lower[(p - 1) * nk + k] = b.lower - x;
            sq.state_upper[(p - 1) * nk + k] = b.upper - x;
        }
    }
    if !sq.rate_scale.is_empty() {
        sq.rate_scale.copy_from_slice(&scale);
        for i in 0..h {
            for j in 0..M {
                let d = input_change(u, previous, i, j);
                sq.rate_lower[i * M + j] = -q.rate_limit[j] - d;
                sq.rate_upper[i * M + j] = q.rate_limit[j] - d;
            }
        }
    }
}

/// `(||e + J du||^2, g^T du)` of the condensed QP from the stage-wise data, without the
/// chain-rule Jacobian: the state steps by the rollout `dx_{i+1} = A_i dx_i + B_i du_i` into
/// `dx` (`(H + 1) n` entries), each error row `e + (J du)_row` from its stage, and the slope
/// `g^T du = e^T (J du) + rho^T C (du_i - du_{i-1})`.
pub(crate) fn linearised_stages<const N: usize, const M: usize>(
    w: &Workspace<N, M>,
    s: &NmpcSettings<N, M>,
    sq: &StageQp,
    du: &[f64],
    dx: &mut [f64],
) -> (f64, f64) {
    let h = w.horizon;
    dx[..N].iter_mut().for_each(|v| *v = 0.0);
    for i in 0..h {
        let (done, next) = dx.split_at_mut((i + 1) * N);
        let (x, a, b) = (&done[i * N..], sq.a_block(i), sq.b_block(i));
        for r in 0..N {
            let ax: f64 = (0..N).map(|c| a[r * N + c] * x[c]).sum();
            let bu: f64 = (0..M).map(|j| b[r * M + j] * du[i * M + j]).sum();
            next[r] = ax + bu;
        }
    }
    let (mut error, mut slope) = (0.0, 0.0);
    let mut add = |e: f64, jd: f64| {
        error += (e + jd) * (e + jd);
        slope += e * jd;
    };
    let mut row = 0;
    for p in std::iter::once(h).chain(s.intermediate_points.iter().copied()) {
        for r in 0..N {
            add(w.err[row], s.state_weights[r] * dx[p * N + r]);
            row += 1;
        }
    }
    for out in &s.input_outputs {
        for &step in &s.output_steps {
            let jd: f64 = (0..M)
                .map(|j| out.weight * out.coefficients[j] * s.input_scale[j] * du[step * M + j])
                .sum();
            add(w.err[row], jd);
            row += 1;
        }
    }
    if !sq.rate.is_empty() {
        for i in 0..h {
            for j in 0..M {
                let before = if i == 0 { 0.0 } else { du[(i - 1) * M + j] };
                slope += sq.rate_residual[i * M + j] * sq.rate[j] * (du[i * M + j] - before);
            }
        }
    }
    (error, slope)
}
