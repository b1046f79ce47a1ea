//! Seed 002's enhanced PID (section IV.A, reconstructed cascade of `pamkit::control::
//! enhanced_pid`) on the arm's linear models: the sampled loop against the continuous closed
//! loop derived here from the transfer functions (an independent second derivation of the
//! structure), its poles on each load, and the ramps' tracking.

use nalgebra::DVector;
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::control::enhanced_pid::{EnhancedPidGains, ENHANCED_PID_FILTER};
use pamkit::plant::ikerlan_models::IkerlanLinearModel;
use pamkit::plant::linear_system::{StateSpace, TransferFunction};
use pamkit_flatness::JET_LEN;

mod common;

use common::arm_run::{arm_run, ArmRun, TS};

fn run(scenario: ScenarioName) -> ArmRun {
    arm_run("enhanced-pid", scenario)
}

/// Product of two polynomials in descending powers.
fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut c = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            c[i + j] += x * y;
        }
    }
    c
}

/// Sum of two polynomials in descending powers.
fn add(a: &[f64], b: &[f64]) -> Vec<f64> {
    let n = a.len().max(b.len());
    let at = |p: &[f64], k: usize| {
        if k + p.len() >= n {
            p[k + p.len() - n]
        } else {
            0.0
        }
    };
    (0..n).map(|k| at(a, k) + at(b, k)).collect()
}

/// The continuous closed loop from the reference (deg) to the angle (deg) of the plant
/// `G = N / D` under the module's law, with `H = w^2 / Hd`, `Hd = s^2 + 2 zeta w s + w^2`:
///
/// ```text
///   u = A_r(s) r - C(s) theta
///   A_r = (Kvp + Kvi/s)(Kp + Ki/s + Kd s) + Kff s
///   C   = (Kvp + Kvi/s)(Kp + Ki/s + (Kd + 1) s H) + Ka s^2 H
///   T   = N (s^2 Hd A_r) / (D s^2 Hd + N s^2 Hd C)
/// ```
fn closed_loop(model: IkerlanLinearModel) -> TransferFunction {
    let g = EnhancedPidGains::SEED;
    let (w, z) = (ENHANCED_PID_FILTER.omega_rad_s, ENHANCED_PID_FILTER.damping);
    let hd = [1.0, 2.0 * z * w, w * w];
    let speed_pi = [g.kvp, g.kvi];
    let reference = mul(
        &hd,
        &add(
            &mul(&speed_pi, &[g.kd, g.kp, g.ki]),
            &[g.kff, 0.0, 0.0, 0.0],
        ),
    );
    let feedback = add(
        &mul(
            &speed_pi,
            &add(&mul(&[g.kp, g.ki], &hd), &[(g.kd + 1.0) * w * w, 0.0, 0.0]),
        ),
        &[g.ka * w * w, 0.0, 0.0, 0.0, 0.0],
    );
    let plant = model.transfer_function();
    let (n, d) = (plant.num(), plant.den());
    let den = add(&mul(&mul(d, &[1.0, 0.0, 0.0]), &hd), &mul(n, &feedback));
    TransferFunction::new(mul(n, &reference), den).unwrap()
}

/// The real parts of the poles of `tf`, largest first.
fn pole_real_parts(tf: &TransferFunction) -> Vec<f64> {
    let a = StateSpace::from_transfer_function(tf).a;
    let mut re: Vec<f64> = a.complex_eigenvalues().iter().map(|p| p.re).collect();
    re.sort_by(|a, b| b.total_cmp(a));
    re
}

/// The continuous closed loop `tf` driven by the scenario's reference: ZOH at `TS / 20`, so
/// the reference's sampling adds no visible error; returns the angle (deg) at every `TS`.
fn continuous_response(tf: &TransferFunction, scenario: &Scenario, samples: usize) -> Vec<f64> {
    const SUBSTEPS: usize = 20;
    let h = TS / SUBSTEPS as f64;
    let d = StateSpace::from_transfer_function(tf)
        .discretize_zoh(h)
        .unwrap();
    let (mut x, mut scratch) = (DVector::zeros(d.order()), DVector::zeros(d.order()));
    let mut jet = [[0.0; JET_LEN]; 1];
    let mut out = Vec::with_capacity(samples);
    for k in 0..samples * SUBSTEPS {
        let t = k as f64 * h;
        scenario.reference.sample_si(t + 0.5 * h, &mut jet);
        let y = d.step(&mut x, jet[0][0].to_degrees(), &mut scratch);
        if k % SUBSTEPS == 0 {
            out.push(y);
        }
    }
    out
}

