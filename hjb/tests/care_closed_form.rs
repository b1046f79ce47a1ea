//! CARE against closed-form solutions.

mod common;

use nalgebra::{dmatrix, DMatrix};
use pamkit_hjb::{care, care_newton_kleinman, care_sign_function, CareMethod};

fn scalar(v: f64) -> DMatrix<f64> {
    DMatrix::from_element(1, 1, v)
}

#[test]
fn scalar_closed_form_both_methods() {
    let cases: [(f64, f64, f64, f64); 4] = [
        (1.0, 1.0, 1.0, 1.0),
        (-2.0, 0.5, 3.0, 0.7),
        (3.0, 2.0, 0.1, 5.0),
        (0.0, 1.0, 4.0, 0.25),
    ];
    for (a, b, q, r) in cases {
        let expected = (a * r + (a * a * r * r + b * b * q * r).sqrt()) / (b * b);
        let (am, bm, qm, rm) = (scalar(a), scalar(b), scalar(q), scalar(r));
        let s = care_sign_function(&am, &bm, &qm, &rm, None).unwrap();
        assert_eq!(s.method, CareMethod::SignFunction);
        assert!(
            (s.p[(0, 0)] - expected).abs() <= 1e-12 * expected.abs(),
            "{a} {b} {q} {r}: {} vs {expected}",
            s.p[(0, 0)]
        );
        // A stabilising start: k0 = (a + 1)/b makes a - b k0 = -1.
        let k0 = scalar((a + 1.0) / b);
        let nk = care_newton_kleinman(&am, &bm, &qm, &rm, None, &k0).unwrap();
        assert_eq!(nk.method, CareMethod::NewtonKleinman);
        assert!((nk.p[(0, 0)] - expected).abs() <= 1e-12 * expected.abs());
        let c = care(&am, &bm, &qm, &rm, None).unwrap();
        assert!((c.p[(0, 0)] - expected).abs() <= 1e-12 * expected.abs());
        assert!((c.k[(0, 0)] - b * expected / r).abs() <= 1e-12 * (b * expected / r).abs());
        assert!(c.closed_loop_spectral_abscissa < 0.0);
    }
}

#[test]
fn double_integrator() {
    let a = dmatrix![0.0, 1.0; 0.0, 0.0];
    let b = dmatrix![0.0; 1.0];
    let q = DMatrix::identity(2, 2);
    let r = scalar(1.0);
    let s3 = 3f64.sqrt();
    let p_exact = dmatrix![s3, 1.0; 1.0, s3];
    let k_exact = dmatrix![1.0, s3];
    let k0 = dmatrix![1.0, 1.0]; // s^2 + s + 1: Hurwitz
    for sol in [
        care(&a, &b, &q, &r, None).unwrap(),
        care_sign_function(&a, &b, &q, &r, None).unwrap(),
        care_newton_kleinman(&a, &b, &q, &r, None, &k0).unwrap(),
    ] {
        assert!(common::rel_err(&sol.p, &p_exact) <= 1e-12, "{:?}", sol.p);
        assert!(common::rel_err(&sol.k, &k_exact) <= 1e-12);
        assert!(sol.residual <= 1e-12);
        // Closed loop s^2 + sqrt3 s + 1: Re = -sqrt3/2.
        assert!((sol.closed_loop_spectral_abscissa + s3 / 2.0).abs() <= 1e-10);
    }
}
