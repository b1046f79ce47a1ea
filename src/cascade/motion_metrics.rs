//! Tracking figures split by phase: the largest error while the reference moves, the
//! steady-state error once it has rested, and the disturbance estimate.
//!
//! A sample counts as *moving* while the reference position's velocity, acceleration or jerk
//! is nonzero; as *steady state* once the reference has rested for [`SETTLE_S`].

use crate::cascade::reference::Reference;
use crate::log::Log;
use pamkit_flatness::JET_LEN;
use serde::Serialize;

/// Rest after a move before its error counts as steady state, s: ten time constants of seed
/// 003's outer-loop poles (40 1/s, `crate::control::adaptive_backstepping::OUTER_POLE`) would be
/// 0.25 s; 0.5 s also lets a 20-50 ms disturbance estimate (seed 003 and 001) settle.
pub const SETTLE_S: f64 = 0.5;

/// The phase figures of one run (SI).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MotionMetrics {
    /// Largest |position error| while the reference moves, m.
    pub max_error_moving_m: f64,
    /// Largest |position error| once the reference has rested for [`SETTLE_S`], m.
    pub steady_state_error_m: f64,
    /// RMS of the position error over the whole run, m.
    pub rms_error_m: f64,
    /// The disturbance estimate at the end of the run, N.
    pub final_estimate_n: f64,
    /// Largest |disturbance estimate| over the run, N.
    pub peak_estimate_n: f64,
}

/// The figures of `log` (columns `t_s`, `error_column` and `estimate_column`; a missing
/// estimate column counts as zero) along `reference`.
pub fn motion_metrics(
    log: &Log,
    reference: &Reference,
    error_column: &str,
    estimate_column: &str,
) -> MotionMetrics {
    let column = |name: &str| log.column(name).unwrap_or_default();
    let (t, e, d_hat) = (column("t_s"), column(error_column), column(estimate_column));
    let mut y = vec![[0.0; JET_LEN]; reference.columns().len()];
    let (mut moving_max, mut steady_max, mut sum_sq) = (0.0f64, 0.0f64, 0.0);
    let mut last_motion = f64::NEG_INFINITY;
    for (k, &tk) in t.iter().enumerate() {
        reference.sample_si(tk, &mut y);
        let err = e.get(k).map_or(0.0, |v| v.abs());
        sum_sq += err * err;
        if y[0][1..4].iter().any(|v| *v != 0.0) {
            last_motion = tk;
            moving_max = moving_max.max(err);
        } else if tk - last_motion >= SETTLE_S {
            steady_max = steady_max.max(err);
        }
    }
    MotionMetrics {
        max_error_moving_m: moving_max,
        steady_state_error_m: steady_max,
        rms_error_m: (sum_sq / t.len().max(1) as f64).sqrt(),
        final_estimate_n: d_hat.last().copied().unwrap_or(0.0),
        peak_estimate_n: d_hat.iter().fold(0.0f64, |m, v| m.max(v.abs())),
    }
}
