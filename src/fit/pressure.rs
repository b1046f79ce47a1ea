//! `pamkit fit pressure`: the pressure dynamics of seed 001 eq. 3 from a pressure log.
//!
//! - Always: the polytropic exponent `n` ([`fit_polytropic`]), with the muscle volume and gas
//!   temperature of `--rig`.
//! - With a valve-command column (role `u`, default name `u_v`): also the valve's flow
//!   characteristic `mdot(u, p)` (seed 001 section 5.2), the ISO 6358 model of
//!   [`crate::plant::valve`] with the rig's neutral/full-scale voltages, supply, exhaust and
//!   laminar ratio. Its conductance `C` and critical pressure ratio `b` are fitted by the
//!   generic one-parameter variable projection of the identification crate
//!   ([`fit_separable`]: for fixed `b` the flow is linear in `C`). The ISO 6358 specifics stay
//!   here, beside the valve model they evaluate, because the identification crate does not
//!   know the rigs.
//!
//! The model file holds `polytropic_exponent` and, with the valve fit, `valve` with `C`, `b` and
//! the nominal flow that gives this `C` at that `b` (the rig's parameterisation);
//! `pamkit fit merge` writes both into the rig.

use crate::error::Error;
use crate::figure::{XySeries, XyStyle};
use crate::fit::outcome::{pairs, savgol, FitPlot, Outcome};
use crate::fit::units::{contraction_m, gauge_pa};
use crate::fit::{FitData, FitOptions, FittedModel, ValveModel};
use crate::plant::muscle::{Muscle, P_ATM_PA};
use crate::plant::valve::{Valve, ValveParams};
use crate::plant::RigParams;
use pamkit_identification::pressure::{fit_polytropic, VolumeSample};
use pamkit_identification::separable::{
    fit_separable, SeparableFit, SeparableSettings, SeparableStatus,
};
use pamkit_identification::FitMetrics;
use serde_json::{json, Value};

/// Role index of the optional valve-command column in a pressure log.
pub(crate) const COMMAND: usize = 4;

/// Central-difference step in `b` for `dG/db` (only the standard errors use it): `1e-6`, where
/// the truncation error (`~h^2`) and the rounding error (`~eps/h`) of `psi` are both below 1e-9
/// relative.
const DB: f64 = 1e-6;

/// The valve with critical ratio `b` (and the rig's other parameters) and its conductance.
fn valve_with(base: &ValveParams, b: f64) -> Valve {
    Valve::new(ValveParams {
        critical_pressure_ratio: b,
        ..*base
    })
    .expect("b lies inside the validated search interval")
}

/// The regressor `G(b) = mdot(u, p) / C` at every sample.
fn unit_flow(base: &ValveParams, b: f64, u: &[f64], p: &[f64], out: &mut [f64]) {
    let valve = valve_with(base, b);
    let c = valve.params().conductance();
    for ((o, &ui), &pi) in out.iter_mut().zip(u).zip(p) {
        *o = valve.mass_flow(ui, pi) / c;
    }
}

/// Fits `C` and `b` of the ISO 6358 flow characteristic to `mdot` at commands `u` and absolute
/// pressures `p`.
pub(crate) fn fit_valve(
    base: &ValveParams,
    u: &[f64],
    p_abs: &[f64],
    mdot: &[f64],
) -> Result<SeparableFit, pamkit_identification::FitError> {
    let n = mdot.len();
    let mut minus = vec![0.0; n];
    // b in (0, laminar ratio): the ISO 6358 range, kept DB away from both ends.
    let bounds = (2.0 * DB, base.laminar_pressure_ratio - 2.0 * DB);
    let model = |b: f64, g: &mut [f64], dg: &mut [f64]| {
        unit_flow(base, b, u, p_abs, g);
        unit_flow(base, b + DB, u, p_abs, dg);
        unit_flow(base, b - DB, u, p_abs, &mut minus);
        for (d, m) in dg.iter_mut().zip(&minus) {
            *d = (*d - m) / (2.0 * DB);
        }
    };
    fit_separable(mdot, 1, bounds, model, &SeparableSettings::default())
}

/// The valve part of the model file and of the report's solver section.
fn valve_json(
    base: &ValveParams,
    fit: &SeparableFit,
    validation: Option<&FitMetrics>,
) -> (ValveModel, Value) {
    let (c, b) = (fit.linear[0], fit.beta);
    // The rig stores the nominal flow; C is proportional to it at fixed b.
    let per_l_per_min = ValveParams {
        critical_pressure_ratio: b,
        nominal_flow_l_per_min: 1.0,
        ..*base
    }
    .conductance();
    let model = ValveModel {
        conductance_kg_per_s_pa: c,
        critical_pressure_ratio: b,
        nominal_flow_l_per_min: c / per_l_per_min,
    };
    let m = &fit.metrics;
    let metrics = |m: &FitMetrics| {
        json!({"samples": m.samples, "nrmse": m.nrmse,
        "fit_percent": m.fit_percent, "r2": m.r2, "rmse": m.rmse})
    };
    let solver = json!({
        "method": "variable projection in b (grid + argmin golden section), least squares in C",
        "status": fit.status,
        "evaluations": fit.evaluations,
        "termination": fit.termination,
        "condition_number": fit.ls.condition,
        "metrics": metrics(m),
        "validation": validation.map(metrics),
    });
    (model, solver)
}

/// Absolute pressure (Pa) of a pressure log.
fn p_abs(log: &FitData, args: &FitOptions) -> Result<Vec<f64>, Error> {
    Ok(gauge_pa(log, 1, args.pressure_reference)?
        .iter()
        .map(|p| p + P_ATM_PA)
        .collect())
}

