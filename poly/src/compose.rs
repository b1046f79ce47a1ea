//! Substitution, re-expansion about a point, reciprocal series, Jacobians and Taylor
//! polynomials of vector fields.

use crate::poly::{Poly, TermBuf};
use crate::PolyError;

impl Poly {
    /// Substitutes `x_i := subs[i]`: returns `q(y) = p(subs[0](y), …, subs[n-1](y))`.
    ///
    /// All substitutions must share one `nvars`, which becomes the result's. When `p` has no
    /// variables (`subs` is empty) the result is `p` itself, with `nvars = 0`.
    ///
    /// # Errors
    /// [`PolyError::WrongArity`] if `subs.len() != self.nvars()`,
    /// [`PolyError::MismatchedNvars`] if the substitutions' `nvars` differ.
    ///
    /// # Panics
    /// If a term of the result would have total degree above `u32::MAX` (use
    /// [`Poly::compose_truncated`] to bound degrees).
    pub fn compose(&self, subs: &[Poly]) -> Result<Poly, PolyError> {
        self.compose_bounded(subs, None)
    }

    /// `truncate(self.compose(subs), max_degree)`, computed with truncated products only
    /// (exact, since truncation commutes with sums and products).
    ///
    /// # Errors
    /// As [`Poly::compose`].
    pub fn compose_truncated(&self, subs: &[Poly], max_degree: u32) -> Result<Poly, PolyError> {
        self.compose_bounded(subs, Some(max_degree))
    }

    fn compose_bounded(&self, subs: &[Poly], max_degree: Option<u32>) -> Result<Poly, PolyError> {
        if subs.len() != self.nvars {
            return Err(PolyError::WrongArity {
                argument: "subs",
                expected: self.nvars,
                found: subs.len(),
            });
        }
        let m = subs.first().map_or(0, Poly::nvars);
        if let Some((index, s)) = subs.iter().enumerate().find(|(_, s)| s.nvars != m) {
            return Err(PolyError::MismatchedNvars {
                index,
                expected: m,
                found: s.nvars,
            });
        }
        let mul = |a: &Poly, b: &Poly| match max_degree {
            Some(d) => a.mul_truncated(b, d),
            None => a.mul(b),
        };
        // powers[i] holds (e, subs[i]^e) for the distinct exponents e of x_i in self,
        // ascending; each is built from the previous one.
        let mut powers: Vec<Vec<(u32, Poly)>> = Vec::with_capacity(self.nvars);
        for (i, s) in subs.iter().enumerate() {
            let mut es: Vec<u32> = self.terms().map(|(e, _)| e[i]).filter(|&e| e > 0).collect();
            es.sort_unstable();
            es.dedup();
            let mut list: Vec<(u32, Poly)> = Vec::with_capacity(es.len());
            for e in es {
                let next = match list.last() {
                    Some((prev, pp)) => mul(pp, &pow_of(s, e - prev, max_degree)),
                    None => pow_of(s, e, max_degree),
                };
                list.push((e, next));
            }
            powers.push(list);
        }
        let lookup = |i: usize, e: u32| -> &Poly {
            let list = &powers[i];
            // Present by construction.
            let k = list.partition_point(|(f, _)| *f < e);
            &list[k].1
        };
        let zeros = vec![0; m];
        let mut buf = TermBuf::new(m);
        for (exp, c) in self.terms() {
            let mut factors = exp
                .iter()
                .enumerate()
                .filter(|(_, &e)| e > 0)
                .map(|(i, &e)| lookup(i, e));
            match factors.next() {
                None => buf.push(&zeros, c),
                Some(first) => {
                    let mut prod = first.scale(c);
                    for f in factors {
                        prod = mul(&prod, f);
                    }
                    buf.push_scaled(&prod, 1.0);
                }
            }
        }
        // Every pushed term already has degree <= max_degree.
        Ok(buf.finish())
    }

