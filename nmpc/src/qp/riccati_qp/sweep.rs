//! The backward Riccati sweep with the fixed inputs as known terms, the rollout of the
//! subspace minimiser and the adjoint recursion for the multipliers (module docs of
//! [`super`]; Rawlings, Mayne & Diehl, Model Predictive Control, 2nd ed., sec. 1.3.3), with
//! the small dense kernels they use.

use super::{RiccatiQp, StageDims};
use crate::cholesky::factor;
use crate::qp::{Bound, StageQp};

impl<D: StageDims> RiccatiQp<D> {
    /// The augmented stage data of `qp` (module docs).
    pub(super) fn prepare(&mut self, qp: &StageQp) {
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
    /// values in `x`; `false` if a reduced Hessian is not positive definite. Each stage runs
    /// through [`StageDims::sweep_stage`]: the kernel of compile-time sizes for `FixedDims`,
    /// [`RiccatiQp::sweep_stage_any`] otherwise.
    pub(super) fn sweep(&mut self, x: &[f64]) -> bool {
        for i in (0..self.valid_from).rev() {
            if !D::sweep_stage(self, i, x) {
                return false;
            }
        }
        self.valid_from = 0;
        true
    }

    /// Stage `i` of the backward sweep at run-time sizes: `P_i`, `p_i`, `K_i`, `k_i` from
    /// `P_{i+1}`, `p_{i+1}` (module docs of [`super`]); `false` if `H_FF` is not positive
    /// definite.
    pub(super) fn sweep_stage_any(&mut self, i: usize, x: &[f64]) -> bool {
        let (nu, na) = (self.dims.nu(), self.dims.na());
        let (nn, nm) = (na * na, na * nu);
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
            self.rhs[a_ * cols..a_ * cols + na].copy_from_slice(&self.hus[j * na..(j + 1) * na]);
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
        true
    }

    /// The states along the inputs `u` (`s_0 = 0`).
    pub(super) fn roll_out(&mut self, u: &[f64]) {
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
    pub(super) fn minimiser(&mut self) {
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
    pub(super) fn gradient_at(&mut self, u: &[f64]) {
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
    pub(super) fn touch(&mut self, variable: usize) {
        self.valid_from = self.valid_from.max(variable / self.dims.nu() + 1);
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
