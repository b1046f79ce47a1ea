//! The comparison of seed 003's Fig. 4-5 for `pamkit compare --scenario seed003[-mismatch]`:
//! per controller the largest tracking error during the moves, the steady-state error while
//! the reference rests, and the disturbance estimate `F_U^`; the overlay plots the tracking
//! errors (mm) and the estimates (N) over time, as Fig. 5 does.
//!
//! Moving and steady-state phases as `crate::cascade::motion_metrics` defines them.

use crate::cascade::closed_loop::ClosedLoopRun;
use crate::cascade::compare::Comparison;
use crate::cascade::motion_metrics::{motion_metrics, MotionMetrics};
use crate::cascade::reference::Reference;
use crate::log::Log;

/// The figures of a high-speed-axis run (log columns of `crate::cascade::high_speed_loop`).
pub fn seed003_metrics(run: &ClosedLoopRun, reference: &Reference) -> MotionMetrics {
    motion_metrics(&run.log, reference, "e_z_m", "d_hat_n")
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