    /// Taylor re-expansion about `x0`: returns `q` with `q(y) = p(x0 + y)` identically.
    ///
    /// Nothing is dropped: `q` has the same degree as `p`, and its coefficients are the
    /// scaled partial derivatives of `p` at `x0` (`q_a = ∂^a p(x0) / a!`).
    ///
    /// # Errors
    /// [`PolyError::WrongArity`] if `x0.len() != self.nvars()`, [`PolyError::NonFiniteInput`]
    /// if an entry of `x0` is NaN or infinite.
    pub fn shift(&self, x0: &[f64]) -> Result<Poly, PolyError> {
        check_point(self.nvars, x0)?;
        let n = self.nvars;
        let subs: Vec<Poly> = x0
            .iter()
            .enumerate()
            .map(|(i, &c)| Poly::variable(n, i).add(&Poly::constant(n, c)))
            .collect();
        self.compose(&subs)
    }

    /// Power series of `1/p` about the origin, truncated to degree `max_degree`.
    ///
    /// The result `r` satisfies `truncate(p * r, max_degree) = 1` (up to rounding). Only the
    /// terms of `p` up to `max_degree` matter.
    ///
    /// # Errors
    /// [`PolyError::ZeroConstantTerm`] if `p(0) = 0` and
    /// [`PolyError::NonFiniteConstantTerm`] if `p(0)` is NaN or infinite.
    pub fn reciprocal_truncated(&self, max_degree: u32) -> Result<Poly, PolyError> {
        let c = self.constant_term();
        if !c.is_finite() {
            return Err(PolyError::NonFiniteConstantTerm { value: c });
        }
        if c == 0.0 {
            return Err(PolyError::ZeroConstantTerm);
        }
        // p = c (1 + u), u(0) = 0; 1/p = (1/c) Σ_{k=0..d} (-u)^k, evaluated by Horner:
        // S = 1 + v (1 + v (1 + …)), v = -u.
        let n = self.nvars;
        let one = Poly::constant(n, 1.0);
        let v = self
            .truncate(max_degree)
            .sub(&Poly::constant(n, c))
            .scale(-1.0 / c);
        let mut s = one.clone();
        for _ in 0..max_degree {
            s = one.add(&v.mul_truncated(&s, max_degree));
        }
        Ok(s.scale(1.0 / c))
    }
}

/// `truncate(s^e, max_degree)` (or the full power).
fn pow_of(s: &Poly, e: u32, max_degree: Option<u32>) -> Poly {
    match max_degree {
        Some(d) => s.pow_truncated(e, d),
        None => {
            let d = s.degree().map_or(0, |d| u64::from(d) * u64::from(e));
            let d = u32::try_from(d).expect("Poly::compose: result degree exceeds u32::MAX");
            s.pow_truncated(e, d)
        }
    }
}

fn check_point(nvars: usize, x0: &[f64]) -> Result<(), PolyError> {
    if x0.len() != nvars {
        return Err(PolyError::WrongArity {
            argument: "x0",
            expected: nvars,
            found: x0.len(),
        });
    }
    if let Some((index, &value)) = x0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(PolyError::NonFiniteInput {
            argument: "x0",
            index,
            value,
        });
    }
    Ok(())
}

/// Jacobian of a vector of polynomials: `result[i][j] = ∂ polys[i] / ∂ x_j`.
///
/// Row `i` has `polys[i].nvars()` entries.
pub fn jacobian(polys: &[Poly]) -> Vec<Vec<Poly>> {
    polys.iter().map(Poly::gradient).collect()
}

/// Taylor polynomial of degree `degree` of the vector field `polys` about `x0`, in the
/// shifted variables `y = x − x0`: entry `i` is `truncate(polys[i].shift(x0), degree)`.
///
/// # Errors
/// As [`Poly::shift`], for the first polynomial whose `nvars` differs from `x0.len()`.
pub fn taylor_expand(polys: &[Poly], x0: &[f64], degree: u32) -> Result<Vec<Poly>, PolyError> {
    polys
        .iter()
        .map(|p| p.shift(x0).map(|q| q.truncate(degree)))
        .collect()
}
