//! `pamkit fit dynamic-hysteresis`: the stable dynamic hysteresis model of
//! `pamkit_identification::dynamic` fitted to one or more runs jointly (each run's states start
//! afresh), scored in free run on the validation log, plotted over time.

use crate::error::Error;
use crate::figure::{XySeries, XyStyle};
use crate::fit::outcome::{pairs, FitPlot, Outcome};
use crate::fit::{FitData, FitOptions, FittedModel};
use pamkit_identification::dynamic::{
    fit_dynamic_hysteresis, DynamicHysteresisModel, DynamicSettings, Run,
};
use pamkit_identification::{FitError, FitMetrics};
use serde_json::json;
use std::ops::Range;

/// The sample time of a run: its time column's mean step (role 2), else `--sample-time-s`.
fn sample_time(log: &FitData, args: &FitOptions) -> Result<f64, Error> {
    match (log.dt, args.sample_time_s) {
        (Some(dt), _) => Ok(dt),
        (None, Some(dt)) if dt > 0.0 && dt.is_finite() => Ok(dt),
        (None, Some(dt)) => Err(Error::invalid(
            "--sample-time-s",
            format!("must be > 0, got {dt}"),
        )),
        (None, None) => Err(log.error_at(
            Some(0),
            "no time column: name it with --column t=NAME or give --sample-time-s".into(),
        )),
    }
}

/// The sample ranges of `windows` (s from the run's start) in `run`.
fn hold_out_ranges(
    run: &FitData,
    windows: &[[f64; 2]],
    dt: f64,
) -> Result<Vec<Range<usize>>, Error> {
    windows
        .iter()
        .map(|&[t0, t1]| {
            if !(t0.is_finite() && t1.is_finite() && 0.0 <= t0 && t0 < t1) {
                return Err(Error::invalid(
                    "hold_out_s",
                    format!("window {t0}:{t1} s must have 0 <= t0 < t1"),
                ));
            }
            let n = run.len();
            let (a, b) = (
                ((t0 / dt).ceil() as usize).min(n),
                ((t1 / dt).floor() as usize + 1).min(n),
            );
            if a >= b {
                return Err(run.error_at(
                    None,
                    format!(
                        "hold-out window {t0}:{t1} s holds no sample of this log ({} s long)",
                        (n - 1) as f64 * dt
                    ),
                ));
            }
            Ok(a..b)
        })
        .collect()
}

/// The hold-out's figures: fit % on the held-out samples of the model fitted without them, of
/// the model fitted on every sample (the same settings), and the held-out model's fit % on
/// every sample of the fitted runs.
fn hold_out_scores(
    model: &DynamicHysteresisModel,
    series: &[Run],
    settings: &DynamicSettings,
    dt: f64,
    windows: &[[f64; 2]],
) -> Result<serde_json::Value, FitError> {
    let all: Vec<Run> = series.iter().map(|r| Run::new(r.input, r.output)).collect();
    let full = fit_dynamic_hysteresis(&all, dt, settings)?;
    // Each run simulated once by each model; the held-out samples (measured, simulated).
    let simulate = |m: &DynamicHysteresisModel| -> Vec<Vec<f64>> {
        series.iter().map(|r| m.simulate(r.input)).collect()
    };
    let held = |sims: &[Vec<f64>]| -> (Vec<f64>, Vec<f64>) {
        let mut out = (Vec::new(), Vec::new());
        for (r, sim) in series.iter().zip(sims) {
            for k in r.hold_out.iter().flat_map(|h| h.clone()) {
                out.0.push(r.output[k]);
                out.1.push(sim[k]);
            }
        }
        out
    };
    let held_runs = simulate(model);
    let (y, held_model) = held(&held_runs);
    let (_, full_model) = held(&simulate(&full.model));
    let every_y: Vec<f64> = series
        .iter()
        .flat_map(|r| r.output.iter().copied())
        .collect();
    let every_sim = held_runs.concat();
    Ok(json!({
        "windows_s": windows,
        "samples": y.len(),
        "fit_percent": FitMetrics::compute(&y, &held_model)?.fit_percent,
        "fit_percent_fitted_on_every_sample": FitMetrics::compute(&y, &full_model)?.fit_percent,
        "whole_run_fit_percent": FitMetrics::compute(&every_y, &every_sim)?.fit_percent,
    }))
}

