//! A dense Horner form of a bivariate polynomial, for the hot paths that evaluate the same
//! characteristic millions of times (muscle force `F(dl, p)` and volume `V(dl, p)`):
//!
//! ```text
//!   p(x, y) = sum_{j=0}^{dy} y^j q_j(x),   q_j(x) = sum_{i=0}^{dx} c_ij x^i
//! ```
//!
//! every `q_j` evaluated by Horner's rule together with its derivative, then the outer sum in
//! `y` by Horner's rule again. Exact up to rounding: the same polynomial as the [`Poly`] it was
//! built from, only evaluated in fewer operations.

use crate::{Poly, PolyError, Scalar};

/// Dense Horner form of a polynomial in two variables `(x, y)` (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Bivariate {
    /// Degree in `x`.
    deg_x: usize,
    /// `coefs[j * (deg_x + 1) + i] = c_ij`.
    coefs: Vec<f64>,
    /// For `deg_y < LOCKSTEP`: `lockstep[i * LOCKSTEP + j] = c_ij` (zero-padded), so that all
    /// `q_j` advance through Horner's rule together (independent chains the CPU overlaps).
    lockstep: Option<Vec<f64>>,
}

/// Largest number of `y` powers evaluated in lockstep.
const LOCKSTEP: usize = 2;

impl Bivariate {
    /// The dense form of `p`, which must have two variables.
    pub fn new(p: &Poly) -> Result<Bivariate, PolyError> {
        if p.nvars() != 2 {
            return Err(PolyError::WrongArity {
                argument: "the polynomial's variables",
                expected: 2,
                found: p.nvars(),
            });
        }
        let deg_x = p.terms().map(|(e, _)| e[0]).max().unwrap_or(0) as usize;
        let deg_y = p.terms().map(|(e, _)| e[1]).max().unwrap_or(0) as usize;
        let mut coefs = vec![0.0; (deg_x + 1) * (deg_y + 1)];
        for (e, c) in p.terms() {
            coefs[e[1] as usize * (deg_x + 1) + e[0] as usize] = c;
        }
        let lockstep = (deg_y < LOCKSTEP).then(|| {
            let mut t = vec![0.0; (deg_x + 1) * LOCKSTEP];
            for (e, c) in p.terms() {
                t[e[0] as usize * LOCKSTEP + e[1] as usize] = c;
            }
            t
        });
        Ok(Bivariate {
            deg_x,
            coefs,
            lockstep,
        })
    }

    /// `p(x, y)`, on `f64` or dual numbers, without allocating.
    #[inline]
    pub fn eval<T: Scalar>(&self, x: T, y: T) -> T {
        if let Some(t) = &self.lockstep {
            let (mut q0, mut q1) = (T::from(0.0), T::from(0.0));
            for c in t.chunks_exact(LOCKSTEP).rev() {
                q0 = q0 * x + c[0];
                q1 = q1 * x + c[1];
            }
            return q1 * y + q0;
        }
        let mut acc = T::from(0.0);
        for row in self.coefs.chunks_exact(self.deg_x + 1).rev() {
            let mut q = T::from(0.0);
            for &c in row.iter().rev() {
                q = q * x + c;
            }
            acc = acc * y + q;
        }
        acc
    }

    /// `(p, dp/dx, dp/dy)` at `(x, y)`, without allocating.
    #[inline]
    pub fn eval_with_gradient<T: Scalar>(&self, x: T, y: T) -> (T, T, T) {
        let zero = T::from(0.0);
        if let Some(t) = &self.lockstep {
            let (mut q0, mut q1, mut d0, mut d1) = (zero, zero, zero, zero);
            for c in t.chunks_exact(LOCKSTEP).rev() {
                d0 = d0 * x + q0;
                d1 = d1 * x + q1;
                q0 = q0 * x + c[0];
                q1 = q1 * x + c[1];
            }
            return (q1 * y + q0, d1 * y + d0, q1);
        }
        let (mut v, mut dx, mut dy) = (zero, zero, zero);
        for row in self.coefs.chunks_exact(self.deg_x + 1).rev() {
            let (mut q, mut dq) = (zero, zero);
            for &c in row.iter().rev() {
                dq = dq * x + q;
                q = q * x + c;
            }
            // (v, dy) <- (v y + q, dy y + v): Horner for the value and its y-derivative.
            dy = dy * y + v;
            v = v * y + q;
            dx = dx * y + dq;
        }
        (v, dx, dy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Poly {
        Poly::from_terms(
            2,
            vec![
                (vec![0, 0], 1.5),
                (vec![3, 0], -2.0),
                (vec![1, 1], 0.25),
                (vec![5, 0], 0.7),
                (vec![2, 2], -1.1),
                (vec![0, 3], 0.3),
            ],
        )
        .unwrap()
    }

    #[test]
    fn agrees_with_the_sparse_polynomial_and_its_derivatives() {
        let p = sample();
        let b = Bivariate::new(&p).unwrap();
        let (px, py) = (p.derivative(0), p.derivative(1));
        for &(x, y) in &[(0.0, 0.0), (0.3, -1.2), (-1.7, 0.9), (2.5, 3.0)] {
            let v: f64 = p.eval(&[x, y]);
            let (bv, bx, by) = b.eval_with_gradient(x, y);
            let tol = 1e-13 * (1.0 + v.abs());
            assert!((b.eval(x, y) - v).abs() < tol);
            assert!((bv - v).abs() < tol);
            assert!((bx - px.eval(&[x, y])).abs() < 1e-12 * (1.0 + bx.abs()));
            assert!((by - py.eval(&[x, y])).abs() < 1e-12 * (1.0 + by.abs()));
        }
    }

    #[test]
    fn lockstep_path_for_polynomials_affine_in_y() {
        // deg_y = 1 takes the lockstep path; compare with the sparse form.
        let p = Poly::from_terms(
            2,
            vec![
                (vec![0, 0], -4.8),
                (vec![5, 0], 3.1),
                (vec![2, 1], 0.7),
                (vec![0, 1], 2.5e-3),
            ],
        )
        .unwrap();
        let b = Bivariate::new(&p).unwrap();
        assert!(b.lockstep.is_some());
        let (px, py) = (p.derivative(0), p.derivative(1));
        for &(x, y) in &[(0.1, 3e5), (-0.02, 1e5), (0.3, 0.0)] {
            let v: f64 = p.eval(&[x, y]);
            let (bv, bx, by) = b.eval_with_gradient(x, y);
            assert!((b.eval(x, y) - v).abs() <= 1e-12 * v.abs().max(1.0));
            assert!((bv - v).abs() <= 1e-12 * v.abs().max(1.0));
            assert!((bx - px.eval(&[x, y])).abs() <= 1e-12 * bx.abs().max(1.0));
            assert!((by - py.eval(&[x, y])).abs() <= 1e-12 * by.abs().max(1.0));
        }
        assert!(Bivariate::new(&sample()).unwrap().lockstep.is_none());
    }

    #[test]
    fn rejects_other_arities_and_handles_zero() {
        assert!(Bivariate::new(&Poly::variable(3, 0)).is_err());
        let z = Bivariate::new(&Poly::zero(2)).unwrap();
        assert_eq!(z.eval(1.0, 2.0), 0.0);
        assert_eq!(z.eval_with_gradient(1.0, 2.0), (0.0, 0.0, 0.0));
    }
}
