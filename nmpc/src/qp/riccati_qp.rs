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

use super::RELATIVE_TOLERANCE;
use super::{
    bounds_cross, reset_working, shift_working, start_in_box, Bound, QpOutcome, QpSolver, QpStatus,
    StageQp,
};
use crate::cholesky::factor;

/// The stage dimensions of a [`RiccatiQp`]: states `nx`, inputs `nu`, augmented state `na`
/// (`nx`, or `nx + nu` with rate weights). [`FixedDims`] makes them compile-time constants
/// (the small loops of every stage unroll), [`DynDims`] carries them at run time.
pub trait StageDims: Clone + std::fmt::Debug {
    /// States per stage.
    fn nx(&self) -> usize;
    /// Inputs per stage.
    fn nu(&self) -> usize;
    /// Augmented state size.
    fn na(&self) -> usize;
}

/// `NX` states, `NU` inputs, no rate weights (`na = nx`), known at compile time.
#[derive(Clone, Copy, Debug, Default)]
pub struct FixedDims<const NX: usize, const NU: usize>;

impl<const NX: usize, const NU: usize> StageDims for FixedDims<NX, NU> {
    #[inline(always)]
    fn nx(&self) -> usize {
        NX
    }
    #[inline(always)]
    fn nu(&self) -> usize {
        NU
    }
    #[inline(always)]
    fn na(&self) -> usize {
        NX
    }
}

/// Stage dimensions known at run time (any shape, rate weights allowed).
#[derive(Clone, Copy, Debug)]
pub struct DynDims {
    nx: usize,
    nu: usize,
    na: usize,
}