/// Fits the pressure dynamics (and the valve, with a command column) on `train`.
pub(crate) fn fit(
    args: &FitOptions,
    train: &FitData,
    validation: Option<&FitData>,
) -> Result<Outcome, Error> {
    let rig = args.rig;
    let params = RigParams::from_file_or_default(rig, args.rig_file.as_deref())?;
    let (muscle, gas, valve) = match &params {
        RigParams::LinearAxis(p) => (&p.muscle, p.gas, p.valve),
        RigParams::HighSpeedAxis(p) => (&p.muscle, p.gas, p.valve),
        RigParams::IkerlanArm(p) => (&p.muscle, p.gas, p.valve),
        RigParams::CarbonellPma(_) => {
            return Err(Error::invalid(
                "--rig",
                "carbonell-pma has no pressure dynamics; use a muscle rig",
            ))
        }
    };
    let muscle = Muscle::new(muscle.clone())?;
    let p_abs_train = p_abs(train, args)?;
    let dl = contraction_m(train, 2, args)?;
    let volume: Vec<VolumeSample> = dl
        .iter()
        .zip(&p_abs_train)
        .map(|(&d, &p)| {
            let v = muscle.volume_partials(d, p);
            VolumeSample {
                v: v.v,
                v_dl: v.v_dl,
                v_p: v.v_p,
            }
        })
        .collect();
    let dt = train.dt.expect("pressure logs have a time column");
    let fit = fit_polytropic(
        &p_abs_train,
        &dl,
        train.col(3),
        &volume,
        gas.rt(),
        dt,
        savgol(args),
    )
    .map_err(|e| train.fit_error(e))?;
    let mut warnings = Vec::new();
    let mut valve_model = None;
    let mut solver = json!({"factorization": "qr", "rig": rig.as_str(), "rt_j_per_kg": gas.rt()});
    let mut names = vec!["polytropic_exponent".to_string()];
    let mut coefficients = fit.ls.theta.clone();
    let mut std_errors = fit.ls.std_errors.clone();
    let t = train.col(0);
    let mut series = vec![XySeries {
        label: "p_bar".into(),
        points: pairs(t, &p_abs_train.iter().map(|p| p * 1e-5).collect::<Vec<_>>()),
        style: XyStyle::Line,
    }];
    let mut title = format!("pressure log, fitted n = {:.4}", fit.exponent);
    if train.names.len() > COMMAND {
        let u = train.col(COMMAND);
        let vfit =
            fit_valve(&valve, u, &p_abs_train, train.col(3)).map_err(|e| train.fit_error(e))?;
        let vmetrics = validation
            .map(|log| -> Result<FitMetrics, Error> {
                if log.names.len() <= COMMAND {
                    return Err(Error::Csv {
                        path: log.path.clone(),
                        line: 1,
                        message: format!(
                            "missing column `{}`: the training log has a valve command, so \
                             the validation log needs one",
                            train.names[COMMAND]
                        ),
                    });
                }
                let p = p_abs(log, args)?;
                let mut g = vec![0.0; p.len()];
                unit_flow(&valve, vfit.beta, log.col(COMMAND), &p, &mut g);
                let predicted: Vec<f64> = g.iter().map(|v| v * vfit.linear[0]).collect();
                FitMetrics::compute(log.col(3), &predicted).map_err(|e| Error::Fit(e.into()))
            })
            .transpose()?;
        if vfit.status == SeparableStatus::AtBound {
            warnings.push(format!(
                "valve: the best critical pressure ratio b = {:.4} lies at the end of (0, {}); \
                 the log may not excite the unchoked flow (pressure ratios above b)",
                vfit.beta, valve.laminar_pressure_ratio
            ));
        }
        let (vmodel, vsolver) = valve_json(&valve, &vfit, vmetrics.as_ref());
        valve_model = Some(vmodel);
        solver["valve"] = vsolver;
        names.extend([
            "valve_conductance_kg_per_s_pa".into(),
            "valve_critical_pressure_ratio".into(),
        ]);
        coefficients.extend(&vfit.ls.theta);
        std_errors.extend(&vfit.ls.std_errors);
        series = vec![
            XySeries {
                label: "measured mdot".into(),
                points: pairs(t, train.col(3)),
                style: XyStyle::Points,
            },
            XySeries {
                label: "valve model mdot".into(),
                points: pairs(t, &vfit.ls.fitted),
                style: XyStyle::Line,
            },
        ];
        title = format!(
            "valve flow, fitted C = {:.4e} kg/(s Pa), b = {:.4}; n = {:.4}",
            vfit.linear[0], vfit.beta, fit.exponent
        );
    }
    if validation.is_some() {
        warnings.push(
            "pressure: validation scoring of the polytropic exponent is not implemented; \
             `validation` is null (the valve's is in solver.valve.validation)"
                .to_string(),
        );
    }
    let y_label = if train.names.len() > COMMAND {
        "mdot, kg/s"
    } else {
        "p, bar (abs)"
    };
    Ok(Outcome {
        model: FittedModel::Pressure {
            polytropic_exponent: fit.exponent,
            valve: valve_model,
        },
        metrics: fit.metrics,
        validation: None,
        names,
        coefficients,
        std_errors,
        covariance: Vec::new(),
        condition: fit.ls.condition,
        residuals: fit.ls.residuals.clone(),
        solver,
        warnings,
        plot: FitPlot {
            series,
            title,
            x_label: "t, s".into(),
            y_label: y_label.into(),
        },
    })
}
