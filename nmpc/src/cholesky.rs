//! In-place dense Cholesky factorisation `S = L L^T` and solves, on caller-owned storage (the
//! NMPC's `S = J J^T + mu I` of seed 001 eq. 27-28 is small and symmetric positive definite).
//!
//! Storage: row-major, leading dimension `ld`; only the lower triangle is read and written.

/// The factorisation failed: pivot `index` was not positive (the matrix is not positive
/// definite to working precision).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NotPositiveDefinite {
    /// Row of the failing pivot.
    pub index: usize,
    /// The pivot's value before the square root.
    pub pivot: f64,
}

/// Factors the leading `n x n` block of `a` (row-major, leading dimension `ld`) in place into
/// its lower Cholesky factor.
#[inline]
pub fn factor(a: &mut [f64], n: usize, ld: usize) -> Result<(), NotPositiveDefinite> {
    for j in 0..n {
        let row_j = &a[j * ld..j * ld + j];
        let d = a[j * ld + j] - dot(row_j, row_j);
        if !(d > 0.0 && d.is_finite()) {
            return Err(NotPositiveDefinite { index: j, pivot: d });
        }
        let ljj = d.sqrt();
        a[j * ld + j] = ljj;
        let inv = 1.0 / ljj;
        for i in j + 1..n {
            let s = a[i * ld + j] - dot(&a[i * ld..i * ld + j], &a[j * ld..j * ld + j]);
            a[i * ld + j] = s * inv;
        }
    }
    Ok(())
}

/// `x . y` over equal-length slices (written so that it vectorises: four partial sums).
#[inline]
pub(crate) fn dot(x: &[f64], y: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (xc, yc) = (x.chunks_exact(4), y.chunks_exact(4));
    let (xr, yr) = (xc.remainder(), yc.remainder());
    for (a, b) in xc.zip(yc) {
        for k in 0..4 {
            acc[k] += a[k] * b[k];
        }
    }
    let tail: f64 = xr.iter().zip(yr).map(|(a, b)| a * b).sum();
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// Solves `L L^T x = b` in place (`b` becomes `x`) with the factor from [`factor`].
#[inline]
pub fn solve(l: &[f64], n: usize, ld: usize, b: &mut [f64]) {
    for i in 0..n {
        let s = b[i] - dot(&l[i * ld..i * ld + i], &b[..i]);
        b[i] = s / l[i * ld + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k * ld + i] * b[k];
        }
        b[i] = s / l[i * ld + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn solves_with_backward_error_at_rounding_level() {
        // S = G G^T + I for a fixed pseudo-random G; compare the residual to n * eps * ||S|| ||x||.
        for n in [1usize, 2, 5, 12, 30] {
            let g = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 13) % 11) as f64 / 5.0 - 1.0);
            let s = &g * g.transpose() + DMatrix::identity(n, n);
            let b = DVector::from_fn(n, |i, _| (i as f64).sin());
            let ld = n + 3;
            let mut a = vec![f64::NAN; n * ld];
            for i in 0..n {
                for j in 0..=i {
                    a[i * ld + j] = s[(i, j)];
                }
            }
            factor(&mut a, n, ld).unwrap();
            let mut x = b.as_slice().to_vec();
            solve(&a, n, ld, &mut x);
            let x = DVector::from_vec(x);
            let residual = (&s * &x - &b).norm();
            let bound = 4.0 * n as f64 * f64::EPSILON * s.norm() * x.norm();
            assert!(
                residual <= bound,
                "n = {n}: residual {residual:e} > {bound:e}"
            );
            // Against an independent factorisation.
            let reference = s.clone().cholesky().unwrap().solve(&b);
            assert!((&x - &reference).norm() <= 1e-10 * reference.norm());
        }
    }

    #[test]
    fn reports_the_failing_pivot() {
        // [[1, 2], [2, 1]] is indefinite: the second pivot is 1 - 4 = -3.
        let mut a = vec![1.0, 0.0, 2.0, 1.0];
        let e = factor(&mut a, 2, 2).unwrap_err();
        assert_eq!(e.index, 1);
        assert!((e.pivot + 3.0).abs() < 1e-15);
    }
}
