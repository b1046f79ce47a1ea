//! The linear equation of one degree of Lukes' method, solved through its Kronecker-sum
//! structure.
//!
//! For a Hurwitz `A` (`n×n`) and a homogeneous polynomial `h` of degree `D`, find the
//! homogeneous `W` of degree `D` with
//!
//! ```text
//!   L_A W := ∇W(x) · A x = h(x).
//! ```
//!
//! In the monomial basis `L_A` is the restriction of the Kronecker sum
//! `A' ⊕ A' ⊕ … ⊕ A'` (`D` terms) to symmetric tensors; its eigenvalues are the sums
//! `λ_{i1} + … + λ_{iD}` of eigenvalues of `A`, all with negative real part, so the equation
//! has a unique solution. It is never assembled densely. Instead, with the real Schur form
//! `A = U S U'` (`U` orthogonal, `S` quasi-upper-triangular with 1×1 and 2×2 diagonal blocks)
//! and `x = U z`, the equation becomes `∇W̃(z) · S z = h̃(z)` for `W̃(z) = W(U z)`,
//! `h̃(z) = h(U z)`. On a monomial, `L_S z^a = Σ_{i,j} a_i S_ij z^(a - e_i + e_j)`: entries of
//! `S` above the diagonal blocks move degree from a variable to one of a later block, entries
//! inside a block keep the degree of every block. Grouping monomials by their degree in each
//! block (`δ`) and ordering the groups by `Σ_b b δ_b`, `L_S` is block lower triangular; each
//! diagonal block is the operator of the Schur blocks on that group only, at most
//! `Π_b (δ_b + 1)` unknowns (1 when `A` has real eigenvalues only). The sweep solves the groups
//! in order, each by a small dense LU, and pushes its contribution forward: `O(N n²)` work
//! for `N = C(n + D - 1, D)` monomials plus the small group solves, instead of the `O(N³)` of a
//! dense solve (or `n^{3D}` of the unsymmetrised Kronecker system).

use std::collections::HashMap;

use nalgebra::{DMatrix, DVector};
use pamkit_poly::{monomial_basis, Poly};

use crate::HjbError;

/// The real Schur form of a Hurwitz closed-loop matrix, ready to solve `∇W · A x = h`.
#[derive(Clone, Debug)]
pub(crate) struct KroneckerSumSolver {
    n: usize,
    /// `U` row-major: `x = U z` takes polynomials in `x` to `z`.
    to_schur: Vec<f64>,
    /// `U'` row-major: `z = U' x`, back.
    from_schur: Vec<f64>,
    s: DMatrix<f64>,
    /// Schur block index of each variable.
    block: Vec<usize>,
}

impl KroneckerSumSolver {
    /// Real Schur decomposition of `a` (assumed Hurwitz; checked by the caller).
    pub fn new(a: &DMatrix<f64>) -> KroneckerSumSolver {
        let n = a.nrows();
        let (u, mut s) = a.clone().schur().unpack();
        // Subdiagonal entries at rounding level are not 2×2 blocks.
        let tiny = 1e-14 * s.norm().max(f64::MIN_POSITIVE);
        let mut block = vec![0; n];
        let mut b = 0;
        let mut i = 0;
        while i < n {
            block[i] = b;
            if i + 1 < n && s[(i + 1, i)].abs() > tiny {
                block[i + 1] = b;
                i += 2;
            } else {
                if i + 1 < n {
                    s[(i + 1, i)] = 0.0;
                }
                i += 1;
            }
            b += 1;
        }
        for j in 0..n {
            for i in j + 1..n {
                if block[i] != block[j] {
                    s[(i, j)] = 0.0;
                }
            }
        }
        let row_major = |m: &DMatrix<f64>| -> Vec<f64> { m.transpose().as_slice().to_vec() };
        KroneckerSumSolver {
            n,
            to_schur: row_major(&u),
            from_schur: row_major(&u.transpose()),
            s,
            block,
        }
    }

