//! The model classes behind `pamkit fit KIND`: unit conversion at the edge, the fit, the
//! validation score, the model file and the plot of each kind.

use crate::cli::fit_log::LogData;
use crate::cli::plot::{XySeries, XyStyle};
use crate::error::Error;
use crate::plant::muscle::P_ATM_PA;
use crate::units::unit_of;
use clap::Args;
use pamkit_identification::force::{fit_force, ForceForm};
use pamkit_identification::savgol::SavGolSettings;
use pamkit_identification::volume::{fit_volume_bivariate, fit_volume_product};
use pamkit_identification::{FitMetrics, LsSettings, PolynomialFit};
use serde_json::{json, Value};
use std::path::PathBuf;

/// Options of the individual kinds (each kind reads its own).
#[derive(Args, Debug)]
pub(crate) struct KindArgs {
    /// force/volume: the pressure column is `gauge` or `absolute` (rig logs: absolute bar).
    #[arg(long, default_value = "absolute", value_name = "gauge|absolute")]
    pub(crate) pressure_reference: String,
    /// force/volume: the contraction column is relative (shortening / nominal length);
    /// multiply by this nominal length, m (needed when the column's unit is not `_m`).
    #[arg(long, value_name = "M")]
    pub(crate) nominal_length_m: Option<f64>,
    /// force: `separable` (seed 001 eq. 4) or `double-sum` (seed 003 eq. 4); volume: `product`
    /// (seed 001 eq. 2) or `bivariate`.
    #[arg(long)]
    pub(crate) form: Option<String>,
    /// force separable: degree of F1.
    #[arg(long, default_value_t = 3)]
    pub(crate) f1_degree: u32,
    /// force separable: degree of F2.
    #[arg(long, default_value_t = 5)]
    pub(crate) f2_degree: u32,
    /// force double-sum: highest pressure power; volume: degree in p.
    #[arg(long)]
    pub(crate) p_degree: Option<u32>,
    /// force double-sum: highest contraction power; volume: degree in dl.
    #[arg(long)]
    pub(crate) dl_degree: Option<u32>,
    /// hysteresis: number of plays (default 10); aspi, dynamic-hysteresis: (default 4).
    #[arg(long)]
    pub(crate) operators: Option<usize>,
    /// hysteresis/aspi: explicit play thresholds, comma separated (input units).
    #[arg(long, value_delimiter = ',')]
    pub(crate) thresholds: Option<Vec<f64>>,
    /// hysteresis/aspi: operator weights of either sign (plain least squares) instead of >= 0.
    #[arg(long)]
    pub(crate) free_weights: bool,
    /// dynamic-hysteresis: initial relaxation time constants, s, comma separated (0.3,5).
    #[arg(long, value_delimiter = ',')]
    pub(crate) time_constants_s: Option<Vec<f64>>,
    /// dynamic-hysteresis: sample time, s, for a log without time column.
    #[arg(long, value_name = "S")]
    pub(crate) sample_time_s: Option<f64>,
    /// hysteresis: no constant offset.
    #[arg(long)]
    pub(crate) no_offset: bool,
    /// aspi: shift factors, comma separated (default 0.5,0.7,0.9).
    #[arg(long, value_delimiter = ',')]
    pub(crate) shift_factors: Option<Vec<f64>>,
    /// aspi: no shift operators (with `--operators 0`: the static polynomial g alone).
    #[arg(long, conflicts_with = "shift_factors")]
    pub(crate) no_shifts: bool,
    /// aspi, dynamic-hysteresis: degree of g(z) (default 3).
    #[arg(long)]
    pub(crate) g_degree: Option<usize>,
    /// pma: known driven mass, kg (default: estimated).
    #[arg(long)]
    pub(crate) mass_kg: Option<f64>,
    /// pma: leave out samples slower than this, m/s (default 0.005).
    #[arg(long)]
    pub(crate) min_speed_mps: Option<f64>,
    /// pma/pressure: Savitzky-Golay half window, samples (default 10).
    #[arg(long)]
    pub(crate) half_window: Option<usize>,
    /// pressure: rig whose muscle volume and gas temperature the pressure log belongs to.
    #[arg(long, default_value = "linear-axis")]
    pub(crate) rig: String,
    /// pressure: that rig's parameter file (default: embedded).
    #[arg(long, value_name = "FILE")]
    pub(crate) rig_file: Option<PathBuf>,
}

/// What to plot.
pub(crate) struct PlotSpec {
    pub series: Vec<XySeries>,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
}

/// Everything a fit hands to the report, model file and plot.
pub(crate) struct FitOutcome {
    pub model: Value,
    pub metrics: FitMetrics,
    pub validation: Option<FitMetrics>,
    pub names: Vec<String>,
    pub coefficients: Vec<f64>,
    pub std_errors: Vec<f64>,
    /// Parameter covariance `sigma^2 (Phi^T Phi)^-1`, row by row (empty where the kind has none).
    pub covariance: Vec<Vec<f64>>,
    pub condition: f64,
    pub residuals: Vec<f64>,
    pub solver: Value,
    pub warnings: Vec<String>,
    pub plot: PlotSpec,
}

/// A least-squares covariance matrix as rows (the fit report's `covariance`).
pub(crate) fn covariance_rows(ls: &pamkit_identification::LeastSquares) -> Vec<Vec<f64>> {
    let c = &ls.covariance;
    (0..c.nrows())
        .map(|i| (0..c.ncols()).map(|j| c[(i, j)]).collect())
        .collect()
}

