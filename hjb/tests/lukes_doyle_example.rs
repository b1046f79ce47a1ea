//! The 2-D example of Doyle, Primbs, Shapiro and Nevistić ("Nonlinear games: examples and
//! counterexamples", IEEE CDC 1996), whose value function is exactly polynomial:
//!
//! ```text
//!   x1' = -x1 + x2,
//!   x2' = -x1/2 - x2/2 (1 - (cos 2x1 + 2)²) + (cos 2x1 + 2) u,
//!   J = ∫ (x'x + u²) dt  =  1/2 ∫ (x'(2I)x + 2u²) dt,
//!   V = x1²/2 + x2²,   u = -(cos 2x1 + 2) x2.
//! ```
//!
//! `cos` enters through its Taylor polynomial of degree 14, exact for every coefficient the
//! synthesis to degree 9 uses. Checks: the value function has exactly the two quadratic
//! terms (every other coefficient up to degree 10 is zero to 1e-9), and every feedback
//! coefficient is the Taylor coefficient of `-(cos 2x1 + 2) x2`.

mod common;

use common::coefficient_error;
use nalgebra::dmatrix;
use pamkit_hjb::{synthesise, PolySystem};
use pamkit_poly::Poly;

/// `cos(2 x0) + 2` to degree 14 in 2 variables.
fn c_of_x1() -> Poly {
    let mut terms = vec![(vec![0u32, 0], 2.0)];
    let mut fact = 1.0;
    for k in 0..=7u32 {
        if k > 0 {
            fact *= (2 * k - 1) as f64 * (2 * k) as f64;
        }
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        terms.push((vec![2 * k, 0], sign * 4f64.powi(k as i32) / fact));
    }
    Poly::from_terms(2, terms).unwrap()
}

#[test]
fn value_is_exactly_quadratic_and_feedback_is_the_cosine_series() {
    let x1 = Poly::variable(2, 0);
    let x2 = Poly::variable(2, 1);
    let c = c_of_x1();
    let f1 = &x2 - &x1;
    let one_minus_c2 = &Poly::constant(2, 1.0) - &(&c * &c);
    let f2 = &x1.scale(-0.5) - &(&x2 * &one_minus_c2).scale(0.5);
    let g = vec![vec![Poly::zero(2)], vec![c.clone()]];
    let q = dmatrix![2.0, 0.0; 0.0, 2.0];
    let sys = PolySystem::control_affine(&[f1, f2], &g, q, dmatrix![2.0], None, None).unwrap();
    let degree = 9;
    let law = synthesise(&sys, degree).unwrap().law;
    let want_v = &(&x1 * &x1).scale(0.5) + &(&x2 * &x2);
    assert!(
        coefficient_error(&law.value, &want_v) < 1e-9,
        "{}",
        law.value
    );
    let want_u = (-(&c * &x2)).truncate(degree);
    assert!(
        coefficient_error(&law.feedback[0], &want_u) < 1e-9,
        "{}",
        law.feedback[0]
    );
}
