//! Ring operations: sums, products (full and truncated), powers and degree projections,
//! and the `std::ops` operators.

use crate::monomial::{degree, degree_u64};
use crate::poly::{Poly, TermBuf};
use std::cmp::Ordering;
use std::ops::{Add, Mul, Neg, Sub};

fn assert_same_nvars(op: &str, a: &Poly, b: &Poly) {
    assert_eq!(
        a.nvars, b.nvars,
        "Poly::{op}: operands have nvars {} and {}",
        a.nvars, b.nvars
    );
}

impl Poly {
    /// `self + other`.
    ///
    /// # Panics
    /// If the operands' `nvars` differ.
    pub fn add(&self, other: &Poly) -> Poly {
        assert_same_nvars("add", self, other);
        self.merge(other, 1.0)
    }

    /// `self - other`.
    ///
    /// # Panics
    /// If the operands' `nvars` differ.
    pub fn sub(&self, other: &Poly) -> Poly {
        assert_same_nvars("sub", self, other);
        self.merge(other, -1.0)
    }

    /// `self + sign * other` by merging the two sorted term lists (`sign` is ±1, exact).
    fn merge(&self, other: &Poly, sign: f64) -> Poly {
        let mut out = Poly::zero(self.nvars);
        out.exps.reserve(self.exps.len() + other.exps.len());
        out.coefs.reserve(self.len() + other.len());
        let mut push = |e: &[u32], c: f64| {
            if c != 0.0 {
                out.exps.extend_from_slice(e);
                out.coefs.push(c);
            }
        };
        let (mut i, mut j) = (0, 0);
        while i < self.len() && j < other.len() {
            let (a, b) = (self.exp(i), other.exp(j));
            match crate::monomial::cmp_grlex(a, b) {
                Ordering::Less => {
                    push(a, self.coefs[i]);
                    i += 1;
                }
                Ordering::Greater => {
                    push(b, sign * other.coefs[j]);
                    j += 1;
                }
                Ordering::Equal => {
                    push(a, self.coefs[i] + sign * other.coefs[j]);
                    i += 1;
                    j += 1;
                }
            }
        }
        for k in i..self.len() {
            push(self.exp(k), self.coefs[k]);
        }
        for k in j..other.len() {
            push(other.exp(k), sign * other.coefs[k]);
        }
        out
    }

    /// `c * self` (the zero polynomial if `c == 0`; products that underflow to zero are
    /// dropped).
    pub fn scale(&self, c: f64) -> Poly {
        let mut out = Poly::zero(self.nvars);
        for (e, v) in self.terms() {
            let w = v * c;
            if w != 0.0 {
                out.exps.extend_from_slice(e);
                out.coefs.push(w);
            }
        }
        out
    }

    /// The full product `self * other`.
    ///
    /// # Panics
    /// If the operands' `nvars` differ, or if a product term's total degree would exceed
    /// `u32::MAX` (use [`Poly::mul_truncated`] to bound degrees).
    pub fn mul(&self, other: &Poly) -> Poly {
        assert_same_nvars("mul", self, other);
        if let (Some(a), Some(b)) = (self.degree(), other.degree()) {
            assert!(
                u64::from(a) + u64::from(b) <= u64::from(u32::MAX),
                "Poly::mul: product degree {a} + {b} exceeds u32::MAX"
            );
        }
        self.mul_bounded(other, u64::MAX)
    }

    /// `truncate(self * other, max_degree)`, skipping the dropped products instead of forming
    /// them. Equal (bitwise) to `self.mul(other).truncate(max_degree)`.
    ///
    /// # Panics
    /// If the operands' `nvars` differ.
    pub fn mul_truncated(&self, other: &Poly, max_degree: u32) -> Poly {
        assert_same_nvars("mul_truncated", self, other);
        self.mul_bounded(other, u64::from(max_degree))
    }

