//! Composition, shifting, reciprocal series, Taylor expansion and the dense basis, against
//! evaluation identities and closed-form series.

mod common;

use common::{abs_eval, close, config, max_coef_diff, point, poly};
use pamkit_poly::{jacobian, monomial_basis, taylor_expand, Poly, PolyError};
use proptest::prelude::*;

fn binomial(n: u64, k: u64) -> u64 {
    (1..=k).fold(1, |acc, i| acc * (n + 1 - i) / i)
}

#[test]
fn monomial_basis_counts_are_binomials() {
    for n in 0..6usize {
        for d in 0..7u32 {
            let all = monomial_basis(n, 0, d);
            assert_eq!(
                all.len() as u64,
                binomial(n as u64 + d as u64, d as u64),
                "n={n} d={d}"
            );
            // Homogeneous degree d: C(n + d - 1, d) for n >= 1.
            if n >= 1 {
                let h = monomial_basis(n, d, d);
                assert_eq!(h.len() as u64, binomial(n as u64 + d as u64 - 1, d as u64));
                assert!(h.iter().all(|e| e.len() == n && e.iter().sum::<u32>() == d));
            }
        }
    }
    assert!(monomial_basis(3, 4, 2).is_empty());
    assert_eq!(monomial_basis(0, 0, 3), vec![Vec::<u32>::new()]);
}

#[test]
fn monomial_basis_is_the_canonical_term_order() {
    let basis = monomial_basis(3, 1, 4);
    let all_ones = Poly::from_terms(3, basis.iter().map(|e| (e.clone(), 1.0))).unwrap();
    let order: Vec<Vec<u32>> = all_ones.terms().map(|(e, _)| e.to_vec()).collect();
    assert_eq!(order, basis);
    assert_eq!(
        monomial_basis(2, 0, 2),
        vec![
            vec![0, 0],
            vec![0, 1],
            vec![1, 0],
            vec![0, 2],
            vec![1, 1],
            vec![2, 0]
        ]
    );
}

#[test]
fn taylor_expand_of_cube_about_one() {
    let x = Poly::variable(1, 0);
    let cube = x.mul(&x).mul(&x);
    let t = taylor_expand(std::slice::from_ref(&cube), &[1.0], 3).unwrap();
    // (1 + y)^3 = 1 + 3 y + 3 y^2 + y^3
    let expected = Poly::from_terms(
        1,
        vec![
            (vec![0], 1.0),
            (vec![1], 3.0),
            (vec![2], 3.0),
            (vec![3], 1.0),
        ],
    )
    .unwrap();
    assert_eq!(t, vec![expected.clone()]);
    let t1 = taylor_expand(&[cube], &[1.0], 1).unwrap();
    assert_eq!(t1, vec![expected.truncate(1)]);
}

#[test]
fn taylor_linearisation_is_the_jacobian() {
    // f(x) = (x0^2 x1, x0 - x1^3), about (2, -1): f = (-4, 3), J = [[2 x0 x1, x0^2], [1, -3 x1^2]]
    let f = vec![
        Poly::from_terms(2, vec![(vec![2, 1], 1.0)]).unwrap(),
        Poly::from_terms(2, vec![(vec![1, 0], 1.0), (vec![0, 3], -1.0)]).unwrap(),
    ];
    let x0 = [2.0, -1.0];
    let lin = taylor_expand(&f, &x0, 1).unwrap();
    let j = jacobian(&f);
    for i in 0..2 {
        assert_eq!(lin[i].constant_term(), f[i].eval(&x0));
        for (k, djk) in j[i].iter().enumerate() {
            let mut e = vec![0; 2];
            e[k] = 1;
            assert_eq!(lin[i].coefficient(&e), djk.eval(&x0), "J[{i}][{k}]");
        }
    }
    assert_eq!(lin[0].to_string(), "-4 x0 + 4 x1 - 4");
    assert_eq!(lin[1].to_string(), "x0 - 3 x1 + 3");
}

#[test]
fn reciprocal_of_one_minus_x_is_geometric() {
    let p = Poly::from_terms(1, vec![(vec![0], 1.0), (vec![1], -1.0)]).unwrap();
    let r = p.reciprocal_truncated(12).unwrap();
    assert_eq!(r.len(), 13);
    for k in 0..=12 {
        assert_eq!(r.coefficient(&[k]), 1.0, "x^{k}");
    }
}

#[test]
fn reciprocal_of_two_plus_x_closed_form() {
    // 1/(2 + x) = Σ (-1)^k x^k / 2^(k+1)
    let p = Poly::from_terms(1, vec![(vec![0], 2.0), (vec![1], 1.0)]).unwrap();
    let r = p.reciprocal_truncated(15).unwrap();
    for k in 0..=15u32 {
        let want = (-1.0f64).powi(k as i32) / 2.0f64.powi(k as i32 + 1);
        assert_eq!(r.coefficient(&[k]), want, "x^{k}");
    }
    assert_eq!(r.degree(), Some(15));
}

#[test]
fn reciprocal_of_one_minus_x0_minus_x1_is_binomial() {
    // 1/(1 - x0 - x1) = Σ_n (x0 + x1)^n: coefficient of x0^a x1^b is C(a + b, a)
    let p = Poly::from_terms(
        2,
        vec![(vec![0, 0], 1.0), (vec![1, 0], -1.0), (vec![0, 1], -1.0)],
    )
    .unwrap();
    let r = p.reciprocal_truncated(8).unwrap();
    assert_eq!(r.len(), monomial_basis(2, 0, 8).len());
    for e in monomial_basis(2, 0, 8) {
        let want = binomial(u64::from(e[0] + e[1]), u64::from(e[0])) as f64;
        assert_eq!(r.coefficient(&e), want, "{e:?}");
    }
}

