//! Construction, inspection, evaluation and formatting, checked against hand computations.

mod common;

use common::{config, naive_eval, point, terms};
use num_dual::{Dual2_64, Dual64, HyperDual64};
use pamkit_poly::{Poly, PolyError};
use proptest::prelude::*;

/// p = 2 x0^2 x1 - 3.5 + x1^3 - 0.5 x0
fn sample() -> Poly {
    Poly::from_terms(
        2,
        vec![
            (vec![2, 1], 2.0),
            (vec![0, 0], -3.5),
            (vec![0, 3], 1.0),
            (vec![1, 0], -0.5),
        ],
    )
    .unwrap()
}

#[test]
fn constructors_and_accessors() {
    let z = Poly::zero(3);
    assert_eq!(
        (z.nvars(), z.len(), z.is_empty(), z.degree()),
        (3, 0, true, None)
    );
    assert_eq!(z.coefficient(&[0, 0, 0]), 0.0);

    let c = Poly::constant(3, 4.25);
    assert_eq!((c.len(), c.degree(), c.constant_term()), (1, Some(0), 4.25));
    assert_eq!(c.coefficient(&[0, 0, 0]), 4.25);
    assert_eq!(Poly::constant(3, 0.0), z);

    let x2 = Poly::variable(3, 2);
    assert_eq!((x2.len(), x2.degree()), (1, Some(1)));
    assert_eq!(x2.coefficient(&[0, 0, 1]), 1.0);
    assert_eq!(x2.coefficient(&[1, 0, 0]), 0.0);
    assert_eq!(x2.constant_term(), 0.0);
    assert_eq!(x2.eval(&[5.0, 6.0, 7.0]), 7.0);

    let p = sample();
    assert_eq!((p.len(), p.degree(), p.constant_term()), (4, Some(3), -3.5));
    assert_eq!(p.coefficient(&[2, 1]), 2.0);
    assert_eq!(p.coefficient(&[1, 0]), -0.5);
    assert_eq!(p.coefficient(&[1, 1]), 0.0);
}

#[test]
fn from_terms_sorts_merges_and_drops_zeros() {
    let p = Poly::from_terms(
        2,
        vec![
            (vec![2, 0], 1.0),
            (vec![0, 1], 3.0),
            (vec![1, 1], 2.0),
            (vec![0, 0], 0.0),
            (vec![2, 0], 0.5),
            (vec![0, 2], 4.0),
            (vec![0, 2], -4.0),
            (vec![1, 0], -1.0),
        ],
    )
    .unwrap();
    // Canonical order: degree, then exponent vector lexicographically.
    let expected: Vec<(Vec<u32>, f64)> = vec![
        (vec![0, 1], 3.0),
        (vec![1, 0], -1.0),
        (vec![1, 1], 2.0),
        (vec![2, 0], 1.5),
    ];
    assert_eq!(common::term_list(&p), expected);
    assert_eq!(p.terms().len(), 4);
}

#[test]
fn from_terms_errors_name_the_term() {
    let e = Poly::from_terms(2, vec![(vec![1, 0], 1.0), (vec![1, 0, 0], 1.0)]).unwrap_err();
    assert_eq!(
        e,
        PolyError::ExponentArity {
            term: 1,
            expected: 2,
            found: 3
        }
    );
    assert_eq!(e.to_string(), "term 1: exp has 3 entries, nvars is 2");

    let e =
        Poly::from_terms(1, vec![(vec![0], 1.0), (vec![1], 2.0), (vec![2], f64::NAN)]).unwrap_err();
    assert!(matches!(e, PolyError::NonFiniteCoefficient { term: 2, .. }));
    assert!(e.to_string().starts_with("term 2: coef NaN"), "{e}");

    let e = Poly::from_terms(1, vec![(vec![0], f64::INFINITY)]).unwrap_err();
    assert_eq!(e.to_string(), "term 0: coef inf is not finite");

    let e = Poly::from_terms(2, vec![(vec![u32::MAX, 1], 1.0)]).unwrap_err();
    assert_eq!(e, PolyError::DegreeOverflow { term: 0 });
    assert!(e.to_string().contains("term 0"));
}

#[test]
fn eval_matches_hand_expansion() {
    let p = sample();
    // At (1.5, -2): 2 * 2.25 * (-2) - 3.5 + (-8) - 0.75 = -9 - 3.5 - 8 - 0.75 = -21.25
    assert_eq!(p.eval(&[1.5, -2.0]), -21.25);
    // At the origin only the constant survives.
    assert_eq!(p.eval(&[0.0, 0.0]), -3.5);
    // At (1, 1): 2 - 3.5 + 1 - 0.5 = -1
    assert_eq!(p.eval(&[1.0, 1.0]), -1.0);
}

#[test]
fn eval_on_dual_numbers_gives_derivatives() {
    let p = sample();
    let (a, b) = (1.5, -2.0);
    // ∂p/∂x0 = 4 x0 x1 - 0.5 = -12.5 ; ∂p/∂x1 = 2 x0^2 + 3 x1^2 = 16.5 at (1.5, -2)
    let d0 = p.eval(&[Dual64::new(a, 1.0), Dual64::new(b, 0.0)]);
    let d1 = p.eval(&[Dual64::new(a, 0.0), Dual64::new(b, 1.0)]);
    assert_eq!((d0.re, d0.eps), (-21.25, -12.5));
    assert_eq!((d1.re, d1.eps), (-21.25, 16.5));

    // ∂²p/∂x1² = 6 x1 = -12
    let s = p.eval(&[Dual2_64::new(a, 0.0, 0.0), Dual2_64::new(b, 1.0, 0.0)]);
    assert_eq!((s.v1, s.v2), (16.5, -12.0));

    // ∂²p/∂x0∂x1 = 4 x0 = 6
    let h = p.eval(&[
        HyperDual64::new(a, 1.0, 0.0, 0.0),
        HyperDual64::new(b, 0.0, 1.0, 0.0),
    ]);
    assert_eq!((h.eps1, h.eps2, h.eps1eps2), (-12.5, 16.5, 6.0));
}

