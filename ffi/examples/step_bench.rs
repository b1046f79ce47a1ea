//! The Rust side of the step benchmark (`ffi/tests/bench.sh`): the exported controller closed
//! around the exported plant for the file's first `SECONDS` (default 10 s), `REPEATS` times
//! (default 5); prints the mean wall time of one `ExportedController::step`, us, the minimum
//! over the repeats (the run least disturbed by other load). `step_bench.c` does the same
//! through the C ABI.
//!
//!   cargo run --release -p pamkit-ffi --example step_bench -- controller.json [SECONDS] [REPEATS]

use pamkit::export::{ExportedController, ExportedPlant};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .ok_or("usage: step_bench controller.json [SECONDS] [REPEATS]")?;
    let seconds: f64 = args.get(2).map_or(Ok(10.0), |s| s.parse())?;
    let repeats: u32 = args.get(3).map_or(Ok(5), |s| s.parse())?;
    let text = std::fs::read_to_string(path)?;
    let mut best = f64::INFINITY;
    let mut steps = 0;
    for _ in 0..repeats {
        let mut c = ExportedController::from_json(&text)?;
        let mut plant = ExportedPlant::from_json(&text)?;
        let dt = c.sample_time_s();
        steps = (seconds / dt).round() as u64;
        c.reset(0.0, &plant.state());
        let mut u = [0.0; 2];
        let mut total_s = 0.0;
        for k in 0..steps {
            let m = plant.measure();
            let clock = Instant::now();
            std::hint::black_box(c.step(k as f64 * dt, &m, &mut u));
            total_s += clock.elapsed().as_secs_f64();
            plant.step(&u)?;
        }
        best = best.min(total_s / steps as f64 * 1e6);
    }
    println!(
        "rust step: {best:.4} us (mean over the {steps} steps of the first {seconds} s, best of {repeats})"
    );
    Ok(())
}
