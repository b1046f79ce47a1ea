//! The chain experiment -> logs -> whole-rig fit -> cascade on a hidden linear axis whose
//! parameters differ from the embedded default by 10-30 % (`common/hidden_rig.rs`): the
//! identified parameters against the truth (issue 29's targets), the cascade designed on them
//! run on the hidden plant, and the fit's refusals of logs that cannot determine a parameter.

#[path = "common/hidden_rig.rs"]
mod hidden_rig;

use hidden_rig::hidden_rig;
use pamkit::api::scenario_run::run_scenario;
use pamkit::cascade::summary::SimSummary;
use pamkit::control::tunable::Tuning;
use pamkit::identify::{
    fit_linear_axis, DynamicExperiment, DynamicLog, RigFit, RigFitSettings, StaticExperiment,
    StaticLog,
};
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit::plant::muscle::{Muscle, P_ATM_PA};
use pamkit::{RigParams, Scenario, ScenarioName, SimOptions};

/// The two experiments of issue 29 on `truth` (static sweep, 120 s dynamic), seeded `seed`.
fn experiments(truth: &LinearAxisParams, seed: u64) -> (DynamicLog, StaticLog) {
    let dynamic = DynamicExperiment {
        seed,
        ..DynamicExperiment::default()
    }
    .run(truth, &mut |_, _| {})
    .unwrap();
    let stat = StaticExperiment {
        seed,
        ..StaticExperiment::default()
    }
    .run(truth)
    .unwrap();
    (
        DynamicLog::from_log("dynamic", &dynamic.log).unwrap(),
        StaticLog::from_log("static", &stat).unwrap(),
    )
}

fn identify(truth: &LinearAxisParams) -> RigFit {
    let (dynamic, stat) = experiments(truth, 1);
    fit_linear_axis(
        &LinearAxisParams::default(),
        &[dynamic],
        Some(&stat),
        &RigFitSettings::default(),
    )
    .unwrap()
}

fn relative(identified: f64, truth: f64) -> f64 {
    (identified - truth).abs() / truth.abs()
}

/// The largest force error over the workspace (contractions 0.02-0.29 m, 0-6 bar gauge) as a
/// share of the true force's range there.
fn force_error_share(truth: &MuscleParamsPair) -> f64 {
    let (t, i) = (
        Muscle::new(truth.0.clone()).unwrap(),
        Muscle::new(truth.1.clone()).unwrap(),
    );
    let (mut worst, mut top) = (0.0f64, 0.0f64);
    for a in 0..=27 {
        for b in 0..=24 {
            let dl = 0.02 + 0.01 * a as f64;
            let p = P_ATM_PA + 0.25e5 * b as f64;
            let (ft, fi): (f64, f64) = (t.force(dl, p), i.force(dl, p));
            worst = worst.max((ft - fi).abs());
            top = top.max(ft);
        }
    }
    worst / top
}

type MuscleParamsPair = (
    pamkit::plant::muscle::MuscleParams,
    pamkit::plant::muscle::MuscleParams,
);

#[test]
fn the_chain_recovers_a_hidden_rig_within_the_issues_targets() {
    let truth = hidden_rig();
    let fit = identify(&truth);
    let id = &fit.params;
    // Issue 29's targets; the critical ratio and the Coulomb level are not targets, their
    // bounds are what the logs give (measured: 3.5 % and 6 %).
    for (name, identified, true_value, bound) in [
        ("mass", id.carriage_mass_kg, truth.carriage_mass_kg, 0.05),
        (
            "exponent",
            id.gas.polytropic_exponent,
            truth.gas.polytropic_exponent,
            0.03,
        ),
        (
            "valve flow",
            id.valve.nominal_flow_l_per_min,
            truth.valve.nominal_flow_l_per_min,
            0.05,
        ),
        ("viscous", id.friction.viscous, truth.friction.viscous, 0.2),
        (
            "critical ratio",
            id.valve.critical_pressure_ratio,
            truth.valve.critical_pressure_ratio,
            0.1,
        ),
        ("coulomb", id.friction.coulomb, truth.friction.coulomb, 0.2),
    ] {
        let r = relative(identified, true_value);
        assert!(r < bound, "{name}: {identified} against {true_value} ({r})");
    }
    let share = force_error_share(&(truth.muscle.clone(), id.muscle.clone()));
    assert!(share < 0.03, "force error {share}");
    // The volume within 1 % over the workspace.
    let (vt, vi) = (
        Muscle::new(truth.muscle.clone()).unwrap(),
        Muscle::new(id.muscle.clone()).unwrap(),
    );
    for dl in [0.02, 0.1, 0.2, 0.29] {
        for p in [1e5, 4e5, 7e5] {
            let (a, b): (f64, f64) = (vt.volume(dl, p), vi.volume(dl, p));
            assert!(
                relative(b, a) < 0.01,
                "volume at {dl} m, {p} Pa: {b} against {a}"
            );
        }
    }
    let v = &fit.report.validation[0];
    assert_eq!(v.samples, 30_000);
    for (what, f) in [
        ("x", v.x_fit_percent),
        ("p_l", v.p_l_fit_percent),
        ("p_r", v.p_r_fit_percent),
    ] {
        assert!(f >= 95.0, "free run {what}: {f} %");
    }
    // The kept parameters are the base's, untouched.
    let base = LinearAxisParams::default();
    assert_eq!(id.max_contraction_m, base.max_contraction_m);
    assert_eq!(id.valve.supply_pa, base.valve.supply_pa);
    assert_eq!(
        id.friction.smoothing_velocity,
        base.friction.smoothing_velocity
    );
    assert!(fit
        .report
        .kept_from_base
        .iter()
        .any(|k| k.name == "max_contraction_m"));
}

