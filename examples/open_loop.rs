//! Open-loop simulation of the linear axis from Rust: build the default rig, excite the valves
//! with an antagonistic sine, and print the carriage travel.
//!
//! `cargo run --release --example open_loop`

use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit::plant::simulate::{simulate, SimOptions};

fn main() -> Result<(), pamkit::Error> {
    let params = LinearAxisParams::default();
    let mut drive = params.build()?;
    let options = SimOptions {
        duration_s: 10.0,
        ..SimOptions::default()
    };
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    simulate(
        &mut drive,
        params.initial_state(),
        &options,
        // 0.2 V antagonistic valve excitation at 0.5 Hz around the closed position (5 V).
        |t, u| {
            let s = 0.2 * (std::f64::consts::PI * t).sin();
            *u = [5.0 + s, 5.0 - s];
        },
        |_| 0.0,
        |_, _, _, x, _| {
            lo = lo.min(x[0]);
            hi = hi.max(x[0]);
        },
    )?;
    println!(
        "carriage travelled between {:.1} mm and {:.1} mm",
        lo * 1e3,
        hi * 1e3
    );
    Ok(())
}
