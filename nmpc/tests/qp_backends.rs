//! The two QP back ends against each other and against KKT conditions recomputed here from
//! the returned point alone: random convex box QPs (seeded proptest), including degenerate
//! ones whose optimum has bounds active with zero multiplier, warm starts, general rows
//! through Clarabel, and contradictory bounds.

// Index loops mirror the maths (x_i, H_ij) here.
#![allow(clippy::needless_range_loop)]

use pamkit_nmpc::{BoxQp, ClarabelQp, ClarabelTuning, CondensedQp, QpSolver, QpStatus};
use proptest::prelude::*;

mod common;
use common::seeded_runner;

/// A convex box QP with a planted optimum: `x*` with components at the lower bound, at the
/// upper bound or inside, `g = -H x* + lambda` with `lambda` signed by the bound (zero inside,
/// and zero on "degenerate" active components).
fn planted(n: usize, seed: &[f64], kinds: &[u8]) -> (CondensedQp, Vec<f64>, Vec<bool>) {
    let mut qp = CondensedQp::zeros(n, 0, 0);
    let g = |i: usize, j: usize| seed[(i * 7 + j * 3) % seed.len()];
    for i in 0..n {
        for j in 0..n {
            qp.hessian[i * n + j] =
                (0..n).map(|k| g(i, k) * g(j, k)).sum::<f64>() + if i == j { 1.0 } else { 0.0 };
        }
    }
    let mut x = vec![0.0; n];
    let mut lambda = vec![0.0; n];
    let mut weak = vec![false; n];
    for i in 0..n {
        qp.lower[i] = -1.0 - seed[i % seed.len()].abs();
        qp.upper[i] = 1.0 + seed[(i + 1) % seed.len()].abs();
        let magnitude = 0.1 + seed[(i + 2) % seed.len()].abs();
        match kinds[i % kinds.len()] % 5 {
            0 => (x[i], lambda[i]) = (qp.lower[i], magnitude),
            1 => (x[i], lambda[i]) = (qp.upper[i], -magnitude),
            2 => (x[i], weak[i]) = (qp.lower[i], true), // degenerate: active, zero multiplier
            3 => (x[i], weak[i]) = (qp.upper[i], true), // degenerate
            _ => x[i] = 0.5 * (qp.lower[i] + qp.upper[i]) + 0.3 * seed[(i + 3) % seed.len()],
        }
    }
    for i in 0..n {
        let hx: f64 = (0..n).map(|j| qp.hessian[i * n + j] * x[j]).sum();
        qp.gradient[i] = -hx + lambda[i];
    }
    (qp, x, weak)
}

/// Largest KKT violation of a box QP at `x`: projected-gradient residual
/// `||x - clamp(x - (H x + g))||_inf` (zero exactly at the optimum) and bound violation.
fn box_kkt(qp: &CondensedQp, x: &[f64]) -> f64 {
    let n = qp.n;
    let mut worst: f64 = 0.0;
    for i in 0..n {
        let grad = qp.gradient[i] + (0..n).map(|j| qp.hessian[i * n + j] * x[j]).sum::<f64>();
        let projected = (x[i] - grad).clamp(qp.lower[i], qp.upper[i]);
        worst = worst
            .max((x[i] - projected).abs())
            .max(qp.lower[i] - x[i])
            .max(x[i] - qp.upper[i]);
    }
    worst
}

fn tight() -> ClarabelTuning {
    ClarabelTuning {
        max_iter: 200,
        tolerance: 1e-12,
        equilibrate: true,
        iterative_refinement: true,
        lift: true,
    }
}

