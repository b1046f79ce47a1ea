//! `pamkit compare`: every controller of a scenario's rig on the same scenario, their metrics
//! as a Markdown table and the comparison JSON of DESIGN.md
//! (`{"scenario", "rows": [{"controller", "metrics": {...}}]}`), and an overlay of their
//! tracking errors and inputs.
//!
//! Tracking metrics are taken after the transient ([`TRANSIENT_S`]) so that they measure the
//! steady tracking the seeds compare, not the recovery from the initial offset.

use crate::cascade::closed_loop::{run_closed_loop, ClosedLoopRun};
use crate::cascade::controller_id::ControllerId;
use crate::cascade::controllers::controllers_for;
use crate::cascade::scenario::Scenario;
use crate::control::tunable::Tuning;
use crate::error::Error;
use crate::log::Log;
use crate::plant::simulate::SimOptions;
use crate::plant::{RigName, RigParams};
use crate::table::write_atomically;
use serde::Serialize;
use std::path::Path;

/// Start of the metrics window of sine-tracking scenarios, s: half a period of seed 000's
/// 0.1 Hz sine, by when the slowest designed mode (the LQR's integral, about 1 s) has settled.
/// Move scenarios (ramps) are measured from the start of their move.
pub const TRANSIENT_S: f64 = 5.0;

/// Settling band of the step metrics: 2 % of the move (the usual definition).
pub const SETTLING_BAND: f64 = 0.02;

/// The metrics of one run (units of the rig's output and input: m and N on the single
/// muscle, rad and V on the arm).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Metrics {
    /// Largest |tracking error| in the metrics window.
    pub tracking_max_abs: f64,
    /// RMS tracking error in the metrics window.
    pub tracking_rms: f64,
    /// Largest |tracking error| over the last 10 % of the run.
    pub steady_state_abs: f64,
    /// `sum |u_k - u_(k-1)|` in the window: the chattering measure.
    pub control_total_variation: f64,
    /// Largest |u| over the whole run.
    pub control_peak_abs: f64,
    /// High-frequency RMS of the inputs, the worst input (`crate::cascade::effort`).
    pub input_hf_rms: f64,
    /// Mean absolute input change per second, the worst input.
    pub input_mean_abs_rate: f64,
    /// Fraction of samples at an input limit, the worst input (`null` without limits).
    pub saturated_fraction: Option<f64>,
    /// Move scenarios: time from 10 % to 90 % of the move, s (`null` if never reached).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rise_time_s: Option<Option<f64>>,
    /// Move scenarios: from the start of the move until the output stays within 2 % of the
    /// move of its target, s (`null` if it does not settle).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub settling_time_s: Option<Option<f64>>,
    /// Move scenarios: overshoot beyond the target, percent of the move.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub overshoot_percent: Option<f64>,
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

/// A single move of the scenario's first output: start time, start and target values.
fn single_move(scenario: &Scenario) -> Option<(f64, f64, f64)> {
    let list = scenario.reference.moves();
    match (scenario.reference.sine(), list.moves()) {
        (None, [m]) => Some((m.t_s, list.initial()[0], m.targets[0])),
        _ => None,
    }
}

/// Rise time, settling time and overshoot of `y(t)` for a move from `y0` to `y1` at `t0`.
pub fn step_metrics(
    t: &[f64],
    y: &[f64],
    (t0, y0, y1): (f64, f64, f64),
) -> (Option<f64>, Option<f64>, f64) {
    let span = y1 - y0;
    let progress = |v: f64| (v - y0) / span;
    let first = |level: f64| {
        t.iter()
            .zip(y)
            .find(|(_, v)| progress(**v) >= level)
            .map(|(ti, _)| *ti)
    };
    let rise = first(0.1).zip(first(0.9)).map(|(a, b)| b - a);
    let last_out = t
        .iter()
        .zip(y)
        .rposition(|(_, v)| (progress(*v) - 1.0).abs() > SETTLING_BAND);
    let settling = match last_out {
        Some(k) if k + 1 < t.len() => Some((t[k + 1] - t0).max(0.0)),
        Some(_) => None,
        None => Some(0.0),
    };
    let peak = y
        .iter()
        .map(|v| progress(*v))
        .fold(f64::NEG_INFINITY, f64::max);
    (rise, settling, 100.0 * (peak - 1.0).max(0.0))
}

