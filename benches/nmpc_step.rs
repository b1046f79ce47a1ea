//! `cargo bench --bench nmpc_step`: one NMPC sample (one Newton-Raphson iteration with its
//! Armijo test and the shift) in the middle of a move of the seed 001 experiment.
//!
//! - `nmpc_step/newton-raphson/M` for the outer loop of the linear axis (n = 2, m = 2), with
//!   M in {15, 30, 60, 120}: the cost should grow linearly in M;
//! - `nmpc_step/newton-raphson-4-state/15`: the axis with its pressure states and the valve
//!   commands as inputs (n = 4, m = 2), 1 ms steps, towards a reachable state;
//! - `nmpc_step/open-panoc/M`: the same outer-loop problem solved by OpEn PANOC (same merit,
//!   box instead of penalty, same warm start), tolerance 1e-6 on its fixed-point residual;
//! - `nmpc_step/qp-box/M`, `nmpc_step/qp-clarabel/M`, `nmpc_step/qp-riccati/M` and
//!   `nmpc_step/qp-clarabel-sparse/M`: the constrained Gauss-Newton QP variant (one RTI
//!   sample: linearisation, QP condensed or stage-wise, solve, step, shift) with the same
//!   pressure box as hard bounds, from the same warm start (copied in before each sample,
//!   which also clears the active-set solvers' working sets: a cold working set, the all-free
//!   start); Clarabel with the default tuning (`ClarabelTuning::default`, one solver built at
//!   setup and updated in place);
//! - `nmpc_step/<qp variant>-4-state/M`: the same four back ends on the 4-state model
//!   (pressures as states, valve commands in [0, 10] V as hard bounds, 1 ms steps), M in
//!   {15, 30, 60, 120}.

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion};
use nalgebra::SVector;
use pamkit::cascade::outer_loop::{schedule_target, OpenOuterSolver};
use pamkit::cascade::setpoints::Schedule;
use pamkit::control::linear_axis_nmpc::{
    linear_axis_nmpc, linear_axis_qp_nmpc, outer_loop_qp_settings, outer_loop_settings,
    pressure_bounds, LinearAxisNmpc,
};
use pamkit::control::open_peer::OpenPeerSettings;
use pamkit::control::plant_dynamics::PlantDynamics;
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit_nmpc::{Euler, Nmpc, NmpcSettings, QpBackendKind, QpNmpc, Target};
use std::hint::black_box;

/// Runs the loop (plant = model) for `warm` samples and returns the controller, the state and
/// the time there; 2.6 s is in the middle of the first 0.155 -> 0.29 m move.
fn warmed(
    params: &LinearAxisParams,
    horizon: usize,
    warm: usize,
) -> (LinearAxisNmpc, SVector<f64, 2>, f64) {
    let schedule = Schedule::seed001_experiment();
    let bounds = pressure_bounds(params);
    let mut nmpc =
        linear_axis_nmpc(params, outer_loop_settings(params, horizon), 0.155, 4e5).unwrap();
    let mut x = SVector::from([0.155, 0.0]);
    for k in 0..warm {
        let mut p = [0.0];
        let target = schedule_target(&nmpc, &schedule, k as f64 * 5e-3, &mut p, bounds);
        nmpc.solve(&x, &target).unwrap();
        x = nmpc.predicted_states()[1];
    }
    (nmpc, x, warm as f64 * 5e-3)
}

