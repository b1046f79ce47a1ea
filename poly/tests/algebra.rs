//! Ring operations against pointwise evaluation and closed forms.

mod common;

use common::{abs_eval, close, config, max_coef_diff, point, poly};
use pamkit_poly::Poly;
use proptest::prelude::*;

#[test]
fn binomial_cube_by_hand() {
    let s = &Poly::variable(2, 0) + &Poly::variable(2, 1);
    let c = s.mul(&s).mul(&s);
    // (x0 + x1)^3 = x1^3 + 3 x0 x1^2 + 3 x0^2 x1 + x0^3, in canonical order
    let expected: Vec<(Vec<u32>, f64)> = vec![
        (vec![0, 3], 1.0),
        (vec![1, 2], 3.0),
        (vec![2, 1], 3.0),
        (vec![3, 0], 1.0),
    ];
    assert_eq!(common::term_list(&c), expected);
    assert_eq!(s.pow_truncated(3, 3), c);
    assert_eq!(s.pow_truncated(3, 2), Poly::zero(2));
    assert_eq!(s.pow_truncated(0, 5), Poly::constant(2, 1.0));
    assert_eq!(Poly::zero(2).pow_truncated(0, 5), Poly::constant(2, 1.0));
    assert_eq!(Poly::zero(2).pow_truncated(4, 5), Poly::zero(2));
}

#[test]
fn truncation_and_homogeneous_parts_by_hand() {
    // p = 1 + x - x^2 + 5 x^4
    let p = Poly::from_terms(
        1,
        vec![
            (vec![0], 1.0),
            (vec![1], 1.0),
            (vec![2], -1.0),
            (vec![4], 5.0),
        ],
    )
    .unwrap();
    assert_eq!(p.truncate(2).to_string(), "-x0^2 + x0 + 1");
    assert_eq!(p.truncate(3), p.truncate(2));
    assert_eq!(p.truncate(0), Poly::constant(1, 1.0));
    assert_eq!(p.homogeneous_part(4).to_string(), "5 x0^4");
    assert!(p.homogeneous_part(3).is_empty());
}

#[test]
fn scale_and_cancellation() {
    let x = Poly::variable(2, 0);
    assert!(x.scale(0.0).is_empty());
    assert!((&x - &x).is_empty());
    let p = &x + &Poly::constant(2, 2.0);
    assert_eq!(p.scale(-2.0).to_string(), "-2 x0 - 4");
    assert_eq!(&p + &(-&p), Poly::zero(2));
}

proptest! {
    #![proptest_config(config(128))]

    /// mul is the pointwise product of the evaluations.
    #[test]
    fn mul_is_pointwise_product(
        p in poly(3, 4, 12), q in poly(3, 4, 12), x in point(3, 1.5)
    ) {
        let r = p.mul(&q);
        let tol = 1e-13 * (1.0 + abs_eval(&p, &x) * abs_eval(&q, &x));
        close(r.eval(&x), p.eval(&x) * q.eval(&x), tol, "mul");
        close((&p * &q).eval(&x), r.eval(&x), 0.0, "operator");
        prop_assert_eq!(r.degree().is_none(), p.is_empty() || q.is_empty());
        if let (Some(a), Some(b), Some(c)) = (p.degree(), q.degree(), r.degree()) {
            prop_assert!(c <= a + b);
        }
    }

    /// add, sub and neg are pointwise.
    #[test]
    fn add_sub_neg_are_pointwise(
        p in poly(2, 5, 12), q in poly(2, 5, 12), x in point(2, 1.5)
    ) {
        let tol = 1e-13 * (1.0 + abs_eval(&p, &x) + abs_eval(&q, &x));
        close(p.add(&q).eval(&x), p.eval(&x) + q.eval(&x), tol, "add");
        close(p.sub(&q).eval(&x), p.eval(&x) - q.eval(&x), tol, "sub");
        close((-&p).eval(&x), -p.eval(&x), 0.0, "neg");
        close(p.scale(-0.75).eval(&x), -0.75 * p.eval(&x), tol, "scale");
        prop_assert_eq!(p.add(&q), q.add(&p));
        prop_assert!(p.sub(&p).is_empty());
    }

    /// mul_truncated is bitwise equal to truncating the full product.
    #[test]
    fn mul_truncated_equals_truncated_mul(
        p in poly(3, 5, 15), q in poly(3, 5, 15), d in 0u32..11
    ) {
        prop_assert_eq!(p.mul_truncated(&q, d), p.mul(&q).truncate(d));
    }

    /// Truncation keeps exactly the terms of degree <= d, and p is the sum of its
    /// homogeneous parts.
    #[test]
    fn truncate_and_homogeneous_parts(p in poly(3, 6, 20), d in 0u32..8) {
        let t = p.truncate(d);
        prop_assert!(t.degree().is_none_or(|k| k <= d));
        for (e, c) in p.terms() {
            let deg: u32 = e.iter().sum();
            let expect = if deg <= d { c } else { 0.0 };
            prop_assert_eq!(t.coefficient(e), expect);
        }
        let mut sum = Poly::zero(3);
        for k in 0..=6 {
            let h = p.homogeneous_part(k);
            prop_assert!(h.terms().all(|(e, _)| e.iter().sum::<u32>() == k));
            sum = sum.add(&h);
        }
        prop_assert_eq!(sum, p);
    }

    /// pow_truncated agrees with repeated multiplication, truncated.
    #[test]
    fn pow_truncated_matches_repeated_mul(p in poly(2, 3, 6), k in 0u32..6, d in 0u32..9) {
        let mut full = Poly::constant(2, 1.0);
        for _ in 0..k {
            full = full.mul(&p);
        }
        let want = full.truncate(d);
        let got = p.pow_truncated(k, d);
        let scale = want.terms().map(|(_, c)| c.abs()).fold(1.0, f64::max);
        prop_assert!(max_coef_diff(&got, &want) <= 1e-12 * scale);
    }
}
