//! Hysteresis models: PI then inverse PI returns the input; PI and ASPI fits recover the
//! weights of simulated loops.

mod common;

use common::Noise;
use pamkit_identification::aspi::{fit_aspi, AspiModel, AspiSettings};
use pamkit_identification::hysteresis::{fit_pi, PiModel, PiSettings};

/// Nested loops of decreasing amplitude with noise-free random turning points.
fn excitation(noise: &mut Noise, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| {
            let t = k as f64 / n as f64;
            5.0 * (1.0 - 0.7 * t) * (2.0 * std::f64::consts::PI * 6.0 * t).sin()
                + 0.3 * noise.normal()
        })
        .collect()
}

#[test]
fn pi_then_inverse_pi_returns_the_input() {
    let mut noise = Noise::new(3);
    let model = PiModel {
        thresholds: vec![0.0, 0.4, 1.1, 2.0, 3.5],
        weights: vec![1.5, 0.8, 0.3, 0.6, 0.2],
        initial_memory: vec![0.0, 0.2, -0.5, 0.0, 1.0],
        offset: 12.0,
    };
    let inverse = model.inverse().unwrap();
    let z = excitation(&mut noise, 5000);
    let back = inverse.simulate(&model.simulate(&z));
    let worst = z
        .iter()
        .zip(&back)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "largest round-trip error {worst:e}");
}

#[test]
fn pi_fit_recovers_the_weights_of_a_simulated_loop() {
    let mut noise = Noise::new(5);
    let z = excitation(&mut noise, 20000);
    let settings = PiSettings {
        operators: 5,
        ..PiSettings::default()
    };
    let thresholds: Vec<f64> = {
        let amax = z.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        (0..5).map(|j| j as f64 / 5.0 * amax).collect()
    };
    let truth = PiModel {
        weights: vec![2.0, 0.0, 1.0, 0.5, 0.0],
        initial_memory: vec![0.0; 5],
        offset: 3.0,
        thresholds,
    };
    let y: Vec<f64> = truth
        .simulate(&z)
        .iter()
        .map(|v| v + 0.01 * noise.normal())
        .collect();
    let fit = fit_pi(&z, &y, &settings).unwrap();
    assert!(fit.solution.kkt.satisfied(1e-8), "{:?}", fit.solution.kkt);
    for (j, (&w, &t)) in fit.model.weights.iter().zip(&truth.weights).enumerate() {
        let se = fit.solution.std_errors[j];
        let tol = if se.is_nan() { 1e-3 } else { 4.0 * se + 1e-9 };
        assert!((w - t).abs() <= tol, "weight {j}: {w} vs {t} (se {se})");
    }
    assert!(
        fit.metrics.fit_percent > 99.5,
        "{}",
        fit.metrics.fit_percent
    );
}

#[test]
fn aspi_fit_reproduces_a_simulated_asymmetric_loop() {
    let mut noise = Noise::new(9);
    let z: Vec<f64> = excitation(&mut noise, 20000)
        .iter()
        .map(|v| v + 6.0)
        .collect();
    let settings = AspiSettings::default();
    let amax = z.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let truth = AspiModel {
        play_thresholds: (1..=4).map(|j| j as f64 / 5.0 * amax).collect(),
        play_weights: vec![0.5, 0.0, 0.3, 0.0],
        shift_factors: vec![0.5, 0.7, 0.9],
        shift_weights: vec![0.0, 0.8, 0.0],
        g: vec![1.0, 2.0, -0.05, 0.001],
        initial_memory: vec![0.0; 7],
    };
    let y = truth.simulate(&z);
    let fit = fit_aspi(&z, &y, &settings).unwrap();
    assert!(fit.solution.kkt.satisfied(1e-8), "{:?}", fit.solution.kkt);
    let yhat = fit.model.simulate(&z);
    let worst = y
        .iter()
        .zip(&yhat)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "noise-free loop reproduced to {worst:e}");
}