/// The metrics of a closed-loop run on `scenario`.
pub fn metrics_of(run: &ClosedLoopRun, scenario: &Scenario) -> Metrics {
    let column = |name: &str| run.log.column(name).unwrap_or_default();
    let (t, e, u) = (
        column("t_s"),
        column(run.error_column),
        column(run.input_column),
    );
    let step = single_move(scenario);
    let effort = run
        .summary
        .effort
        .as_ref()
        .map(|e| e.worst)
        .unwrap_or_default();
    // Moves are measured from their start (before it the loop may still settle its initial
    // state), tracking scenarios after the transient.
    let transient_s = step.map_or(TRANSIENT_S, |(t0, _, _)| t0);
    let end = t.last().copied().unwrap_or(0.0);
    let after = |from: f64| t.iter().position(|&ti| ti >= from).unwrap_or(t.len());
    let (k0, k_last) = (after(transient_s.min(end)), after(0.9 * end));
    let window = &e[k0..];
    let max_abs = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let (rise, settling, overshoot) = match step {
        Some(m) => {
            let y = column(run.output_column);
            let (a, b, c) = step_metrics(&t[k0..], &y[k0..], m);
            (Some(a), Some(b), Some(c))
        }
        None => (None, None, None),
    };
    Metrics {
        tracking_max_abs: max_abs(window),
        tracking_rms: (window.iter().map(|x| x * x).sum::<f64>() / window.len().max(1) as f64)
            .sqrt(),
        steady_state_abs: max_abs(&e[k_last..]),
        control_total_variation: u[k0..].windows(2).map(|w| (w[1] - w[0]).abs()).sum(),
        control_peak_abs: max_abs(&u),
        input_hf_rms: effort.input_hf_rms,
        input_mean_abs_rate: effort.input_mean_abs_rate,
        saturated_fraction: effort.saturated_fraction,
        rise_time_s: rise,
        settling_time_s: settling,
        overshoot_percent: overshoot,
    }
}

/// Runs every controller of the scenario's rig; returns the comparison and the runs.
pub fn run_comparison(
    params: &RigParams,
    scenario: &Scenario,
    options: &SimOptions,
) -> Result<(Comparison, Vec<ClosedLoopRun>), Error> {
    run_comparison_tuned(params, scenario, options, &CompareWith::default())
}

/// What a comparison changes from the defaults: tuned values, and a plant apart from the
/// controllers' model.
#[derive(Clone, Copy, Debug, Default)]
pub struct CompareWith<'a> {
    /// Tuned values by controller (`pamkit tune`; the last one given for a controller wins).
    pub tunings: &'a [(ControllerId, Tuning)],
    /// The plant simulated (`--plant-file`); `None`: the controllers' model itself.
    pub plant: Option<&'a RigParams>,
}

