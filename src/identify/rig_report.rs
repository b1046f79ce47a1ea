//! The report of a whole-rig fit (`pamkit fit rig --report`): each parameter with its
//! standard error, what the logs could not determine and was kept, and the check that refuses
//! a rig whose parameters the logs barely determine.

use crate::error::Error;
use crate::identify::free_run::FreeRun;
use crate::identify::rig_fit::RigFitSettings;
use serde::Serialize;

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

pub(crate) fn param(
    name: &str,
    (value, std_error): (f64, f64),
    unit: &str,
    from: &str,
) -> FittedParameter {
    FittedParameter {
        name: name.into(),
        value,
        std_error,
        unit: unit.into(),
        from: from.into(),
    }
}

/// The parameters a whole-rig fit does not determine, with the reason.
pub(crate) fn kept_from_base() -> Vec<KeptParameter> {
    [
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
    .collect()
}

/// Warns about every fitted parameter known to worse than 10 % and refuses the rig when one is
/// past `settings.max_relative_std_error` (unless allowed). The muscle's polynomial
/// coefficients are judged by the static fit's residual, the force offset is expected near
/// zero and the `clamped` ones were written as zero with their own warning, so none of those
/// is held to it.
///
/// A parameter that may be zero on a real rig (a friction term) is judged against the larger
/// of its value and its magnitude `floors` gives (the base rig's value: an engineering
/// estimate of its size), so that a friction the logs find near zero is not refused for its
/// relative error.
pub(crate) fn check_uncertainty(
    parameters: &[FittedParameter],
    (clamped, floors): (&[&str], &[(&str, f64)]),
    settings: &RigFitSettings,
    warnings: &mut Vec<String>,
) -> Result<(), Error> {
    let mut uncertain = Vec::new();
    for p in parameters {
        let floor = floors
            .iter()
            .find(|(name, _)| *name == p.name)
            .map_or(0.0, |f| f.1.abs());
        // A variance the fit could not give (negative by cancellation, NaN) is no evidence.
        let rel = match p.std_error / p.value.abs().max(floor) {
            r if r.is_nan() => f64::INFINITY,
            r => r,
        };
        let exempt = p.name.starts_with("muscle.")
            || p.name == "force_offset_n"
            || clamped.contains(&p.name.as_str());
        if exempt || rel <= 0.1 {
            continue;
        }
        let line = format!(
            "{}: standard error {:.1} % of the value{}; the logs barely determine it",
            p.name,
            100.0 * rel,
            if floor > p.value.abs() {
                format!(" (judged against {floor}, the base rig's)")
            } else {
                String::new()
            }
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
                "{}; lengthen the experiment or excite it more (a larger differential_bar or \
                 dither_v), or allow it (--allow-uncertain) to write the rig anyway",
                uncertain.join("; ")
            ),
        ));
    }
    Ok(())
}
