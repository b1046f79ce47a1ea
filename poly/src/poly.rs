//! The [`Poly`] type: storage, construction, inspection, evaluation and differentiation.

use crate::monomial::{cmp_grlex, degree, degree_u64, powu};
use crate::{PolyError, Scalar};

/// A multivariate polynomial with `f64` coefficients, stored sparsely in canonical
/// (graded lexicographic) order with like terms merged and exact zeros dropped.
///
/// Storage is flat: all exponent vectors in one `Vec<u32>` with stride `nvars`, and the
/// coefficients in a parallel `Vec<f64>`. See the crate docs for the order and the maths.
#[derive(Clone, Debug, PartialEq)]
pub struct Poly {
    pub(crate) nvars: usize,
    /// `len() * nvars` exponents, term `k` at `k * nvars .. (k + 1) * nvars`.
    pub(crate) exps: Vec<u32>,
    /// One nonzero coefficient per term.
    pub(crate) coefs: Vec<f64>,
}

/// Collects terms in any order, then sorts them canonically, merges like terms and drops
/// zeros. Merging is stable: like terms are summed in the order they were pushed.
pub(crate) struct TermBuf {
    nvars: usize,
    exps: Vec<u32>,
    coefs: Vec<f64>,
}

impl TermBuf {
    pub(crate) fn new(nvars: usize) -> TermBuf {
        TermBuf::with_capacity(nvars, 0)
    }

    pub(crate) fn with_capacity(nvars: usize, terms: usize) -> TermBuf {
        TermBuf {
            nvars,
            exps: Vec::with_capacity(terms * nvars),
            coefs: Vec::with_capacity(terms),
        }
    }

    #[inline]
    pub(crate) fn push(&mut self, exp: &[u32], coef: f64) {
        debug_assert_eq!(exp.len(), self.nvars);
        self.exps.extend_from_slice(exp);
        self.coefs.push(coef);
    }

    /// Pushes the product monomial `a + b` with coefficient `coef`.
    #[inline]
    pub(crate) fn push_product(&mut self, a: &[u32], b: &[u32], coef: f64) {
        self.exps.extend(a.iter().zip(b).map(|(x, y)| x + y));
        self.coefs.push(coef);
    }

    /// Pushes all terms of `p`, each multiplied by `c`.
    pub(crate) fn push_scaled(&mut self, p: &Poly, c: f64) {
        debug_assert_eq!(p.nvars, self.nvars);
        self.exps.extend_from_slice(&p.exps);
        self.coefs.extend(p.coefs.iter().map(|&v| v * c));
    }

    pub(crate) fn finish(self) -> Poly {
        let n = self.nvars;
        let m = self.coefs.len();
        let exp = |k: usize| &self.exps[k * n..(k + 1) * n];
        let mut order: Vec<usize> = (0..m).collect();
        // Stable, so like terms are summed in push order (deterministic results).
        order.sort_by(|&a, &b| cmp_grlex(exp(a), exp(b)));
        let mut out = Poly {
            nvars: n,
            exps: Vec::with_capacity(self.exps.len()),
            coefs: Vec::with_capacity(m),
        };
        let mut i = 0;
        while i < m {
            let e = exp(order[i]);
            let mut c = self.coefs[order[i]];
            let mut j = i + 1;
            while j < m && exp(order[j]) == e {
                c += self.coefs[order[j]];
                j += 1;
            }
            if c != 0.0 {
                out.exps.extend_from_slice(e);
                out.coefs.push(c);
            }
            i = j;
        }
        out
    }
}

impl Poly {
    /// The zero polynomial in `nvars` variables (no terms).
    pub fn zero(nvars: usize) -> Poly {
        Poly {
            nvars,
            exps: Vec::new(),
            coefs: Vec::new(),
        }
    }

    /// The constant polynomial `c` in `nvars` variables (the zero polynomial if `c == 0`).
    ///
    /// A non-finite `c` is stored as given; use [`Poly::from_terms`] to validate.
    pub fn constant(nvars: usize, c: f64) -> Poly {
        let mut p = Poly::zero(nvars);
        if c != 0.0 {
            p.exps.resize(nvars, 0);
            p.coefs.push(c);
        }
        p
    }

