//! The flatness feedforward on the nominal plants (plant = model, no disturbance): over the
//! whole built-in scenarios the outputs stay on the reference, so the inverse models invert
//! the plants; and a reference beyond a rig is an error naming the time and the quantity.

use pamkit::cascade::feedforward::run_feedforward;
use pamkit::cascade::reference::Reference;
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::control::drive_inverse::{DriveInverse, SecondFlatOutput};
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::{RigName, RigParams};
use pamkit::Error;
use pamkit_flatness::{Move, MoveList, MoveShape, RestToRest, JET_LEN};

fn options(params: &RigParams, duration_s: f64) -> SimOptions {
    SimOptions {
        duration_s,
        sample_time_s: 1e-3,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: params.simulator().unwrap().default_substeps(1e-3),
        },
    }
}

fn run(name: ScenarioName) -> pamkit::cascade::feedforward::FeedforwardRun {
    let scenario = Scenario::builtin(name);
    let params = RigParams::default_for(scenario.rig);
    run_feedforward(
        &params,
        &scenario,
        &options(&params, scenario.duration_s),
        &mut |_, _| {},
    )
    .unwrap()
    .completed()
    .unwrap()
}

#[test]
fn seed001_feedforward_keeps_the_linear_axis_on_the_reference() {
    let r = run(ScenarioName::Seed001);
    let t = r.summary.tracking;
    // The acceptance figures: 0.1 mm and 0.005 bar.
    assert!(t.position_max_abs_m < 1e-4, "{t:?}");
    assert!(t.mean_pressure_max_abs_bar.unwrap() < 5e-3, "{t:?}");
    assert_eq!(r.summary.samples, 80_001);
    assert_eq!(r.summary.solver.failures, 0);
    // The log carries the reference and the errors.
    for c in [
        "x_ref_m",
        "p_mean_ref_bar",
        "e_x_m",
        "e_p_mean_bar",
        "u_l_v",
    ] {
        assert!(r.log.column(c).is_some(), "{c}");
    }
}

#[test]
fn seed003_feedforward_keeps_the_high_speed_axis_on_the_reference() {
    let r = run(ScenarioName::Seed003);
    let t = r.summary.tracking;
    assert!(t.position_max_abs_m < 1e-4, "{t:?}");
    assert!(t.mean_pressure_max_abs_bar.unwrap() < 5e-3, "{t:?}");
}

#[test]
fn mean_force_references_track_on_the_high_speed_axis() {
    // The mean force at rest in the centre at 4 bar, then 50 N more while the carriage moves
    // (seed 003 section 5.2).
    let hs = pamkit::plant::high_speed_axis::HighSpeedAxisParams::default();
    let at_rest = DriveInverse::high_speed_axis(&hs, SecondFlatOutput::MeanPressure)
        .unwrap()
        .evaluate(&[[0.0; JET_LEN], [4e5, 0.0, 0.0, 0.0, 0.0]])
        .unwrap();
    let f0 = 0.5 * (at_rest.forces_n[0] + at_rest.forces_n[1]);
    let list = MoveList::new(
        vec![0.0, f0],
        vec![
            Move {
                t_s: 0.5,
                duration_s: 1.5,
                targets: vec![0.2, f0],
            },
            Move {
                t_s: 2.5,
                duration_s: 1.5,
                targets: vec![-0.1, f0 + 50.0],
            },
        ],
        MoveShape::Polynomial(RestToRest::new(3).unwrap()),
    )
    .unwrap();
    let scenario = Scenario::new(
        "mean-force",
        RigName::HighSpeedAxis,
        Reference::new(vec!["x_m".into(), "f_mean_n".into()], list).unwrap(),
        4.5,
    );
    let params = RigParams::default_for(RigName::HighSpeedAxis);
    let r = run_feedforward(&params, &scenario, &options(&params, 4.5), &mut |_, _| {})
        .unwrap()
        .completed()
        .unwrap();
    let t = r.summary.tracking;
    assert!(t.position_max_abs_m < 1e-4, "{t:?}");
    assert!(t.mean_force_max_abs_n.unwrap() < 0.5, "{t:?}");
    assert!(t.mean_pressure_max_abs_bar.is_none());
}

#[test]
fn a_move_too_fast_for_the_valves_is_reported_with_time_and_quantity() {
    // The full stroke in 0.15 s needs about 30 m/s^2: more than the pressures can give.
    let list = MoveList::new(
        vec![0.02, 4e5],
        vec![Move {
            t_s: 0.2,
            duration_s: 0.15,
            targets: vec![0.29, 4e5],
        }],
        MoveShape::Polynomial(RestToRest::new(3).unwrap()),
    )
    .unwrap();
    let scenario = Scenario::new(
        "too-fast",
        RigName::LinearAxis,
        Reference::new(vec!["x_m".into(), "p_mean_bar".into()], list).unwrap(),
        1.0,
    );
    let params = RigParams::default_for(RigName::LinearAxis);
    let e =
        run_feedforward(&params, &scenario, &options(&params, 1.0), &mut |_, _| {}).unwrap_err();
    match &e {
        Error::Infeasible { t_s, detail } => {
            assert!(*t_s > 0.2 && *t_s < 0.35, "{e}");
            assert!(detail.contains("beyond its limit"), "{e}");
        }
        other => panic!("expected Infeasible, got {other}"),
    }
}
