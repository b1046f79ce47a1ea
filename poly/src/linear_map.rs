//! Linear changes of variables `q(z) = p(M z)`, computed degree by degree in dense arrays.
//!
//! [`Poly::compose`] handles any substitution but multiplies sparse polynomials, which for a
//! dense linear substitution costs about `N²` products per degree (`N` monomials of that
//! degree) plus sorting. Here `M = P L U` (LU with partial pivoting) and the substitution is
//! done one variable at a time: the permutation relabels the variables, then
//! `y_k := Σ_{j≤k} L_kj w_j` for `k = 0, 1, …` and `w_k := Σ_{j≥k} U_kj z_j` for
//! `k = n-1, …, 0` (each step leaves the slots it has not reached untouched, so the
//! intermediate polynomials always have `n` variables). One step maps `x^a` to
//! `ℓ^(a_k) x^(a - a_k e_k)` with the powers of the linear form `ℓ` precomputed; all work is
//! on dense coefficient vectors indexed by the monomial's rank in the graded order.

use crate::monomial::degree;
use crate::{monomial_basis, Poly, PolyError};

impl Poly {
    /// `q(z) = p(M z)`, i.e. `x_i := Σ_j M_ij z_j`, for the `n×n` matrix `m` given row-major
    /// (`n = self.nvars()`). Equal to [`Poly::compose`] with the linear substitutions, up to
    /// rounding, at a fraction of the cost for dense substitutions.
    ///
    /// # Errors
    /// [`PolyError::WrongArity`] (argument `"m"`) if `m.len() != n²`,
    /// [`PolyError::NonFiniteInput`] for a NaN or infinite entry.
    pub fn linear_substitution(&self, m: &[f64]) -> Result<Poly, PolyError> {
        let n = self.nvars;
        if m.len() != n * n {
            return Err(PolyError::WrongArity {
                argument: "m",
                expected: n * n,
                found: m.len(),
            });
        }
        if let Some((index, &value)) = m.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(PolyError::NonFiniteInput {
                argument: "m",
                index,
                value,
            });
        }
        let Some(top) = self.degree() else {
            return Ok(Poly::zero(n));
        };
        let (perm, lower, upper) = plu(m, n);
        let bases: Vec<Vec<Vec<u32>>> = (0..=top).map(|d| monomial_basis(n, d, d)).collect();
        let ranker = Ranker::new(n, top);
        let mut terms = Vec::new();
        for d in 0..=top {
            let mut dense = vec![0.0; bases[d as usize].len()];
            let mut e = vec![0u32; n];
            for (a, c) in self.terms().filter(|(a, _)| degree(a) == d) {
                // x = P y: x_i = y_perm[i].
                for (i, &ai) in a.iter().enumerate() {
                    e[perm[i]] = ai;
                }
                dense[ranker.rank(&e)] += c;
            }
            if dense.iter().all(|&c| c == 0.0) {
                continue;
            }
            for k in 0..n {
                let row: Vec<f64> = (0..n)
                    .map(|j| if j <= k { lower[k * n + j] } else { 0.0 })
                    .collect();
                dense = substitute_slot(&dense, k, &row, d, &bases, &ranker);
            }
            for k in (0..n).rev() {
                let row: Vec<f64> = (0..n)
                    .map(|j| if j >= k { upper[k * n + j] } else { 0.0 })
                    .collect();
                dense = substitute_slot(&dense, k, &row, d, &bases, &ranker);
            }
            terms.extend(bases[d as usize].iter().cloned().zip(dense));
        }
        Poly::from_terms(n, terms)
    }
}

/// `x_k := Σ_j row_j x_j` in the homogeneous polynomial `dense` of degree `d`.
fn substitute_slot(
    dense: &[f64],
    k: usize,
    row: &[f64],
    d: u32,
    bases: &[Vec<Vec<u32>>],
    ranker: &Ranker,
) -> Vec<f64> {
    if row
        .iter()
        .enumerate()
        .all(|(j, &v)| v == if j == k { 1.0 } else { 0.0 })
    {
        return dense.to_vec();
    }
    let n = row.len();
    // powers[e] = ℓ^e as (exponent index in bases[e], coefficient), nonzeros only.
    let mut powers: Vec<Vec<(usize, f64)>> = vec![vec![(0, 1.0)]];
    for e in 1..=d as usize {
        let mut next = vec![0.0; bases[e].len()];
        let mut x = vec![0u32; n];
        for &(idx, c) in &powers[e - 1] {
            for (j, &rj) in row.iter().enumerate().filter(|(_, r)| **r != 0.0) {
                x.copy_from_slice(&bases[e - 1][idx]);
                x[j] += 1;
                next[ranker.rank(&x)] += c * rj;
            }
        }
        powers.push(
            next.into_iter()
                .enumerate()
                .filter(|(_, c)| *c != 0.0)
                .collect(),
        );
    }
    let basis = &bases[d as usize];
    let mut out = vec![0.0; dense.len()];
    let mut x = vec![0u32; n];
    for (a, &c) in basis.iter().zip(dense) {
        if c == 0.0 {
            continue;
        }
        let e = a[k] as usize;
        for &(idx, cp) in &powers[e] {
            let b = &bases[e][idx];
            for i in 0..n {
                x[i] = if i == k { 0 } else { a[i] } + b[i];
            }
            out[ranker.rank(&x)] += c * cp;
        }
    }
    out
}

