//! The seed 001 NMPC outer loop from Rust: track the first 20 s of the seed 001 experiment on
//! the nominal linear axis (ideal pressure loops) and print the tracking and solve times.
//!
//! `cargo run --release --example nmpc_outer_loop`

use pamkit::cascade::outer_loop::{run_outer_loop, OuterSolver};
use pamkit::cascade::setpoints::Schedule;
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit_nmpc::TimingStats;

fn main() -> Result<(), pamkit::Error> {
    let params = LinearAxisParams::default();
    let run = run_outer_loop(
        &params,
        &Schedule::seed001_experiment(),
        15,
        4000,
        OuterSolver::Newton,
    )?;
    let t = TimingStats::from_samples(&mut run.solve_us.clone()).expect("4000 samples");
    println!(
        "max position error {:.2} mm, max mean-pressure error {:.4} bar",
        run.position_max_abs_m * 1e3,
        run.mean_pressure_max_abs_bar
    );
    println!(
        "solve time: median {:.2} us, p99 {:.2} us, max {:.1} us of a 5000 us budget; {} failures",
        t.median_us, t.p99_us, t.max_us, run.failures
    );
    Ok(())
}