impl StageDims for DynDims {
    fn nx(&self) -> usize {
        self.nx
    }
    fn nu(&self) -> usize {
        self.nu
    }
    fn na(&self) -> usize {
        self.na
    }
}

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

    /// The augmented stage data of `qp` (module docs).
    fn prepare(&mut self, qp: &StageQp) {
        let (h, nx, nu, na) = (self.horizon, self.dims.nx(), self.dims.nu(), self.dims.na());
        let rate = !qp.rate.is_empty();
        self.aa.iter_mut().for_each(|v| *v = 0.0);
        self.ba.iter_mut().for_each(|v| *v = 0.0);
        self.qa.iter_mut().for_each(|v| *v = 0.0);
        self.sa.iter_mut().for_each(|v| *v = 0.0);
        self.qv.iter_mut().for_each(|v| *v = 0.0);
        for i in 0..=h {
            let (qa, qv) = (&mut self.qa[i * na * na..], &mut self.qv[i * na..]);
            for r in 0..nx {
                for c in 0..nx {
                    qa[r * na + c] = qp.q_hess[i * nx * nx + r * nx + c];
                }
                qv[r] = qp.q_grad[i * nx + r];
            }
            if i == h {
                break;
            }
            let (a, b) = (qp.a_block(i), qp.b_block(i));
            for r in 0..nx {
                for c in 0..nx {
                    self.aa[i * na * na + r * na + c] = a[r * nx + c];
                }
                for j in 0..nu {
                    self.ba[i * na * nu + r * nu + j] = b[r * nu + j];
                }
            }
            for j in 0..nu {
                for l in 0..nu {
                    self.ra[i * nu * nu + j * nu + l] = qp.r_hess[i * nu * nu + j * nu + l];
                }
                self.rv[i * nu + j] = qp.r_grad[i * nu + j];
            }
            if rate {
                for j in 0..nu {
                    let (c, rho) = (qp.rate[j], qp.rate_residual[i * nu + j]);
                    let v = nx + j;
                    self.ba[i * na * nu + v * nu + j] = 1.0;
                    self.qa[i * na * na + v * na + v] = c * c;
                    self.qv[i * na + v] = -c * rho;
                    self.sa[i * nu * na + j * na + v] = -c * c;
                    self.ra[i * nu * nu + j * nu + j] += c * c;
                    self.rv[i * nu + j] += c * rho;
                }
            }
        }
    }

    /// Backward sweep over the stages below `valid_from` for the working set and the fixed
    /// values in `x`; `false` if a reduced Hessian is not positive definite.
    fn sweep(&mut self, x: &[f64]) -> bool {
        let (nu, na) = (self.dims.nu(), self.dims.na());
        let (nn, nm) = (na * na, na * nu);
        for i in (0..self.valid_from).rev() {
            let (pm_all, pm_next) = self.pm.split_at_mut((i + 1) * nn);
            let (pv_all, pv_next) = self.pv.split_at_mut((i + 1) * na);
            let (p, pvec) = (&pm_next[..nn], &pv_next[..na]);
            let a = &self.aa[i * nn..(i + 1) * nn];
            let b = &self.ba[i * nm..(i + 1) * nm];
            // pb = P B, pa = P A; H_uu, H_us, h_u; H_ss and h_s into this stage's P, p.
            self.pb.iter_mut().for_each(|v| *v = 0.0);
            self.pa.iter_mut().for_each(|v| *v = 0.0);
            mul_add(&mut self.pb, p, b, na, na, nu);
            mul_add(&mut self.pa, p, a, na, na, na);
            self.huu
                .copy_from_slice(&self.ra[i * nu * nu..(i + 1) * nu * nu]);
            self.hus
                .copy_from_slice(&self.sa[i * nu * na..(i + 1) * nu * na]);
            self.hu.copy_from_slice(&self.rv[i * nu..(i + 1) * nu]);
            tmul_add(&mut self.huu, b, &self.pb, nu, na, nu);
            tmul_add(&mut self.hus, b, &self.pa, nu, na, na);
            tmul_add(&mut self.hu, b, pvec, nu, na, 1);
            for j in 0..nu {
                self.curvature = self.curvature.max(self.huu[j * nu + j].abs());
            }
            let (pi, pvi) = (&mut pm_all[i * nn..], &mut pv_all[i * na..]);
            let (pi, pvi) = (&mut pi[..nn], &mut pvi[..na]);
            pi.copy_from_slice(&self.qa[i * nn..(i + 1) * nn]);
            pvi.copy_from_slice(&self.qv[i * na..(i + 1) * na]);
            tmul_add(pi, a, &self.pa, na, na, na);
            tmul_add(pvi, a, pvec, na, na, 1);
            // Fixed inputs as known terms.
            self.free.clear();
            for j in 0..nu {
                if self.working[i * nu + j] == Bound::Free {
                    self.free.push(j);
                    continue;
                }
                let v = x[i * nu + j];
                for l in 0..nu {
                    self.hu[l] += self.huu[l * nu + j] * v;
                }
                for (pc, h) in pvi.iter_mut().zip(&self.hus[j * na..(j + 1) * na]) {
                    *pc += h * v;
                }
            }
            let nf = self.free.len();
            for (a_, &j) in self.free.iter().enumerate() {
                for (b_, &l) in self.free.iter().enumerate().take(a_ + 1) {
                    self.chol[a_ * nu + b_] = self.huu[j * nu + l];
                }
            }
            if factor(&mut self.chol, nf, nu).is_err() {
                return false;
            }
            let (gain, feed) = (&mut self.gain[i * nu * na..], &mut self.feed[i * nu..]);
            for j in 0..nu {
                gain[j * na..(j + 1) * na].iter_mut().for_each(|g| *g = 0.0);
                feed[j] = x[i * nu + j];
            }
            // K_F = -H_FF^-1 H_us[F, :], k_F = -H_FF^-1 h_F: na + 1 right-hand sides.
            let cols = na + 1;
            for (a_, &j) in self.free.iter().enumerate() {
                self.rhs[a_ * cols..a_ * cols + na]
                    .copy_from_slice(&self.hus[j * na..(j + 1) * na]);
                self.rhs[a_ * cols + na] = self.hu[j];
            }
            solve_many(&self.chol, nf, nu, &mut self.rhs, cols);
            for (a_, &j) in self.free.iter().enumerate() {
                for c in 0..na {
                    gain[j * na + c] = -self.rhs[a_ * cols + c];
                }
                feed[j] = -self.rhs[a_ * cols + na];
            }
            for &j in &self.free {
                for r in 0..na {
                    let h_r = self.hus[j * na + r];
                    for c in 0..na {
                        pi[r * na + c] += h_r * gain[j * na + c];
                    }
                    pvi[r] += h_r * feed[j];
                }
            }
        }
        self.valid_from = 0;
        true
    }

    /// The states along the inputs `u` (`s_0 = 0`).
    fn roll_out(&mut self, u: &[f64]) {
        let (nu, na) = (self.dims.nu(), self.dims.na());
        self.states[..na].iter_mut().for_each(|v| *v = 0.0);
        for i in 0..self.horizon {
            let (done, next) = self.states.split_at_mut((i + 1) * na);
            let s = &done[i * na..];
            let next = &mut next[..na];
            next.iter_mut().for_each(|v| *v = 0.0);
            mul_add(
                next,
                &self.aa[i * na * na..(i + 1) * na * na],
                &s[..na],
                na,
                na,
                1,
            );
            mul_add(
                next,
                &self.ba[i * na * nu..(i + 1) * na * nu],
                &u[i * nu..(i + 1) * nu],
                na,
                nu,
                1,
            );
        }
    }

    /// The subspace minimiser into `trial`: `du_i = K_i s_i + k_i` along its own states.
    fn minimiser(&mut self) {
        let (nu, na) = (self.dims.nu(), self.dims.na());
        self.states[..na].iter_mut().for_each(|v| *v = 0.0);
        for i in 0..self.horizon {
            let (done, next) = self.states.split_at_mut((i + 1) * na);
            let s = &done[i * na..];
            for j in 0..nu {
                let k = &self.gain[(i * nu + j) * na..(i * nu + j + 1) * na];
                let ks: f64 = k.iter().zip(s).map(|(g, v)| g * v).sum();
                self.trial[i * nu + j] = ks + self.feed[i * nu + j];
            }
            let (a, b) = (&self.aa[i * na * na..], &self.ba[i * na * nu..]);
            for r in 0..na {
                let ax: f64 = (0..na).map(|c| a[r * na + c] * s[c]).sum();
                let bu: f64 = (0..nu)
                    .map(|j| b[r * nu + j] * self.trial[i * nu + j])
                    .sum();
                next[r] = ax + bu;
            }
        }
    }

    /// The objective's gradient in the inputs at `u` by the adjoint recursion.
    fn gradient_at(&mut self, u: &[f64]) {
        let (h, nu, na) = (self.horizon, self.dims.nu(), self.dims.na());
        self.roll_out(u);
        let (qh, sh) = (&self.qa[h * na * na..], &self.states[h * na..]);
        for r in 0..na {
            self.lambda[r] =
                (0..na).map(|c| qh[r * na + c] * sh[c]).sum::<f64>() + self.qv[h * na + r];
        }
        for i in (0..h).rev() {
            std::mem::swap(&mut self.lambda, &mut self.lambda_next);
            let s = &self.states[i * na..(i + 1) * na];
            let ui = &u[i * nu..(i + 1) * nu];
            let (a, b) = (&self.aa[i * na * na..], &self.ba[i * na * nu..]);
            let (ra, sa, qa) = (
                &self.ra[i * nu * nu..],
                &self.sa[i * nu * na..],
                &self.qa[i * na * na..],
            );
            let ln = &self.lambda_next;
            for j in 0..nu {
                let ru: f64 = (0..nu).map(|l| ra[j * nu + l] * ui[l]).sum();
                let ss: f64 = (0..na).map(|c| sa[j * na + c] * s[c]).sum();
                let bl: f64 = (0..na).map(|k| b[k * nu + j] * ln[k]).sum();
                self.gradient[i * nu + j] = ru + ss + self.rv[i * nu + j] + bl;
            }
            for r in 0..na {
                let qs: f64 = (0..na).map(|c| qa[r * na + c] * s[c]).sum();
                let su: f64 = (0..nu).map(|j| sa[j * na + r] * ui[j]).sum();
                let al: f64 = (0..na).map(|k| a[k * na + r] * ln[k]).sum();
                self.lambda[r] = qs + su + self.qv[i * na + r] + al;
            }
        }
    }

    /// Marks stage `i`'s inputs changed: the sweep restarts there.
    fn touch(&mut self, variable: usize) {
        self.valid_from = self.valid_from.max(variable / self.dims.nu() + 1);
    }
}