/// `M = P L U` with partial pivoting, row-major: returns `perm` with `x = P y` meaning
/// `x_i = y_perm[i]`, the unit lower `L` and the upper `U`. Exact factorisation for singular
/// `M` too (a zero pivot column is skipped).
fn plu(m: &[f64], n: usize) -> (Vec<usize>, Vec<f64>, Vec<f64>) {
    let mut a = m.to_vec();
    let mut rows: Vec<usize> = (0..n).collect();
    let mut lower = vec![0.0; n * n];
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))
            .unwrap_or(k);
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
                lower.swap(k * n + j, p * n + j);
            }
            rows.swap(k, p);
        }
        let pivot = a[k * n + k];
        if pivot != 0.0 {
            for i in k + 1..n {
                let f = a[i * n + k] / pivot;
                lower[i * n + k] = f;
                for j in k..n {
                    a[i * n + j] -= f * a[k * n + j];
                }
            }
        }
    }
    for k in 0..n {
        lower[k * n + k] = 1.0;
    }
    // Row k of L U is row rows[k] of M: M = P (L U) with (P v)_{rows[k]} = v_k, so
    // x = M z = P y gives x_{rows[k]} = y_k.
    let mut perm = vec![0; n];
    for (k, &r) in rows.iter().enumerate() {
        perm[r] = k;
    }
    (perm, lower, a)
}

/// Rank of an exponent vector among the monomials of its degree, in the crate's graded
/// (lexicographically ascending within a degree) order.
struct Ranker {
    n: usize,
    /// `binom[s][t] = C(s, t)` for `s ≤ top + n`.
    binom: Vec<Vec<usize>>,
}

impl Ranker {
    fn new(n: usize, top: u32) -> Ranker {
        let size = top as usize + n + 1;
        let mut binom = vec![vec![0usize; size + 1]; size + 1];
        for s in 0..=size {
            binom[s][0] = 1;
            for t in 1..=s {
                // Saturating: with many variables the middle coefficients exceed usize, but a
                // rank only ever needs those that count monomials that exist in memory.
                binom[s][t] =
                    binom[s - 1][t - 1].saturating_add(if t < s { binom[s - 1][t] } else { 0 });
            }
        }
        Ranker { n, binom }
    }

    /// Number of ways to write `s` as an ordered sum of `parts` nonnegative integers.
    #[inline]
    fn compositions(&self, s: usize, parts: usize) -> usize {
        if parts == 0 {
            usize::from(s == 0)
        } else {
            self.binom[s + parts - 1][parts - 1]
        }
    }

    #[inline]
    fn rank(&self, a: &[u32]) -> usize {
        let mut rem: usize = a.iter().map(|&v| v as usize).sum();
        let mut r = 0;
        for (k, &ak) in a.iter().enumerate() {
            let parts = self.n - k - 1;
            for v in 0..ak as usize {
                r += self.compositions(rem - v, parts);
            }
            rem -= ak as usize;
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_follow_the_basis_order() {
        for n in 1..5 {
            let r = Ranker::new(n, 5);
            for d in 0..=5 {
                for (k, e) in monomial_basis(n, d, d).iter().enumerate() {
                    assert_eq!(r.rank(e), k, "n {n} d {d} {e:?}");
                }
            }
        }
    }

    #[test]
    fn matches_compose_on_dense_and_singular_matrices() {
        let n = 3;
        let terms = monomial_basis(n, 0, 5)
            .into_iter()
            .enumerate()
            .map(|(k, e)| (e, ((k * 37 % 11) as f64 - 5.0) / 3.0));
        let p = Poly::from_terms(n, terms).unwrap();
        let mats: [[f64; 9]; 3] = [
            [0.3, -1.2, 0.5, 2.0, 0.1, -0.7, -0.4, 0.9, 1.1],
            [0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0],
            [1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.5, -1.0, 0.0],
        ];
        for m in mats {
            let subs: Vec<Poly> = (0..n)
                .map(|i| {
                    Poly::from_terms(
                        n,
                        (0..n).map(|j| {
                            let mut e = vec![0u32; n];
                            e[j] = 1;
                            (e, m[i * n + j])
                        }),
                    )
                    .unwrap()
                })
                .collect();
            let want = p.compose(&subs).unwrap();
            let got = p.linear_substitution(&m).unwrap();
            let scale = want.terms().map(|(_, c)| c.abs()).fold(1.0, f64::max);
            for (e, c) in want.terms().chain(got.terms()) {
                let diff = (got.coefficient(e) - want.coefficient(e)).abs();
                assert!(diff < 1e-12 * scale, "{e:?}: {c} {diff}");
            }
        }
    }

    #[test]
    fn bad_matrices_are_errors() {
        let p = Poly::variable(2, 0);
        assert!(p.linear_substitution(&[1.0, 0.0, 0.0]).is_err());
        assert!(p.linear_substitution(&[1.0, f64::NAN, 0.0, 1.0]).is_err());
    }
}
