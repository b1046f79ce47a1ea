//! The continuous Lyapunov equation `A'X + X A + Q = 0`.

use nalgebra::{DMatrix, DVector};

use crate::util::{check_finite, check_shape, spectral_abscissa, symmetrised};
use crate::RiccatiError;

/// Solves `A'X + X A + Q = 0` for `X`, where `A` is Hurwitz and `Q` symmetric.
///
/// The solution is `X = ∫₀^∞ e^{A't} Q e^{At} dt`, symmetric, and positive (semi)definite
/// whenever `Q` is. It is computed by the Kronecker (vectorised) form
/// `(I ⊗ A' + A' ⊗ I) vec X = -vec Q`, an `n²×n²` LU solve costing `O(n⁶)` flops and `O(n⁴)`
/// memory. **Intended for `n ≤ 10`** (a 100×100 system); it is correct for larger `n` but
/// becomes slow quickly (a Bartels-Stewart solver would be needed beyond a few tens of states).
///
/// `Q` is checked for symmetry (relative `1e-12`) and symmetrised; the result is symmetrised.
///
/// # Errors
/// [`RiccatiError::DimensionMismatch`] if `A` is not square or `Q` not of its size,
/// [`RiccatiError::NonFinite`] for NaN/infinite input, [`RiccatiError::NotSymmetric`] for an
/// asymmetric `Q`, and [`RiccatiError::NotStabilisable`] if `A` is not Hurwitz (then the
/// integral above does not exist) or the linear system is numerically singular.
pub fn lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, RiccatiError> {
    let n = a.nrows();
    check_shape(a, "a", n, n, "a must be square")?;
    check_shape(q, "q", n, n, "q must have the size of a")?;
    check_finite(a, "a")?;
    check_finite(q, "q")?;
    let q = symmetrised(q, "q")?;
    if n == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    if spectral_abscissa(a) >= 0.0 {
        return Err(RiccatiError::NotStabilisable);
    }
    lyapunov_unchecked(a, &q)
}

/// [`lyapunov`] without the input checks (used inside Newton-Kleinman, where `A` is known to
/// be Hurwitz and `Q` symmetric and finite).
pub(crate) fn lyapunov_unchecked(
    a: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> Result<DMatrix<f64>, RiccatiError> {
    let n = a.nrows();
    let at = a.transpose();
    let eye = DMatrix::<f64>::identity(n, n);
    // Column-major vec: vec(A'X) = (I ⊗ A') vec X, vec(X A) = (A' ⊗ I) vec X.
    let kron = eye.kronecker(&at) + at.kronecker(&eye);
    let rhs = -DVector::from_column_slice(q.as_slice());
    let x = kron.lu().solve(&rhs).ok_or(RiccatiError::NotStabilisable)?;
    let x = DMatrix::from_column_slice(n, n, x.as_slice());
    let x = (&x + x.transpose()) * 0.5;
    check_finite(&x, "lyapunov solution")?;
    Ok(x)
}
