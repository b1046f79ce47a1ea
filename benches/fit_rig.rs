//! `cargo bench --bench fit_rig`: one `pamkit fit rig` whole-rig fit (static force and volume
//! polynomials, the pressure dynamics' variable projection, the carriage's least squares and
//! the 30 s free-run validation) on the default experiments of the embedded linear axis: a
//! 120 s dynamic log at 1 kHz and the 312-point static log (issue 29: at most 2 s).

use criterion::{criterion_group, criterion_main, Criterion};
use pamkit::identify::{
    fit_linear_axis, DynamicExperiment, DynamicLog, RigFitSettings, StaticExperiment, StaticLog,
};
use pamkit::plant::linear_axis::LinearAxisParams;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let rig = LinearAxisParams::default();
    let dynamic = DynamicExperiment::default()
        .run(&rig, &mut |_, _| {})
        .expect("the default experiment runs");
    let dynamic = DynamicLog::from_log("dynamic", &dynamic.log).expect("its log");
    let stat = StaticExperiment::default()
        .run(&rig)
        .expect("the static sweep");
    let stat = StaticLog::from_log("static", &stat).expect("its log");
    let settings = RigFitSettings::default();
    let mut group = c.benchmark_group("fit_rig");
    group.sample_size(10);
    group.bench_function("linear_axis_120s_1khz", |b| {
        b.iter(|| {
            fit_linear_axis(
                black_box(&rig),
                black_box(std::slice::from_ref(&dynamic)),
                Some(&stat),
                &settings,
            )
            .expect("fit")
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
