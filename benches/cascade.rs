//! `cargo bench --bench cascade`: the seed 001 cascade (`nmpc-hjb`) on the `seed001-mismatch`
//! plant: one inner 1 ms step of the controller alone (observer, velocity filter, feedforward,
//! HJB lookups, inverse valve; an NMPC solve every fifth step), and 10 s of the whole closed
//! loop (plant with spools and hysteresis, sensors, log in memory). `pamkit bench cascade`
//! times the full 80 s scenario.

use criterion::{criterion_group, criterion_main, Criterion};
use pamkit::cascade::closed_loop::run_closed_loop;
use pamkit::cascade::controllers::controller_for_scenario;
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::{RigName, RigParams};
use pamkit_flatness::JET_LEN;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let params = RigParams::default_for(RigName::LinearAxis);
    let scenario = Scenario::builtin(ScenarioName::Seed001Mismatch);
    let options = SimOptions {
        duration_s: 10.0,
        sample_time_s: 1e-3,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: 2,
        },
    };
    let mut group = c.benchmark_group("cascade");
    group.sample_size(10);
    let mut controller =
        controller_for_scenario("nmpc-hjb", &params, &scenario, &options, None).expect("cascade");
    let mut y = [[0.0; JET_LEN]; 2];
    scenario.reference.sample_si(0.0, &mut y);
    let m = [y[0][0], 0.0, 4e5, 4e5];
    controller.reset(0.0, &m);
    let mut u = [0.0; 2];
    let mut t = 0.0;
    group.bench_function("inner_step_1ms", |b| {
        b.iter(|| {
            t += 1e-3;
            controller.step(black_box(t), &y, black_box(&m), &mut u)
        })
    });
    group.bench_function("closed_loop_10s", |b| {
        b.iter(|| {
            let mut c = controller_for_scenario("nmpc-hjb", &params, &scenario, &options, None)
                .expect("cascade");
            run_closed_loop(&params, &scenario, c.as_mut(), &options, &mut |_, _| {})
                .expect("run")
                .summary
        })
    });
    group.finish();
}

fn config() -> Criterion {
    Criterion::default().without_plots()
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench
}
criterion_main!(benches);
