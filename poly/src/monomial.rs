//! Exponent vectors: total degree, the canonical order, the dense basis and scalar powers.

use crate::Scalar;
use std::cmp::Ordering;

/// Total degree of an exponent vector, computed without overflow.
#[inline]
pub(crate) fn degree_u64(exp: &[u32]) -> u64 {
    exp.iter().map(|&e| u64::from(e)).sum()
}

/// Total degree of an exponent vector of a valid polynomial (known to fit a `u32`).
#[inline]
pub(crate) fn degree(exp: &[u32]) -> u32 {
    // Invariant of `Poly`: every stored term's total degree fits a u32.
    degree_u64(exp) as u32
}

/// The canonical (graded lexicographic) order: total degree first, then the exponent vectors
/// entry by entry.
#[inline]
pub(crate) fn cmp_grlex(a: &[u32], b: &[u32]) -> Ordering {
    degree_u64(a).cmp(&degree_u64(b)).then_with(|| a.cmp(b))
}

/// `x^e` by binary powering; `x^0 = 1` (also for `x = 0`).
#[inline]
pub(crate) fn powu<T: Scalar>(x: T, mut e: u32) -> T {
    let mut acc = T::from(1.0);
    if e == 0 {
        return acc;
    }
    let mut base = x;
    loop {
        if e & 1 == 1 {
            acc *= base;
        }
        e >>= 1;
        if e == 0 {
            return acc;
        }
        base = base * base;
    }
}

/// Dense graded monomial basis: all exponent vectors of `nvars` variables with
/// `min_degree <= total degree <= max_degree`, in the canonical order (see the crate docs).
///
/// For `nvars = 2`, `min_degree = 0`, `max_degree = 2` this is
/// `[0,0], [0,1], [1,0], [0,2], [1,1], [2,0]`. The number of vectors of degree at most `d` is
/// the binomial coefficient `C(nvars + d, d)`; the list is empty when
/// `min_degree > max_degree`. With `nvars = 0` the only exponent vector is the empty one
/// (degree 0).
///
/// ```
/// let basis = pamkit_poly::monomial_basis(2, 1, 2);
/// assert_eq!(basis, vec![vec![0, 1], vec![1, 0], vec![0, 2], vec![1, 1], vec![2, 0]]);
/// ```
pub fn monomial_basis(nvars: usize, min_degree: u32, max_degree: u32) -> Vec<Vec<u32>> {
    let mut out = Vec::new();
    if min_degree > max_degree {
        return out;
    }
    if nvars == 0 {
        if min_degree == 0 {
            out.push(Vec::new());
        }
        return out;
    }
    for d in min_degree..=max_degree {
        // Start at the lexicographically smallest vector of degree d: [0, …, 0, d].
        let mut exp = vec![0u32; nvars];
        exp[nvars - 1] = d;
        loop {
            out.push(exp.clone());
            if !next_same_degree(&mut exp) {
                break;
            }
        }
    }
    out
}

/// Advances `exp` to the lexicographically next vector with the same total degree.
/// Returns `false` (leaving `exp` unspecified) when `exp` was the last one, `[d, 0, …, 0]`.
fn next_same_degree(exp: &mut [u32]) -> bool {
    let n = exp.len();
    // Find the rightmost position i < n-1 that can be incremented: it needs some degree to
    // its right. Incrementing exp[i] and putting all remaining degree to its right at the
    // last position gives the smallest larger vector.
    let mut tail: u32 = exp[n - 1];
    for i in (0..n - 1).rev() {
        if tail > 0 {
            exp[i] += 1;
            for e in exp[i + 1..].iter_mut() {
                *e = 0;
            }
            exp[n - 1] = tail - 1;
            return true;
        }
        tail += exp[i];
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_is_sorted_and_distinct() {
        let b = monomial_basis(3, 0, 4);
        for w in b.windows(2) {
            assert_eq!(
                cmp_grlex(&w[0], &w[1]),
                Ordering::Less,
                "{:?} {:?}",
                w[0],
                w[1]
            );
        }
    }

    #[test]
    fn powu_matches_repeated_multiplication() {
        for e in 0..20u32 {
            let mut r = 1.0f64;
            for _ in 0..e {
                r *= 1.1;
            }
            let p = powu(1.1f64, e);
            assert!((p - r).abs() <= 1e-13 * r, "e = {e}");
        }
        assert_eq!(powu(0.0f64, 0), 1.0);
    }
}