/// Fits the model on `runs` (jointly), scores `validation` in free run.
pub(crate) fn fit(
    args: &FitOptions,
    train: &FitData,
    validation: Option<&FitData>,
) -> Result<Outcome, Error> {
    let runs: Vec<&FitData> = if train.parts.is_empty() {
        vec![train]
    } else {
        train.parts.iter().map(|(_, p)| p).collect()
    };
    let dt = sample_time(runs[0], args)?;
    for r in &runs[1..] {
        let d = sample_time(r, args)?;
        if (d - dt).abs() > 0.05 * dt {
            return Err(r.error_at(
                None,
                format!("sample time {d} s differs from the first log's {dt} s by more than 5 %"),
            ));
        }
    }
    let mut settings = DynamicSettings::default();
    if let Some(n) = args.operators {
        settings.plays = n;
    }
    if let Some(d) = args.g_degree {
        settings.g_degree = d;
    }
    if let Some(t) = &args.time_constants_s {
        settings.initial_time_constants_s.clone_from(t);
    }
    if let Some(n) = args.knots {
        settings.knots = n;
    }
    settings.force_time_constant_s = args.force_time_constant_s;
    let windows = args.hold_out_s.as_deref().unwrap_or(&[]);
    let held: Vec<Vec<Range<usize>>> = runs
        .iter()
        .map(|r| hold_out_ranges(r, windows, dt))
        .collect::<Result<_, _>>()?;
    let series: Vec<Run> = runs
        .iter()
        .zip(&held)
        .map(|(r, h)| Run {
            input: r.col(0),
            output: r.col(1),
            hold_out: h,
        })
        .collect();
    let fit = fit_dynamic_hysteresis(&series, dt, &settings).map_err(|e| train.fit_error(e))?;
    let hold_out = if windows.is_empty() {
        serde_json::Value::Null
    } else {
        hold_out_scores(&fit.model, &series, &settings, dt, windows)
            .map_err(|e| train.fit_error(e))?
    };
    // The static cubic alone (no knots, plays or states), for the plot's comparison.
    let cubic = DynamicSettings {
        plays: 0,
        knots: 0,
        initial_time_constants_s: Vec::new(),
        force_time_constant_s: None,
        ..settings.clone()
    };
    let cubic = fit_dynamic_hysteresis(&series, dt, &cubic).map_err(|e| train.fit_error(e))?;
    let poles = fit.model.poles();
    let model = FittedModel::DynamicHysteresis {
        input_column: runs[0].names[0].clone(),
        output_column: runs[0].names[1].clone(),
        dynamic: fit.model.clone(),
        poles: poles.clone(),
    };
    let vhat = validation.map(|v| fit.model.simulate(v.col(0)));
    let vmetrics = match (validation, &vhat) {
        (Some(v), Some(h)) => {
            Some(FitMetrics::compute(v.col(1), h).map_err(|e| Error::Fit(e.into()))?)
        }
        _ => None,
    };
    let t = |log: &FitData| -> Vec<f64> {
        let d = log.dt.unwrap_or(dt);
        (0..log.len()).map(|k| k as f64 * d).collect()
    };
    let first = runs[0];
    let yhat0 = fit.model.simulate(first.col(0));
    let mut plot = vec![
        XySeries {
            label: format!("measured {}", first.label),
            points: pairs(&t(first), first.col(1)),
            style: XyStyle::Line,
        },
        XySeries {
            label: "dynamic model (free run)".into(),
            points: pairs(&t(first), &yhat0),
            style: XyStyle::Line,
        },
    ];
    if let (Some(v), Some(h)) = (validation, &vhat) {
        plot.push(XySeries {
            label: format!("validation measured {}", v.label),
            points: pairs(&t(v), v.col(1)),
            style: XyStyle::Line,
        });
        plot.push(XySeries {
            label: "validation: static cubic".into(),
            points: pairs(&t(v), &cubic.model.simulate(v.col(0))),
            style: XyStyle::Line,
        });
        plot.push(XySeries {
            label: "validation: dynamic model (free run)".into(),
            points: pairs(&t(v), h),
            style: XyStyle::Line,
        });
    }
    let mut solver = json!({"method": "variable projection: Nelder-Mead (argmin) on ln tau, QR least squares on the rest",
                       "iterations": fit.iterations, "cost_evaluations": fit.evaluations, "termination": fit.termination,
                       "runs": runs.len(), "sample_time_s": dt, "poles": poles,
                       "free_run": "no output feedback: the fitted values are the free-run simulation"});
    if !hold_out.is_null() {
        solver["hold_out"] = hold_out;
    }
    if let Some(a) = fit.model.force_pole() {
        solver["force_pole"] = json!(a);
    }
    Ok(Outcome {
        model,
        metrics: fit.metrics,
        validation: vmetrics,
        names: fit.names,
        coefficients: fit.coefficients,
        std_errors: fit.std_errors,
        covariance: Vec::new(),
        condition: fit.condition,
        residuals: fit.residuals,
        solver,
        warnings: Vec::new(),
        plot: FitPlot {
            series: plot,
            title: format!("dynamic hysteresis: {} over time, free run", first.names[1]),
            x_label: "t, s".into(),
            y_label: first.names[1].clone(),
        },
    })
}
