//! `pamkit fit force|volume`: the static muscle force and volume polynomials of seed 001
//! eq. 2 and 4 and seed 003 eq. 4, fitted and scored on their columns.

use crate::error::Error;
use crate::figure::{XySeries, XyStyle};
use crate::fit::outcome::{covariance_rows, pairs, FitPlot, Outcome, Series3};
use crate::fit::units::{contraction_m, gauge_pa};
use crate::fit::{FitData, FitKind, FitOptions, FittedModel};
use pamkit_identification::force::{fit_force, ForceForm};
use pamkit_identification::volume::{fit_volume_bivariate, fit_volume_product};
use pamkit_identification::{FitMetrics, LsSettings, PolynomialFit};
use serde_json::json;

/// Fits `kind` (force or volume) on `train`, scores `validation`.
pub(crate) fn fit(
    kind: FitKind,
    args: &FitOptions,
    train: &FitData,
    validation: Option<&FitData>,
) -> Result<Outcome, Error> {
    let force = kind == FitKind::Force;
    let inputs = |log: &FitData| -> Result<Series3, Error> {
        Ok((
            contraction_m(log, 0, args)?,
            gauge_pa(log, 1, args.pressure_reference)?,
            log.col(2).to_vec(),
        ))
    };
    let (dl, p, y) = inputs(train)?;
    let form = args.form.as_deref();
    let mut solver = json!({"factorization": "qr", "pressure_variable": "gauge_pa", "contraction_variable": "dl_m"});
    let (poly, fit, names): (pamkit_poly::Poly, PolynomialFit, Vec<String>) = if force {
        let form = match form.unwrap_or("separable") {
            "separable" => ForceForm::Separable {
                f1_degree: args.f1_degree,
                f2_degree: args.f2_degree,
            },
            "double-sum" => ForceForm::DoubleSum {
                pressure_degree: args.p_degree.unwrap_or(3),
                contraction_degree: args.dl_degree.unwrap_or(4),
            },
            other => {
                return Err(Error::UnknownName {
                    what: "force form",
                    name: other.into(),
                    valid: "separable, double-sum".into(),
                })
            }
        };
        let fit =
            fit_force(&dl, &p, &y, form, &LsSettings::default()).map_err(|e| train.fit_error(e))?;
        solver["form"] = serde_json::to_value(form).expect("serialises");
        (fit.poly.clone(), fit, form.names())
    } else {
        let (jd, kd) = (args.dl_degree.unwrap_or(3), args.p_degree.unwrap_or(1));
        match form.unwrap_or("product") {
            "product" => {
                let f = fit_volume_product(&dl, &p, &y, jd, kd).map_err(|e| train.fit_error(e))?;
                solver["gauss_newton"] = json!({"status": f.status, "iterations": f.iterations, "termination": f.termination});
                let names = (0..=jd)
                    .map(|j| format!("a_{j}"))
                    .chain((1..=kd).map(|k| format!("b_{k}")))
                    .collect();
                let fit = PolynomialFit {
                    poly: f.poly.clone(),
                    basis: Vec::new(),
                    ls: f.ls,
                    metrics: f.metrics,
                };
                (f.poly, fit, names)
            }
            "bivariate" => {
                let fit =
                    fit_volume_bivariate(&dl, &p, &y, jd, kd).map_err(|e| train.fit_error(e))?;
                let names = fit
                    .basis
                    .iter()
                    .map(|e| format!("dl^{} p^{}", e[0], e[1]))
                    .collect();
                (fit.poly.clone(), fit, names)
            }
            other => {
                return Err(Error::UnknownName {
                    what: "volume form",
                    name: other.into(),
                    valid: "product, bivariate".into(),
                })
            }
        }
    };
    let predict = |dl: &[f64], p: &[f64]| -> Vec<f64> {
        dl.iter()
            .zip(p)
            .map(|(a, b)| poly.eval(&[*a, *b]))
            .collect()
    };
    // Force is scored where the muscle pulls (F > 0), as it is fitted.
    let keep =
        |y: &[f64]| -> Vec<usize> { (0..y.len()).filter(|&i| !force || y[i] > 0.0).collect() };
    let score = |log: &FitData| -> Result<(Vec<f64>, Vec<f64>), Error> {
        let (dl, p, y) = inputs(log)?;
        let idx = keep(&y);
        let pick = |v: &[f64]| idx.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        let yhat = predict(&pick(&dl), &pick(&p));
        Ok((pick(&y), yhat))
    };
    let (ym, yhat) = score(train)?;
    let val = validation.map(score).transpose()?;
    let vmetrics = val
        .as_ref()
        .map(|(a, b)| FitMetrics::compute(a, b))
        .transpose()
        .map_err(|e| Error::Fit(e.into()))?;
    let field = if force { "force_n" } else { "volume_m3" };
    let unit = if force { "N" } else { "m^3" };
    let lo = ym.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = ym.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut series = vec![XySeries {
        label: "fitting samples".into(),
        points: pairs(&ym, &yhat),
        style: XyStyle::Points,
    }];
    if let Some((a, b)) = &val {
        series.push(XySeries {
            label: "validation samples".into(),
            points: pairs(a, b),
            style: XyStyle::Points,
        });
    }
    series.push(XySeries {
        label: "model = measured".into(),
        points: vec![(lo, lo), (hi, hi)],
        style: XyStyle::Line,
    });
    let model = if force {
        FittedModel::Force { force_n: poly }
    } else {
        FittedModel::Volume { volume_m3: poly }
    };
    Ok(Outcome {
        model,
        metrics: fit.metrics,
        validation: vmetrics,
        names,
        coefficients: fit.ls.theta.clone(),
        std_errors: fit.ls.std_errors.clone(),
        covariance: covariance_rows(&fit.ls),
        condition: fit.ls.condition,
        residuals: fit.ls.residuals.clone(),
        solver,
        warnings: Vec::new(),
        plot: FitPlot {
            series,
            title: format!("{kind} fit: model against measured"),
            x_label: format!("measured {field}, {unit}"),
            y_label: format!("model {field}, {unit}"),
        },
    })
}