fn cascade_on(model: &LinearAxisParams, plant: &LinearAxisParams) -> SimSummary {
    let scenario = Scenario::builtin(ScenarioName::Seed001Mismatch);
    let run = run_scenario(
        (
            &RigParams::LinearAxis(model.clone()),
            Some(&RigParams::LinearAxis(plant.clone())),
        ),
        &scenario,
        ("nmpc-hjb", &Tuning::default()),
        &SimOptions {
            duration_s: scenario.duration_s,
            ..SimOptions::default()
        },
        None,
        None,
        &mut |_, _| {},
    )
    .unwrap()
    .completed()
    .unwrap();
    run.summary
}

#[test]
fn the_cascade_designed_on_the_identified_rig_holds_its_figures_on_the_hidden_rig() {
    let truth = hidden_rig();
    let fit = identify(&truth);
    let on_truth = cascade_on(&truth, &truth);
    let on_identified = cascade_on(&fit.params, &truth);
    let moving = |s: &SimSummary| s.phases.as_ref().unwrap().max_error_moving_m;
    let (t, i) = (moving(&on_truth), moving(&on_identified));
    assert!(i <= 1.25 * t, "identified {i} m against true {t} m");
    assert!(i <= 1e-3, "{i} m");
    let effort = on_identified.effort.as_ref().unwrap().worst;
    assert!(effort.input_hf_rms <= 0.1, "{}", effort.input_hf_rms);
    assert_eq!(effort.saturated_fraction, Some(0.0));
}

#[test]
fn without_a_static_log_the_mass_is_asked_for_and_with_it_the_force_scale_is_fitted() {
    let truth = hidden_rig();
    let (dynamic, _) = experiments(&truth, 2);
    let base = LinearAxisParams {
        muscle: truth.muscle.clone(),
        ..LinearAxisParams::default()
    };
    let e = fit_linear_axis(
        &base,
        std::slice::from_ref(&dynamic),
        None,
        &RigFitSettings::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("cannot be told apart") && e.contains("--static") && e.contains("--mass-kg"),
        "{e}"
    );
    // The base's force is the truth's shape at 1/1.12 of its scale: the fit finds the scale.
    let weaker = LinearAxisParams {
        muscle: pamkit::plant::muscle::MuscleParams {
            force_n: truth.muscle.force_n.scale(1.0 / 1.12),
            ..truth.muscle.clone()
        },
        ..base
    };
    let fit = fit_linear_axis(
        &weaker,
        &[dynamic],
        None,
        &RigFitSettings {
            mass_kg: Some(truth.carriage_mass_kg),
            ..RigFitSettings::default()
        },
    )
    .unwrap();
    let scale = fit
        .report
        .parameters
        .iter()
        .find(|p| p.name == "muscle_force_scale")
        .unwrap();
    assert!(relative(scale.value, 1.12) < 0.03, "{}", scale.value);
    assert_eq!(fit.params.carriage_mass_kg, truth.carriage_mass_kg);
    assert!(relative(fit.params.friction.viscous, truth.friction.viscous) < 0.2);
    assert!(fit
        .report
        .warnings
        .iter()
        .any(|w| w.contains("volume assumed")));
    assert!(fit
        .report
        .kept_from_base
        .iter()
        .any(|k| k.name == "muscle.volume_m3"));
}

