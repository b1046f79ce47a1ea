//! Streaming ("tall-skinny") Householder QR: the triangular factor of a tall matrix
//! accumulated block by block, `R <- qr([R; A_block])`, so that only one block of rows is
//! held at a time. Householder QR is backward stable for each stacked problem, hence for the
//! whole (Demmel et al., "Communication-optimal parallel and sequential QR", SIAM J. Sci.
//! Comput. 34, 2012).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::qr::no_pivoting::factor::{
    qr_in_place, qr_in_place_scratch, recommended_block_size,
};
use faer::{Mat, MatMut, Par};

/// Rows per block: 2048 rows of 11 columns (the default force fit plus its right-hand side)
/// are 180 KB, which stays in a core's L2 cache while it is factorised.
pub(crate) const BLOCK_ROWS: usize = 2048;

/// The accumulator of the triangular factor of a `? x k` matrix.
pub(crate) struct Tsqr {
    k: usize,
    /// Rows `0..k`: the current `R` (zero below the diagonal); rows `k..`: the next block.
    stack: Mat<f64>,
    coeff: Mat<f64>,
    buf: MemBuffer,
}

impl Tsqr {
    /// An accumulator for `k` columns taking blocks of at most `block_rows` rows.
    pub(crate) fn new(k: usize, block_rows: usize) -> Tsqr {
        let m = k + block_rows;
        let block = recommended_block_size::<f64>(m, k);
        Tsqr {
            k,
            stack: Mat::zeros(m, k),
            coeff: Mat::zeros(block, k),
            buf: MemBuffer::new(qr_in_place_scratch::<f64>(
                m,
                k,
                block,
                Par::Seq,
                Default::default(),
            )),
        }
    }

    /// The space for the next block of `len` rows (column-major, to be filled by the caller).
    pub(crate) fn block_mut(&mut self, len: usize) -> MatMut<'_, f64> {
        self.stack.as_mut().subrows_mut(self.k, len)
    }

    /// Folds the filled block of `len` rows into `R`.
    pub(crate) fn absorb(&mut self, len: usize) {
        let k = self.k;
        qr_in_place(
            self.stack.as_mut().subrows_mut(0, k + len),
            self.coeff.as_mut(),
            Par::Seq,
            MemStack::new(&mut self.buf),
            Default::default(),
        );
        for j in 0..k {
            for i in j + 1..k {
                self.stack[(i, j)] = 0.0;
            }
        }
    }

    /// The accumulated `k x k` upper triangular factor.
    pub(crate) fn r(&self) -> Mat<f64> {
        self.stack.get(..self.k, ..).to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocked_factor_has_the_gram_matrix_of_the_whole() {
        // R^T R = A^T A for any orthogonal factorisation; blocks of 7 rows over 50.
        let a = Mat::<f64>::from_fn(50, 4, |i, j| ((i * (j + 3)) as f64 * 0.37).sin() + j as f64);
        let mut t = Tsqr::new(4, 7);
        for start in (0..50).step_by(7) {
            let len = 7.min(50 - start);
            t.block_mut(len).copy_from(a.get(start..start + len, ..));
            t.absorb(len);
        }
        let r = t.r();
        let (g, h) = (r.transpose() * &r, a.transpose() * &a);
        for i in 0..4 {
            for j in 0..4 {
                assert!((g[(i, j)] - h[(i, j)]).abs() < 1e-10 * h[(i, i)], "{i} {j}");
                if i > j {
                    assert_eq!(r[(i, j)], 0.0);
                }
            }
        }
    }
}
