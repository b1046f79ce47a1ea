//! `cargo bench --bench pressure_table`: the linear axis's 101 x 51 degree-3 inner
//! pressure-loop table (seed 001 section 3.1), synthesised in parallel (rayon, all cores), and
//! one online lookup of it (bilinear interpolation of the coefficients, no allocation).

use criterion::{criterion_group, criterion_main, Criterion};
use pamkit::control::pressure_loop::{PressureLoop, PressureLoopSettings, BAR_PA};
use pamkit::plant::linear_axis::LinearAxisParams;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let pl = PressureLoop::new(
        &LinearAxisParams::default(),
        PressureLoopSettings::default(),
    )
    .expect("default rig");
    let mut group = c.benchmark_group("pressure_table");
    group.sample_size(10);
    group.bench_function("synthesise_101x51_degree3", |b| {
        b.iter(|| {
            pl.synthesise_table(black_box([101, 51]), &|| {})
                .expect("table")
        })
    });
    let table = pl.synthesise_table([101, 51], &|| {}).expect("table");
    group.bench_function("lookup", |b| {
        b.iter(|| table.feedback_w(black_box(0.123), black_box(0.1), black_box(4.3 * BAR_PA)))
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