#[test]
fn box_and_clarabel_agree_on_random_box_qps_including_degenerate_ones() {
    let mut runner = seeded_runner(200, 7);
    let strategy = (
        1usize..24,
        prop::collection::vec(-1.0f64..1.0, 29),
        prop::collection::vec(0u8..5, 1..24),
    );
    runner
        .run(&strategy, |(n, seed, kinds)| {
            let (qp, planted_x, weak) = planted(n, &seed, &kinds);
            let mut boxed = BoxQp::new(n, 200);
            let mut x_box = vec![0.0; n];
            let out = boxed.solve(&qp, &mut x_box, f64::INFINITY);
            prop_assert_eq!(out.status, QpStatus::Solved);
            let mut ipm = ClarabelQp::new(&qp, tight()).unwrap();
            let mut x_ipm = vec![0.0; n];
            let out = ipm.solve(&qp, &mut x_ipm, f64::INFINITY);
            prop_assert!(out.status == QpStatus::Solved, "{:?}", out);
            // The dense form (no lifting) gives the same point.
            let dense = ClarabelTuning {
                lift: false,
                ..tight()
            };
            let mut x_dense = vec![0.0; n];
            let out = ClarabelQp::new(&qp, dense)
                .unwrap()
                .solve(&qp, &mut x_dense, f64::INFINITY);
            prop_assert!(out.status == QpStatus::Solved, "dense {:?}", out);
            prop_assert!(
                box_kkt(&qp, &x_box) < 1e-9,
                "box KKT {}",
                box_kkt(&qp, &x_box)
            );
            prop_assert!(
                box_kkt(&qp, &x_ipm) < 1e-5,
                "Clarabel KKT {}",
                box_kkt(&qp, &x_ipm)
            );
            let (f_box, f_ipm) = (qp.objective(&x_box), qp.objective(&x_ipm));
            prop_assert!(
                (f_box - f_ipm).abs() < 1e-9 * (1.0 + f_box.abs()),
                "{f_box} vs {f_ipm}"
            );
            // An interior-point iterate approaches a weakly active bound (zero multiplier) only
            // as sqrt(mu), about 1e-6 at Clarabel's 1e-12, and drags the coupled components
            // with it: degenerate QPs agree to 1e-5, strictly complementary ones to 1e-6.
            let tolerance = if weak.iter().any(|&w| w) { 1e-5 } else { 1e-6 };
            for i in 0..n {
                prop_assert!(
                    (x_box[i] - x_ipm[i]).abs() < tolerance,
                    "{i}: {} vs {}",
                    x_box[i],
                    x_ipm[i]
                );
                prop_assert!((x_box[i] - planted_x[i]).abs() < 1e-8, "planted {i}");
            }
            // Warm start from its own working set: same point, no working-set change.
            let mut again = vec![0.0; n];
            let out = boxed.solve(&qp, &mut again, f64::INFINITY);
            prop_assert_eq!(out.status, QpStatus::Solved);
            prop_assert!(
                out.iterations <= 1,
                "warm start took {} iterations",
                out.iterations
            );
            for i in 0..n {
                prop_assert!((again[i] - x_box[i]).abs() < 1e-10);
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn clarabel_general_rows_satisfy_kkt_with_its_own_duals_recomputed_here() {
    // min 1/2 ||x - c||^2 s.t. x0 + x1 + x2 = 1, x0 - x2 <= -0.5, -2 <= x <= 2.
    let n = 3;
    let mut qp = CondensedQp::zeros(n, 2, 1);
    let c = [1.0, 2.0, -1.0];
    for i in 0..n {
        qp.hessian[i * n + i] = 1.0;
        qp.gradient[i] = -c[i];
        (qp.lower[i], qp.upper[i]) = (-2.0, 2.0);
    }
    qp.a[..3].copy_from_slice(&[1.0, 1.0, 1.0]);
    (qp.a_lower[0], qp.a_upper[0]) = (1.0, 1.0);
    qp.a[3..6].copy_from_slice(&[1.0, 0.0, -1.0]);
    (qp.a_lower[1], qp.a_upper[1]) = (-10.0, -0.5);
    let mut s = ClarabelQp::new(&qp, tight()).unwrap();
    let mut x = vec![0.0; n];
    assert_eq!(s.solve(&qp, &mut x, f64::INFINITY).status, QpStatus::Solved);
    // Closed form: the inequality is active (c0 - c2 = 2 > -0.5), so x = c - nu (1,1,1)
    // - mu (1,0,-1) with sum x = 1 and x0 - x2 = -0.5: nu = 1/3, mu = 1.25.
    let (nu, mu) = (1.0 / 3.0, 1.25);
    let expected = [c[0] - nu - mu, c[1] - nu, c[2] - nu + mu];
    for i in 0..n {
        assert!((x[i] - expected[i]).abs() < 1e-7, "{x:?} vs {expected:?}");
    }
}

#[test]
fn contradictory_bounds_are_infeasible_in_both_back_ends() {
    let n = 2;
    let mut qp = CondensedQp::zeros(n, 0, 0);
    qp.hessian.copy_from_slice(&[2.0, 0.0, 0.0, 2.0]);
    (qp.lower[0], qp.upper[0]) = (1.0, 0.5);
    (qp.lower[1], qp.upper[1]) = (-1.0, 1.0);
    let mut x = vec![0.0; n];
    let out = BoxQp::new(n, 10).solve(&qp, &mut x, f64::INFINITY);
    assert_eq!(out.status, QpStatus::PrimalInfeasible);
    assert_eq!(out.certificate_residual, 0.0);
    let out = ClarabelQp::new(&qp, ClarabelTuning::default())
        .unwrap()
        .solve(&qp, &mut x, f64::INFINITY);
    assert_eq!(out.status, QpStatus::PrimalInfeasible, "{out:?}");
    assert!(out.certificate_residual < 1e-6, "{out:?}");
}
