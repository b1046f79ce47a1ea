//! The per-sample NMPC path allocates nothing: a counting global allocator watches a run of
//! solves (moving targets, active penalties, line-search backtracks, a NaN fallback) after
//! setup, for the Newton-Raphson NMPC and the constrained QP variant's active-set back ends,
//! dense box and Riccati (active bounds, working-set changes; infeasible QPs from
//! contradictory runtime bounds are not possible there, so a NaN fallback and the reset after
//! repeated failures stand in).
//! Allocations are counted per thread, so the tests may run in parallel.

use nalgebra::SVector;
use pamkit::cascade::outer_loop::schedule_target;
use pamkit::cascade::setpoints::Schedule;
use pamkit::control::linear_axis_nmpc::{
    linear_axis_nmpc, linear_axis_qp_nmpc, outer_loop_qp_settings, outer_loop_settings,
    pressure_bounds,
};
use pamkit::plant::integrate::{advance_fixed, FixedMethod};
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit::plant::ContinuousModel;
use pamkit_nmpc::{QpBackendKind, QpMode};
mod common;

use common::alloc::{allocations, Counting};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn solves_allocate_nothing() {
    let params = LinearAxisParams::default();
    let bounds = pressure_bounds(&params);
    let schedule = Schedule::seed001_experiment();
    for horizon in [15, 60] {
        let mut settings = outer_loop_settings(&params, horizon);
        settings.iterations = 3;
        settings.time_limit_s = Some(1.0);
        // Penalty bounds of 3-5 bar, inside what the experiment's moves ask for, so that the
        // penalty path runs (the target's own bounds stay the rig's 1-7 bar).
        settings.input_lower = [3e5; 2];
        settings.input_upper = [5e5; 2];
        let mut nmpc = linear_axis_nmpc(&params, settings, 0.155, 4e5).unwrap();
        let mut x = SVector::from([0.155, 0.0]);
        let mut p = [4e5];
        let before = allocations();
        let mut statuses = 0u32;
        let (mut penalised, mut backtracked) = (0u32, 0u32);
        for k in 0..3000 {
            let t = k as f64 * 5e-3;
            // Every 500th sample is a bad measurement.
            let measured = if k % 500 == 250 {
                SVector::from([f64::NAN, 0.0])
            } else {
                x
            };
            let target = schedule_target(&nmpc, &schedule, t, &mut p, bounds);
            let (_, info) = nmpc.solve(&measured, &target).unwrap();
            statuses += u32::from(info.status.is_fallback());
            penalised += u32::from(info.active_penalties > 0);
            backtracked += u32::from(info.trials > 1);
            x = nmpc.predicted_states()[1];
            if !x.iter().all(|v| v.is_finite()) {
                x = SVector::from([schedule.at(t).x_m, 0.0]);
            }
        }
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "M = {horizon}: {} allocations in 3000 solves",
            after - before
        );
        assert!(
            statuses >= 6,
            "the NaN samples must have gone through the fallback"
        );
        assert!(
            penalised > 0 && backtracked > 0,
            "M = {horizon}: penalised {penalised}, backtracked {backtracked} solves"
        );
    }
}

#[test]
fn active_set_qp_solves_allocate_nothing() {
    let params = LinearAxisParams::default();
    let bounds = pressure_bounds(&params);
    // The saturating move of nmpc_qp_linear_axis.rs (bounds active, working-set changes),
    // then the seed 001 experiment; RTI and SQP.
    let saturating = pamkit::cascade::setpoints::Schedule::new(vec![
        pamkit::cascade::setpoints::Move {
            t_s: 0.0,
            duration_s: 0.0,
            x_m: 0.155,
            p_mean_pa: 4e5,
        },
        pamkit::cascade::setpoints::Move {
            t_s: 0.1,
            duration_s: 1.5,
            x_m: 0.03,
            p_mean_pa: 6.5e5,
        },
    ])
    .unwrap();
    let plant = pamkit::control::linear_axis_nmpc::LinearAxisMechanics::new(&params).unwrap();
    let cases = [
        (saturating.clone(), QpMode::Rti, true),
        (Schedule::seed001_experiment(), QpMode::Rti, false),
        (
            saturating,
            QpMode::Sqp {
                iterations: 3,
                tolerance: 1e-9,
            },
            true,
        ),
    ];
    // The dense box back end; Riccati with compile-time stage sizes, and with rate weights
    // (augmented stages of run-time size); horizons 15 and 60.
    let backends = [
        (QpBackendKind::Box, false, 15),
        (QpBackendKind::Riccati, false, 15),
        (QpBackendKind::Riccati, true, 15),
        (QpBackendKind::Riccati, false, 60),
    ];
    for ((schedule, mode, saturates), (backend, rates, horizon)) in backends
        .iter()
        .flat_map(|b| cases.iter().map(move |c| (c.clone(), *b)))
    {
        let mut settings = outer_loop_settings(&params, horizon);
        settings.time_limit_s = Some(1.0);
        let newton = linear_axis_nmpc(&params, settings.clone(), 0.155, 4e5).unwrap();
        let mut q = outer_loop_qp_settings(backend);
        if rates {
            q.rate_weights = vec![1e-5, 1e-5];
        }
        q.mode = mode;
        q.failures_before_reset = 2;
        let mut qp = linear_axis_qp_nmpc(&params, settings, q, 0.155, 4e5).unwrap();
        let mut x = SVector::from([0.155, 0.0]);
        let mut p = [4e5];
        let (mut active, mut fallbacks) = (0usize, 0u32);
        let before = allocations();
        for k in 0..1200 {
            let t = k as f64 * 5e-3;
            // Two bad measurements in a row every 400 samples: fallback, then reset.
            let measured = if k % 400 == 250 || k % 400 == 251 {
                SVector::from([f64::NAN, 0.0])
            } else {
                x
            };
            let target = schedule_target(&newton, &schedule, t, &mut p, bounds);
            let (u, info) = qp.solve(&measured, &target).unwrap();
            fallbacks += u32::from(info.status.is_fallback());
            active += qp.last_qp().active_bounds;
            let mut f = |_t: f64, s: &SVector<f64, 2>| plant.derivative(s, &u, 0.0);
            x = advance_fixed(FixedMethod::Rk4, &mut f, t, &x, 5e-3, 5);
        }
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "{backend:?} (rates {rates}, M = {horizon}) {mode:?}: {} allocations",
            after - before
        );
        assert!(
            fallbacks >= 6 && qp.resets() >= 3,
            "{backend:?} {mode:?}: {fallbacks} fallbacks"
        );
        if saturates {
            assert!(
                active > 1000,
                "{backend:?} {mode:?}: only {active} active bounds"
            );
        }
    }
}
