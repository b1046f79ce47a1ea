//! Seed 003's cascades in closed loop on the nominal high-speed axis: the control Lyapunov
//! function of eq. 19 along the run, the adaptive estimate of eq. 17 against a known constant
//! disturbance, and the pressure and force cascades against each other.

use pamkit::cascade::closed_loop::{run_closed_loop, ClosedLoopRun};
use pamkit::cascade::controllers::controller_for;
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::control::adaptive_backstepping::OuterGains;
use pamkit::control::seed003_cascade::{InnerLoop, Seed003Cascade};
use pamkit::plant::high_speed_axis::HighSpeedAxisParams;
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::RigParams;
use pamkit_flatness::JET_LEN;

/// The injected disturbance force on the carriage, N (in `+z`).
const DISTURBANCE_N: f64 = 20.0;

fn run(controller: &str, disturbance_n: f64, duration_s: f64) -> (ClosedLoopRun, Scenario) {
    let mut p = HighSpeedAxisParams::default();
    p.disturbance.constant = disturbance_n;
    let params = RigParams::HighSpeedAxis(p);
    let scenario = Scenario::builtin(ScenarioName::Seed003);
    let options = SimOptions {
        duration_s,
        sample_time_s: 1e-3,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: 4,
        },
    };
    let mut c = controller_for(controller, &params, 1e-3).unwrap();
    let run = run_closed_loop(&params, &scenario, c.as_mut(), &options, &mut |_, _| {}).unwrap();
    (run, scenario)
}

/// `V_1` of eq. 19 per sample, from the log: `e_1`, `e_2 = c_1 e_1 + c_2 e_1^3 + e_1'` and
/// `F_U - F_U^` with `F_U = -d` (the plant's `m z'' = ... + d` is the seed's `... - F_U`).
fn lyapunov(run: &ClosedLoopRun, scenario: &Scenario, f_u: f64) -> (Vec<f64>, Vec<f64>) {
    let g = OuterGains::adaptive(HighSpeedAxisParams::default().reduced_mass_kg());
    let col = |n: &str| run.log.column(n).unwrap();
    let (t, e1, v, d_hat) = (col("t_s"), col("e_z_m"), col("v_mps"), col("d_hat_n"));
    let mut y = [[0.0; JET_LEN]; 2];
    let v1 = (0..t.len())
        .map(|k| {
            scenario.reference.sample_si(t[k], &mut y);
            let e2 = g.c1 * e1[k] + g.c2 * e1[k].powi(3) + (y[0][1] - v[k]);
            0.5 * (e1[k] * e1[k] + e2 * e2) + (f_u - d_hat[k]).powi(2) / (2.0 * g.gamma)
        })
        .collect();
    (t, v1)
}

