//! `cargo bench -p pamkit-hjb --bench synthesis`: Lukes synthesis of a seeded random
//! polynomial system (quadratic and cubic drift, state-dependent input gains).
//!
//! - `hjb_synthesis/n4_m2_degree4`: the target (at most 10 ms);
//! - `hjb_synthesis/n{2,4}_m2_degree{2,6}`: the corners of the scaling table
//!   (the full table: `cargo run --release -p pamkit-hjb --example scaling`).

use criterion::{criterion_group, criterion_main, Criterion};
use pamkit_hjb::synthesise;
use std::hint::black_box;

mod common {
    pub mod random_system;
}
use common::random_system::random_system;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("hjb_synthesis");
    for (n, degree) in [(4, 4), (2, 2), (2, 6), (4, 2), (4, 6)] {
        let sys = random_system(n, 2, 1);
        group.bench_function(format!("n{n}_m2_degree{degree}"), |b| {
            b.iter(|| synthesise(black_box(&sys), degree).expect("synthesis"))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
