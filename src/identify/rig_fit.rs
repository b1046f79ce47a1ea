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
use crate::identify::free_run::{free_run, MIN_FREE_RUN_SAMPLES};
use crate::identify::mechanics_fit::{fit_mechanics, MechanicsCase, MotionSignals};
use crate::identify::muscle_fit::fit_static;
use crate::identify::pressure_fit::fit_pressure;
use crate::identify::rig_logs::{DynamicLog, StaticLog};
use crate::identify::rig_report::{
    check_uncertainty, kept_from_base, param, KeptParameter, RigFitReport,
};
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::muscle::Muscle;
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
    /// it (the default experiments give at most 10 %, the critical ratio's on
    /// `docs/identify-then-control.md`'s rigs).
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

/// An identified rig.
#[derive(Clone, Debug)]
pub struct RigFit {
    /// The rig file (`pamkit rig show` format).
    pub params: LinearAxisParams,
    /// The report.
    pub report: RigFitReport,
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
    let mut kept = kept_from_base();
    // Fitting and validation parts.
    let mut train = Vec::new();
    let mut hold = Vec::new();
    for (index, log) in dynamic.iter().enumerate() {
        log.check_against(base)?;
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
        if f > 0.0 {
            if log.len() - cut < MIN_FREE_RUN_SAMPLES {
                return Err(Error::invalid(
                    "validation_fraction",
                    format!(
                        "{f} of {} leaves {} samples for the free run, fewer than its \
                         {MIN_FREE_RUN_SAMPLES}: raise it, or 0 for no validation",
                        log.label,
                        log.len() - cut
                    ),
                ));
            }
            hold.push((index, cut, log.slice(cut..log.len())));
        }
    }
    if hold.is_empty() {
        warnings.push("no free-run validation: validation_fraction is 0".into());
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
    if mech.force_scale <= 0.0 {
        return Err(Error::invalid(
            "muscle_force_scale",
            format!(
                "fitted {:.4}: the motion says the muscles push; check the base rig's force \
                 and the pressure columns (left and right swapped?)",
                mech.force_scale
            ),
        ));
    }
    let mut clamped = Vec::new();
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
            clamped.push(name);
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
    let floors = [
        ("friction.viscous", base.friction.viscous),
        ("friction.coulomb", base.friction.coulomb),
    ];
    check_uncertainty(&parameters, (&clamped, &floors), settings, &mut warnings)?;
    params.build().map_err(|e| {
        Error::invalid(
            "identified rig",
            format!("the fitted parameters are not a valid rig: {e}"),
        )
    })?;
    let validation = hold
        .iter()
        .map(|(index, cut, l)| free_run(&params, l, (*index, *cut)))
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