fn nmpc_step(c: &mut Criterion) {
    let params = LinearAxisParams::default();
    let schedule = Schedule::seed001_experiment();
    let bounds = pressure_bounds(&params);
    let mut group = c.benchmark_group("nmpc_step");
    for horizon in [15usize, 30, 60, 120] {
        let (nmpc, x, t) = warmed(&params, horizon, 520);
        let mut p = [0.0];
        let target = schedule_target(&nmpc, &schedule, t, &mut p, bounds);
        group.bench_with_input(
            BenchmarkId::new("newton-raphson", horizon),
            &horizon,
            |b, _| {
                b.iter_batched_ref(
                    || nmpc.clone(),
                    |n| black_box(n.solve(black_box(&x), &target).unwrap()),
                    BatchSize::SmallInput,
                )
            },
        );
        for backend in QpBackendKind::ALL {
            let name = backend.variant_name();
            let mut qp = linear_axis_qp_nmpc(
                &params,
                outer_loop_settings(&params, horizon),
                outer_loop_qp_settings(backend),
                x[0],
                target.outputs[0],
            )
            .unwrap();
            let warm = nmpc.sequence().to_vec();
            let previous = warm[0];
            group.bench_with_input(BenchmarkId::new(name, horizon), &horizon, |b, _| {
                b.iter(|| {
                    qp.set_sequence(&warm, previous);
                    black_box(qp.solve(black_box(&x), &target).unwrap())
                })
            });
        }
        group.bench_with_input(BenchmarkId::new("open-panoc", horizon), &horizon, |b, _| {
            b.iter_batched_ref(
                || {
                    let mut peer = OpenOuterSolver::new(
                        &params,
                        horizon,
                        OpenPeerSettings::default(),
                        x[0],
                        target.outputs[0],
                    )
                    .unwrap();
                    peer.set_sequence(nmpc.sequence());
                    peer
                },
                |peer| black_box(peer.solve(black_box(&x), &target)),
                BatchSize::SmallInput,
            )
        });
    }
    // The 4-state model: pressures as states, valve commands as inputs, 1 ms steps.
    let drive = params.build().unwrap();
    let mut s4 = NmpcSettings::new([1e3, 1e2, 1e-4, 1e-4], [0.0, 0.0], [10.0, 10.0]);
    s4.horizon = 15;
    s4.penalty_weight = 10.0;
    let model = Euler {
        dynamics: PlantDynamics {
            model: drive,
            disturbance: 0.0,
        },
        step_s: 1e-3,
    };
    let x4 = SVector::from([0.16, 0.02, 4.1e5, 3.9e5]);
    // A reachable target: where holding (5.3 V, 4.7 V) for the horizon leads.
    let mut end4 = x4;
    for _ in 0..15 {
        end4 = pamkit_nmpc::DiscreteModel::next(&model, &end4, &SVector::from([5.3, 4.7]));
    }
    let nmpc4 = Nmpc::new(model.clone(), s4.clone(), SVector::from([5.0, 5.0])).unwrap();
    let target4 = Target {
        end_state: end4,
        intermediate_states: &[],
        outputs: &[],
        tail_input: SVector::from([5.0, 5.0]),
    };
    group.bench_function(BenchmarkId::new("newton-raphson-4-state", 15), |b| {
        b.iter_batched_ref(
            || nmpc4.clone(),
            |n| black_box(n.solve(black_box(&x4), &target4).unwrap()),
            BatchSize::SmallInput,
        )
    });
    // The QP back ends on the 4-state model: the reachable target of the horizon, hard valve
    // bounds, the start sequence (5.3 V, 4.7 V) everywhere.
    for horizon in [15usize, 30, 60, 120] {
        let mut s = s4.clone();
        s.horizon = horizon;
        let mut end = x4;
        for _ in 0..horizon {
            end = pamkit_nmpc::DiscreteModel::next(&model, &end, &SVector::from([5.3, 4.7]));
        }
        // Ask for a little more position than the held input gives, so that bounds can bite.
        end[0] += 0.01;
        let target = Target {
            end_state: end,
            ..target4
        };
        let warm = vec![SVector::from([5.3, 4.7]); horizon];
        for backend in QpBackendKind::ALL {
            let q = outer_loop_qp_settings(backend);
            let mut qp = QpNmpc::new(model.clone(), s.clone(), q, warm[0]).unwrap();
            let name = format!("{}-4-state", backend.variant_name());
            group.bench_with_input(BenchmarkId::new(name, horizon), &horizon, |b, _| {
                b.iter(|| {
                    qp.set_sequence(&warm, warm[0]);
                    black_box(qp.solve(black_box(&x4), &target).unwrap())
                })
            });
        }
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = nmpc_step
}
criterion_main!(benches);