#[test]
fn reciprocal_errors() {
    let x = Poly::variable(2, 0);
    assert_eq!(x.reciprocal_truncated(3), Err(PolyError::ZeroConstantTerm));
    let e = Poly::zero(1).reciprocal_truncated(0).unwrap_err();
    assert!(e.to_string().contains("constant term is zero"), "{e}");
    let inf = Poly::constant(1, 1e308).scale(10.0);
    assert!(matches!(
        inf.reciprocal_truncated(2),
        Err(PolyError::NonFiniteConstantTerm { .. })
    ));
    assert_eq!(
        Poly::constant(1, 4.0).reciprocal_truncated(0).unwrap(),
        Poly::constant(1, 0.25)
    );
}

#[test]
fn compose_and_shift_errors() {
    let p = Poly::variable(2, 0);
    let e = p.compose(&[Poly::variable(1, 0)]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "subs has 1 entries, expected 2 (one per variable)"
    );
    let e = p
        .compose(&[Poly::variable(1, 0), Poly::variable(2, 0)])
        .unwrap_err();
    assert_eq!(
        e,
        PolyError::MismatchedNvars {
            index: 1,
            expected: 1,
            found: 2
        }
    );
    assert!(e.to_string().contains("subs[1]"));
    let e = p.shift(&[1.0]).unwrap_err();
    assert!(
        e.to_string().starts_with("x0 has 1 entries, expected 2"),
        "{e}"
    );
    let e = p.shift(&[1.0, f64::NAN]).unwrap_err();
    assert_eq!(e.to_string(), "x0[1] = NaN is not finite");
    assert!(taylor_expand(&[p], &[0.0, 0.0, 0.0], 2).is_err());
}

#[test]
fn compose_changes_the_number_of_variables() {
    // p(x0, x1) = x0 x1 + 1 with x0 = t^2, x1 = 1 - t gives t^2 - t^3 + 1
    let p = Poly::from_terms(2, vec![(vec![1, 1], 1.0), (vec![0, 0], 1.0)]).unwrap();
    let t = Poly::variable(1, 0);
    let subs = [t.mul(&t), &Poly::constant(1, 1.0) - &t];
    let q = p.compose(&subs).unwrap();
    assert_eq!(q.to_string(), "-x0^3 + x0^2 + 1");
    assert_eq!(
        p.compose_truncated(&subs, 2).unwrap().to_string(),
        "x0^2 + 1"
    );
}

proptest! {
    #![proptest_config(config(64))]

    /// compose evaluates like p at the evaluated substitutions.
    #[test]
    fn compose_matches_evaluation(
        p in poly(2, 4, 8),
        s0 in poly(3, 2, 5),
        s1 in poly(3, 2, 5),
        y in point(3, 1.2),
    ) {
        let q = p.compose(&[s0.clone(), s1.clone()]).unwrap();
        prop_assert_eq!(q.nvars(), 3);
        let sx = [s0.eval(&y), s1.eval(&y)];
        let sabs = [abs_eval(&s0, &y), abs_eval(&s1, &y)];
        let tol = 1e-12 * (1.0 + abs_eval(&p, &sabs));
        close(q.eval(&y), p.eval(&sx), tol, "compose");
    }

    /// compose_truncated equals truncating the full composition (up to rounding).
    #[test]
    fn compose_truncated_equals_truncated_compose(
        p in poly(2, 4, 8), s0 in poly(2, 2, 5), s1 in poly(2, 2, 5), d in 0u32..7
    ) {
        let subs = [s0, s1];
        let full = p.compose(&subs).unwrap();
        let got = p.compose_truncated(&subs, d).unwrap();
        prop_assert!(got.degree().is_none_or(|k| k <= d));
        let want = full.truncate(d);
        let scale = full.terms().map(|(_, c)| c.abs()).fold(1.0, f64::max);
        prop_assert!(max_coef_diff(&got, &want) <= 1e-12 * scale);
    }

    /// shift is the exact re-expansion: q(y) = p(x0 + y), same degree, and shifting back
    /// recovers p.
    #[test]
    fn shift_reexpands(p in poly(3, 5, 12), x0 in point(3, 1.0), y in point(3, 1.0)) {
        let q = p.shift(&x0).unwrap();
        let x: Vec<f64> = x0.iter().zip(&y).map(|(a, b)| a + b).collect();
        let tol = 1e-12 * (1.0 + abs_eval(&p, &[2.0; 3]));
        close(q.eval(&y), p.eval(&x), tol, "shift");
        close(q.constant_term(), p.eval(&x0), tol, "constant term");
        prop_assert_eq!(q.degree(), p.degree());
        let neg: Vec<f64> = x0.iter().map(|v| -v).collect();
        let back = q.shift(&neg).unwrap();
        prop_assert!(max_coef_diff(&back, &p) <= tol);
    }

    /// truncate(p * reciprocal_truncated(p, d), d) == 1.
    #[test]
    fn reciprocal_inverts_to_degree_d(
        rest in poly(2, 4, 8), c0 in prop_oneof![-3.0..-0.8f64, 0.8..3.0f64], d in 0u32..8
    ) {
        let p = rest.truncate(4).sub(&Poly::constant(2, rest.constant_term()))
            .add(&Poly::constant(2, c0));
        let r = p.reciprocal_truncated(d).unwrap();
        prop_assert!(r.degree().is_none_or(|k| k <= d));
        let one = p.mul_truncated(&r, d);
        let scale = p.mul(&r).terms().map(|(_, c)| c.abs()).fold(1.0, f64::max);
        prop_assert!(max_coef_diff(&one, &Poly::constant(2, 1.0)) <= 1e-12 * scale.max(1.0),
            "p = {}, r = {}, p r = {}", p, r, one);
    }
}