/// Three sample series (inputs and output, or time, measured and model).
pub(crate) type Series3 = (Vec<f64>, Vec<f64>, Vec<f64>);

pub(crate) fn pairs(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    x.iter().copied().zip(y.iter().copied()).collect()
}

impl KindArgs {
    /// The degrees and operator counts against [`crate::limits::FIT_DEGREE`] and
    /// [`crate::limits::FIT_OPERATORS`], before a log is read or a basis built.
    pub(crate) fn check_sizes(&self) -> Result<(), Error> {
        use crate::limits::{check, FIT_DEGREE, FIT_OPERATORS};
        let degrees = [
            ("f1_degree", Some(self.f1_degree as usize)),
            ("f2_degree", Some(self.f2_degree as usize)),
            ("p_degree", self.p_degree.map(|d| d as usize)),
            ("dl_degree", self.dl_degree.map(|d| d as usize)),
            ("g_degree", self.g_degree),
        ];
        for (field, d) in degrees {
            check(&FIT_DEGREE, field, d.unwrap_or(0))?;
        }
        let counts = [
            ("operators", self.operators),
            ("thresholds", self.thresholds.as_ref().map(Vec::len)),
            ("shift_factors", self.shift_factors.as_ref().map(Vec::len)),
        ];
        for (field, n) in counts {
            check(&FIT_OPERATORS, field, n.unwrap_or(0))?;
        }
        Ok(())
    }
}

/// Gauge pressure in Pa from a column whose unit is its name's suffix.
pub(crate) fn gauge_pa(log: &LogData, j: usize, reference: &str) -> Result<Vec<f64>, Error> {
    let name = &log.names[j];
    let scale = match unit_of(name) {
        "bar" => 1e5,
        "kpa" => 1e3,
        "pa" => 1.0,
        _ => {
            return Err(log.error_at(
                Some(0),
                format!(
                "cannot tell the unit of pressure column `{name}`: name it *_bar, *_kpa or *_pa"
            ),
            ))
        }
    };
    let offset = match reference {
        "gauge" => 0.0,
        "absolute" => P_ATM_PA,
        other => {
            return Err(Error::UnknownName {
                what: "pressure reference",
                name: other.into(),
                valid: "gauge, absolute".into(),
            })
        }
    };
    Ok(log.col(j).iter().map(|v| v * scale - offset).collect())
}

/// Contraction in m: as is for `_m` columns, else relative times `--nominal-length-m`.
pub(crate) fn contraction_m(log: &LogData, j: usize, args: &KindArgs) -> Result<Vec<f64>, Error> {
    let name = &log.names[j];
    match (unit_of(name), args.nominal_length_m) {
        ("m", _) => Ok(log.col(j).to_vec()),
        (_, Some(l0)) if l0 > 0.0 && l0.is_finite() => Ok(log.col(j).iter().map(|c| c * l0).collect()),
        _ => Err(log.error_at(
            Some(0),
            format!("contraction column `{name}` is not in m (*_m): give --nominal-length-m for a relative contraction"),
        )),
    }
}

/// Runs the fit of `kind` on `train`, scores `validation`.
pub(crate) fn fit_kind(
    kind: &str,
    args: &KindArgs,
    train: &LogData,
    validation: Option<&LogData>,
) -> Result<FitOutcome, Error> {
    match kind {
        "force" | "volume" => fit_static(kind, args, train, validation),
        "hysteresis" | "aspi" => crate::cli::fit_hysteresis::fit(kind, args, train, validation),
        "dynamic-hysteresis" => crate::cli::fit_dynamic::fit(args, train, validation),
        "pma" => super::fit_pma::fit_pma_kind(args, train, validation),
        _ => crate::cli::fit_pressure::fit_pressure_kind(args, train, validation),
    }
}

fn fit_static(
    kind: &str,
    args: &KindArgs,
    train: &LogData,
    validation: Option<&LogData>,
) -> Result<FitOutcome, Error> {
    let inputs = |log: &LogData| -> Result<Series3, Error> {
        Ok((
            contraction_m(log, 0, args)?,
            gauge_pa(log, 1, &args.pressure_reference)?,
            log.col(2).to_vec(),
        ))
    };
    let (dl, p, y) = inputs(train)?;
    let form = args.form.as_deref();
    let mut solver = json!({"factorization": "qr", "pressure_variable": "gauge_pa", "contraction_variable": "dl_m"});
    let (poly, fit, names): (pamkit_poly::Poly, PolynomialFit, Vec<String>) = if kind == "force" {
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
    let keep = |y: &[f64]| -> Vec<usize> {
        (0..y.len())
            .filter(|&i| kind != "force" || y[i] > 0.0)
            .collect()
    };
    let score = |log: &LogData| -> Result<(Vec<f64>, Vec<f64>), Error> {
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
    let field = if kind == "force" {
        "force_n"
    } else {
        "volume_m3"
    };
    let unit = if kind == "force" { "N" } else { "m^3" };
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
    Ok(FitOutcome {
        model: json!({"kind": kind, field: poly}),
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
        plot: PlotSpec {
            series,
            title: format!("{kind} fit: model against measured"),
            x_label: format!("measured {field}, {unit}"),
            y_label: format!("model {field}, {unit}"),
        },
    })
}

pub(crate) fn savgol(args: &KindArgs) -> SavGolSettings {
    SavGolSettings {
        half_window: args.half_window.unwrap_or(10),
        ..SavGolSettings::default()
    }
}
