//! The dynamic hysteresis model: a synthetic Hammerstein log with known static curve, play
//! weights, relaxation weights and time constants is recovered within three standard errors
//! at the noise floor (one run and two runs jointly), and the free-run output is bounded with
//! its poles inside the unit circle for any parameters.

use pamkit_identification::dynamic::{
    fit_dynamic_hysteresis, DynamicHysteresisModel, DynamicSettings, Run,
};
use rand::{RngExt, SeedableRng};
use rand_xorshift::XorShiftRng;

const DT: f64 = 0.001;

/// A pressure-like input, kPa: 800, then random levels in 0..800 reached by 0.2-3 s ramps and held
/// 1-8 s (the holds excite the relaxation, the reversals the plays).
fn input(seed: u64, n: usize) -> Vec<f64> {
    let mut rng = XorShiftRng::seed_from_u64(seed);
    let mut z = Vec::with_capacity(n);
    let mut level: f64 = 0.0;
    while z.len() < n {
        // The first level is the maximum, so that the fit's input scale is the truth's.
        let target: f64 = if z.is_empty() {
            800.0
        } else {
            rng.random_range(0.0..800.0)
        };
        let ramp = (rng.random_range(0.2..3.0) / DT) as usize;
        let hold = (rng.random_range(1.0..8.0) / DT) as usize;
        for k in 0..ramp {
            z.push(level + (target - level) * (k + 1) as f64 / ramp as f64);
        }
        z.extend(std::iter::repeat_n(target, hold));
        level = target;
    }
    z.truncate(n);
    z
}

fn truth() -> DynamicHysteresisModel {
    DynamicHysteresisModel {
        input_scale: 800.0,
        g: vec![5.0, 600.0, 150.0, -80.0],
        play_thresholds: vec![0.1, 0.2, 0.3, 0.4],
        play_weights: vec![20.0, -10.0, 15.0, 8.0],
        time_constants_s: vec![0.4, 6.0],
        relaxation_weights: vec![30.0, 25.0],
        dt_s: DT,
        start_samples: 0,
    }
}

/// `truth` simulated on `z` plus seeded Gaussian noise of `sigma` N (Box-Muller).
fn measured(z: &[f64], sigma: f64, seed: u64) -> Vec<f64> {
    let mut rng = XorShiftRng::seed_from_u64(seed);
    truth()
        .simulate(z)
        .into_iter()
        .map(|v| {
            let (u1, u2): (f64, f64) = (rng.random_range(1e-12..1.0), rng.random_range(0.0..1.0));
            v + sigma * (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        })
        .collect()
}

fn check_recovered(runs: &[Run<'_>], sigma: f64) {
    let settings = DynamicSettings {
        initial_time_constants_s: vec![0.2, 3.0],
        ..DynamicSettings::default()
    };
    let fit = fit_dynamic_hysteresis(runs, DT, &settings).unwrap();
    let t = truth();
    let expected: Vec<f64> =
        t.g.iter()
            .chain(&t.play_weights)
            .chain(&t.relaxation_weights)
            .chain(&t.time_constants_s)
            .copied()
            .collect();
    assert_eq!(fit.coefficients.len(), expected.len());
    for ((name, (c, se)), e) in fit
        .names
        .iter()
        .zip(fit.coefficients.iter().zip(&fit.std_errors))
        .zip(&expected)
    {
        assert!(se.is_finite() && *se > 0.0, "{name}: se {se}");
        assert!((c - e).abs() <= 3.0 * se, "{name}: {c} vs {e} (se {se})");
    }
    // At the noise floor: the residual RMS is the noise's.
    let rms =
        (fit.residuals.iter().map(|r| r * r).sum::<f64>() / fit.residuals.len() as f64).sqrt();
    assert!(
        (rms / sigma - 1.0).abs() < 0.02,
        "rms {rms} vs noise {sigma}"
    );
}

#[test]
fn a_synthetic_hammerstein_log_is_recovered_within_three_standard_errors() {
    let z = input(1, 30_000);
    let y = measured(&z, 2.0, 2);
    check_recovered(
        &[Run {
            input: &z,
            output: &y,
        }],
        2.0,
    );
}

#[test]
fn two_runs_fitted_jointly_recover_the_same_model() {
    let (z1, z2) = (input(3, 15_000), input(4, 15_000));
    let (y1, y2) = (measured(&z1, 2.0, 5), measured(&z2, 2.0, 6));
    check_recovered(
        &[
            Run {
                input: &z1,
                output: &y1,
            },
            Run {
                input: &z2,
                output: &y2,
            },
        ],
        2.0,
    );
}

#[test]
fn free_run_is_bounded_with_poles_inside_the_unit_circle_for_any_parameters() {
    let mut rng = XorShiftRng::seed_from_u64(7);
    let z = input(8, 20_000);
    let zmax = z.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for _ in 0..200 {
        let mut m = truth();
        let mut w = |n: usize| {
            (0..n)
                .map(|_| rng.random_range(-1e3..1e3))
                .collect::<Vec<f64>>()
        };
        m.g = w(4);
        m.play_weights = w(4);
        m.relaxation_weights = w(2);
        m.input_scale = rng.random_range(1.0..2000.0);
        // Any real log time constant, also far outside what a fit would choose.
        m.time_constants_s = (0..2)
            .map(|_| rng.random_range(-20.0f64..20.0).exp())
            .collect();
        for a in m.poles() {
            assert!(
                (0.0..1.0).contains(&a),
                "pole {a} for {:?}",
                m.time_constants_s
            );
        }
        // Bound: |g(z)| + sum |w| (|z| + r) + sum |b| 2 max|z| / (1 - a), z = input / scale.
        let s = zmax / m.input_scale;
        let bound =
            m.g.iter()
                .enumerate()
                .map(|(i, g)| g.abs() * s.powi(i as i32))
                .sum::<f64>()
                + m.play_weights
                    .iter()
                    .zip(&m.play_thresholds)
                    .map(|(w, r)| w.abs() * (s + r))
                    .sum::<f64>()
                + m.relaxation_weights
                    .iter()
                    .zip(m.poles())
                    .map(|(b, a)| b.abs() * 2.0 * s / (1.0 - a).max(f64::MIN_POSITIVE))
                    .sum::<f64>();
        let y = m.simulate(&z);
        assert!(y
            .iter()
            .all(|v| v.is_finite() && v.abs() <= bound * (1.0 + 1e-9)));
    }
}