#[test]
fn zero_variables() {
    let c = Poly::constant(0, 2.5);
    assert_eq!(c.eval::<f64>(&[]), 2.5);
    assert_eq!(c.terms().next(), Some((&[][..], 2.5)));
    assert_eq!(c.coefficient(&[]), 2.5);
    assert_eq!(c.mul(&c).eval::<f64>(&[]), 6.25);
    assert!(c.gradient().is_empty());
    assert_eq!(c.compose(&[]).unwrap(), c);
    assert_eq!(c.to_string(), "2.5");
}

#[test]
fn display_format() {
    assert_eq!(sample().to_string(), "2 x0^2 x1 + x1^3 - 0.5 x0 - 3.5");
    let p = Poly::from_terms(2, vec![(vec![2, 1], 2.0), (vec![0, 0], -3.5)]).unwrap();
    assert_eq!(p.to_string(), "2 x0^2 x1 - 3.5");
    assert_eq!(Poly::zero(2).to_string(), "0");
    let q = &Poly::variable(2, 1) - &Poly::variable(2, 0);
    assert_eq!(q.to_string(), "-x0 + x1");
    assert_eq!((-&q).to_string(), "x0 - x1");
    assert_eq!(Poly::constant(1, -1.0).to_string(), "-1");
    assert_eq!(format!("{:.2}", p), "2.00 x0^2 x1 - 3.50");
    assert_eq!(Poly::constant(1, 1e-9).to_string(), "1e-9");
}

#[test]
#[should_panic(expected = "out of range")]
fn variable_index_out_of_range_panics() {
    let _ = Poly::variable(2, 2);
}

#[test]
#[should_panic(expected = "nvars")]
fn mismatched_nvars_panics() {
    let _ = Poly::variable(2, 0).add(&Poly::variable(3, 0));
}

proptest! {
    #![proptest_config(config(128))]

    /// eval agrees with a direct evaluation of the raw (unsorted, unmerged) input terms.
    #[test]
    fn eval_matches_reference(t in terms(3, 5, 12), x in point(3, 1.5)) {
        let p = Poly::from_terms(3, t.clone()).unwrap();
        let scale: f64 = 1.0 + t.iter().map(|(_, c)| c.abs()).sum::<f64>() * 1.5f64.powi(5);
        common::close(p.eval(&x), naive_eval(&t, &x), 1e-13 * scale, "eval");
    }

    /// Terms are strictly increasing in the canonical order and none is zero.
    #[test]
    fn terms_are_canonical(t in terms(3, 4, 15)) {
        let p = Poly::from_terms(3, t).unwrap();
        let list = common::term_list(&p);
        for w in list.windows(2) {
            let key = |e: &Vec<u32>| (e.iter().sum::<u32>(), e.clone());
            prop_assert!(key(&w[0].0) < key(&w[1].0));
        }
        prop_assert!(list.iter().all(|(_, c)| *c != 0.0));
    }
}

#[test]
fn dual_vector_types_are_scalars() {
    fn assert_scalar<T: pamkit_poly::Scalar>() {}
    assert_scalar::<f64>();
    assert_scalar::<Dual64>();
    assert_scalar::<Dual2_64>();
    assert_scalar::<HyperDual64>();
    assert_scalar::<num_dual::DualSVec64<3>>();
}

#[test]
fn eval_and_gradient_of_a_high_degree_product() {
    // x0 * p for a dense degree-15 p: values and gradients must follow the product rule.
    let terms = (0..=15u32)
        .flat_map(|d| (0..=d).map(move |i| (vec![i, d - i], 1.0 / (1.0 + f64::from(d + i)))));
    let p = pamkit_poly::Poly::from_terms(2, terms).unwrap();
    let q = p.mul(&pamkit_poly::Poly::variable(2, 0));
    assert_eq!(q.degree(), Some(16));
    for &(a, b) in &[(0.7, -0.9), (1.1, 0.3), (-1.05, 1.02)] {
        let (pv, qv): (f64, f64) = (p.eval(&[a, b]), q.eval(&[a, b]));
        assert!(
            (qv - a * pv).abs() <= 1e-12 * qv.abs().max(1.0),
            "{qv} vs {}",
            a * pv
        );
        let (mut gp, mut gq) = ([0.0; 2], [0.0; 2]);
        p.eval_with_gradient(&[a, b], &mut gp);
        q.eval_with_gradient(&[a, b], &mut gq);
        // d(x0 p)/dx0 = p + x0 dp/dx0, d(x0 p)/dx1 = x0 dp/dx1.
        assert!((gq[0] - (pv + a * gp[0])).abs() <= 1e-11 * gq[0].abs().max(1.0));
        assert!((gq[1] - a * gp[1]).abs() <= 1e-11 * gq[1].abs().max(1.0));
    }
}
