//! The full seed 001 cascade on the linear axis (issue 8): the nominal plant within 0.5 mm,
//! the observer's estimate against a known injected force, and the ablations on the mismatch
//! plant moving the errors the way seed 001 argues (the observer removes the steady-state
//! error, the feedforward reduces the error during the moves), with the issue's targets.

use pamkit::cascade::closed_loop::{run_closed_loop, ClosedLoopRun};
use pamkit::cascade::controllers::controller_for_scenario;
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::RigParams;

fn run(
    scenario: ScenarioName,
    controller: &str,
    disturbance_n: f64,
    duration_s: f64,
) -> ClosedLoopRun {
    let mut p = LinearAxisParams::default();
    p.disturbance.constant = disturbance_n;
    let params = RigParams::LinearAxis(p);
    let scenario = Scenario::builtin(scenario);
    let options = SimOptions {
        duration_s,
        sample_time_s: 1e-3,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: 2,
        },
    };
    let mut c = controller_for_scenario(controller, &params, &scenario, &options, None).unwrap();
    run_closed_loop(&params, &scenario, c.as_mut(), &options, &mut |_, _| {}).unwrap()
}

/// Mean of the log column `name` over `[from_s, to_s)`.
fn mean_over(run: &ClosedLoopRun, name: &str, from_s: f64, to_s: f64) -> f64 {
    let (t, v) = (
        run.log.column("t_s").unwrap(),
        run.log.column(name).unwrap(),
    );
    let picked: Vec<f64> = t
        .iter()
        .zip(&v)
        .filter(|(t, _)| **t >= from_s && **t < to_s)
        .map(|(_, v)| *v)
        .collect();
    picked.iter().sum::<f64>() / picked.len() as f64
}

#[test]
fn nominal_cascade_tracks_seed001_within_half_a_millimetre() {
    let r = run(ScenarioName::Seed001, "nmpc-hjb", 0.0, 80.0);
    let s = &r.summary;
    println!("{s:?}");
    assert!(s.tracking.position_max_abs_m < 0.5e-3, "{s:?}");
    assert!(
        s.tracking.mean_pressure_max_abs_bar.unwrap() < 0.01,
        "{s:?}"
    );
    assert_eq!(s.solver.failures, 0);
    assert_eq!(s.failed_steps, Some(0));
    // One outer solve per 5 ms, timed against the 5 ms budget.
    assert_eq!(s.solver.budget_us, 5000.0);
    let status = r.log.column("outer_status").unwrap();
    assert_eq!(status.iter().filter(|c| **c >= 0.0).count(), 16_001);
    assert_eq!(s.samples, 80_001);
}

#[test]
fn observer_estimate_converges_to_an_injected_constant_force() {
    // The first move of seed001 starts at 2 s: over [1.5, 2) s the carriage has rested for
    // 75 observer time constants. The difference of the estimates with and without a 60 N
    // push is the push (whatever the estimate holds for the unmodelled Coulomb friction).
    let (with, without) = (
        run(ScenarioName::Seed001, "nmpc-hjb", 60.0, 2.0),
        run(ScenarioName::Seed001, "nmpc-hjb", 0.0, 2.0),
    );
    let d = mean_over(&with, "d_hat_n", 1.5, 2.0) - mean_over(&without, "d_hat_n", 1.5, 2.0);
    assert!((d - 60.0).abs() < 0.3, "estimate {d} N of 60 N");
    // With the compensation the pushed carriage still holds its position.
    assert!(mean_over(&with, "e_x_m", 1.5, 2.0).abs() < 1e-5);
    // Without the observer the push moves the carriage (the NMPC alone has no integral
    // action): the estimate is what removes the offset.
    let open = run(ScenarioName::Seed001, "nmpc-hjb-no-observer", 60.0, 2.0);
    assert!(mean_over(&open, "e_x_m", 1.5, 2.0).abs() > 1e-4);
}

