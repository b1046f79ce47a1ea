//! Seed 002's linear controllers (PI, H-infinity) on the arm's linear models: the Tustin
//! discretisation at 2 ms against the continuous `K(s)` in frequency response, the step
//! metrics against a closed-form response, and the closed loops on the seed's ramps.

use nalgebra::{Complex, DMatrix, DVector};
use pamkit::cascade::compare::{step_metrics, Metrics};
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::control::linear_controller::{
    hinf_transfer_function, pi_transfer_function, LinearController, PI_GAINS,
};
use pamkit::plant::linear_system::{DiscreteStateSpace, TransferFunction};

mod common;

use common::arm_run::TS;

/// `Cd (z I - Ad)^-1 Bd + Dd` at `z = exp(j omega T)`, by a complex LU solve.
fn discrete_response(d: &DiscreteStateSpace, omega: f64) -> Complex<f64> {
    let n = d.order();
    let z = Complex::from_polar(1.0, omega * d.ts_s);
    let m = DMatrix::from_fn(n, n, |i, j| {
        let diag = if i == j { z } else { Complex::new(0.0, 0.0) };
        diag - d.ad[(i, j)]
    });
    let rhs = DVector::from_fn(n, |i, _| Complex::new(d.bd[(i, 0)], 0.0));
    let x = m.lu().solve(&rhs).expect("z is not a pole");
    (0..n).map(|j| x[j] * d.c[(0, j)]).sum::<Complex<f64>>() + d.d[(0, 0)]
}

fn check(tf: &TransferFunction, name: &str) {
    let c = LinearController::new(name, tf, TS).unwrap();
    let nyquist = std::f64::consts::PI / TS;
    let mut worst_unwarped: f64 = 0.0;
    for i in 0..=200 {
        // 0.01 rad/s up to 0.98 of Nyquist, log-spaced.
        let omega = 0.01 * (0.98 * nyquist / 0.01f64).powf(i as f64 / 200.0);
        let kd = discrete_response(c.law(), omega);
        // Tustin is exact at the prewarped frequency ...
        let warped = 2.0 / TS * (omega * TS / 2.0).tan();
        let k = tf.frequency_response(warped);
        assert!(
            (kd - k).norm() <= 1e-7 * k.norm(),
            "{name} at {omega} rad/s: {kd} vs {k}"
        );
        // ... and close to K(j omega) itself well below Nyquist.
        if omega < 0.1 * nyquist {
            let k = tf.frequency_response(omega);
            worst_unwarped = worst_unwarped.max((kd - k).norm() / k.norm());
        }
    }
    assert!(worst_unwarped < 0.03, "{name}: {worst_unwarped}");
}

#[test]
fn tustin_discretisations_match_their_k_of_s_below_nyquist() {
    check(&hinf_transfer_function(), "hinf");
    check(&pi_transfer_function(PI_GAINS.0, PI_GAINS.1).unwrap(), "pi");
}

fn arm_run(controller: &str, scenario: ScenarioName) -> (Metrics, Scenario) {
    let r = common::arm_run::arm_run(controller, scenario);
    (r.metrics, r.scenario)
}

#[test]
fn step_metrics_match_the_closed_form_second_order_response() {
    // y = 1 - exp(-z w t) (cos(wd t) + z w / wd sin(wd t)): overshoot exp(-z pi / sqrt(1 - z^2)).
    let (z, w) = (0.3f64, 10.0f64);
    let wd = w * (1.0 - z * z).sqrt();
    let t: Vec<f64> = (0..=20_000).map(|k| k as f64 * 1e-4).collect();
    let y: Vec<f64> = t
        .iter()
        .map(|t| 1.0 - (-z * w * t).exp() * ((wd * t).cos() + z * w / wd * (wd * t).sin()))
        .collect();
    let (rise, settling, overshoot) = step_metrics(&t, &y, (0.0, 0.0, 1.0));
    let expected = 100.0 * (-z * std::f64::consts::PI / (1.0 - z * z).sqrt()).exp();
    assert!(
        (overshoot - expected).abs() < 1e-3,
        "{overshoot} vs {expected}"
    );
    // The envelope exp(-z w t) falls below 2 % at 4 / (z w) = 1.3 s; the response itself
    // leaves the band for the last time a little earlier, within one half period.
    let settling = settling.unwrap();
    let envelope = -(0.02f64 * (1.0 - z * z).sqrt()).ln() / (z * w);
    assert!(settling <= envelope && settling > envelope - std::f64::consts::PI / wd);
    assert!(rise.unwrap() > 0.1 && rise.unwrap() < 0.2, "{rise:?}");
}

#[test]
fn hinf_removes_the_steady_state_error_the_pi_leaves_on_every_load() {
    for scenario in [
        ScenarioName::Seed002Ramp10Linear,
        ScenarioName::Seed002Ramp40Kg0Linear,
        ScenarioName::Seed002Ramp40Kg3Linear,
        ScenarioName::Seed002Ramp40Kg6Linear,
    ] {
        let (hinf, s) = arm_run("hinf", scenario);
        let (pi, _) = arm_run("pi", scenario);
        let span = s.reference.moves().moves()[0].targets[0];
        assert!(
            hinf.steady_state_abs < 0.02 * span,
            "{scenario:?}: {hinf:?}"
        );
        assert!(hinf.settling_time_s.unwrap().is_some());
        // The PI overshoots by more than 10 % and has not settled by the end (section V:
        // "an overshoot and an excessive settling time").
        assert!(pi.overshoot_percent.unwrap() > 10.0, "{scenario:?}: {pi:?}");
        assert_eq!(pi.settling_time_s, Some(None), "{scenario:?}");
    }
}
