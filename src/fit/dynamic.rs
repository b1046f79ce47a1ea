//! `pamkit fit dynamic-hysteresis`: the stable dynamic hysteresis model of
//! `pamkit_identification::dynamic` fitted to one or more runs jointly (each run's states start
//! afresh), scored in free run on the validation log, plotted over time.

use crate::error::Error;
use crate::figure::{XySeries, XyStyle};
use crate::fit::outcome::{pairs, FitPlot, Outcome};
use crate::fit::{FitData, FitOptions, FittedModel};
use pamkit_identification::dynamic::{fit_dynamic_hysteresis, DynamicSettings, Run};
use pamkit_identification::FitMetrics;
use serde_json::json;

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
    let series: Vec<Run> = runs
        .iter()
        .map(|r| Run {
            input: r.col(0),
            output: r.col(1),
        })
        .collect();
    let fit = fit_dynamic_hysteresis(&series, dt, &settings).map_err(|e| train.fit_error(e))?;
    // The static cubic alone (no plays, no states), for the plot's comparison.
    let cubic = DynamicSettings {
        plays: 0,
        initial_time_constants_s: Vec::new(),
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
        solver: json!({"method": "variable projection: Nelder-Mead (argmin) on ln tau, QR least squares on the rest",
                       "iterations": fit.iterations, "cost_evaluations": fit.evaluations, "termination": fit.termination,
                       "runs": runs.len(), "sample_time_s": dt, "poles": poles,
                       "free_run": "no output feedback: the fitted values are the free-run simulation"}),
        warnings: Vec::new(),
        plot: FitPlot {
            series: plot,
            title: format!("dynamic hysteresis: {} over time, free run", first.names[1]),
            x_label: "t, s".into(),
            y_label: first.names[1].clone(),
        },
    })
}
