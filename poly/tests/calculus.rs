//! Derivatives, gradients and Jacobians against finite differences, dual numbers and hand
//! computations.

mod common;

use common::{abs_eval, close, config, point, poly};
use num_dual::Dual64;
use pamkit_poly::{jacobian, Poly};
use proptest::prelude::*;

#[test]
fn derivative_by_hand() {
    // p = x0^3 x1^2 - 4 x1 + 7
    let p = Poly::from_terms(
        2,
        vec![(vec![3, 2], 1.0), (vec![0, 1], -4.0), (vec![0, 0], 7.0)],
    )
    .unwrap();
    let d0 = p.derivative(0); // 3 x0^2 x1^2
    assert_eq!(common::term_list(&d0), vec![(vec![2, 2], 3.0)]);
    let d1 = p.derivative(1); // 2 x0^3 x1 - 4
    assert_eq!(
        common::term_list(&d1),
        vec![(vec![0, 0], -4.0), (vec![3, 1], 2.0)]
    );
    assert!(Poly::constant(2, 3.0).derivative(1).is_empty());
}

#[test]
fn jacobian_by_hand() {
    let x = Poly::variable(2, 0);
    let y = Poly::variable(2, 1);
    // f = (x y, x^2 + 3 y)
    let f = vec![&x * &y, &(&x * &x) + &y.scale(3.0)];
    let j = jacobian(&f);
    let at = [2.0, -1.0];
    let vals: Vec<Vec<f64>> = j
        .iter()
        .map(|row| row.iter().map(|d| d.eval(&at)).collect())
        .collect();
    assert_eq!(vals, vec![vec![-1.0, 2.0], vec![4.0, 3.0]]);
}

#[test]
fn eval_with_gradient_at_points_with_zero_coordinates() {
    // p = x0 x1 + x0^2 x2: at (0, 2, 0): p = 0, grad = (x1 + 2 x0 x2, x0, x0^2) = (2, 0, 0)
    let p = Poly::from_terms(3, vec![(vec![1, 1, 0], 1.0), (vec![2, 0, 1], 1.0)]).unwrap();
    let mut g = [9.0; 3];
    let v = p.eval_with_gradient(&[0.0, 2.0, 0.0], &mut g);
    assert_eq!((v, g), (0.0, [2.0, 0.0, 0.0]));
    // at the origin everything vanishes
    let v = p.eval_with_gradient(&[0.0; 3], &mut g);
    assert_eq!((v, g), (0.0, [0.0; 3]));
}

proptest! {
    #![proptest_config(config(96))]

    /// derivative() agrees with a central finite difference of eval().
    #[test]
    fn derivative_matches_central_difference(
        p in poly(3, 5, 12), x in point(3, 1.2), var in 0usize..3
    ) {
        let h = 1e-5;
        let mut xp = x.clone();
        let mut xm = x.clone();
        xp[var] += h;
        xm[var] -= h;
        let fd = (p.eval(&xp) - p.eval(&xm)) / (2.0 * h);
        let scale = abs_eval(&p, &[1.3, 1.3, 1.3]);
        // Truncation error ~ h^2 p''' / 6, rounding ~ eps p / h.
        close(p.derivative(var).eval(&x), fd, 1e-6 * (1.0 + scale), "fd");
    }

    /// derivative() agrees with forward-mode AD through eval::<Dual64>.
    #[test]
    fn derivative_matches_dual_numbers(
        p in poly(3, 6, 15), x in point(3, 1.5), var in 0usize..3
    ) {
        let xd: Vec<Dual64> = x
            .iter()
            .enumerate()
            .map(|(i, &v)| Dual64::new(v, if i == var { 1.0 } else { 0.0 }))
            .collect();
        let d = p.eval(&xd);
        let dp = p.derivative(var);
        let tol = 1e-13 * (1.0 + 6.0 * abs_eval(&p, &[1.5, 1.5, 1.5]));
        close(d.re, p.eval(&x), tol, "value");
        close(d.eps, dp.eval(&x), tol, "derivative");
    }

    /// eval_with_gradient agrees with eval() and with evaluating gradient().
    #[test]
    fn eval_with_gradient_matches_gradient(p in poly(4, 5, 15), x in point(4, 1.5)) {
        let mut g = [f64::NAN; 4];
        let v = p.eval_with_gradient(&x, &mut g);
        let tol = 1e-13 * (1.0 + 5.0 * abs_eval(&p, &[1.5; 4]));
        close(v, p.eval(&x), tol, "value");
        for (j, dj) in p.gradient().iter().enumerate() {
            close(g[j], dj.eval(&x), tol, "gradient");
        }
    }

    /// Mixed partials commute: ∂0∂1 p = ∂1∂0 p exactly (same integer factors).
    #[test]
    fn mixed_partials_commute(p in poly(3, 5, 12)) {
        prop_assert_eq!(p.derivative(0).derivative(1), p.derivative(1).derivative(0));
    }
}
