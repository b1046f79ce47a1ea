//! The examples of a user's own parts on the engine, run by the test suite:
//! `examples/custom_controller.rs` (a user's controller on the built-in linear axis) and
//! `examples/custom_rig.rs` (a user's rig under a built-in controller). Each is included as a
//! module and run over a shortened duration; the bounds come from the scenarios' references,
//! not from a recorded run.

#[allow(dead_code)]
#[path = "../examples/custom_controller.rs"]
mod custom_controller;

#[allow(dead_code)]
#[path = "../examples/custom_rig.rs"]
mod custom_rig;

use pamkit::cascade::scenario::{SEED000_FREQUENCY_HZ, SEED000_UNIT_M, SETTLE_AFTER_REFERENCE_S};
use pamkit::cascade::summary::SimSummary;
use pamkit::control::backstepping::BacksteppingGains;
use pamkit::plant::carbonell::CarbonellParams;
use pamkit_flatness::JET_LEN;

/// Checks what every summary must hold: finite tracking figures (the RMS within the largest
/// error) and an effort for each of `inputs`.
fn check_common(s: &SimSummary, inputs: &[&str]) {
    let t = &s.tracking;
    assert!(
        t.position_max_abs_m.is_finite() && t.position_rms_m.is_finite(),
        "{s:?}"
    );
    assert!(t.position_rms_m <= t.position_max_abs_m, "{s:?}");
    let effort = s.effort.as_ref().expect("an effort");
    let names: Vec<&str> = effort.inputs.iter().map(|i| i.input.as_str()).collect();
    assert_eq!(names, inputs);
    assert!(effort.worst.input_hf_rms.is_finite() && effort.worst.input_mean_abs_rate > 0.0);
}

#[test]
fn a_users_pd_feedforward_tracks_the_linear_axis_through_sensors_and_faults() {
    // Through seed 001's first move (2 s to 3.5 s) and a second of its hold.
    let duration_s = 3.5 + SETTLE_AFTER_REFERENCE_S / 2.0;
    let run = custom_controller::run(duration_s).unwrap();
    let s = &run.summary;
    assert_eq!(s.controller, "pd-feedforward");
    assert_eq!(s.rig, "linear-axis");
    assert_eq!(run.log.rows() as f64, (duration_s / 1e-3).round() + 1.0);
    check_common(s, &["u_l_v", "u_r_v"]);
    // The bound: a tenth of the reference's travel over the run (the first move's 135 mm).
    // The feedforward alone, without the feedback, leaves it under these faults (17 mm when
    // the example was written), and so does a loop that lost the carriage.
    let reference = custom_controller::scenario(duration_s).unwrap().reference;
    let mut y = vec![[0.0; JET_LEN]; 2];
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..=(duration_s / 1e-3) as usize {
        reference.sample_si(k as f64 * 1e-3, &mut y);
        lo = lo.min(y[0][0]);
        hi = hi.max(y[0][0]);
    }
    let travel = hi - lo;
    assert!(travel > 0.05, "{travel}");
    assert!(s.tracking.position_max_abs_m < 0.1 * travel, "{s:?}");
    // Every fault is reported; the dropout's 20 ms are 20 failed steps at 1 ms, the only ones.
    let kinds: Vec<&str> = s.faults.iter().map(|f| f.kind.as_str()).collect();
    assert_eq!(kinds, ["dropout", "supply-drop", "valve-stuck"]);
    assert_eq!(s.failed_steps, Some(20));
    // The controller's own signal is logged after the engine's columns.
    assert!(run.log.column("du_pd_v").is_some());
}

#[test]
fn a_users_muscle_follows_the_seed000_sine_under_the_built_in_backstepping() {
    let duration_s = 10.0;
    let run = custom_rig::run(duration_s).unwrap();
    let s = &run.summary;
    assert_eq!(
        (s.rig.as_str(), s.controller.as_str()),
        ("user-muscle", "backstepping")
    );
    assert_eq!(s.scenario, "seed000");
    assert_eq!(s.samples, 10_001);
    check_common(s, &["u_n"]);
    // The force has no limits, so no saturated fraction.
    assert_eq!(s.effort.as_ref().unwrap().worst.saturated_fraction, None);
    // Closed form: the law cancels the spring and the nominal damper `B+`, so with
    // `w = (B+ - b) x' / M` the errors obey `z1' = -k1 z1 + z2`, `z2' = -z1 - (k2/2) z2 + w`
    // (seed 000 eq. 13 without its robust term, which only adds damping to `z2`). Along the
    // sine `x' ~ A w0 sin`, so `|e| = |z1| ~ |B+ - b| A w0 / (M |(j w0 + k1)(j w0 + k2/2) + 1|)`.
    let g = BacksteppingGains::default();
    let p = CarbonellParams::default();
    let b_nominal = 0.5 * (p.damping_inflation[0] + p.damping_deflation[0]);
    let w0 = std::f64::consts::TAU * SEED000_FREQUENCY_HZ;
    let (re, im) = (g.k1 * 0.5 * g.k2 + 1.0 - w0 * w0, w0 * (g.k1 + 0.5 * g.k2));
    let forced = (b_nominal - custom_rig::DAMPING_N_S_PER_M).abs() * SEED000_UNIT_M * w0
        / (custom_rig::MASS_KG * re.hypot(im));
    // Half again for the start from rest (the sine starts moving at once) and the sampling.
    assert!(
        s.tracking.position_max_abs_m < 1.5 * forced,
        "{forced} {s:?}"
    );
    // Far inside the sine: the controller follows the user's muscle.
    assert!(forced < 0.01 * SEED000_UNIT_M, "{forced}");
}