#[test]
fn mismatch_cascade_meets_the_targets_and_ablations_move_errors_as_the_seed_argues() {
    let full = run(ScenarioName::Seed001Mismatch, "nmpc-hjb", 0.0, 80.0);
    let no_observer = run(
        ScenarioName::Seed001Mismatch,
        "nmpc-hjb-no-observer",
        0.0,
        80.0,
    );
    let no_ff = run(
        ScenarioName::Seed001Mismatch,
        "nmpc-hjb-no-feedforward",
        0.0,
        80.0,
    );
    let phases = |r: &ClosedLoopRun| r.summary.phases.unwrap();
    let f = phases(&full);
    println!("full {f:?}");
    println!("no observer {:?}", phases(&no_observer));
    println!("no feedforward {:?}", phases(&no_ff));
    // The targets of the noise-robust cascade (issue 16) on the mismatch plant, with margin:
    // moving <= 1 mm (0.41 measured), steady state <= 0.1 mm (0.070), <= 0.12 bar (0.011),
    // valve HF RMS <= 0.1 V (0.082).
    assert!(f.max_error_moving_m <= 0.8e-3, "{f:?}");
    assert!(f.steady_state_error_m < 0.09e-3, "{f:?}");
    let p = full.summary.tracking.mean_pressure_max_abs_bar.unwrap();
    assert!(p <= 0.1, "mean-pressure error {p} bar");
    assert_eq!(full.summary.solver.failures, 0);
    let effort = full.summary.effort.as_ref().unwrap().worst;
    assert!(effort.input_hf_rms <= 0.095, "{effort:?}");
    assert_eq!(effort.saturated_fraction, Some(0.0), "{effort:?}");
    // The pressure estimate against the plant's true pressures: below the 1 kPa sensor noise,
    // and better than the measurement itself, over the run after the start-up.
    let column = |name: &str| full.log.column(name).unwrap();
    let t = column("t_s");
    for side in ["l", "r"] {
        let truth = column(&format!("p_{side}_bar"));
        let estimate = column(&format!("p_{side}_hat_bar"));
        let measured = column(&format!("p_{side}_meas_bar"));
        let rms = |v: &[f64]| {
            let (sum, n) = t
                .iter()
                .zip(v.iter().zip(&truth))
                .filter(|(t, _)| **t >= 0.1)
                .fold((0.0, 0usize), |(s, n), (_, (v, p))| {
                    (s + (v - p).powi(2), n + 1)
                });
            (sum / n as f64).sqrt()
        };
        let (e_est, e_meas) = (rms(&estimate), rms(&measured));
        println!("p_{side}: estimate RMS error {e_est:.2e} bar, measured {e_meas:.2e} bar");
        assert!((e_meas - 0.01).abs() < 0.001, "sensor noise {e_meas} bar");
        assert!(e_est < 0.5 * e_meas, "{e_est} vs {e_meas}");
    }
    // Seed 001's own inner tuning on the raw measurements buys 0.07 mm with 17x the noise.
    let stiff = run(ScenarioName::Seed001Mismatch, "nmpc-hjb-stiff", 0.0, 80.0);
    let stiff_effort = stiff.summary.effort.as_ref().unwrap().worst;
    assert!(stiff_effort.input_hf_rms > 10.0 * effort.input_hf_rms);
    // Seed 001 section 5.2: the observer removes the steady-state error of the model
    // mismatch; section 3.2: the feedforward reduces the error during the moves.
    assert!(phases(&no_observer).steady_state_error_m > 3.0 * f.steady_state_error_m);
    assert!(phases(&no_ff).max_error_moving_m > f.max_error_moving_m);
}

#[test]
fn a_reference_the_rig_cannot_follow_is_refused_with_its_time() {
    // Regression: a rig with a shorter stroke ran seed001 with its feedforward quietly frozen.
    let p = LinearAxisParams {
        max_contraction_m: 0.25,
        initial_position_m: 0.12,
        ..LinearAxisParams::default()
    };
    let params = RigParams::LinearAxis(p);
    let scenario = Scenario::builtin(ScenarioName::Seed001);
    let options = SimOptions::default();
    let e = controller_for_scenario("nmpc-hjb", &params, &scenario, &options, None)
        .err()
        .expect("refused")
        .to_string();
    // The first move to 0.29 m crosses the 0.25 m stroke on its way up (it starts at 2 s).
    assert!(e.contains("x_m") && e.contains("t = 2."), "{e}");
}