#[test]
fn the_sampled_loop_follows_its_continuous_transfer_function() {
    for (scenario, model) in [
        (ScenarioName::Seed002Ramp10Linear, IkerlanLinearModel::G3N),
        (ScenarioName::Seed002Ramp40Kg6Linear, IkerlanLinearModel::G6),
    ] {
        let ArmRun {
            metrics,
            scenario: s,
            run,
        } = run(scenario);
        // The check is of the linear loop: the command must stay off the valve's 5 V limit.
        assert!(metrics.control_peak_abs < 4.0, "{scenario:?}: {metrics:?}");
        let theta: Vec<f64> = run
            .log
            .column("theta_rad")
            .unwrap()
            .iter()
            .map(|t| t.to_degrees())
            .collect();
        let expected = continuous_response(&closed_loop(model), &s, theta.len());
        let span = s.reference.moves().moves()[0].targets[0].to_degrees();
        let worst = theta
            .iter()
            .zip(&expected)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        // The 2 ms loop differs from the continuous one by its hold (half a sample of delay),
        // Tustin's filter and the forward-sum integrals: under 0.1 % of the move (0.05 % measured).
        assert!(worst < 0.001 * span, "{scenario:?}: {worst} deg");
        // ... and the check can fail: the trajectory moves by the whole span.
        let moved = theta.iter().fold(0.0f64, |m, t| m.max(t.abs()));
        assert!(moved > 0.9 * span, "{scenario:?}: {moved}");
    }
}

#[test]
fn the_nominal_and_heavy_arms_are_stable_and_the_empty_arm_is_not() {
    let stable = |m| pole_real_parts(&closed_loop(m))[0] < 0.0;
    assert!(stable(IkerlanLinearModel::G3N));
    assert!(stable(IkerlanLinearModel::G6));
    // G0's lightly damped 38 rad/s resonance is driven unstable by the speed loop:
    // a pole pair at 4.8 +- 48.6j rad/s (the seed's gains were tuned on the nominal 3 kg).
    let g0 = pole_real_parts(&closed_loop(IkerlanLinearModel::G0));
    assert!(g0[0] > 1.0, "{g0:?}");
    // The sampled loop then runs into the valve's 5 V limit and does not settle.
    let m = run(ScenarioName::Seed002Ramp40Kg0Linear).metrics;
    assert!(m.control_peak_abs >= 4.999, "{m:?}");
    assert_eq!(m.settling_time_s, Some(None));
}

#[test]
fn enhanced_pid_tracks_the_ramps_without_overshoot_but_settles_slowly() {
    for scenario in [
        ScenarioName::Seed002Ramp10Linear,
        ScenarioName::Seed002Ramp40Kg3Linear,
        ScenarioName::Seed002Ramp40Kg6Linear,
    ] {
        let r = run(scenario);
        let (m, span) = (r.metrics, r.span());
        // Section V: "with the PI and enhanced PID controllers, there is no overshoot; however,
        // the settling time is quite high": a few percent here, against the PI's 15-20 %.
        assert!(m.overshoot_percent.unwrap() < 6.0, "{scenario:?}: {m:?}");
        assert!(m.rise_time_s.unwrap().is_some(), "{scenario:?}");
        // The slow closed-loop pole near the speed PI's zero (Kvi / Kvp = 0.25 rad/s) leaves a
        // residual that decays but is still above the 2 % band at the end of the run.
        assert!(m.steady_state_abs < 0.06 * span, "{scenario:?}: {m:?}");
        let e = r.run.log.column("e_theta_rad").unwrap();
        let (mid, last) = (e[e.len() / 2].abs(), e[e.len() - 1].abs());
        assert!(last < mid, "{scenario:?}: {mid} -> {last}");
    }
}

#[test]
fn the_seeds_gains_hold_every_load_and_zone_of_the_nonlinear_arm() {
    // On the nonlinear arm the empty arm's resonance (37 rad/s) is damped by the joint's
    // viscous friction (c / 2J = 30 1/s), unlike G0's (3.2 1/s), so the 3 kg gains hold it.
    for scenario in [
        ScenarioName::Seed002Ramp10Upper,
        ScenarioName::Seed002Ramp10Middle,
        ScenarioName::Seed002Ramp10Lower,
        ScenarioName::Seed002Ramp40Kg0,
        ScenarioName::Seed002Ramp40Kg3,
        ScenarioName::Seed002Ramp40Kg6,
    ] {
        let r = run(scenario);
        let m = r.metrics;
        // No limit cycle: never at the valve's limit, no chattering, the error decays.
        assert!(m.control_peak_abs < 4.0, "{scenario:?}: {m:?}");
        assert_eq!(m.saturated_fraction, Some(0.0), "{scenario:?}: {m:?}");
        assert!(m.input_hf_rms < 0.05, "{scenario:?}: {m:?}");
        let e = r.run.log.column("e_theta_rad").unwrap();
        let (mid, last) = (e[e.len() / 2].abs(), e[e.len() - 1].abs());
        assert!(
            last < mid && m.overshoot_percent.unwrap() < 10.0,
            "{scenario:?}: {m:?}"
        );
    }
}