/// A dynamic log of the default rig, `seconds` long, changed by `edit`.
fn default_log(seconds: f64, edit: impl FnOnce(&mut DynamicExperiment)) -> DynamicLog {
    let mut experiment = DynamicExperiment {
        duration_s: seconds,
        ..DynamicExperiment::default()
    };
    edit(&mut experiment);
    let run = experiment
        .run(&LinearAxisParams::default(), &mut |_, _| {})
        .unwrap();
    DynamicLog::from_log("dynamic", &run.log).unwrap()
}

fn fit_error(dynamic: DynamicLog) -> String {
    let stat = StaticLog::from_log(
        "static",
        &StaticExperiment::default()
            .run(&LinearAxisParams::default())
            .unwrap(),
    )
    .unwrap();
    fit_linear_axis(
        &LinearAxisParams::default(),
        &[dynamic],
        Some(&stat),
        &RigFitSettings::default(),
    )
    .unwrap_err()
    .to_string()
}

#[test]
fn a_log_that_does_not_excite_a_parameter_is_refused_naming_it() {
    // No differential steps, no dither, one mean pressure: the carriage stays at the centre.
    let still = default_log(20.0, |e| {
        e.differential_bar = 0.0;
        e.dither_v = 0.0;
        e.mean_pressure_bar = (4.0, 4.0);
    });
    let e = fit_error(still);
    assert!(
        e.contains("carriage mass") && e.contains("no acceleration above 0.1 m/s^2"),
        "{e}"
    );
    // The dither alone moves the carriage by a few mm: too little to separate the exponent
    // from the valve flow, which are named with their standard errors.
    let dither_only = default_log(20.0, |e| e.differential_bar = 0.0);
    let e = fit_error(dither_only);
    assert!(
        e.contains("gas.polytropic_exponent: standard error") && e.contains("--allow-uncertain"),
        "{e}"
    );
    // The valves held closed: nothing about their flow.
    let mut closed = default_log(20.0, |_| {});
    closed.u_v = [vec![5.0; closed.len()], vec![5.0; closed.len()]];
    let e = fit_error(closed);
    assert!(
        e.contains("valve flow") && e.contains("excite the valve commands"),
        "{e}"
    );
    // Too short once a quarter is held out.
    let e = fit_error(default_log(6.0, |_| {}));
    assert!(e.contains("at least 5 s"), "{e}");
}

#[test]
fn a_friction_near_zero_is_written_as_zero_not_refused() {
    // Regression: a Coulomb level fitted slightly negative was clamped to zero with a warning,
    // and then refused because its standard error exceeds 20 % of a value near zero.
    let mut truth = hidden_rig();
    truth.friction.coulomb = 0.0;
    let fit = identify(&truth);
    assert!(
        fit.params.friction.coulomb < 0.3,
        "{}",
        fit.params.friction.coulomb
    );
    assert!(relative(fit.params.carriage_mass_kg, truth.carriage_mass_kg) < 0.05);
}

#[test]
fn logs_that_do_not_fit_the_rig_are_refused_naming_the_line() {
    let (dynamic, stat) = experiments(&LinearAxisParams::default(), 3);
    let fit = |d: DynamicLog, settings: RigFitSettings| {
        fit_linear_axis(&LinearAxisParams::default(), &[d], Some(&stat), &settings)
            .unwrap_err()
            .to_string()
    };
    // A gauge log read where the muscle vents to the atmosphere.
    let mut gauge = dynamic.clone();
    gauge.p_pa[0][100] = 0.02e5;
    let e = fit(gauge, RigFitSettings::default());
    assert!(
        e.contains("gauge pressure") && e.contains("line 102"),
        "{e}"
    );
    let mut outside = dynamic.clone();
    outside.x_m[500] = 0.5;
    let e = fit(outside, RigFitSettings::default());
    assert!(
        e.contains("line 502") && e.contains("max_contraction_m"),
        "{e}"
    );
    let mut command = dynamic.clone();
    command.u_v[1][7] = 12.0;
    let e = fit(command, RigFitSettings::default());
    assert!(e.contains("u_r_v = 12 V") && e.contains("line 9"), "{e}");
    // A held-out part too short for the free run's filter.
    let e = fit(
        dynamic,
        RigFitSettings {
            validation_fraction: 1e-5,
            ..RigFitSettings::default()
        },
    );
    assert!(
        e.contains("validation_fraction") && e.contains("fewer than its 21"),
        "{e}"
    );
}
