//! `cargo bench --bench dynamic_hysteresis`: one `pamkit fit dynamic-hysteresis` fit (Nelder-
//! Mead on two time constants, projected least squares per cost evaluation; the default model
//! with its 6 knots) on one 29,000-sample real run, `Test1Data` of the 30 cm DMSP-20 MAT log
//! (issues 24 and 33: at most 1 s).

use criterion::{criterion_group, criterion_main, Criterion};
use pamkit::table::{LogSource, Table};
use pamkit_identification::dynamic::{fit_dynamic_hysteresis, DynamicSettings, Run};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let source = LogSource {
        path: concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/data/festo-dmsp20-static-mat/2022JAN19_20mm_30cm_Unkinked_Data.mat"
        )
        .into(),
        variable: Some("Test1Data".into()),
        columns: Some(vec![
            "force_n".into(),
            "pressure_kpa".into(),
            "time_s".into(),
        ]),
    };
    let t = Table::read(&source, &["pressure_kpa", "force_n", "time_s"]).expect("the MAT log");
    let time = &t.columns[2];
    let dt = (time[time.len() - 1] - time[0]) / (time.len() - 1) as f64;
    let run = Run::new(&t.columns[0], &t.columns[1]);
    let settings = DynamicSettings::default();
    let mut group = c.benchmark_group("dynamic_hysteresis");
    group.sample_size(10);
    group.bench_function("fit_29000_samples", |b| {
        b.iter(|| fit_dynamic_hysteresis(black_box(&[run]), dt, &settings).expect("fit"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
