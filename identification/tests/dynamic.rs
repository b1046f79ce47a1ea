//! The dynamic hysteresis model: a synthetic Hammerstein log with known static curve (cubic
//! and knot hinges), play weights, relaxation weights and time constants is recovered within
//! three standard errors at the noise floor (one run, two runs jointly, and with samples held
//! out), and the free-run output is bounded with its poles inside the unit circle for any
//! parameters.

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
        // The default knots l / 14, l = 1..6, with a slack-like bend at the lowest ones.
        knots: (1..=6).map(|l| l as f64 / 14.0).collect(),
        knot_weights: vec![120.0, -60.0, -30.0, 20.0, -15.0, 10.0],
        play_thresholds: vec![0.1, 0.2, 0.3, 0.4],
        play_weights: vec![20.0, -10.0, 15.0, 8.0],
        time_constants_s: vec![0.4, 6.0],
        relaxation_weights: vec![30.0, 25.0],
        dt_s: DT,
        start_samples: 0,
        force_time_constant_s: None,
    }
}

/// `truth` with a force lag of 5 ms (five samples).
fn truth_with_lag() -> DynamicHysteresisModel {
    DynamicHysteresisModel {
        force_time_constant_s: Some(0.005),
        ..truth()
    }
}

/// `truth` simulated on `z` plus seeded Gaussian noise of `sigma` N (Box-Muller).
fn measured(z: &[f64], sigma: f64, seed: u64) -> Vec<f64> {
    measured_by(&truth(), z, sigma, seed)
}