    /// Solves `∇W(x) · A x = h(x)` for the homogeneous `W` of degree `degree`; `h` must be
    /// homogeneous of that degree (other terms are ignored).
    pub fn solve(&self, h: &Poly, degree: u32) -> Result<Poly, HjbError> {
        let n = self.n;
        let h = h.homogeneous_part(degree);
        if h.is_empty() {
            return Ok(Poly::zero(n));
        }
        let h_z = h
            .linear_substitution(&self.to_schur)
            .expect("an n×n finite matrix");
        let basis = monomial_basis(n, degree, degree);
        let index: HashMap<&[u32], usize> = basis
            .iter()
            .enumerate()
            .map(|(k, e)| (e.as_slice(), k))
            .collect();
        let mut rhs = vec![0.0; basis.len()];
        for (e, c) in h_z.terms() {
            rhs[index[e]] = c;
        }
        let mut coef = vec![0.0; basis.len()];
        let mut scratch = vec![0u32; n];
        for group in self.groups(&basis) {
            let size = group.len();
            let local: HashMap<usize, usize> =
                group.iter().enumerate().map(|(r, &k)| (k, r)).collect();
            let mut mat = DMatrix::<f64>::zeros(size, size);
            for (col, &k) in group.iter().enumerate() {
                let a = &basis[k];
                for i in (0..n).filter(|&i| a[i] > 0) {
                    for j in (0..n).filter(|&j| self.block[j] == self.block[i]) {
                        let sij = self.s[(i, j)];
                        if sij != 0.0 {
                            shifted(a, i, j, &mut scratch);
                            mat[(local[&index[scratch.as_slice()]], col)] += a[i] as f64 * sij;
                        }
                    }
                }
            }
            let b = DVector::from_iterator(size, group.iter().map(|&k| rhs[k]));
            let x = mat.lu().solve(&b).ok_or_else(|| HjbError::Singular {
                degree,
                reason: "a diagonal block of the Kronecker-sum operator is singular".into(),
            })?;
            for (r, &k) in group.iter().enumerate() {
                coef[k] = x[r];
                let a = &basis[k];
                for i in (0..n).filter(|&i| a[i] > 0) {
                    for j in (0..n).filter(|&j| self.block[j] > self.block[i]) {
                        let sij = self.s[(i, j)];
                        if sij != 0.0 {
                            shifted(a, i, j, &mut scratch);
                            rhs[index[scratch.as_slice()]] -= a[i] as f64 * sij * x[r];
                        }
                    }
                }
            }
        }
        if coef.iter().any(|c| !c.is_finite()) {
            return Err(HjbError::Singular {
                degree,
                reason: "non-finite coefficients".into(),
            });
        }
        let w_z = Poly::from_terms(n, basis.into_iter().zip(coef)).expect("basis exponents");
        Ok(w_z
            .linear_substitution(&self.from_schur)
            .expect("an n×n finite matrix")
            .homogeneous_part(degree))
    }

    /// Monomial indices grouped by their degree in each Schur block, groups in sweep order.
    fn groups(&self, basis: &[Vec<u32>]) -> Vec<Vec<usize>> {
        let nblocks = self.block.last().map_or(0, |b| b + 1);
        let mut by_delta: HashMap<Vec<u32>, Vec<usize>> = HashMap::new();
        for (k, a) in basis.iter().enumerate() {
            let mut delta = vec![0u32; nblocks];
            for (i, &ai) in a.iter().enumerate() {
                delta[self.block[i]] += ai;
            }
            by_delta.entry(delta).or_default().push(k);
        }
        let mut groups: Vec<(u64, Vec<u32>, Vec<usize>)> = by_delta
            .into_iter()
            .map(|(d, g)| {
                let w = d
                    .iter()
                    .enumerate()
                    .map(|(b, &x)| b as u64 * x as u64)
                    .sum();
                (w, d, g)
            })
            .collect();
        groups.sort();
        groups.into_iter().map(|(_, _, g)| g).collect()
    }
}

/// `a - e_i + e_j` into `out`.
fn shifted(a: &[u32], i: usize, j: usize, out: &mut [u32]) {
    out.copy_from_slice(a);
    out[i] -= 1;
    out[j] += 1;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `∇W · A x` computed directly with polynomial arithmetic.
    fn apply(a: &DMatrix<f64>, w: &Poly) -> Poly {
        let n = a.nrows();
        let grad = w.gradient();
        let mut out = Poly::zero(n);
        for (i, g) in grad.iter().enumerate() {
            for j in 0..n {
                out = &out + &(g * &Poly::variable(n, j)).scale(a[(i, j)]);
            }
        }
        out
    }

    #[test]
    fn solves_with_real_and_complex_schur_blocks() {
        // Eigenvalues -1 ± 2i, -0.5 ± 0.3i, -2 (two 2×2 blocks, one 1×1), mixed by a
        // non-orthogonal similarity.
        let d = DMatrix::from_row_slice(
            5,
            5,
            &[
                -1.0, 2.0, 0.0, 0.0, 0.0, -2.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.5, 0.3, 0.0, 0.0,
                0.0, -0.3, -0.5, 0.0, 0.0, 0.0, 0.0, 0.0, -2.0,
            ],
        );
        let t = DMatrix::from_fn(5, 5, |i, j| {
            if i == j {
                1.0
            } else {
                0.1 * ((i * 7 + j * 3) % 5) as f64 - 0.2
            }
        });
        let a = &t * d * t.clone().try_inverse().unwrap();
        let solver = KroneckerSumSolver::new(&a);
        for degree in [2u32, 3, 4] {
            let h = Poly::from_terms(
                5,
                monomial_basis(5, degree, degree)
                    .into_iter()
                    .enumerate()
                    .map(|(k, e)| (e, ((k * 13 % 7) as f64 - 3.0) / 2.0)),
            )
            .unwrap();
            let w = solver.solve(&h, degree).unwrap();
            let back = apply(&a, &w);
            for (e, c) in h.terms().chain(back.terms()) {
                let diff = (back.coefficient(e) - h.coefficient(e)).abs();
                assert!(diff < 1e-10, "degree {degree} {e:?}: {c} off by {diff}");
            }
        }
    }
}
