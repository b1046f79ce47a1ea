//! The model interface of the NMPC: continuous dynamics `x' = f(x, u)` with Jacobians, and
//! their discretisation to `x_{k+1} = F(x_k, u_k)` with `A_k = dF/dx`, `B_k = dF/du`
//! (seed 001 eq. 17, 35-36).
//!
//! - Euler (seed 001 eq. 45): `F = x + h f(x, u)`, `A = I + h f_x`, `B = h f_u`.
//! - Heun: `x1 = x + h f(x, u)`, `F = x + h/2 (f(x, u) + f(x1, u))`,
//!   `A = I + h/2 (f_x(x) + f_x(x1) (I + h f_x(x)))`, `B = h/2 (f_u(x) + f_x(x1) h f_u(x) + f_u(x1))`.
//!
//! A model without hand-written Jacobians implements [`GenericDynamics`] (its right-hand side
//! generic over dual numbers) and gets them by forward-mode automatic differentiation through
//! [`AutoJacobian`].

use nalgebra::{SMatrix, SVector};
use num_dual::Dual64;
use pamkit_poly::Scalar;

/// Continuous-time dynamics with Jacobians.
pub trait ContinuousDynamics<const N: usize, const M: usize> {
    /// `f(x, u)`.
    fn f(&self, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N>;
    /// `(f, df/dx, df/du)`.
    fn f_with_jacobians(
        &self,
        x: &SVector<f64, N>,
        u: &SVector<f64, M>,
    ) -> (SVector<f64, N>, SMatrix<f64, N, N>, SMatrix<f64, N, M>);
}

/// Discrete-time model `x_{k+1} = F(x_k, u_k)`.
pub trait DiscreteModel<const N: usize, const M: usize> {
    /// `F(x, u)`.
    fn next(&self, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N>;
    /// `(F, dF/dx, dF/du)`.
    fn next_with_jacobians(
        &self,
        x: &SVector<f64, N>,
        u: &SVector<f64, M>,
    ) -> (SVector<f64, N>, SMatrix<f64, N, N>, SMatrix<f64, N, M>);
}

/// Explicit Euler discretisation with step `step_s` (seed 001 eq. 45).
#[derive(Clone, Debug)]
pub struct Euler<D> {
    /// The continuous dynamics.
    pub dynamics: D,
    /// Step, s.
    pub step_s: f64,
}

impl<const N: usize, const M: usize, D: ContinuousDynamics<N, M>> DiscreteModel<N, M> for Euler<D> {
    #[inline]
    fn next(&self, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N> {
        x + self.dynamics.f(x, u) * self.step_s
    }

    #[inline]
    fn next_with_jacobians(
        &self,
        x: &SVector<f64, N>,
        u: &SVector<f64, M>,
    ) -> (SVector<f64, N>, SMatrix<f64, N, N>, SMatrix<f64, N, M>) {
        let h = self.step_s;
        let (f, fx, fu) = self.dynamics.f_with_jacobians(x, u);
        (x + f * h, SMatrix::identity() + fx * h, fu * h)
    }
}

/// Heun (explicit trapezoidal) discretisation with step `step_s`.
#[derive(Clone, Debug)]
pub struct Heun<D> {
    /// The continuous dynamics.
    pub dynamics: D,
    /// Step, s.
    pub step_s: f64,
}

impl<const N: usize, const M: usize, D: ContinuousDynamics<N, M>> DiscreteModel<N, M> for Heun<D> {
    #[inline]
    fn next(&self, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N> {
        let h = self.step_s;
        let f0 = self.dynamics.f(x, u);
        let x1 = x + f0 * h;
        x + (f0 + self.dynamics.f(&x1, u)) * (0.5 * h)
    }

    #[inline]
    fn next_with_jacobians(
        &self,
        x: &SVector<f64, N>,
        u: &SVector<f64, M>,
    ) -> (SVector<f64, N>, SMatrix<f64, N, N>, SMatrix<f64, N, M>) {
        let h = self.step_s;
        let (f0, a0, b0) = self.dynamics.f_with_jacobians(x, u);
        let x1 = x + f0 * h;
        let (f1, a1, b1) = self.dynamics.f_with_jacobians(&x1, u);
        let identity = SMatrix::<f64, N, N>::identity();
        let a = identity + (a0 + a1 * (identity + a0 * h)) * (0.5 * h);
        let b = (b0 + a1 * b0 * h + b1) * (0.5 * h);
        (x + (f0 + f1) * (0.5 * h), a, b)
    }
}

/// Dynamics whose right-hand side is written generically over the scalar type.
pub trait GenericDynamics<const N: usize, const M: usize> {
    /// `f(x, u)` on `f64` or dual numbers.
    fn f_generic<T: Scalar>(&self, x: &[T; N], u: &[T; M]) -> [T; N];
}

/// Jacobians of a [`GenericDynamics`] by forward-mode automatic differentiation (one
/// dual-number pass per column).
#[derive(Clone, Debug)]
pub struct AutoJacobian<G>(pub G);

impl<const N: usize, const M: usize, G: GenericDynamics<N, M>> ContinuousDynamics<N, M>
    for AutoJacobian<G>
{
    #[inline]
    fn f(&self, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N> {
        SVector::from(self.0.f_generic::<f64>(&(*x).into(), &(*u).into()))
    }

    fn f_with_jacobians(
        &self,
        x: &SVector<f64, N>,
        u: &SVector<f64, M>,
    ) -> (SVector<f64, N>, SMatrix<f64, N, N>, SMatrix<f64, N, M>) {
        let xd: [Dual64; N] = std::array::from_fn(|i| Dual64::from(x[i]));
        let ud: [Dual64; M] = std::array::from_fn(|i| Dual64::from(u[i]));
        let mut a = SMatrix::<f64, N, N>::zeros();
        let mut b = SMatrix::<f64, N, M>::zeros();
        for j in 0..N {
            let mut xs = xd;
            xs[j] = xs[j].derivative();
            let f = self.0.f_generic(&xs, &ud);
            for i in 0..N {
                a[(i, j)] = f[i].eps;
            }
        }
        for j in 0..M {
            let mut us = ud;
            us[j] = us[j].derivative();
            let f = self.0.f_generic(&xd, &us);
            for i in 0..N {
                b[(i, j)] = f[i].eps;
            }
        }
        (self.f(x, u), a, b)
    }
}
