//! `pamkit fit pma`: the PMA spring and damper `K(x)`, `B(x')` per inflation/deflation mode
//! of seed 000 eq. 1-3 from a motion log (`pamkit_identification::pma`), its validation
//! score and model file.

use crate::error::Error;
use crate::figure::{XySeries, XyStyle};
use crate::fit::outcome::{covariance_rows, pairs, savgol, FitPlot, Outcome, Series3};
use crate::fit::{FitData, FitOptions, FittedModel};
use pamkit_identification::pma::{fit_pma, PmaSettings};
use pamkit_identification::FitMetrics;
use serde_json::json;

/// Fits the pma model on `train`, scores `validation`.
pub(crate) fn fit(
    args: &FitOptions,
    train: &FitData,
    validation: Option<&FitData>,
) -> Result<Outcome, Error> {
    let mut settings = PmaSettings {
        mass_kg: args.mass_kg,
        savgol: savgol(args),
        ..PmaSettings::default()
    };
    if let Some(v) = args.min_speed_mps {
        settings.min_speed_mps = v;
    }
    let dt = train.dt.expect("pma logs have a time column");
    let fit = fit_pma(train.col(1), train.col(2), dt, &settings).map_err(|e| train.fit_error(e))?;
    let score = |log: &FitData| -> Result<Series3, Error> {
        let (used, uhat) = fit
            .predict(log.col(1), log.dt.expect("time column"), &settings)
            .map_err(|e| log.fit_error(e))?;
        Ok((
            used.iter().map(|&k| log.col(0)[k]).collect(),
            used.iter().map(|&k| log.col(2)[k]).collect(),
            uhat,
        ))
    };
    let (t, u, uhat) = score(train)?;
    let val = validation.map(score).transpose()?;
    let vmetrics = val
        .as_ref()
        .map(|(_, a, b)| FitMetrics::compute(a, b))
        .transpose()
        .map_err(|e| Error::Fit(e.into()))?;
    let model = FittedModel::Pma {
        mass_kg: fit.mass_kg,
        spring_inflation: fit.spring_inflation,
        spring_deflation: fit.spring_deflation,
        damping_inflation: fit.damping_inflation,
        damping_deflation: fit.damping_deflation,
    };
    Ok(Outcome {
        model,
        metrics: fit.metrics,
        validation: vmetrics,
        names: fit.names.clone(),
        coefficients: fit.ls.theta.clone(),
        std_errors: fit.ls.std_errors.clone(),
        covariance: covariance_rows(&fit.ls),
        condition: fit.ls.condition,
        residuals: fit.ls.residuals.clone(),
        solver: json!({"factorization": "qr", "savgol": settings.savgol, "min_speed_mps": settings.min_speed_mps,
                       "samples_left_out": train.col(0).len() - fit.used.len()}),
        warnings: Vec::new(),
        plot: FitPlot {
            series: vec![
                XySeries {
                    label: "measured u".into(),
                    points: pairs(&t, &u),
                    style: XyStyle::Points,
                },
                XySeries {
                    label: "model u".into(),
                    points: pairs(&t, &uhat),
                    style: XyStyle::Points,
                },
            ],
            title: "pma fit: input force, measured and model".into(),
            x_label: "t, s".into(),
            y_label: "u, N".into(),
        },
    })
}