    fn mul_bounded(&self, other: &Poly, max_degree: u64) -> Poly {
        let db: Vec<u64> = (0..other.len()).map(|k| degree_u64(other.exp(k))).collect();
        let mut buf = TermBuf::with_capacity(self.nvars, self.len() * other.len());
        for (a, ca) in self.terms() {
            let da = degree_u64(a);
            if da > max_degree {
                break; // terms are sorted by degree
            }
            for (k, (b, cb)) in other.terms().enumerate() {
                if da + db[k] > max_degree {
                    break;
                }
                buf.push_product(a, b, ca * cb);
            }
        }
        buf.finish()
    }

    /// Drops every term of total degree greater than `max_degree`.
    pub fn truncate(&self, max_degree: u32) -> Poly {
        let keep = self
            .terms()
            .take_while(|(e, _)| degree(e) <= max_degree)
            .count();
        Poly {
            nvars: self.nvars,
            exps: self.exps[..keep * self.nvars].to_vec(),
            coefs: self.coefs[..keep].to_vec(),
        }
    }

    /// The terms of total degree exactly `degree` (a homogeneous polynomial, possibly zero).
    pub fn homogeneous_part(&self, degree: u32) -> Poly {
        let mut out = Poly::zero(self.nvars);
        for (e, c) in self.terms() {
            if crate::monomial::degree(e) == degree {
                out.exps.extend_from_slice(e);
                out.coefs.push(c);
            }
        }
        out
    }

    /// `truncate(self^k, max_degree)` by binary powering with truncated products.
    ///
    /// `p^0` is the constant 1 (also for the zero polynomial).
    pub fn pow_truncated(&self, k: u32, max_degree: u32) -> Poly {
        let mut acc = Poly::constant(self.nvars, 1.0);
        if k == 0 {
            return acc;
        }
        let mut base = self.truncate(max_degree);
        let mut e = k;
        loop {
            if e & 1 == 1 {
                acc = acc.mul_truncated(&base, max_degree);
            }
            e >>= 1;
            if e == 0 {
                return acc;
            }
            if base.is_empty() {
                return Poly::zero(self.nvars);
            }
            base = base.mul_truncated(&base, max_degree);
        }
    }
}

macro_rules! binop {
    ($tr:ident, $method:ident, $inherent:path) => {
        impl $tr<&Poly> for &Poly {
            type Output = Poly;
            /// Delegates to the inherent method of the same name (panics if `nvars` differ).
            fn $method(self, rhs: &Poly) -> Poly {
                $inherent(self, rhs)
            }
        }
        impl $tr<Poly> for Poly {
            type Output = Poly;
            /// Delegates to the inherent method of the same name (panics if `nvars` differ).
            fn $method(self, rhs: Poly) -> Poly {
                $inherent(&self, &rhs)
            }
        }
        impl $tr<&Poly> for Poly {
            type Output = Poly;
            /// Delegates to the inherent method of the same name (panics if `nvars` differ).
            fn $method(self, rhs: &Poly) -> Poly {
                $inherent(&self, rhs)
            }
        }
        impl $tr<Poly> for &Poly {
            type Output = Poly;
            /// Delegates to the inherent method of the same name (panics if `nvars` differ).
            fn $method(self, rhs: Poly) -> Poly {
                $inherent(self, &rhs)
            }
        }
    };
}

binop!(Add, add, Poly::add);
binop!(Sub, sub, Poly::sub);
binop!(Mul, mul, Poly::mul);

impl Neg for &Poly {
    type Output = Poly;
    /// Negates every coefficient (exact).
    fn neg(self) -> Poly {
        Poly {
            nvars: self.nvars,
            exps: self.exps.clone(),
            coefs: self.coefs.iter().map(|c| -c).collect(),
        }
    }
}

impl Neg for Poly {
    type Output = Poly;
    /// Negates every coefficient (exact).
    fn neg(mut self) -> Poly {
        self.coefs.iter_mut().for_each(|c| *c = -*c);
        self
    }
}
