//! Every trajectory type against central finite differences of itself, its bounds at every
//! sample, and synchronised outputs starting and ending together.

use pamkit_flatness::{
    synchronised, JerkLimitedMove, Jet, MotionBounds, Move, MoveList, MoveShape, RestToRest,
    JET_LEN,
};
use proptest::prelude::*;

/// Central differences of derivative `n` against derivative `n + 1`, away from the phase
/// switches where a derivative jumps.
fn assert_derivatives_consistent(
    sample: impl Fn(f64) -> Jet,
    t: f64,
    orders: usize,
    scale: &[f64],
) {
    let h = 1e-7;
    let (a, b, c) = (sample(t - h), sample(t), sample(t + h));
    for n in 0..orders {
        let fd = (c[n] - a[n]) / (2.0 * h);
        let tol = 1e-5 * scale[n + 1].max(1e-9) + 1e-13 * scale[n].abs() / h;
        assert!(
            (fd - b[n + 1]).abs() <= tol,
            "t = {t}, order {n}: finite difference {fd} vs {} (tol {tol})",
            b[n + 1]
        );
    }
}

fn bounds(v: f64, a: f64, j: f64) -> MotionBounds {
    MotionBounds {
        velocity: v,
        acceleration: a,
        jerk: j,
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]

    #[test]
    fn jerk_limited_moves_respect_bounds_end_exactly_and_differentiate(
        d in -1.0f64..1.0, v in 0.1f64..2.0, a in 0.5f64..20.0, j in 5.0f64..500.0,
    ) {
        let b = bounds(v, a, j);
        let m = JerkLimitedMove::new(d, b).unwrap();
        let t_end = m.duration_s();
        let sample = |t: f64| { let mut o = [0.0; JET_LEN]; m.sample(t, &mut o); o };
        let n = 400;
        for i in 0..=n {
            let y = sample(t_end * i as f64 / n as f64);
            prop_assert!(y[1].abs() <= v * (1.0 + 1e-9), "v {} > {v}", y[1]);
            prop_assert!(y[2].abs() <= a * (1.0 + 1e-9), "a {} > {a}", y[2]);
            prop_assert!(y[3].abs() <= j * (1.0 + 1e-9));
            prop_assert!(y[0].abs() <= d.abs() * (1.0 + 1e-12));
        }
        let end = sample(t_end);
        prop_assert_eq!(end[0], d);
        prop_assert_eq!(&end[1..], &[0.0; 4][..]);
        // Derivatives inside the phases (at irrational fractions, away from the switches).
        for frac in [0.0713, 0.2391, 0.4517, 0.6189, 0.8873] {
            assert_derivatives_consistent(sample, frac * t_end, 2, &[d.abs(), v, a, j]);
        }
    }

    #[test]
    fn synchronised_outputs_start_and_end_together_within_their_bounds(
        d1 in -0.7f64..0.7, d2 in -2.0f64..2.0,
    ) {
        let b = [bounds(1.3, 15.0, 300.0), bounds(5.0, 50.0, 2000.0)];
        let moves = synchronised(&[d1, d2], &b).unwrap();
        let t = moves[0].duration_s();
        prop_assert!((moves[1].duration_s() - t).abs() <= 1e-12 * t.max(1.0));
        let optimal = moves.iter().map(|m| m.optimal_duration_s()).fold(0.0, f64::max);
        prop_assert!((t - optimal).abs() <= 1e-12 * t.max(1.0), "the slowest sets the time");
        for (m, b) in moves.iter().zip(&b) {
            let mut y = [0.0; JET_LEN];
            for i in 1..200 {
                m.sample(t * i as f64 / 200.0, &mut y);
                prop_assert!(y[1].abs() <= b.velocity * (1.0 + 1e-9));
                prop_assert!(y[2].abs() <= b.acceleration * (1.0 + 1e-9));
            }
        }
    }
}

#[test]
fn polynomial_move_lists_differentiate_to_the_fourth_derivative() {
    for k in [3u32, 4, 5] {
        let list = MoveList::new(
            vec![0.155, 4e5],
            vec![
                Move {
                    t_s: 1.0,
                    duration_s: 1.5,
                    targets: vec![0.29, 4e5],
                },
                Move {
                    t_s: 4.0,
                    duration_s: 0.5,
                    targets: vec![0.27, 5e5],
                },
            ],
            MoveShape::Polynomial(RestToRest::new(k).unwrap()),
        )
        .unwrap();
        for &t in &[1.11, 1.73, 2.31, 4.07, 4.33] {
            for out in 0..2 {
                let sample = |t: f64| {
                    let mut y = [[0.0; JET_LEN]; 2];
                    list.sample(t, &mut y);
                    y[out]
                };
                let peak = sample(t).iter().fold(1.0f64, |m, v| m.max(v.abs()));
                assert_derivatives_consistent(sample, t, 4, &[peak; JET_LEN]);
            }
        }
    }
}

#[test]
fn jerk_limited_move_lists_keep_outputs_synchronised_and_continuous() {
    let b = vec![bounds(1.3, 15.0, 300.0), bounds(2e5, 2e6, 5e7)];
    let list = MoveList::new(
        vec![-0.3, 4e5],
        vec![
            Move {
                t_s: 0.5,
                duration_s: 1.0,
                targets: vec![0.35, 5e5],
            },
            Move {
                t_s: 2.0,
                duration_s: 1.0,
                targets: vec![-0.3, 4e5],
            },
        ],
        MoveShape::JerkLimited(b),
    )
    .unwrap();
    let mut prev = [[0.0; JET_LEN]; 2];
    list.sample(0.0, &mut prev);
    let dt = 1e-4;
    for i in 1..=40_000 {
        let mut y = [[0.0; JET_LEN]; 2];
        list.sample(i as f64 * dt, &mut y);
        // Position and velocity are continuous: steps bounded by the next derivative's bound.
        assert!((y[0][0] - prev[0][0]).abs() <= 1.3 * dt * 1.0001);
        assert!((y[0][1] - prev[0][1]).abs() <= 15.0 * dt * 1.0001);
        assert!((y[1][0] - prev[1][0]).abs() <= 2e5 * dt * 1.0001);
        prev = y;
    }
    let mut y = [[0.0; JET_LEN]; 2];
    list.sample(1.5, &mut y);
    assert_eq!((y[0][0], y[1][0]), (0.35, 5e5));
}
