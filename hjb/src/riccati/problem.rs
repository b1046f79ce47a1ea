//! A validated CARE instance with the cross term transformed away.

use nalgebra::DMatrix;

use super::{CareMethod, CareSolution};
use crate::util::{check_finite, check_shape, spectral_abscissa, symmetrised};
use crate::RiccatiError;

/// Validated data `(A, B, Q, R, N)` plus the cross-term-free form `(Ã, Q̃)` and `G = B R⁻¹ B'`.
pub(crate) struct Problem {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub q: DMatrix<f64>,
    pub r: DMatrix<f64>,
    /// Cross weight `N` (zeros when absent).
    pub n: DMatrix<f64>,
    /// Cholesky factor of `R`.
    r_chol: nalgebra::Cholesky<f64, nalgebra::Dyn>,
    /// `Ã = A - B R⁻¹ N'`.
    pub a_t: DMatrix<f64>,
    /// `Q̃ = Q - N R⁻¹ N'` (symmetrised).
    pub q_t: DMatrix<f64>,
    /// `G = B R⁻¹ B'` (symmetrised).
    pub g: DMatrix<f64>,
}

impl Problem {
    /// Checks the inputs (dimensions, finiteness, symmetry, `R ≻ 0`) and transforms.
    pub fn new(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
        n: Option<&DMatrix<f64>>,
    ) -> Result<Self, RiccatiError> {
        let ns = a.nrows();
        check_shape(a, "a", ns, ns, "a must be square")?;
        let m = b.ncols();
        check_shape(b, "b", ns, m, "b must have as many rows as a")?;
        check_shape(q, "q", ns, ns, "q must have the size of a")?;
        check_shape(r, "r", m, m, "r must be square with as many columns as b")?;
        if let Some(n) = n {
            check_shape(n, "n", ns, m, "n must have the shape of b")?;
        }
        check_finite(a, "a")?;
        check_finite(b, "b")?;
        check_finite(q, "q")?;
        check_finite(r, "r")?;
        if let Some(n) = n {
            check_finite(n, "n")?;
        }
        let q = symmetrised(q, "q")?;
        let r = symmetrised(r, "r")?;
        let r_chol = r
            .clone()
            .cholesky()
            .ok_or(RiccatiError::RNotPositiveDefinite)?;
        let n = n.cloned().unwrap_or_else(|| DMatrix::zeros(ns, m));
        let rinv_nt = r_chol.solve(&n.transpose());
        let rinv_bt = r_chol.solve(&b.transpose());
        let a_t = a - b * &rinv_nt;
        let q_t = &q - &n * &rinv_nt;
        let q_t = (&q_t + q_t.transpose()) * 0.5;
        let g = b * &rinv_bt;
        let g = (&g + g.transpose()) * 0.5;
        Ok(Self {
            a: a.clone(),
            b: b.clone(),
            q,
            r,
            n,
            r_chol,
            a_t,
            q_t,
            g,
        })
    }

    /// State dimension `n`.
    pub fn nstates(&self) -> usize {
        self.a.nrows()
    }

    /// `K = R⁻¹ (B'P + N')`.
    pub fn gain(&self, p: &DMatrix<f64>) -> DMatrix<f64> {
        self.r_chol
            .solve(&(self.b.transpose() * p + self.n.transpose()))
    }

    /// `R⁻¹ N'`, the difference between the original gain and the transformed-problem gain.
    pub fn cross_gain(&self) -> DMatrix<f64> {
        self.r_chol.solve(&self.n.transpose())
    }

    /// `‖A'P + PA - (PB + N)R⁻¹(B'P + N') + Q‖_F / max(1, ‖Q‖_F)` in the original form.
    pub fn residual(&self, p: &DMatrix<f64>) -> f64 {
        let pbn = p * &self.b + &self.n;
        let k = self.r_chol.solve(&pbn.transpose());
        let res = self.a.transpose() * p + p * &self.a - pbn * k + &self.q;
        res.norm() / self.q.norm().max(1.0)
    }

    /// Assembles a [`CareSolution`] from a symmetric `P`, rejecting non-stabilising ones.
    pub fn finish(
        &self,
        p: DMatrix<f64>,
        iterations: usize,
        method: CareMethod,
    ) -> Result<CareSolution, RiccatiError> {
        check_finite(&p, "p")?;
        let k = self.gain(&p);
        let abscissa = spectral_abscissa(&(&self.a - &self.b * &k));
        if abscissa.is_nan() || abscissa >= 0.0 {
            return Err(RiccatiError::NotStabilisable);
        }
        Ok(CareSolution {
            residual: self.residual(&p),
            p,
            k,
            closed_loop_spectral_abscissa: abscissa,
            iterations,
            method,
        })
    }
}
