//! Fit speed: a force polynomial on 10^6 samples (target <= 0.3 s) and a 10-operator PI fit on
//! 30 000 samples (target <= 50 ms).

use criterion::{criterion_group, criterion_main, Criterion};
use pamkit_identification::force::{fit_force, ForceForm};
use pamkit_identification::hysteresis::{fit_pi, PiSettings};
use pamkit_identification::LsSettings;
use std::hint::black_box;

fn force_samples(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    // Deterministic quasi-random samples (golden-ratio sequences) over the DMSP-20 range.
    let (mut dl, mut p, mut f) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for i in 0..n {
        let a = (i as f64 * 0.618_033_988_75).fract();
        let b = (i as f64 * 0.754_877_666_25).fract();
        let (d, q) = (0.2 * a, 6e5 * b);
        dl.push(d);
        p.push(q);
        f.push((2e-3 - 5e-3 * d) * q - 50.0 + 1e3 * d + (i % 7) as f64);
    }
    (dl, p, f)
}

fn bench(c: &mut Criterion) {
    let (dl, p, f) = force_samples(1_000_000);
    let form = ForceForm::default();
    c.bench_function("force_fit_1e6_samples", |b| {
        b.iter(|| fit_force(black_box(&dl), &p, &f, form, &LsSettings::default()).unwrap())
    });
    let z: Vec<f64> = (0..30_000)
        .map(|k| {
            let t = k as f64 / 30_000.0;
            300.0 * (1.0 - 0.5 * t) * (1.0 - (2.0 * std::f64::consts::PI * 5.0 * t).cos())
        })
        .collect();
    let y: Vec<f64> = z
        .iter()
        .enumerate()
        .map(|(k, v)| 0.8 * v + (k % 5) as f64)
        .collect();
    c.bench_function("pi_fit_10_operators_30000_samples", |b| {
        b.iter(|| fit_pi(black_box(&z), &y, &PiSettings::default()).unwrap())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots().sample_size(10);
    targets = bench
}
criterion_main!(benches);