    /// The coordinate polynomial `x_i` in `nvars` variables.
    ///
    /// # Panics
    /// If `i >= nvars` (there is no such variable).
    pub fn variable(nvars: usize, i: usize) -> Poly {
        assert!(
            i < nvars,
            "Poly::variable: index {i} out of range for nvars {nvars}"
        );
        let mut exps = vec![0; nvars];
        exps[i] = 1;
        Poly {
            nvars,
            exps,
            coefs: vec![1.0],
        }
    }

    /// Builds a polynomial from `(exponent vector, coefficient)` pairs in any order.
    ///
    /// Repeated exponent vectors are summed (in input order) and zero results dropped.
    ///
    /// # Errors
    /// [`PolyError::ExponentArity`] if an exponent vector does not have `nvars` entries,
    /// [`PolyError::NonFiniteCoefficient`] for a NaN or infinite coefficient and
    /// [`PolyError::DegreeOverflow`] if a term's total degree exceeds `u32::MAX`; each names
    /// the term's index in `terms`.
    pub fn from_terms<I: IntoIterator<Item = (Vec<u32>, f64)>>(
        nvars: usize,
        terms: I,
    ) -> Result<Poly, PolyError> {
        // No capacity from `nvars` up front: it may come from a file (a huge `nvars` with
        // short exponents is an arity error below, not an allocation of `nvars` entries).
        let mut buf = TermBuf::new(nvars);
        for (term, (exp, coef)) in terms.into_iter().enumerate() {
            if exp.len() != nvars {
                return Err(PolyError::ExponentArity {
                    term,
                    expected: nvars,
                    found: exp.len(),
                });
            }
            if !coef.is_finite() {
                return Err(PolyError::NonFiniteCoefficient { term, value: coef });
            }
            if degree_u64(&exp) > u64::from(u32::MAX) {
                return Err(PolyError::DegreeOverflow { term });
            }
            buf.push(&exp, coef);
        }
        Ok(buf.finish())
    }

    /// Number of variables.
    #[inline]
    pub fn nvars(&self) -> usize {
        self.nvars
    }

    /// Number of (nonzero) terms.
    #[inline]
    pub fn len(&self) -> usize {
        self.coefs.len()
    }

