//! The whole-rig fit of the linear axis (`pamkit fit rig`): every model the seed 001 cascade
//! uses, from a static and a dynamic log, written into a complete rig file.
//!
//! 1. **Static log** ([`crate::identify::StaticExperiment`]): the muscle force polynomial
//!    `F1(dl) p - F2(dl)` (seed 001 eq. 4, cubic and quintic: the degrees of the datasheet fit,
//!    `crate::plant::datasheet`) and the volume `V(dl)(1 + b_1 p)` (seed 001 eq. 2, cubic in
//!    `dl`), both muscles' samples pooled (the rig has two of one type).
//! 2. **Pressure dynamics** ([`crate::identify::pressure_fit`]): polytropic exponent, valve
//!    conductance and critical ratio, from the pressures, the motion and the valve commands.
//! 3. **Carriage** ([`crate::identify::mechanics_fit`]): mass, viscous and Coulomb friction and
//!    a constant force, from the motion and the force characteristic.
//! 4. **Free-run validation** ([`crate::identify::free_run`]) on the last
//!    `validation_fraction` of each dynamic log, which steps 2 and 3 never see.
//!
//! What the logs determine, and what they cannot (stated in every report):
//! - **Force scale and carriage mass**: motion and pressures alone determine only `F / m`:
//!   scaling the force, the mass and the friction together leaves the dynamics unchanged. The
//!   static log's load cell fixes the force; without it the mass must be given (`--mass-kg`,
//!   the carriage weighed) and the force is the base rig's times a fitted scale. With neither,
//!   the fit stops and says so.
//! - **Volume scale and valve flow**: scaling the volume and the valve conductance together
//!   leaves every pressure rate unchanged. The static log's volume fixes it; without one the
//!   base rig's volume is assumed, the report says so, and the fitted valve flow is the one
//!   that goes with that volume.
//! - Not fitted, kept from the base rig and listed in the report: the geometry (stroke
//!   `max_contraction_m`, muscle nominal length: measured with a rule), the valve's neutral
//!   and full-scale voltages, supply and exhaust pressures and laminar ratio (set by the valve
//!   and the supply), the gas constant and temperature, the friction's smoothing velocity
//!   (below what the encoder resolves), the pressure limits and the initial state.

use crate::error::Error;
use crate::identify::free_run::{free_run, FreeRun};
use crate::identify::mechanics_fit::{fit_mechanics, MechanicsCase, MotionSignals};
use crate::identify::pressure_fit::fit_pressure;
use crate::identify::rig_logs::{DynamicLog, StaticLog};
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::muscle::{Muscle, MuscleParams};
use pamkit_identification::force::{fit_force, ForceForm};
use pamkit_identification::volume::fit_volume_product;
use pamkit_identification::LsSettings;
use serde::{Deserialize, Serialize};

/// Settings of [`fit_linear_axis`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RigFitSettings {
    /// The carriage's weighed mass, kg: none (fitted from a static log's force).
    pub mass_kg: Option<f64>,
    /// Share of each dynamic log kept for the free-run validation (its end): 0.25.
    pub validation_fraction: f64,
    /// Half window of the motion's Savitzky-Golay filter, samples: 20 (41 ms at 1 kHz: short
    /// against the axis's 2 Hz ringing, long enough to differentiate 10 um counts twice).
    pub motion_half_window: usize,
    /// Sample intervals averaged per row of the pressure fit: 10 (module docs of
    /// `pressure_fit`).
    pub flow_block: usize,
    /// Largest standard error, relative to the value, of a parameter written into the rig:
    /// 0.2. A parameter known to worse than 20 % is not identified; the fit stops and names
    /// it (the default experiments give at most 2 %).
    pub max_relative_std_error: f64,
    /// Write the rig even when a parameter exceeds `max_relative_std_error` (each named in
    /// the warnings): false.
    pub allow_uncertain: bool,
}

impl Default for RigFitSettings {
    fn default() -> Self {
        RigFitSettings {
            mass_kg: None,
            validation_fraction: 0.25,
            motion_half_window: 20,
            flow_block: 10,
            max_relative_std_error: 0.2,
            allow_uncertain: false,
        }
    }
}

/// Shortest fitting part of a dynamic log, s: 5 (a few steps of the excitation).
pub const MIN_FIT_DURATION_S: f64 = 5.0;

/// Force below which a static sample counts as a slack muscle, N: three times the load cell's
/// noise ([`crate::identify::instruments::LOAD_CELL_NOISE_N`]).
pub const SLACK_THRESHOLD_N: f64 = 3.0 * crate::identify::instruments::LOAD_CELL_NOISE_N;