/// As [`run_comparison`], with the changes of `with`: each controller of `with.tunings`
/// built with its tuned values, the others with their defaults (a tuning of a controller the
/// scenario does not run is an error naming it); every controller designed on `params` and
/// run on `with.plant` where given.
pub fn run_comparison_tuned(
    params: &RigParams,
    scenario: &Scenario,
    options: &SimOptions,
    with: &CompareWith<'_>,
) -> Result<(Comparison, Vec<ClosedLoopRun>), Error> {
    let tunings = with.tunings;
    let plant = with.plant.unwrap_or(params);
    plant.require_rig(params.name(), "plant")?;
    let ids = controllers_for(scenario);
    if ids.is_empty() {
        return Err(Error::invalid(
            "scenario",
            format!(
                "no closed-loop controllers on {} yet",
                scenario.rig.as_str()
            ),
        ));
    }
    if let Some((id, _)) = tunings.iter().find(|(c, _)| !ids.contains(c)) {
        return Err(Error::invalid(
            "tuned",
            format!("{id} does not run on scenario {}", scenario.name),
        ));
    }
    let mut rows = Vec::new();
    let mut runs = Vec::new();
    for id in ids {
        let none = Tuning::none();
        // The last tuning given for a controller is the one it runs with.
        let tuning = tunings
            .iter()
            .rev()
            .find(|(c, _)| *c == id)
            .map_or(&none, |(_, t)| t);
        let mut controller =
            id.build_tuned_for_scenario(params, scenario, options, None, tuning)?;
        let run = run_closed_loop(
            plant,
            scenario,
            controller.as_mut(),
            options,
            &mut |_, _| {},
        )?;
        rows.push(Row {
            controller: id.to_string(),
            metrics: metrics_of(&run, scenario),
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

/// How a table shows a rig's output and input: unit names and the factors from SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplayUnits {
    /// Output unit name (`mm`, `deg`).
    pub output: &'static str,
    /// SI output to the displayed unit.
    pub output_scale: f64,
    /// Input unit name (`N`, `V`).
    pub input: &'static str,
}

impl DisplayUnits {
    /// The units of `rig`'s tables: mm and N on the single muscle, mm and V (valve commands)
    /// on the two axes, degrees and V on the arm.
    pub fn of(rig: RigName) -> DisplayUnits {
        match rig {
            RigName::LinearAxis | RigName::HighSpeedAxis => DisplayUnits {
                output: "mm",
                output_scale: 1e3,
                input: "V",
            },
            RigName::IkerlanArm => DisplayUnits {
                output: "deg",
                output_scale: 180.0 / std::f64::consts::PI,
                input: "V",
            },
            _ => DisplayUnits {
                output: "mm",
                output_scale: 1e3,
                input: "N",
            },
        }
    }
}

fn cell(v: Option<Option<f64>>) -> String {
    match v {
        Some(Some(x)) => format!("{x:.3}"),
        Some(None) => "never".into(),
        None => "-".into(),
    }
}

impl Comparison {
    /// The Markdown table in `units`; move scenarios add rise, settling and overshoot.
    pub fn markdown(&self, units: DisplayUnits) -> String {
        let moves = self.rows.iter().any(|r| r.metrics.rise_time_s.is_some());
        let (o, i) = (units.output, units.input);
        let mut s = format!(
            "| controller | max error ({o}) | RMS error ({o}) | final error ({o}) | input TV ({i}) | peak input ({i}) | input HF RMS ({i}) | input rate ({i}/s) | saturated (%) |"
        );
        s += if moves {
            " rise (s) | settling (s) | overshoot (%) |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n"
        } else {
            "\n|---|---|---|---|---|---|---|---|---|\n"
        };
        for r in &self.rows {
            let m = &r.metrics;
            let k = units.output_scale;
            s += &format!(
                "| {} | {:.4} | {:.4} | {:.4} | {:.4e} | {:.3} | {:.4} | {:.4} | {} |",
                r.controller,
                m.tracking_max_abs * k,
                m.tracking_rms * k,
                m.steady_state_abs * k,
                m.control_total_variation,
                m.control_peak_abs,
                m.input_hf_rms,
                m.input_mean_abs_rate,
                crate::cascade::effort::percent_cell(m.saturated_fraction),
            );
            if moves {
                s += &format!(
                    " {} | {} | {:.2} |",
                    cell(m.rise_time_s),
                    cell(m.settling_time_s),
                    m.overshoot_percent.unwrap_or(0.0)
                );
            }
            s += "\n";
        }
        s
    }

    /// Writes the comparison JSON (atomically).
    pub fn write_json(&self, path: &Path) -> Result<(), Error> {
        let text = serde_json::to_string_pretty(self).expect("the comparison serialises");
        write_atomically(path, |w| writeln!(w, "{text}"))
    }
}

/// The overlay, for the command line's `plot_log` (one panel per unit). Runs with a feedforward
/// column (`u_ff_n`, the single muscle), after the transient: each run's tracking error
/// (`e_<controller>_m`) and feedback share of the input, `u - u_ff` (`du_<controller>_n`,
/// where chattering shows). Other runs, whole: the reference and each run's output
/// (`<controller>_rad`) and input (`u_<controller>_v`), as the seed 002 figures show them.
pub fn overlay(comparison: &Comparison, runs: &[ClosedLoopRun]) -> Log {
    let Some(first) = runs.first() else {
        return Log::new(vec!["t_s".into()]);
    };
    let column = |run: &ClosedLoopRun, name: &str| run.log.column(name).unwrap_or_default();
    let tracking = first.log.column("u_ff_n").is_some();
    let unit = |c: &str| crate::units::unit_of(c).to_string();
    let (out_unit, in_unit) = (unit(first.output_column), unit(first.input_column));
    let mut columns = vec!["t_s".to_string()];
    let mut series: Vec<Vec<f64>> = Vec::new();
    if !tracking {
        columns.push(format!("reference_{out_unit}"));
        let (y, e) = (
            column(first, first.output_column),
            column(first, first.error_column),
        );
        series.push(y.iter().zip(&e).map(|(y, e)| y + e).collect());
    }
    for (r, run) in comparison.rows.iter().zip(runs) {
        if tracking {
            columns.push(format!("e_{}_{out_unit}", r.controller));
            series.push(column(run, run.error_column));
        } else {
            columns.push(format!("{}_{out_unit}", r.controller));
            series.push(column(run, run.output_column));
        }
    }
    for (r, run) in comparison.rows.iter().zip(runs) {
        let u = column(run, run.input_column);
        if tracking {
            columns.push(format!("du_{}_{in_unit}", r.controller));
            let u_ff = column(run, "u_ff_n");
            series.push(u.iter().zip(&u_ff).map(|(u, f)| u - f).collect());
        } else {
            columns.push(format!("u_{}_{in_unit}", r.controller));
            series.push(u);
        }
    }
    let t = column(first, "t_s");
    let from = if tracking { TRANSIENT_S } else { 0.0 };
    let mut log = Log::new(columns);
    let mut row = vec![0.0; 1 + series.len()];
    for (k, tk) in t.iter().enumerate().filter(|(_, tk)| **tk >= from) {
        row[0] = *tk;
        for (slot, s) in row[1..].iter_mut().zip(&series) {
            *slot = s[k];
        }
        log.push_row(&row);
    }
    log
}
