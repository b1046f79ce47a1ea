//! Faults in the loop (issue 11): the seed 001 cascade on the mismatch plant survives each
//! fault, logs its handling, and tracks again within twice the fault-free error one second
//! after the fault ends (compared over the same window of a run without the fault).

use pamkit::cascade::closed_loop::{run_closed_loop, ClosedLoopRun};
use pamkit::cascade::controllers::controller_for_scenario;
use pamkit::cascade::faults::{Fault, FaultReport};
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::RigName;
use pamkit::plant::RigParams;
use std::sync::OnceLock;

/// When every fault starts: the carriage rests at 0.02 m from 8 s to 13 s of seed001.
const START_S: f64 = 9.0;

fn run(faults: &[&str]) -> ClosedLoopRun {
    let params = RigParams::default_for(RigName::LinearAxis);
    let mut scenario = Scenario::builtin(ScenarioName::Seed001Mismatch);
    for f in faults {
        scenario.faults.faults.push(Fault::parse(f, 1e-3).unwrap());
    }
    let options = SimOptions {
        duration_s: 14.0,
        sample_time_s: 1e-3,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: 2,
        },
    };
    let mut c = controller_for_scenario("nmpc-hjb", &params, &scenario, &options, None).unwrap();
    run_closed_loop(&params, &scenario, c.as_mut(), &options, &mut |_, _| {}).unwrap()
}

/// Largest |e_x| of `run` over `[from_s, to_s)`.
fn max_error(run: &ClosedLoopRun, from_s: f64, to_s: f64) -> f64 {
    let (t, e) = (
        run.log.column("t_s").unwrap(),
        run.log.column("e_x_m").unwrap(),
    );
    t.iter()
        .zip(&e)
        .filter(|(t, _)| **t >= from_s && **t < to_s)
        .fold(0.0f64, |m, (_, e)| m.max(e.abs()))
}

/// Runs one fault; checks recovery against the fault-free run and returns its report.
fn survives_and_recovers(fault: &str, clean: &ClosedLoopRun) -> (ClosedLoopRun, FaultReport) {
    let r = run(&[fault]);
    let report = r.summary.faults[0].clone();
    let end = report.end_s.unwrap();
    let after = report.max_error_after_m.unwrap();
    let reference = max_error(clean, end + 1.0, end + 2.0);
    println!("{fault}: {report:?}; fault-free {reference}");
    assert!(
        after <= 2.0 * reference,
        "{fault}: {after} m after vs {reference} m"
    );
    (r, report)
}

/// The fault-free run, shared by the tests.
fn clean() -> &'static ClosedLoopRun {
    static CLEAN: OnceLock<ClosedLoopRun> = OnceLock::new();
    CLEAN.get_or_init(|| {
        let r = run(&[]);
        assert!(r.summary.faults.is_empty());
        r
    })
}

#[test]
fn dropout_holds_the_valves_for_every_nan_sample_and_recovers() {
    let (_, report) = survives_and_recovers("dropout@9:0.05", clean());
    assert_eq!(report.failed_steps, 50);
}

#[test]
fn a_position_spike_barely_moves_the_carriage() {
    let (_, report) = survives_and_recovers("spike@9", clean());
    assert!(report.max_error_during_m < 1e-3);
}

#[test]
fn stuck_valves_are_frozen_in_the_log_and_the_loop_recovers() {
    let (r, _) = survives_and_recovers("valve-stuck@9:0.1", clean());
    let (t, u) = (r.log.column("t_s").unwrap(), r.log.column("u_l_v").unwrap());
    let held: Vec<f64> = (0..t.len())
        .filter(|&k| t[k] >= START_S && t[k] < START_S + 0.1)
        .map(|k| u[k])
        .collect();
    assert_eq!(held.len(), 100);
    assert!(held.iter().all(|v| *v == held[0]));
}

#[test]
fn a_supply_drop_is_survived() {
    survives_and_recovers("supply-drop@9:2", clean());
}

#[test]
fn a_doubled_carriage_mass_is_survived() {
    survives_and_recovers("mass@9:2", clean());
}

#[test]
fn solver_failures_fall_back_to_the_shifted_solution() {
    // 100 ms = 20 outer solves, every one a fallback.
    let (_, report) = survives_and_recovers("solver-fail@9:0.1", clean());
    assert_eq!(report.fallbacks, 20);
}

#[test]
fn solver_overruns_apply_the_planned_input() {
    let (r, report) = survives_and_recovers("solver-overrun@9:0.1", clean());
    assert_eq!(report.fallbacks, 20);
    assert_eq!(r.summary.solver.failures, 20);
}
