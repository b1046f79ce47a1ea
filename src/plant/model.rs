//! The continuous-time model interface every rig implements, and independent checks of its
//! analytic Jacobians (num-dual forward mode and central finite differences).
//!
//! A rig is `x' = f(x, u, d)` with state `x in R^N`, input `u in R^M` and a scalar disturbance
//! force `d` (N, acting in the direction of the rig's positive coordinate). The right-hand side
//! is written once, generically over [`Scalar`], so the same code runs on `f64` in the
//! simulator and on dual numbers for automatic differentiation; the analytic Jacobians
//! `A = df/dx`, `B = df/du` are written by hand for speed and checked against both.

use nalgebra::{SMatrix, SVector};
use num_dual::Dual64;

use pamkit_poly::Scalar;

/// A continuous-time rig model `x' = f(x, u, d)`.
pub trait ContinuousModel<const N: usize, const M: usize> {
    /// The right-hand side `f(x, u, d)`, generic over the scalar type.
    fn rhs<T: Scalar>(&self, x: &[T; N], u: &[T; M], d: T) -> [T; N];

    /// The analytic Jacobians `(df/dx, df/du)` at `(x, u, d)`.
    fn jacobians(
        &self,
        x: &SVector<f64, N>,
        u: &SVector<f64, M>,
        d: f64,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, M>);

    /// `f(x, u, d)` on `f64` vectors.
    fn derivative(&self, x: &SVector<f64, N>, u: &SVector<f64, M>, d: f64) -> SVector<f64, N> {
        SVector::from(self.rhs::<f64>(&(*x).into(), &(*u).into(), d))
    }

    /// `(f, df/dx, df/du)` together; models override it when the two share work.
    fn derivative_and_jacobians(
        &self,
        x: &SVector<f64, N>,
        u: &SVector<f64, M>,
        d: f64,
    ) -> (SVector<f64, N>, SMatrix<f64, N, N>, SMatrix<f64, N, M>) {
        let (a, b) = self.jacobians(x, u, d);
        (self.derivative(x, u, d), a, b)
    }

    /// Called with the state at the end of every accepted sample: models with memory
    /// (hysteresis operators) update it here. The default does nothing.
    fn commit(&mut self, _x: &SVector<f64, N>) {}
}

/// Jacobians computed by forward-mode automatic differentiation (one dual-number pass per
/// column), independent of the model's hand-written [`ContinuousModel::jacobians`].
pub fn dual_jacobians<const N: usize, const M: usize, R: ContinuousModel<N, M>>(
    model: &R,
    x: &SVector<f64, N>,
    u: &SVector<f64, M>,
    d: f64,
) -> (SMatrix<f64, N, N>, SMatrix<f64, N, M>) {
    let xd: [Dual64; N] = std::array::from_fn(|i| Dual64::from(x[i]));
    let ud: [Dual64; M] = std::array::from_fn(|i| Dual64::from(u[i]));
    let dd = Dual64::from(d);
    let mut a = SMatrix::<f64, N, N>::zeros();
    let mut b = SMatrix::<f64, N, M>::zeros();
    for j in 0..N {
        let mut xs = xd;
        xs[j] = xs[j].derivative();
        let f = model.rhs(&xs, &ud, dd);
        for i in 0..N {
            a[(i, j)] = f[i].eps;
        }
    }
    for j in 0..M {
        let mut us = ud;
        us[j] = us[j].derivative();
        let f = model.rhs(&xd, &us, dd);
        for i in 0..N {
            b[(i, j)] = f[i].eps;
        }
    }
    (a, b)
}

/// Jacobians by central finite differences with relative step `rel_step` (per component,
/// `h_j = rel_step * max(|z_j|, scale_j)`), for checking.
pub fn finite_difference_jacobians<const N: usize, const M: usize, R: ContinuousModel<N, M>>(
    model: &R,
    x: &SVector<f64, N>,
    u: &SVector<f64, M>,
    d: f64,
    rel_step: f64,
) -> (SMatrix<f64, N, N>, SMatrix<f64, N, M>) {
    let mut a = SMatrix::<f64, N, N>::zeros();
    let mut b = SMatrix::<f64, N, M>::zeros();
    let step = |v: f64| rel_step * v.abs().max(1e-3);
    for j in 0..N {
        let h = step(x[j]);
        let (mut xp, mut xm) = (*x, *x);
        xp[j] += h;
        xm[j] -= h;
        let df = (model.derivative(&xp, u, d) - model.derivative(&xm, u, d)) / (2.0 * h);
        a.set_column(j, &df);
    }
    for j in 0..M {
        let h = step(u[j]);
        let (mut up, mut um) = (*u, *u);
        up[j] += h;
        um[j] -= h;
        let df = (model.derivative(x, &up, d) - model.derivative(x, &um, d)) / (2.0 * h);
        b.set_column(j, &df);
    }
    (a, b)
}

/// Largest entrywise mismatch `|p - q| / (|q| + floor)` between two matrices.
pub fn max_relative_mismatch<const R: usize, const C: usize>(
    p: &SMatrix<f64, R, C>,
    q: &SMatrix<f64, R, C>,
    floor: f64,
) -> f64 {
    p.iter()
        .zip(q.iter())
        .map(|(a, b)| (a - b).abs() / (b.abs() + floor))
        .fold(0.0, f64::max)
}

/// A scalar constant lifted into `T`.
#[inline]
pub fn lift<T: Scalar>(v: f64) -> T {
    T::from(v)
}

/// `max(v, 0)` with the derivative of the branch taken.
#[inline]
pub fn positive_part<T: Scalar>(v: T) -> T {
    if v.re() > 0.0 {
        v
    } else {
        T::zero()
    }
}