/// Largest per-sample increase of `V_1` over `[from_s, to_s)`, relative to `V_1` there.
fn largest_relative_rise(t: &[f64], v1: &[f64], from_s: f64, to_s: f64) -> f64 {
    (1..t.len())
        .filter(|&k| t[k - 1] >= from_s && t[k] < to_s)
        .map(|k| (v1[k] - v1[k - 1]) / v1[k - 1])
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn lyapunov_function_falls_at_rest_and_barely_rises_along_moves() {
    let (run, scenario) = run("adaptive-backstepping-aspi", DISTURBANCE_N, 18.0);
    let (t, v1) = lyapunov(&run, &scenario, -DISTURBANCE_N);
    // At rest before the first move (1 s) the cascade is the designed error system with a
    // constant F_U: V_1 falls at every sample, by a million from its start.
    let rise = largest_relative_rise(&t, &v1, 0.0, 1.0);
    assert!(rise < 0.0, "V_1 rose by {rise:e} of itself in one sample");
    let k = t.iter().position(|&tk| tk >= 1.0).unwrap();
    assert!(v1[k] < 1e-6 * v1[0], "{} vs {}", v1[k], v1[0]);
    // Along the moves the sampled inputs, the pressure loops' lag (eq. 24 is not exact) and
    // the estimate's Euler step perturb eq. 19: V_1 may rise, but by no more than 1e-5 of
    // its initial value in any sample (the run gives 2e-6).
    let worst = (1..t.len())
        .map(|k| v1[k] - v1[k - 1])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(worst <= 1e-5 * v1[0], "{worst:e} against {:e}", v1[0]);
}

#[test]
fn estimate_converges_to_an_injected_constant_disturbance() {
    let (adaptive, _) = run("adaptive-backstepping-aspi", DISTURBANCE_N, 18.0);
    let t = adaptive.log.column("t_s").unwrap();
    let d_hat = adaptive.log.column("d_hat_n").unwrap();
    // F_U = -d (seed 003 eq. 1 writes the disturbance as a force against the motion).
    let at = |s: f64| d_hat[t.iter().position(|&tk| tk >= s).unwrap()];
    // At 1 s the carriage moves; the moving loop's discretisation perturbs the estimate by
    // about 1 mN (5e-5 of the force).
    assert!((at(1.0) + DISTURBANCE_N).abs() < 2e-3, "{}", at(1.0));
    assert!(
        (d_hat[d_hat.len() - 1] + DISTURBANCE_N).abs() < 1e-2,
        "{}",
        d_hat[d_hat.len() - 1]
    );
    // Without the estimate the same disturbance leaves a position error at rest.
    let (fixed, _) = run("backstepping-aspi", DISTURBANCE_N, 1.0);
    let e = fixed.log.column("e_z_m").unwrap();
    assert!(e[e.len() - 1].abs() > 1e-3, "{}", e[e.len() - 1]);
}

#[test]
fn pressure_and_force_cascades_agree_on_the_nominal_plant() {
    let (pressure, _) = run("adaptive-backstepping-aspi", 0.0, 18.0);
    let (force, _) = run("adaptive-backstepping-force", 0.0, 18.0);
    let max_abs = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let (ep, ef) = (
        pressure.log.column("e_z_m").unwrap(),
        force.log.column("e_z_m").unwrap(),
    );
    let gap: Vec<f64> = ep.iter().zip(&ef).map(|(a, b)| a - b).collect();
    let tracking = max_abs(&ep).max(max_abs(&ef));
    assert!(tracking < 20e-6, "{tracking}");
    assert!(max_abs(&gap) <= tracking, "{} > {tracking}", max_abs(&gap));
}

#[test]
fn aspi_compensation_removes_the_hysteresis_error() {
    let (with, _) = run("backstepping-aspi", 0.0, 18.0);
    let (without, _) = run("backstepping", 0.0, 18.0);
    let max_abs = |r: &ClosedLoopRun| {
        r.log
            .column("e_z_m")
            .unwrap()
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()))
    };
    // The ASPI loop of the nominal rig is 20 N wide; the outer loop's stiffness
    // m (c_1 c_3 + 1) = 8.5 kN/m turns half of it into about 1 mm.
    assert!(max_abs(&with) < 20e-6, "{}", max_abs(&with));
    assert!(max_abs(&without) > 0.3e-3, "{}", max_abs(&without));
}