/// `model` simulated on `z` plus seeded Gaussian noise of `sigma` N (Box-Muller).
fn measured_by(model: &DynamicHysteresisModel, z: &[f64], sigma: f64, seed: u64) -> Vec<f64> {
    let mut rng = XorShiftRng::seed_from_u64(seed);
    model
        .simulate(z)
        .into_iter()
        .map(|v| {
            let (u1, u2): (f64, f64) = (rng.random_range(1e-12..1.0), rng.random_range(0.0..1.0));
            v + sigma * (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        })
        .collect()
}

fn check_recovered(runs: &[Run<'_>], sigma: f64) -> DynamicHysteresisModel {
    check_recovered_model(runs, sigma, &truth())
}

fn check_recovered_model(
    runs: &[Run<'_>],
    sigma: f64,
    t: &DynamicHysteresisModel,
) -> DynamicHysteresisModel {
    let settings = DynamicSettings {
        initial_time_constants_s: vec![0.2, 3.0],
        force_time_constant_s: t.force_time_constant_s.map(|_| 0.002),
        ..DynamicSettings::default()
    };
    let fit = fit_dynamic_hysteresis(runs, DT, &settings).unwrap();
    let expected: Vec<f64> =
        t.g.iter()
            .chain(&t.knot_weights)
            .chain(&t.play_weights)
            .chain(&t.relaxation_weights)
            .chain(&t.time_constants_s)
            .chain(&t.force_time_constant_s)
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
    let fitted: usize = runs
        .iter()
        .map(|r| r.input.len() - r.hold_out.iter().map(|h| h.len()).sum::<usize>())
        .sum();
    assert_eq!(fit.residuals.len(), fitted);
    fit.model
}

#[test]
fn a_synthetic_hammerstein_log_is_recovered_within_three_standard_errors() {
    let z = input(1, 30_000);
    let y = measured(&z, 2.0, 2);
    check_recovered(&[Run::new(&z, &y)], 2.0);
}

#[test]
fn a_synthetic_log_with_a_force_lag_is_recovered_within_three_standard_errors() {
    let z = input(13, 30_000);
    let y = measured_by(&truth_with_lag(), &z, 2.0, 14);
    let model = check_recovered_model(&[Run::new(&z, &y)], 2.0, &truth_with_lag());
    let a = model.force_pole().unwrap();
    assert!((0.0..1.0).contains(&a));
}

#[test]
fn samples_held_out_are_not_fitted_and_are_predicted_at_the_noise_floor() {
    let z = input(9, 30_000);
    let y = measured(&z, 2.0, 10);
    let hold_out = [6_000..9_000, 15_000..18_000, 24_000..27_000];
    let run = Run {
        input: &z,
        output: &y,
        hold_out: &hold_out,
    };
    let model = check_recovered(&[run], 2.0);
    // The held-out samples, predicted in free run, miss by the noise alone.
    let sim = model.simulate(&z);
    let (mut sq, mut n) = (0.0, 0);
    for k in hold_out.iter().flat_map(|r| r.clone()) {
        sq += (y[k] - sim[k]).powi(2);
        n += 1;
    }
    let rms = (sq / n as f64).sqrt();
    assert!((rms / 2.0 - 1.0).abs() < 0.05, "held-out rms {rms}");
}

#[test]
fn two_runs_fitted_jointly_recover_the_same_model() {
    let (z1, z2) = (input(3, 15_000), input(4, 15_000));
    let (y1, y2) = (measured(&z1, 2.0, 5), measured(&z2, 2.0, 6));
    check_recovered(&[Run::new(&z1, &y1), Run::new(&z2, &y2)], 2.0);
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
        m.knot_weights = w(6);
        m.play_weights = w(4);
        m.relaxation_weights = w(2);
        m.input_scale = rng.random_range(1.0..2000.0);
        // Any real log time constant, also far outside what a fit would choose.
        m.time_constants_s = (0..2)
            .map(|_| rng.random_range(-20.0f64..20.0).exp())
            .collect();
        // A force lag, any time constant: F is a convex combination of its past and H, so
        // the bound on H holds for F.
        m.force_time_constant_s = rng
            .random_bool(0.5)
            .then(|| rng.random_range(-20.0f64..20.0).exp());
        if let Some(a) = m.force_pole() {
            assert!((0.0..=1.0).contains(&a), "force pole {a}");
        }
        for a in m.poles() {
            assert!(
                (0.0..1.0).contains(&a),
                "pole {a} for {:?}",
                m.time_constants_s
            );
        }
        // Bound: |g(z)| + sum |h| max|z| + sum |w| (|z| + r) + sum |b| 2 max|z| / (1 - a),
        // z = input / scale (every knot is >= 0, so |max(z - c, 0)| <= |z|).
        let s = zmax / m.input_scale;
        let bound =
            m.g.iter()
                .enumerate()
                .map(|(i, g)| g.abs() * s.powi(i as i32))
                .sum::<f64>()
                + m.knot_weights.iter().map(|h| h.abs() * s).sum::<f64>()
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

#[test]
fn sample_by_sample_advance_is_the_free_run_simulation() {
    for m in [truth(), truth_with_lag()] {
        check_advance(&m);
    }
}

fn check_advance(m: &DynamicHysteresisModel) {
    let z = input(11, 5_000);
    let sim = m.simulate(&z);
    let mut state = m.initial_state(z[0]);
    for (k, &u) in z.iter().enumerate() {
        let f = m.advance(&mut state, u);
        assert!(
            (f - sim[k]).abs() <= 1e-9 * sim[k].abs().max(1.0),
            "k {k}: {f} vs {}",
            sim[k]
        );
    }
}

#[test]
fn the_inverse_recovers_the_input_that_produced_each_force() {
    for m in [truth(), truth_with_lag()] {
        check_inverse(&m);
    }
}

fn check_inverse(m: &DynamicHysteresisModel) {
    let z = input(12, 8_000);
    let forces = m.simulate(&z);
    let mut state = m.initial_state(z[0]);
    for (k, (&u, &f)) in z.iter().zip(&forces).enumerate() {
        let step = m.inverse(&state, f, (0.0, 800.0));
        assert!(step.exact, "k {k}");
        assert!(
            (step.input - u).abs() <= 1e-9 * 800.0,
            "k {k}: {} vs {u}",
            step.input
        );
        let applied = m.advance(&mut state, step.input);
        assert!((applied - f).abs() <= 1e-8 * f.abs().max(1.0), "k {k}");
        assert_eq!(applied, step.output);
    }
    // Out of reach: the end of the interval nearest to it, flagged.
    let high = m.inverse(&state, 1e6, (0.0, 800.0));
    assert!(!high.exact);
    assert_eq!(high.input, 800.0);
    assert_eq!(high.output, m.output_at(&state, 800.0));
    let low = m.inverse(&state, -1e6, (0.0, 800.0));
    assert!(!low.exact && low.input == 0.0);
}
