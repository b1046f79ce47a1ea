//! `pamkit compare`: every controller of a scenario's rig on the same scenario, their metrics
//! as a Markdown table and the comparison JSON of DESIGN.md
//! (`{"scenario", "rows": [{"controller", "metrics": {...}}]}`), and an overlay of their
//! tracking errors and inputs.
//!
//! Tracking metrics are taken after the transient ([`TRANSIENT_S`]) so that they measure the
//! steady tracking the seeds compare, not the recovery from the initial offset.

use crate::cascade::closed_loop::{run_closed_loop, ClosedLoopRun};
use crate::cascade::controllers::{controller_for, controller_names};
use crate::cascade::scenario::Scenario;
use crate::error::Error;
use crate::log::Log;
use crate::plant::simulate::SimOptions;
use crate::plant::RigParams;
use crate::table::write_atomically;
use serde::Serialize;
use std::path::Path;

/// Start of the metrics window, s: half a period of seed 000's 0.1 Hz sine, by when the
/// slowest designed mode (the LQR's integral, about 1 s) has settled.
pub const TRANSIENT_S: f64 = 5.0;

/// The metrics of one run (units of the rig's output and input: m and N here).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Metrics {
    /// Largest |tracking error| after the transient.
    pub tracking_max_abs: f64,
    /// RMS tracking error after the transient.
    pub tracking_rms: f64,
    /// Largest |tracking error| over the last 10 % of the run.
    pub steady_state_abs: f64,
    /// `sum |u_k - u_(k-1)|` after the transient: the chattering measure.
    pub control_total_variation: f64,
    /// Largest |u| over the whole run.
    pub control_peak_abs: f64,
}

/// One controller's row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// Controller name.
    pub controller: String,
    /// Its metrics.
    pub metrics: Metrics,
}

/// The comparison of DESIGN.md.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// Scenario name.
    pub scenario: String,
    /// One row per controller.
    pub rows: Vec<Row>,
}

/// The metrics of a closed-loop log (`t_s`, `e_x_m`, `u_n` columns).
pub fn metrics_of(log: &Log, transient_s: f64) -> Metrics {
    let column = |name: &str| log.column(name).unwrap_or_default();
    let (t, e, u) = (column("t_s"), column("e_x_m"), column("u_n"));
    let end = t.last().copied().unwrap_or(0.0);
    let after = |from: f64| t.iter().position(|&ti| ti >= from).unwrap_or(t.len());
    let (k0, k_last) = (after(transient_s.min(end)), after(0.9 * end));
    let window = &e[k0..];
    let max_abs = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    Metrics {
        tracking_max_abs: max_abs(window),
        tracking_rms: (window.iter().map(|x| x * x).sum::<f64>() / window.len().max(1) as f64)
            .sqrt(),
        steady_state_abs: max_abs(&e[k_last..]),
        control_total_variation: u[k0..].windows(2).map(|w| (w[1] - w[0]).abs()).sum(),
        control_peak_abs: max_abs(&u),
    }
}

/// Runs every controller of the scenario's rig; returns the comparison and the runs.
pub fn run_comparison(
    params: &RigParams,
    scenario: &Scenario,
    options: &SimOptions,
) -> Result<(Comparison, Vec<ClosedLoopRun>), Error> {
    let names = controller_names(scenario.rig);
    if names.is_empty() {
        return Err(Error::invalid(
            "scenario",
            format!(
                "no closed-loop controllers on {} yet",
                scenario.rig.as_str()
            ),
        ));
    }
    let mut rows = Vec::new();
    let mut runs = Vec::new();
    for name in names {
        let mut controller = controller_for(name, params)?;
        let run = run_closed_loop(
            params,
            scenario,
            controller.as_mut(),
            options,
            &mut |_, _| {},
        )?;
        rows.push(Row {
            controller: (*name).into(),
            metrics: metrics_of(&run.log, TRANSIENT_S),
        });
        runs.push(run);
    }
    Ok((
        Comparison {
            scenario: scenario.name.clone(),
            rows,
        },
        runs,
    ))
}

impl Comparison {
    /// The Markdown table (errors in mm, inputs in N).
    pub fn markdown(&self) -> String {
        let mut s = String::from(
            "| controller | max error (mm) | RMS error (mm) | final error (mm) | input TV (N) | peak input (N) |\n|---|---|---|---|---|---|\n",
        );
        for r in &self.rows {
            let m = &r.metrics;
            s += &format!(
                "| {} | {:.4} | {:.4} | {:.4} | {:.4e} | {:.1} |\n",
                r.controller,
                m.tracking_max_abs * 1e3,
                m.tracking_rms * 1e3,
                m.steady_state_abs * 1e3,
                m.control_total_variation,
                m.control_peak_abs
            );
        }
        s
    }

    /// Writes the comparison JSON (atomically).
    pub fn write_json(&self, path: &Path) -> Result<(), Error> {
        let text = serde_json::to_string_pretty(self).expect("the comparison serialises");
        write_atomically(path, |w| writeln!(w, "{text}"))
    }
}

/// The overlay after the transient: time, then each run's tracking error (`e_<controller>_m`)
/// and feedback share of the input, `u - u_ff` (`du_<controller>_n`, where the chattering
/// shows), for `crate::plot::plot_log` (one panel per unit).
pub fn overlay(comparison: &Comparison, runs: &[ClosedLoopRun]) -> Log {
    let mut columns = vec!["t_s".to_string()];
    for r in &comparison.rows {
        columns.push(format!("e_{}_m", r.controller));
    }
    for r in &comparison.rows {
        columns.push(format!("du_{}_n", r.controller));
    }
    let column = |run: &ClosedLoopRun, name: &str| run.log.column(name).unwrap_or_default();
    let series: Vec<[Vec<f64>; 3]> = runs
        .iter()
        .map(|r| [column(r, "e_x_m"), column(r, "u_n"), column(r, "u_ff_n")])
        .collect();
    let t = runs.first().map(|r| column(r, "t_s")).unwrap_or_default();
    let mut log = Log::new(columns);
    let mut row = vec![0.0; 1 + 2 * runs.len()];
    for (k, tk) in t.iter().enumerate().filter(|(_, tk)| **tk >= TRANSIENT_S) {
        row[0] = *tk;
        for (i, [e, u, u_ff]) in series.iter().enumerate() {
            row[1 + i] = e[k];
            row[1 + runs.len() + i] = u[k] - u_ff[k];
        }
        log.push_row(&row);
    }
    log
}