impl<D: StageDims> QpSolver<StageQp> for RiccatiQp<D> {
    fn solve(&mut self, qp: &StageQp, x: &mut [f64], _time_limit_s: f64) -> QpOutcome {
        let (h, nu, na) = (self.horizon, self.dims.nu(), self.dims.na());
        let n = h * nu;
        let mut outcome = QpOutcome::FAILED;
        let rate_na = if qp.rate.is_empty() {
            qp.nx
        } else {
            qp.nx + qp.nu
        };
        if qp.horizon != h || qp.nu != nu || qp.nx != self.dims.nx() || rate_na != na {
            return outcome;
        }
        if qp.has_general_rows() || x.len() < n || !qp.is_finite() {
            return outcome;
        }
        if bounds_cross(&qp.lower[..n], &qp.upper[..n]) {
            outcome.status = QpStatus::PrimalInfeasible;
            outcome.certificate_residual = 0.0;
            return outcome;
        }
        start_in_box(
            &mut x[..n],
            &mut self.working[..n],
            &qp.lower[..n],
            &qp.upper[..n],
        );
        self.prepare(qp);
        self.pm[h * na * na..].copy_from_slice(&self.qa[h * na * na..]);
        self.pv[h * na..].copy_from_slice(&self.qv[h * na..]);
        self.valid_from = h;
        self.curvature = 0.0;
        for _ in 0..self.max_iterations {
            if !self.sweep(x) {
                return outcome;
            }
            self.minimiser();
            let mut step_norm: f64 = 0.0;
            let mut x_norm: f64 = 1.0;
            for ((xi, ti), wi) in x[..n].iter().zip(&self.trial).zip(&self.working) {
                x_norm = x_norm.max(xi.abs());
                if *wi == Bound::Free {
                    step_norm = step_norm.max((ti - xi).abs());
                }
            }
            if step_norm > RELATIVE_TOLERANCE * x_norm {
                let mut alpha = 1.0;
                let mut blocking = None;
                for i in (0..n).filter(|&i| self.working[i] == Bound::Free) {
                    let p = self.trial[i] - x[i];
                    let room = if p < 0.0 {
                        (qp.lower[i] - x[i]) / p
                    } else if p > 0.0 {
                        (qp.upper[i] - x[i]) / p
                    } else {
                        continue;
                    };
                    if room < alpha {
                        alpha = room.max(0.0);
                        blocking = Some((i, if p < 0.0 { Bound::Lower } else { Bound::Upper }));
                    }
                }
                for i in (0..n).filter(|&i| self.working[i] == Bound::Free) {
                    let p = self.trial[i] - x[i];
                    x[i] = (x[i] + alpha * p).clamp(qp.lower[i], qp.upper[i]);
                }
                outcome.iterations += 1;
                if let Some((i, bound)) = blocking {
                    x[i] = if bound == Bound::Lower {
                        qp.lower[i]
                    } else {
                        qp.upper[i]
                    };
                    self.working[i] = bound;
                    self.touch(i);
                    continue;
                }
            }
            // Subspace minimiser: multipliers of the fixed inputs (none fixed: optimal).
            if self.working.iter().all(|b| *b == Bound::Free) {
                outcome.status = QpStatus::Solved;
                return outcome;
            }
            self.gradient_at(x);
            let scale =
                1.0 + self.curvature + self.gradient.iter().fold(0.0f64, |m, g| m.max(g.abs()));
            let mut worst = None;
            let mut most_negative = -RELATIVE_TOLERANCE * scale;
            for i in 0..n {
                let multiplier = match self.working[i] {
                    Bound::Free => continue,
                    _ if qp.lower[i] == qp.upper[i] => continue,
                    Bound::Lower => self.gradient[i],
                    Bound::Upper => -self.gradient[i],
                };
                if multiplier < most_negative {
                    most_negative = multiplier;
                    worst = Some(i);
                }
            }
            let Some(i) = worst else {
                outcome.status = QpStatus::Solved;
                return outcome;
            };
            self.working[i] = Bound::Free;
            self.touch(i);
            outcome.iterations += 1;
        }
        outcome.status = QpStatus::MaxIterations;
        outcome
    }

