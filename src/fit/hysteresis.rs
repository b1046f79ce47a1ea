//! `pamkit fit hysteresis|aspi` (`pamkit::fit`): PI (with its inverse) and ASPI fits of an input/output log,
//! scored, written and plotted the same way.

use crate::error::Error;
use crate::figure::{XySeries, XyStyle};
use crate::fit::outcome::{pairs, FitPlot, Outcome};
use crate::fit::{FitData, FitKind, FitOptions, FittedModel};
use pamkit_identification::aspi::{fit_aspi, AspiSettings};
use pamkit_identification::hysteresis::{fit_pi, HysteresisFit, PiSettings};
use pamkit_identification::FitMetrics;
use serde_json::{json, Value};

fn hysteresis_solver<M>(fit: &HysteresisFit<M>) -> Value {
    let s = &fit.solution;
    json!({"method": "nnls (clarabel, residual form)", "status": s.status, "iterations": s.iterations,
           "kkt": s.kkt, "at_bound": s.at_bound})
}

/// A model's output series for an input series.
type Simulate = Box<dyn Fn(&[f64]) -> Vec<f64>>;

/// A fitted PI or ASPI model, type-erased for the shared scoring and plotting.
struct HysteresisPart {
    model: FittedModel,
    simulate: Simulate,
    names: Vec<String>,
    solver: Value,
    solution: pamkit_identification::Nnls,
    metrics: FitMetrics,
    condition: f64,
}

impl HysteresisPart {
    fn new<M: 'static>(
        fit: HysteresisFit<M>,
        model: FittedModel,
        simulate: impl Fn(&M, &[f64]) -> Vec<f64> + 'static,
    ) -> HysteresisPart {
        let solver = hysteresis_solver(&fit);
        let m = fit.model;
        HysteresisPart {
            model,
            simulate: Box::new(move |z| simulate(&m, z)),
            names: fit.names,
            solver,
            solution: fit.solution,
            metrics: fit.metrics,
            condition: fit.condition,
        }
    }
}

/// Fits `kind` (`hysteresis` or `aspi`) on `train`, scores `validation`.
pub(crate) fn fit(
    kind: FitKind,
    args: &FitOptions,
    train: &FitData,
    validation: Option<&FitData>,
) -> Result<Outcome, Error> {
    let (z, y) = (train.col(0), train.col(1));
    let (input_column, output_column) = (train.names[0].clone(), train.names[1].clone());
    let mut warnings = Vec::new();
    let part = if kind == FitKind::Hysteresis {
        let settings = PiSettings {
            operators: args.operators.unwrap_or(10),
            thresholds: args.thresholds.clone(),
            offset: !args.no_offset,
            nonnegative: !args.free_weights,
            ..PiSettings::default()
        };
        let fit = fit_pi(z, y, &settings).map_err(|e| train.fit_error(e))?;
        let inverse = match fit.model.inverse() {
            Ok(inv) => Some(inv),
            Err(e) => {
                warnings.push(format!("no inverse: {e}"));
                None
            }
        };
        let model = FittedModel::Hysteresis {
            input_column,
            output_column,
            pi: fit.model.clone(),
            inverse,
        };
        HysteresisPart::new(fit, model, |m, z| m.simulate(z))
    } else {
        let mut settings = AspiSettings {
            plays: args.operators.unwrap_or(4),
            thresholds: args.thresholds.clone(),
            nonnegative: !args.free_weights,
            ..AspiSettings::default()
        };
        if let Some(c) = &args.shift_factors {
            settings.shift_factors.clone_from(c);
        }
        if args.no_shifts {
            settings.shift_factors.clear();
        }
        if let Some(d) = args.g_degree {
            settings.g_degree = d;
        }
        let fit = fit_aspi(z, y, &settings).map_err(|e| train.fit_error(e))?;
        let model = FittedModel::Aspi {
            input_column,
            output_column,
            aspi: fit.model.clone(),
        };
        HysteresisPart::new(fit, model, |m, z| m.simulate(z))
    };
    let yhat = (part.simulate)(z);
    let vhat = validation.map(|v| (part.simulate)(v.col(0)));
    let HysteresisPart {
        model,
        names,
        solver,
        solution: sol,
        metrics,
        condition,
        ..
    } = part;
    if !sol.kkt.satisfied(1e-6) {
        warnings.push(format!("KKT residuals above 1e-6: {:?}", sol.kkt));
    }
    let vmetrics = match (validation, &vhat) {
        (Some(v), Some(h)) => {
            Some(FitMetrics::compute(v.col(1), h).map_err(|e| Error::Fit(e.into()))?)
        }
        _ => None,
    };
    let mut series = vec![
        XySeries {
            label: "measured".into(),
            points: pairs(z, y),
            style: XyStyle::Line,
        },
        XySeries {
            label: format!("{kind} model"),
            points: pairs(z, &yhat),
            style: XyStyle::Line,
        },
    ];
    if let (Some(v), Some(h)) = (validation, &vhat) {
        series.push(XySeries {
            label: "validation measured".into(),
            points: pairs(v.col(0), v.col(1)),
            style: XyStyle::Line,
        });
        series.push(XySeries {
            label: "validation model".into(),
            points: pairs(v.col(0), h),
            style: XyStyle::Line,
        });
    }
    Ok(Outcome {
        model,
        metrics,
        validation: vmetrics,
        names,
        coefficients: sol.theta.clone(),
        std_errors: sol.std_errors.clone(),
        covariance: Vec::new(),
        condition,
        residuals: sol.residuals.clone(),
        solver,
        warnings: std::mem::take(&mut warnings),
        plot: FitPlot {
            series,
            title: format!("{kind} loop: {} against {}", train.names[1], train.names[0]),
            x_label: train.names[0].clone(),
            y_label: train.names[1].clone(),
        },
    })
}