    /// `true` for the zero polynomial.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.coefs.is_empty()
    }

    /// Exponent vector of term `k` (`k < len()`).
    #[inline]
    pub(crate) fn exp(&self, k: usize) -> &[u32] {
        &self.exps[k * self.nvars..(k + 1) * self.nvars]
    }

    /// The nonzero terms `(exponent vector, coefficient)` in canonical order.
    pub fn terms(&self) -> impl DoubleEndedIterator<Item = (&[u32], f64)> + ExactSizeIterator + '_ {
        (0..self.len()).map(move |k| (self.exp(k), self.coefs[k]))
    }

    /// Coefficient of the monomial `x^exp`; `0.0` if the polynomial has no such term.
    ///
    /// # Panics
    /// If `exp.len() != nvars`.
    pub fn coefficient(&self, exp: &[u32]) -> f64 {
        assert_eq!(
            exp.len(),
            self.nvars,
            "Poly::coefficient: exponent has {} entries, nvars is {}",
            exp.len(),
            self.nvars
        );
        let mut lo = 0;
        let mut hi = self.len();
        while lo < hi {
            let mid = (lo + hi) / 2;
            match cmp_grlex(self.exp(mid), exp) {
                std::cmp::Ordering::Less => lo = mid + 1,
                std::cmp::Ordering::Greater => hi = mid,
                std::cmp::Ordering::Equal => return self.coefs[mid],
            }
        }
        0.0
    }

    /// The constant term `p(0)`.
    pub fn constant_term(&self) -> f64 {
        match self.terms().next() {
            Some((e, c)) if degree(e) == 0 => c,
            _ => 0.0,
        }
    }

    /// Total degree (of the highest-degree term); `None` for the zero polynomial.
    pub fn degree(&self) -> Option<u32> {
        self.terms().next_back().map(|(e, _)| degree(e))
    }

    /// Evaluates `p(x)` on `f64` or dual numbers, without allocating.
    ///
    /// `x` must have exactly `nvars` entries: this is checked by a `debug_assert`; in release
    /// builds a shorter `x` panics on indexing and extra entries are ignored.
    ///
    /// ```
    /// use num_dual::Dual64;
    /// use pamkit_poly::Poly;
    /// let x = Poly::variable(1, 0);
    /// let p = &x * &x; // x^2
    /// let v = p.eval(&[Dual64::new(3.0, 1.0)]);
    /// assert_eq!((v.re, v.eps), (9.0, 6.0));
    /// ```
    pub fn eval<T: Scalar>(&self, x: &[T]) -> T {
        debug_assert_eq!(x.len(), self.nvars, "Poly::eval: x has the wrong length");
        let table = Monomials(x);
        let mut sum = T::from(0.0);
        for (exp, c) in self.terms() {
            sum += table.monomial(exp, None) * c;
        }
        sum
    }

    /// Returns `p(x)` and writes the exact gradient `∂p/∂x_j (x)` into `grad`, in one pass
    /// over the terms and without allocating.
    ///
    /// `x` and `grad` must have `nvars` entries (checked by `debug_assert`, as in
    /// [`Poly::eval`]). `grad` is overwritten. Works on `f64` and dual numbers alike.
    pub fn eval_with_gradient<T: Scalar>(&self, x: &[T], grad: &mut [T]) -> T {
        debug_assert_eq!(x.len(), self.nvars, "Poly::eval_with_gradient: x length");
        debug_assert_eq!(
            grad.len(),
            self.nvars,
            "Poly::eval_with_gradient: grad length"
        );
        grad.iter_mut().for_each(|g| *g = T::from(0.0));
        let table = Monomials(x);
        let mut sum = T::from(0.0);
        for (exp, c) in self.terms() {
            sum += table.monomial(exp, None) * c;
            // ∂/∂x_j of c Π x_i^e_i = c e_j x_j^(e_j - 1) Π_{i≠j} x_i^e_i, without dividing
            // by x_j (which may be zero).
            for (j, (&ej, g)) in exp.iter().zip(grad.iter_mut()).enumerate() {
                if ej != 0 {
                    *g += table.monomial(exp, Some(j)) * (c * f64::from(ej));
                }
            }
        }
        sum
    }

    /// Partial derivative `∂p/∂x_var`.
    ///
    /// # Panics
    /// If `var >= nvars`.
    pub fn derivative(&self, var: usize) -> Poly {
        assert!(
            var < self.nvars,
            "Poly::derivative: variable {var} out of range for nvars {}",
            self.nvars
        );
        let mut out = Poly::zero(self.nvars);
        for (exp, c) in self.terms() {
            let e = exp[var];
            if e == 0 {
                continue;
            }
            let d = c * f64::from(e);
            // Lowering one fixed entry by one keeps the canonical order of the survivors.
            let start = out.exps.len();
            out.exps.extend_from_slice(exp);
            out.exps[start + var] -= 1;
            out.coefs.push(d);
        }
        out
    }

    /// All partial derivatives `[∂p/∂x_0, …, ∂p/∂x_(n-1)]`.
    pub fn gradient(&self) -> Vec<Poly> {
        (0..self.nvars).map(|j| self.derivative(j)).collect()
    }
}

/// Monomials at an evaluation point, by repeated squaring, one at a time (no allocation; a
/// stack table of powers was measured slower for the short polynomials pamkit evaluates:
/// 67.1 vs 60.2 million instructions over a 5 s linear-axis simulation, callgrind).
struct Monomials<'a, T: Scalar>(&'a [T]);

impl<T: Scalar> Monomials<'_, T> {
    /// `prod_i x_i^{e_i}`, with the exponent of variable `lowered` reduced by one if given
    /// (the monomial part of a partial derivative; that exponent must be at least 1).
    #[inline]
    fn monomial(&self, exp: &[u32], lowered: Option<usize>) -> T {
        let mut m = T::from(1.0);
        for (i, (&e, &xi)) in exp.iter().zip(self.0).enumerate() {
            let e = if lowered == Some(i) { e - 1 } else { e };
            if e != 0 {
                m *= powu(xi, e);
            }
        }
        m
    }
}