    fn shift(&mut self, m: usize) {
        shift_working(&mut self.working, m);
    }

    fn reset(&mut self) {
        reset_working(&mut self.working);
    }
}

/// `out += a b` for row-major `a` (`m x k`), `b` (`k x n`), `out` (`m x n`).
#[inline]
fn mul_add(out: &mut [f64], a: &[f64], b: &[f64], m: usize, k: usize, n: usize) {
    for (out_row, a_row) in out[..m * n]
        .chunks_exact_mut(n)
        .zip(a[..m * k].chunks_exact(k))
    {
        for (&a_il, b_row) in a_row.iter().zip(b[..k * n].chunks_exact(n)) {
            for (o, &bv) in out_row.iter_mut().zip(b_row) {
                *o += a_il * bv;
            }
        }
    }
}

/// `out += a^T b` for row-major `a` (`k x m`), `b` (`k x n`), `out` (`m x n`).
#[inline]
fn tmul_add(out: &mut [f64], a: &[f64], b: &[f64], m: usize, k: usize, n: usize) {
    for (a_row, b_row) in a[..k * m].chunks_exact(m).zip(b[..k * n].chunks_exact(n)) {
        for (&a_li, out_row) in a_row.iter().zip(out[..m * n].chunks_exact_mut(n)) {
            for (o, &bv) in out_row.iter_mut().zip(b_row) {
                *o += a_li * bv;
            }
        }
    }
}

/// Solves `L L^T X = B` in place for the `cols` columns of `b` (row-major `n x cols`), with
/// the lower factor `l` of [`factor`] (leading dimension `ld`).
#[inline]
fn solve_many(l: &[f64], n: usize, ld: usize, b: &mut [f64], cols: usize) {
    for i in 0..n {
        for k in 0..i {
            let lik = l[i * ld + k];
            for c in 0..cols {
                b[i * cols + c] -= lik * b[k * cols + c];
            }
        }
        let inv = 1.0 / l[i * ld + i];
        b[i * cols..(i + 1) * cols]
            .iter_mut()
            .for_each(|v| *v *= inv);
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            let lki = l[k * ld + i];
            for c in 0..cols {
                b[i * cols + c] -= lki * b[k * cols + c];
            }
        }
        let inv = 1.0 / l[i * ld + i];
        b[i * cols..(i + 1) * cols]
            .iter_mut()
            .for_each(|v| *v *= inv);
    }
}
