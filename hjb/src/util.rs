//! Small shared helpers: input checks, spectral abscissa, stagnation-aware stopping.

use nalgebra::DMatrix;

use crate::RiccatiError;

/// Relative asymmetry tolerance `‖M - M'‖_F ≤ SYM_TOL · ‖M‖_F`.
pub(crate) const SYM_TOL: f64 = 1e-12;

/// Errors with [`RiccatiError::NonFinite`] if `m` has a NaN or infinite entry.
pub(crate) fn check_finite(m: &DMatrix<f64>, which: &'static str) -> Result<(), RiccatiError> {
    if m.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(RiccatiError::NonFinite { which })
    }
}

/// Errors with [`RiccatiError::DimensionMismatch`] unless `m` is `rows×cols`.
pub(crate) fn check_shape(
    m: &DMatrix<f64>,
    which: &str,
    rows: usize,
    cols: usize,
    reason: &str,
) -> Result<(), RiccatiError> {
    if m.nrows() == rows && m.ncols() == cols {
        Ok(())
    } else {
        Err(RiccatiError::DimensionMismatch {
            what: format!(
                "{which} is {}x{} but must be {rows}x{cols} ({reason})",
                m.nrows(),
                m.ncols()
            ),
        })
    }
}

/// Checks symmetry to [`SYM_TOL`] and returns the symmetrised `(M + M')/2`.
pub(crate) fn symmetrised(
    m: &DMatrix<f64>,
    which: &'static str,
) -> Result<DMatrix<f64>, RiccatiError> {
    let asym = (m - m.transpose()).norm();
    if asym > SYM_TOL * m.norm() {
        return Err(RiccatiError::NotSymmetric { which });
    }
    Ok((m + m.transpose()) * 0.5)
}

/// `max Re λ(m)` over the eigenvalues of the square matrix `m`.
pub(crate) fn spectral_abscissa(m: &DMatrix<f64>) -> f64 {
    if m.nrows() == 0 {
        return f64::NEG_INFINITY;
    }
    m.clone()
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Stopping rule for quadratically convergent iterations: stop when the relative change is
/// below `tol`, or when it is already small (`< 1e-8`) but no longer decreasing by at least a
/// factor two (the rounding floor has been reached).
pub(crate) fn converged(change: f64, previous_change: f64, tol: f64) -> bool {
    change <= tol || (change < 1e-8 && change > 0.5 * previous_change)
}