/// One identified parameter.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FittedParameter {
    /// Rig-file field (or a report-only quantity).
    pub name: String,
    /// Value.
    pub value: f64,
    /// Standard error (white-residual least squares).
    pub std_error: f64,
    /// Unit.
    pub unit: String,
    /// The log and fit it comes from.
    pub from: String,
}

/// A parameter the logs did not determine.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KeptParameter {
    /// Rig-file field.
    pub name: String,
    /// Why it is not fitted.
    pub why: String,
}

/// The report of a whole-rig fit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RigFitReport {
    /// The rig.
    pub rig: String,
    /// Fitted parameters.
    pub parameters: Vec<FittedParameter>,
    /// Parameters kept from the base rig, with the reason.
    pub kept_from_base: Vec<KeptParameter>,
    /// What the logs could and could not tell apart (module docs).
    pub identifiability: Vec<String>,
    /// Warnings.
    pub warnings: Vec<String>,
    /// RMS residuals of the static fits: force (N) and volume (m^3).
    pub static_rmse: Option<(f64, f64)>,
    /// Fit % of the pressure fit's block-mean rates.
    pub pressure_rate_fit_percent: f64,
    /// Free-run validation, one per dynamic log.
    pub validation: Vec<FreeRun>,
}

/// An identified rig.
#[derive(Clone, Debug)]
pub struct RigFit {
    /// The rig file (`pamkit rig show` format).
    pub params: LinearAxisParams,
    /// The report.
    pub report: RigFitReport,
}

fn param(name: &str, (value, std_error): (f64, f64), unit: &str, from: &str) -> FittedParameter {
    FittedParameter {
        name: name.into(),
        value,
        std_error,
        unit: unit.into(),
        from: from.into(),
    }
}

/// The static fits.
struct StaticFit {
    /// The muscle with the fitted force and volume.
    muscle: MuscleParams,
    /// RMS residuals of force (N) and volume (m^3).
    rmse: (f64, f64),
    /// Their coefficients.
    parameters: Vec<FittedParameter>,
}

/// The static fits of `log`, on the base muscle's nominal length.
fn fit_static(base: &MuscleParams, log: &StaticLog) -> Result<StaticFit, Error> {
    let label = |e: pamkit_identification::FitError, what: &str| {
        Error::invalid(format!("{}: {what}", log.label), e.to_string())
    };
    let form = ForceForm::default();
    // A slack muscle reads the load cell's noise about zero; its samples say nothing about the
    // polynomial (which is negative there). They are left out below three noise deviations,
    // and then, of what is left, where the first fit's polynomial is not positive (a slack
    // sample's noise can exceed three deviations: 0.13 % of them do).
    let fit_on = |keep: &dyn Fn(usize) -> bool| {
        let rows: Vec<usize> = (0..log.force_n.len()).filter(|&i| keep(i)).collect();
        let pick = |v: &[f64]| rows.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        fit_force(
            &pick(&log.dl_m),
            &pick(&log.p_gauge_pa),
            &pick(&log.force_n),
            form,
            &LsSettings::default(),
        )
        .map_err(|e| label(e, "muscle force"))
    };
    let pulling = |i: usize| log.force_n[i] > SLACK_THRESHOLD_N;
    let first = fit_on(&pulling)?;
    let force =
        fit_on(&|i| pulling(i) && first.poly.eval(&[log.dl_m[i], log.p_gauge_pa[i]]) > 0.0)?;
    let volume = fit_volume_product(&log.dl_m, &log.p_gauge_pa, &log.volume_m3, 3, 1)
        .map_err(|e| label(e, "muscle volume"))?;
    let from = format!("{} (static)", log.label);
    let mut parameters: Vec<FittedParameter> = form
        .names()
        .iter()
        .zip(force.ls.theta.iter().zip(&force.ls.std_errors))
        .map(|(n, (&v, &s))| param(&format!("muscle.force_n[{n}]"), (v, s), "N", &from))
        .collect();
    let vnames = ["a_0", "a_1", "a_2", "a_3", "b_1"];
    parameters.extend(
        vnames
            .iter()
            .zip(volume.ls.theta.iter().zip(&volume.ls.std_errors))
            .map(|(n, (&v, &s))| {
                param(
                    &format!("muscle.volume_m3[{n}]"),
                    (v, s),
                    "m^3, per m^j, per Pa",
                    &from,
                )
            }),
    );
    Ok(StaticFit {
        muscle: MuscleParams {
            nominal_length_m: base.nominal_length_m,
            force_n: force.poly,
            volume_m3: volume.poly,
        },
        rmse: (force.metrics.rmse, volume.metrics.rmse),
        parameters,
    })
}

