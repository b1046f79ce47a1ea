//! The comparison by phase of the two antagonistic axes, for `pamkit compare --scenario
//! seed001-mismatch` (the cascade and its ablations) and `seed003[-mismatch]` (seed 003
//! Fig. 5): per controller the largest tracking error during the moves, the steady-state error
//! while the reference rests, the disturbance estimate, and (linear axis) the mean-pressure
//! error; the overlay plots the tracking errors (mm) and the estimates (N) over time.
//!
//! Moving and steady-state phases as `crate::cascade::motion_metrics` defines them.

use crate::cascade::closed_loop::ClosedLoopRun;
use crate::cascade::compare::Comparison;
use crate::cascade::motion_metrics::{motion_metrics, MotionMetrics};
use crate::cascade::reference::Reference;
use crate::log::Log;

/// The position and reference columns of a run's log (`x` on the linear axis, `z` on the
/// high-speed axis).
fn position_columns(run: &ClosedLoopRun) -> (&'static str, &'static str) {
    if run.error_column == "e_x_m" {
        ("e_x_m", "x_ref_m")
    } else {
        ("e_z_m", "z_ref_m")
    }
}

/// The phase figures of an axis run (log columns of `crate::cascade::high_speed_loop` or
/// `crate::cascade::linear_axis_loop`).
pub fn phase_metrics(run: &ClosedLoopRun, reference: &Reference) -> MotionMetrics {
    motion_metrics(&run.log, reference, position_columns(run).0, "d_hat_n")
}

/// The phase table (mm, N and, where the runs have it, the mean-pressure error in bar) of
/// the comparison's runs, with each run's outer-solver failures.
pub fn phase_markdown(
    comparison: &Comparison,
    runs: &[ClosedLoopRun],
    reference: &Reference,
) -> String {
    let pressure = runs
        .iter()
        .all(|r| r.summary.tracking.mean_pressure_max_abs_bar.is_some());
    let mut s = String::from(
        "| controller | max error moving (mm) | steady-state error (mm) | RMS error (mm) | final d^ (N) | peak d^ (N) |",
    );
    s += if pressure {
        " max mean-pressure error (bar) | failures | input HF RMS (V) | input rate (V/s) | saturated (%) |\n|---|---|---|---|---|---|---|---|---|---|---|\n"
    } else {
        " failures | input HF RMS (V) | input rate (V/s) | saturated (%) |\n|---|---|---|---|---|---|---|---|---|---|\n"
    };
    for (row, run) in comparison.rows.iter().zip(runs) {
        let m = phase_metrics(run, reference);
        s += &format!(
            "| {} | {:.4} | {:.4} | {:.4} | {:.2} | {:.2} |",
            row.controller,
            m.max_error_moving_m * 1e3,
            m.steady_state_error_m * 1e3,
            m.rms_error_m * 1e3,
            m.final_estimate_n,
            m.peak_estimate_n
        );
        if let (true, Some(p)) = (pressure, run.summary.tracking.mean_pressure_max_abs_bar) {
            s += &format!(" {p:.4} |");
        }
        let e = row.metrics;
        s += &format!(
            " {} | {:.4} | {:.1} | {} |\n",
            run.summary.solver.failures,
            e.input_hf_rms,
            e.input_mean_abs_rate,
            crate::cascade::effort::percent_cell(e.saturated_fraction)
        );
    }
    s
}

/// The overlay (seed 003 Fig. 5): the reference position (m), each controller's tracking error
/// (mm) and disturbance estimate (N).
pub fn phase_overlay(comparison: &Comparison, runs: &[ClosedLoopRun]) -> Log {
    let Some(first) = runs.first() else {
        return Log::new(vec!["t_s".into()]);
    };
    let column = |run: &ClosedLoopRun, name: &str| run.log.column(name).unwrap_or_default();
    let (_, reference) = position_columns(first);
    let mut columns = vec!["t_s".to_string(), reference.to_string()];
    let mut series = vec![column(first, reference)];
    for (r, run) in comparison.rows.iter().zip(runs) {
        columns.push(format!("e_{}_mm", r.controller));
        let error = column(run, position_columns(run).0);
        series.push(error.iter().map(|e| e * 1e3).collect());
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
