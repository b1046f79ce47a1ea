//! `cargo bench --bench plant`: the cost of the plant models.
//!
//! - `plant_step/<rig>`: one 1 ms sample of each rig (RK4, 2 sub-steps: 8 right-hand sides);
//! - `plant_rhs/<rig>` and `plant_jacobians/<rig>`: one evaluation of `f` and of `(A, B)`;
//! - `plant_sim/linear-axis-80s-1khz`: a whole 80 s open-loop run at 1 kHz (80 000 samples),
//!   the length of the seed 001 experiment.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::SVector;
use pamkit::plant::carbonell::{CarbonellParams, CarbonellPma};
use pamkit::plant::high_speed_axis::HighSpeedAxisParams;
use pamkit::plant::ikerlan_arm::IkerlanArmParams;
use pamkit::plant::integrate::{advance_fixed, FixedMethod};
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit::plant::model::ContinuousModel;
use pamkit::plant::simulate::{simulate, SimOptions};
use std::hint::black_box;

fn bench_model<const N: usize, const M: usize, R: ContinuousModel<N, M>>(
    c: &mut Criterion,
    name: &str,
    model: &R,
    x: SVector<f64, N>,
    u: SVector<f64, M>,
) {
    c.bench_function(&format!("plant_step/{name}"), |b| {
        b.iter(|| {
            let mut f = |_t: f64, xs: &SVector<f64, N>| model.derivative(xs, &u, 0.0);
            black_box(advance_fixed(
                FixedMethod::Rk4,
                &mut f,
                0.0,
                black_box(&x),
                1e-3,
                2,
            ))
        })
    });
    c.bench_function(&format!("plant_rhs/{name}"), |b| {
        b.iter(|| black_box(model.derivative(black_box(&x), &u, 0.0)))
    });
    c.bench_function(&format!("plant_jacobians/{name}"), |b| {
        b.iter(|| black_box(model.jacobians(black_box(&x), &u, 0.0)))
    });
}

fn plant(c: &mut Criterion) {
    let u2 = SVector::from([5.3, 4.7]);
    let la = LinearAxisParams::default();
    bench_model(
        c,
        "linear-axis",
        &la.build().unwrap(),
        SVector::from([0.12, 0.1, 3.5e5, 4.5e5]),
        u2,
    );
    let hs = HighSpeedAxisParams::default();
    bench_model(
        c,
        "high-speed-axis",
        &hs.build().unwrap(),
        SVector::from([0.05, 0.5, 3.5e5, 4.5e5]),
        u2,
    );
    let arm = IkerlanArmParams::default();
    bench_model(
        c,
        "ikerlan-arm",
        &arm.build().unwrap(),
        SVector::from([0.1, 0.2, 3.5e5, 4.5e5]),
        u2,
    );
    let pma = CarbonellPma::new(CarbonellParams::default()).unwrap();
    bench_model(
        c,
        "carbonell-pma",
        &pma,
        SVector::from([0.04, 0.01]),
        SVector::from([900.0]),
    );

    let mut group = c.benchmark_group("plant_sim");
    group.sample_size(20);
    group.bench_function("linear-axis-80s-1khz", |b| {
        b.iter(|| {
            let mut drive = la.build().unwrap();
            let options = SimOptions {
                duration_s: 80.0,
                ..SimOptions::default()
            };
            let mut last = 0.0;
            simulate(
                &mut drive,
                la.initial_state(),
                &options,
                |t, u| {
                    let s = 0.2 * (std::f64::consts::PI * t).sin();
                    *u = [5.0 + s, 5.0 - s];
                },
                |_| 0.0,
                |_, _, _, x, _| last = x[0],
            )
            .unwrap();
            black_box(last)
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    // Criterion's own report plots need system fonts; the numbers are what matter here.
    config = Criterion::default().without_plots();
    targets = plant
}
criterion_main!(benches);