/// ASPI compensation (eq. 15): the inverse's pressures, put into the plant model with its own
/// hysteresis memory driven along the same path, give back the requested force to 1e-9 N,
/// also with the mismatch plant's asymmetric (shift-operator) hysteresis.
#[test]
fn aspi_model_then_inverse_returns_the_force() {
    use pamkit::cascade::seed003_mismatch::mismatch_plant;
    use pamkit::control::drive_inverse::{DriveInverse, SecondFlatOutput};
    use pamkit::plant::model::ContinuousModel;
    use pamkit_flatness::{FlatPoint, FlatSystem};
    for params in [
        HighSpeedAxisParams::default(),
        mismatch_plant(&HighSpeedAxisParams::default()),
    ] {
        let mut plant = params.build().unwrap();
        let mut inverse =
            DriveInverse::high_speed_axis(&params, SecondFlatOutput::MeanPressure).unwrap();
        let lever = plant.sides.map(|s| s.muscles * s.contraction_gain);
        let (mut worst, mut hysteresis) = (0.0f64, 0.0f64);
        for k in 0..3000 {
            let t = k as f64 * 1e-3;
            // Reversals of decreasing amplitude: plays and shifts switch branches.
            let w = std::f64::consts::PI;
            let amp = 0.3 * (-t / 2.0).exp();
            let y = [
                [
                    amp * (w * t).sin(),
                    amp * w * (w * t).cos(),
                    -amp * w * w * (w * t).sin(),
                    0.0,
                    0.0,
                ],
                [4e5, 0.0, 0.0, 0.0, 0.0],
            ];
            let p = inverse.pressures(&y).unwrap();
            let x = nalgebra::SVector::from([y[0][0], y[0][1], p[0], p[1]]);
            let produced = lever[0] * plant.side_force(0, &x) + lever[1] * plant.side_force(1, &x);
            let required = plant.inertia * y[0][2] + plant.friction.force(y[0][1]);
            worst = worst.max((produced - required).abs());
            let dl = plant.sides[0].contraction(x[0]);
            hysteresis = hysteresis.max(plant.hysteresis_force::<f64>(0, dl).abs());
            plant.commit(&x);
            FlatSystem::<2, 4, 2>::commit(
                &mut inverse,
                &FlatPoint {
                    state: [x[0], x[1], p[0], p[1]],
                    state_rate: [0.0; 4],
                    input: [0.0; 2],
                },
            );
        }
        assert!(worst < 1e-9, "force returned to {worst:e} N");
        // ... where the hysteresis force itself reaches several newtons.
        assert!(hysteresis > 5.0, "{hysteresis}");
    }
}

/// Issue 10's targets on the mismatch plant: variant a) within 2 mm during the moves and
/// below 0.2 mm at rest, and the ordering a) < b) < c) of Fig. 5.
#[test]
fn mismatch_targets_and_the_fig5_ordering_hold() {
    use pamkit::cascade::phase_compare::phase_metrics;
    let params = RigParams::HighSpeedAxis(HighSpeedAxisParams::default());
    let scenario = Scenario::builtin(ScenarioName::Seed003Mismatch);
    let options = SimOptions {
        duration_s: scenario.duration_s,
        sample_time_s: 1e-3,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: 4,
        },
    };
    let mut hf_rms_v = f64::NAN;
    let mut metrics = |name: &str| {
        let mut c = controller_for(name, &params, 1e-3).unwrap();
        let r = run_closed_loop(&params, &scenario, c.as_mut(), &options, &mut |_, _| {}).unwrap();
        if name == "adaptive-backstepping-aspi" {
            hf_rms_v = r.summary.effort.as_ref().unwrap().worst.input_hf_rms;
        }
        phase_metrics(&r, &scenario.reference)
    };
    let (a, b, c) = (
        metrics("adaptive-backstepping-aspi"),
        metrics("backstepping-aspi"),
        metrics("backstepping"),
    );
    // The pressure estimate halves the valve noise of the cascade on the measured pressures
    // (0.64 V; 0.34 V measured, issue 16).
    assert!(hf_rms_v < 0.45, "valve HF RMS {hf_rms_v} V");
    // The same cascade on the measured pressures, as the seed: at least 1.5x the noise.
    let mut seed = Seed003Cascade::new(
        "adaptive-backstepping-aspi",
        &HighSpeedAxisParams::default(),
        InnerLoop::Pressure,
        true,
        true,
        1e-3,
    )
    .unwrap()
    .on_measured_pressures();
    let raw = run_closed_loop(&params, &scenario, &mut seed, &options, &mut |_, _| {}).unwrap();
    let raw_hf = raw.summary.effort.as_ref().unwrap().worst.input_hf_rms;
    assert!(raw_hf > 1.5 * hf_rms_v, "{raw_hf} V against {hf_rms_v} V");
    println!("a {a:?}\nb {b:?}\nc {c:?}");
    assert!(a.max_error_moving_m <= 2e-3, "{a:?}");
    assert!(a.steady_state_error_m < 0.2e-3, "{a:?}");
    assert!(a.max_error_moving_m < b.max_error_moving_m);
    assert!(b.max_error_moving_m < c.max_error_moving_m);
    assert!(a.steady_state_error_m < b.steady_state_error_m);
    assert!(b.steady_state_error_m < c.steady_state_error_m);
}
