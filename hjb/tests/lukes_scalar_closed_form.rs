//! Scalar problems `x' = x φ(x) + g(x) u`, `J = 1/2 ∫ (q x² + r u²) dt`, whose HJB equation
//! `V' x φ + q x²/2 - g² V'²/(2r) = 0` is a quadratic in `V'` with the closed-form root
//!
//! ```text
//!   V'(x) = r x (φ + sqrt(φ² + g² q / r)) / g²,      u(x) = -g V' / r,
//! ```
//!
//! (the root with `V'' (0) > 0`). Its Taylor series is computed here by independent
//! power-series recurrences (square root, quotient); every coefficient of the synthesised
//! law must match to 1e-9 (relative to max(1, |c|)) up to degree 8.

mod common;

use common::series;
use nalgebra::dmatrix;
use pamkit_hjb::{residual_check, synthesise, PolySystem};
use pamkit_poly::Poly;

const DEGREE: u32 = 8;

/// `(φ, g, q, r)` as coefficient lists in `x`.
fn check(phi: &[f64], g: &[f64], q: f64, r: f64) {
    let k = DEGREE as usize + 1;
    let phi_s = series::padded(phi, k);
    let g_s = series::padded(g, k);
    let g2 = series::mul(&g_s, &g_s);
    let disc: Vec<f64> = series::mul(&phi_s, &phi_s)
        .iter()
        .zip(&g2)
        .map(|(p, g)| p + g * q / r)
        .collect();
    let root = series::sqrt(&disc);
    let sum: Vec<f64> = phi_s.iter().zip(&root).map(|(a, b)| a + b).collect();
    // V'(x)/x and u(x)/x as series.
    let vp_over_x: Vec<f64> = series::div(&sum, &g2).iter().map(|c| c * r).collect();
    let u_over_x: Vec<f64> = series::div(&sum, &g_s).iter().map(|c| -c).collect();

    // The problem in the variables (x, u).
    let x = Poly::variable(2, 0);
    let u = Poly::variable(2, 1);
    let poly = |c: &[f64]| {
        Poly::from_terms(
            2,
            c.iter().enumerate().map(|(i, &v)| (vec![i as u32, 0], v)),
        )
        .unwrap()
    };
    let f = &(&x * &poly(phi)) + &(&poly(g) * &u);
    let sys = PolySystem::new(1, vec![f], dmatrix![q], dmatrix![r], None, None).unwrap();
    let syn = synthesise(&sys, DEGREE).unwrap();
    let law = &syn.law;
    assert!(syn.closed_loop_spectral_abscissa < 0.0);
    for j in 1..=DEGREE as usize {
        let want_u = u_over_x[j - 1];
        let got_u = law.feedback[0].coefficient(&[j as u32]);
        assert!(
            (got_u - want_u).abs() <= 1e-9 * want_u.abs().max(1.0),
            "u_{j}: {got_u} vs {want_u}"
        );
        let want_v = vp_over_x[j - 1] / (j as f64 + 1.0);
        let got_v = law.value.coefficient(&[j as u32 + 1]);
        assert!(
            (got_v - want_v).abs() <= 1e-9 * want_v.abs().max(1.0),
            "V_{}: {got_v} vs {want_v}",
            j + 1
        );
    }
    assert_eq!(law.value.coefficient(&[1]), 0.0);
    // The built-in residual check sees order k + 2 (or more).
    let check = residual_check(&sys, law, &[0.2, 0.1], 1, 7);
    assert!(check.observed_order > DEGREE as f64 + 1.5, "{check:?}");
}

#[test]
fn quadratic_drift_constant_gain() {
    // x' = -0.5 x + 0.8 x² + 1.5 u, q = 2, r = 0.5.
    check(&[-0.5, 0.8], &[1.5], 2.0, 0.5);
}

#[test]
fn unstable_cubic_drift() {
    // x' = x + x³ - 0.4 x² + u: open-loop unstable.
    check(&[1.0, -0.4, 1.0], &[1.0], 1.0, 1.0);
}

#[test]
fn state_dependent_input_gain() {
    // x' = 0.3 x - x² + (2 + 0.7 x - 0.2 x²) u, q = 1, r = 3.
    check(&[0.3, -1.0], &[2.0, 0.7, -0.2], 1.0, 3.0);
}

#[test]
fn pure_cubic_drift() {
    // x' = x³ + u, q = r = 1: V' = x³ + x sqrt(x⁴ + 1).
    check(&[0.0, 0.0, 1.0], &[1.0], 1.0, 1.0);
}
