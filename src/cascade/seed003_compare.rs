//! The comparison of seed 003's Fig. 4-5 for `pamkit compare --scenario seed003[-mismatch]`:
//! per controller the largest tracking error during the moves, the steady-state error while
//! the reference rests, and the disturbance estimate `F_U^`; the overlay plots the tracking
//! errors (mm) and the estimates (N) over time, as Fig. 5 does.
//!
//! A sample counts as *moving* while the reference's velocity, acceleration or jerk is nonzero;
//! as *steady state* once the reference has rested for [`SETTLE_S`].

use crate::cascade::closed_loop::ClosedLoopRun;
use crate::cascade::compare::Comparison;
use crate::cascade::reference::Reference;
use crate::log::Log;
use pamkit_flatness::JET_LEN;
use serde::Serialize;

/// Rest after a move before its error counts as steady state, s: ten time constants of the
/// outer loop's 40 1/s poles (`crate::control::adaptive_backstepping::OUTER_POLE`) would be
/// 0.25 s; 0.5 s also lets the 50 ms disturbance estimate settle.
pub const SETTLE_S: f64 = 0.5;

/// The Fig. 5 figures of one run (SI).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Seed003Metrics {
    /// Largest |e_z| while the reference moves, m.
    pub max_error_moving_m: f64,
    /// Largest |e_z| once the reference has rested for [`SETTLE_S`], m.
    pub steady_state_error_m: f64,
    /// RMS of e_z over the whole run, m.
    pub rms_error_m: f64,
    /// The disturbance estimate at the end of the run, N.
    pub final_estimate_n: f64,
    /// Largest |F_U^| over the run, N.
    pub peak_estimate_n: f64,
}

/// The figures of a high-speed-axis run (log columns of `crate::cascade::high_speed_loop`).
pub fn seed003_metrics(run: &ClosedLoopRun, reference: &Reference) -> Seed003Metrics {
    let column = |name: &str| run.log.column(name).unwrap_or_default();
    let (t, e, d_hat) = (column("t_s"), column("e_z_m"), column("d_hat_n"));
    let mut y = vec![[0.0; JET_LEN]; reference.columns().len()];
    let (mut moving_max, mut steady_max, mut sum_sq) = (0.0f64, 0.0f64, 0.0);
    let mut last_motion = f64::NEG_INFINITY;
    for (k, &tk) in t.iter().enumerate() {
        reference.sample_si(tk, &mut y);
        let err = e[k].abs();
        sum_sq += err * err;
        if y[0][1..4].iter().any(|v| *v != 0.0) {
            last_motion = tk;
            moving_max = moving_max.max(err);
        } else if tk - last_motion >= SETTLE_S {
            steady_max = steady_max.max(err);
        }
    }
    Seed003Metrics {
        max_error_moving_m: moving_max,
        steady_state_error_m: steady_max,
        rms_error_m: (sum_sq / t.len().max(1) as f64).sqrt(),
        final_estimate_n: d_hat.last().copied().unwrap_or(0.0),
        peak_estimate_n: d_hat.iter().fold(0.0f64, |m, v| m.max(v.abs())),
    }
}

/// The Fig. 5 table (mm and N) of the comparison's runs.
pub fn seed003_markdown(
    comparison: &Comparison,
    runs: &[ClosedLoopRun],
    reference: &Reference,
) -> String {
    let mut s = String::from(
        "| controller | max error moving (mm) | steady-state error (mm) | RMS error (mm) | final F_U^ (N) | peak F_U^ (N) |\n|---|---|---|---|---|---|\n",
    );
    for (row, run) in comparison.rows.iter().zip(runs) {
        let m = seed003_metrics(run, reference);
        s += &format!(
            "| {} | {:.4} | {:.4} | {:.4} | {:.2} | {:.2} |\n",
            row.controller,
            m.max_error_moving_m * 1e3,
            m.steady_state_error_m * 1e3,
            m.rms_error_m * 1e3,
            m.final_estimate_n,
            m.peak_estimate_n
        );
    }
    s
}

/// The overlay of Fig. 5: the reference position (m), each controller's tracking error (mm)
/// and disturbance estimate (N).
pub fn seed003_overlay(comparison: &Comparison, runs: &[ClosedLoopRun]) -> Log {
    let Some(first) = runs.first() else {
        return Log::new(vec!["t_s".into()]);
    };
    let column = |run: &ClosedLoopRun, name: &str| run.log.column(name).unwrap_or_default();
    let mut columns = vec!["t_s".to_string(), "z_ref_m".to_string()];
    let mut series = vec![column(first, "z_ref_m")];
    for (r, run) in comparison.rows.iter().zip(runs) {
        columns.push(format!("e_{}_mm", r.controller));
        series.push(column(run, "e_z_m").iter().map(|e| e * 1e3).collect());
    }
    for (r, run) in comparison.rows.iter().zip(runs) {
        columns.push(format!("d_hat_{}_n", r.controller));
        series.push(column(run, "d_hat_n"));
    }
    let t = column(first, "t_s");
    let mut log = Log::new(columns);
    let mut row = vec![0.0; 1 + series.len()];
    for (k, tk) in t.iter().enumerate() {
        row[0] = *tk;
        for (slot, s) in row[1..].iter_mut().zip(&series) {
            *slot = s.get(k).copied().unwrap_or(f64::NAN);
        }
        log.push_row(&row);
    }
    log
}
