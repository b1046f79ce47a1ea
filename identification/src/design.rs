//! Designs given row block by row block, so that a fit on 10^6 samples never holds the whole
//! `N x p` matrix: a column-major matrix ([`MatRef`]) or a monomial basis evaluated on input
//! columns ([`Monomials`]).

use crate::error::FitError;
use faer::prelude::ReborrowMut;
use faer::{MatMut, MatRef};

/// Rows of a design matrix, produced on demand.
pub(crate) trait Design {
    /// Number of rows `N`.
    fn nrows(&self) -> usize;
    /// Number of columns `p`.
    fn ncols(&self) -> usize;
    /// Writes rows `start..start + out.nrows()` into `out` (`p` columns, row stride 1).
    fn rows(&self, start: usize, out: MatMut<'_, f64>);
}

impl Design for MatRef<'_, f64> {
    fn nrows(&self) -> usize {
        MatRef::nrows(self)
    }

    fn ncols(&self) -> usize {
        MatRef::ncols(self)
    }

    fn rows(&self, start: usize, mut out: MatMut<'_, f64>) {
        let len = out.nrows();
        out.copy_from(self.subrows(start, len));
    }
}

/// The monomial design `Phi[i][j] = prod_v columns[v][i]^basis[j][v]`, evaluated per block.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Monomials<'a> {
    columns: &'a [&'a [f64]],
    basis: &'a [Vec<u32>],
    n: usize,
}

impl<'a> Monomials<'a> {
    /// Checks that the columns have one length and finite samples, and that every exponent
    /// vector has one entry per column.
    pub(crate) fn new(
        columns: &'a [&'a [f64]],
        basis: &'a [Vec<u32>],
    ) -> Result<Monomials<'a>, FitError> {
        let n = crate::polynomial::check_columns(columns)?;
        if let Some(b) = basis.iter().find(|b| b.len() != columns.len()) {
            return Err(FitError::InvalidSetting {
                field: "basis",
                reason: format!(
                    "exponent vector {b:?} has {} entries for {} variables",
                    b.len(),
                    columns.len()
                ),
            });
        }
        Ok(Monomials { columns, basis, n })
    }
}

impl Design for Monomials<'_> {
    fn nrows(&self) -> usize {
        self.n
    }

    fn ncols(&self) -> usize {
        self.basis.len()
    }

    fn rows(&self, start: usize, mut out: MatMut<'_, f64>) {
        let len = out.nrows();
        for (j, exps) in self.basis.iter().enumerate() {
            let col = out
                .rb_mut()
                .col_mut(j)
                .try_as_col_major_mut()
                .expect("designs are written into column-major blocks")
                .as_slice_mut();
            col.fill(1.0);
            // Repeated products (vectorised over the block) instead of `powi` per entry.
            for (c, &e) in self.columns.iter().zip(exps) {
                let x = &c[start..start + len];
                for _ in 0..e {
                    for (d, v) in col.iter_mut().zip(x) {
                        *d *= v;
                    }
                }
            }
        }
    }
}