/// Fits the linear axis (module docs) to `dynamic` logs and an optional `static_log`, keeping
/// what the logs cannot determine from `base`.
pub fn fit_linear_axis(
    base: &LinearAxisParams,
    dynamic: &[DynamicLog],
    static_log: Option<&StaticLog>,
    settings: &RigFitSettings,
) -> Result<RigFit, Error> {
    let f = settings.validation_fraction;
    if !(0.0..0.9).contains(&f) {
        return Err(Error::invalid(
            "validation_fraction",
            format!("must lie in [0, 0.9), got {f}"),
        ));
    }
    if let Some(m) = settings.mass_kg {
        crate::error::require_positive("mass_kg", m)?;
    }
    if dynamic.is_empty() {
        return Err(Error::invalid(
            "--log",
            "a whole-rig fit needs at least one dynamic log",
        ));
    }
    let mut warnings = Vec::new();
    let mut identifiability = Vec::new();
    let mut kept: Vec<KeptParameter> = [
        (
            "max_contraction_m",
            "geometry: measured with a rule, not by the logs",
        ),
        (
            "muscle.nominal_length_m",
            "geometry: measured with a rule, not by the logs",
        ),
        (
            "valve.neutral_v, valve.full_scale_v",
            "the valve's command range (its datasheet)",
        ),
        (
            "valve.supply_pa, valve.exhaust_pa",
            "the supply's regulator and the atmosphere",
        ),
        (
            "valve.laminar_pressure_ratio",
            "shapes the last 0.1 % of pressure drop only",
        ),
        (
            "gas.gas_constant_j_per_kgk, gas.temperature_k",
            "air and the laboratory",
        ),
        (
            "friction.smoothing_velocity",
            "below what a 10 um encoder's counts resolve",
        ),
        (
            "pressure_min_pa, pressure_max_pa, initial_*",
            "limits and start, not dynamics",
        ),
        (
            "disturbance.amplitude, disturbance.frequency_hz",
            "no periodic load in the logs",
        ),
    ]
    .into_iter()
    .map(|(name, why)| KeptParameter {
        name: name.into(),
        why: why.into(),
    })
    .collect();
    // Fitting and validation parts.
    let mut train = Vec::new();
    let mut hold = Vec::new();
    for log in dynamic {
        let cut = ((1.0 - f) * log.len() as f64).round() as usize;
        let part = log.slice(0..cut);
        if part.duration_s() < MIN_FIT_DURATION_S {
            return Err(log.error_at(
                log.len().saturating_sub(1),
                format!(
                    "{:.2} s to fit on after holding out {:.0} % for validation; at least \
                     {MIN_FIT_DURATION_S} s are needed",
                    part.duration_s(),
                    100.0 * f
                ),
            ));
        }
        train.push(part);
        if cut + 2 < log.len() {
            hold.push(log.slice(cut..log.len()));
        }
    }
    let mut parameters = Vec::new();
    let (muscle_params, static_rmse) = match static_log {
        Some(s) => {
            let fitted = fit_static(&base.muscle, s)?;
            parameters.extend(fitted.parameters);
            identifiability.push(
                "force scale and carriage mass: told apart by the static log's load cell".into(),
            );
            identifiability
                .push("volume scale and valve flow: told apart by the static log's volume".into());
            (fitted.muscle, Some(fitted.rmse))
        }
        None => {
            if settings.mass_kg.is_none() {
                return Err(Error::invalid(
                    "carriage mass and muscle force",
                    "from motion and pressures alone they cannot be told apart (scaling the \
                     force, the mass and the friction together leaves the dynamics \
                     unchanged): give a static log (--static, the clamped force \
                     measurements) or the weighed mass (--mass-kg)",
                ));
            }
            identifiability.push(
                "force scale and carriage mass: the mass given (--mass-kg), the force fitted \
                 as the base rig's times a scale"
                    .into(),
            );
            identifiability.push(
                "volume scale and valve flow: NOT told apart (no static log); the base rig's \
                 volume is assumed and the valve's nominal flow is the one that goes with it"
                    .into(),
            );
            warnings.push(
                "no static log: muscle volume assumed from the base rig; the valve's nominal \
                 flow scales with any error in it"
                    .into(),
            );
            kept.push(KeptParameter {
                name: "muscle.volume_m3".into(),
                why: "no static log: not separable from the valve flow".into(),
            });
            (base.muscle.clone(), None)
        }
    };
    let muscle = Muscle::new(muscle_params.clone()).map_err(|e| e.within("muscle"))?;
    let dl_max = base.max_contraction_m;
    let from_dynamic = train
        .iter()
        .map(|l| l.label.as_str())
        .collect::<Vec<_>>()
        .join(" + ");
    let signals = train
        .iter()
        .map(|l| MotionSignals::new(l, settings.motion_half_window))
        .collect::<Result<Vec<_>, Error>>()?;
    let case = match (static_log.is_some(), settings.mass_kg) {
        (true, None) => MechanicsCase::ForceKnown(&muscle),
        (true, Some(m)) => MechanicsCase::BothKnown(&muscle, m),
        (false, Some(m)) => MechanicsCase::MassKnown(&muscle, m),
        (false, None) => unreachable!("refused above"),
    };
    let mech = fit_mechanics(&signals, dl_max, &base.friction, case)?;
    for (name, v, s, unit) in &mech.parameters {
        parameters.push(param(name, (*v, *s), unit, &from_dynamic));
    }
    let pf = fit_pressure(
        &train,
        dl_max,
        &muscle,
        &base.gas,
        &base.valve,
        settings.flow_block,
    )?;
    if pf.at_bound {
        warnings.push(format!(
            "valve critical pressure ratio: the best b = {:.4} lies at the end of its range; \
             the log may not reach unchoked flow",
            pf.critical_ratio.0
        ));
    }
    parameters.push(param(
        "gas.polytropic_exponent",
        pf.exponent,
        "1",
        &from_dynamic,
    ));
    parameters.push(param(
        "valve_conductance_kg_per_s_pa",
        pf.conductance,
        "kg/(s Pa)",
        &from_dynamic,
    ));
    parameters.push(param(
        "valve.critical_pressure_ratio",
        pf.critical_ratio,
        "1",
        &from_dynamic,
    ));
    parameters.push(param(
        "valve.nominal_flow_l_per_min",
        pf.nominal_flow_l_per_min,
        "l/min (ANR)",
        &from_dynamic,
    ));
    let mut params = base.clone();
    params.muscle = muscle_params;
    if mech.force_scale != 1.0 {
        params.muscle.force_n = params.muscle.force_n.scale(mech.force_scale);
    }
    params.carriage_mass_kg = mech.mass_kg;
    params.gas.polytropic_exponent = pf.exponent.0;
    params.valve.critical_pressure_ratio = pf.critical_ratio.0;
    params.valve.nominal_flow_l_per_min = pf.nominal_flow_l_per_min.0;
    params.disturbance.constant = -mech.offset_n;
    let se = |name: &str| {
        mech.parameters
            .iter()
            .find(|p| p.0 == name)
            .map_or(0.0, |p| p.2)
    };
    for (name, value, slot) in [
        (
            "friction.viscous",
            mech.friction.0,
            &mut params.friction.viscous,
        ),
        (
            "friction.coulomb",
            mech.friction.1,
            &mut params.friction.coulomb,
        ),
    ] {
        if value >= 0.0 {
            *slot = value;
        } else if value > -2.0 * se(name) {
            *slot = 0.0;
            warnings.push(format!(
                "{name}: fitted {value:.3} (standard error {:.3}), not distinguishable from \
                 zero; written as 0",
                se(name)
            ));
        } else {
            return Err(Error::invalid(
                name,
                format!(
                    "fitted {value:.3}, negative beyond twice its standard error {:.3}: the \
                     force model does not explain the motion (check the static log and the \
                     pressure sensors)",
                    se(name)
                ),
            ));
        }
    }
    // Parameters the logs barely determine: a warning, and past the bound an error naming
    // each (the muscle's polynomial coefficients are judged by the static fit's residual and
    // the force offset is expected to be near zero, so neither is held to it).
    let mut uncertain = Vec::new();
    for p in &parameters {
        let rel = p.std_error / p.value.abs();
        if p.name.starts_with("muscle.") || p.name == "force_offset_n" || rel.is_nan() || rel <= 0.1
        {
            continue;
        }
        let line = format!(
            "{}: standard error {:.1} % of the value; the logs barely determine it",
            p.name,
            100.0 * rel
        );
        if rel > settings.max_relative_std_error {
            uncertain.push(line.clone());
        }
        warnings.push(line);
    }
    if !uncertain.is_empty() && !settings.allow_uncertain {
        return Err(Error::invalid(
            "identified rig",
            format!(
                "{}; lengthen the experiment or excite it more (a larger differential_bar or                  dither_v), or allow it (--allow-uncertain) to write the rig anyway",
                uncertain.join("; ")
            ),
        ));
    }
    params.build().map_err(|e| {
        Error::invalid(
            "identified rig",
            format!("the fitted parameters are not a valid rig: {e}"),
        )
    })?;
    let validation = hold
        .iter()
        .map(|l| free_run(&params, l))
        .collect::<Result<Vec<_>, Error>>()?;
    Ok(RigFit {
        params,
        report: RigFitReport {
            rig: "linear-axis".into(),
            parameters,
            kept_from_base: kept,
            identifiability,
            warnings,
            static_rmse,
            pressure_rate_fit_percent: pf.metrics.fit_percent,
            validation,
        },
    })
}
