//! [`RigParams::apply`]: a fitted model written into a rig's parameters (what `pamkit fit
//! merge` writes, for `pamkit sim --rig-file`).

use crate::error::Error;
use crate::fit::FittedModel;
use crate::plant::{RigName, RigParams};
use crate::units::unit_of;
use pamkit_identification::aspi::AspiModel;
use pamkit_identification::hysteresis::PiModel;
use serde_json::{json, Value};
use std::path::Path;

fn set(target: &mut Value, path: &[&str], value: Value, rig: RigName) -> Result<(), Error> {
    let missing = || {
        Error::invalid(
            "--rig",
            format!("{} has no `{}` field", rig.as_str(), path.join(".")),
        )
    };
    let mut node = target;
    for key in path {
        node = node.get_mut(*key).ok_or_else(missing)?;
    }
    *node = value;
    Ok(())
}

/// The high-speed-axis hysteresis input must be the contraction in m.
fn check_contraction_input(input: &str) -> Result<(), Error> {
    if unit_of(input) != "m" {
        return Err(Error::invalid(
            "--model",
            format!(
                "the high-speed-axis hysteresis input is the muscle contraction in m; this model's \
                 input is `{input}` (fit with --column input=<contraction column>_m)"
            ),
        ));
    }
    Ok(())
}

/// The high-speed-axis hysteresis parameters from a PI model; a warning for its offset.
fn pi_params(input: &str, pi: &PiModel, warnings: &mut Vec<String>) -> Result<Value, Error> {
    check_contraction_input(input)?;
    if pi.offset != 0.0 {
        warnings.push(format!(
            "offset {} dropped: the rig's hysteresis force has no constant",
            Value::from(pi.offset)
        ));
    }
    Ok(
        json!({"play_thresholds": pi.thresholds, "play_weights": pi.weights,
              "shift_factors": [], "shift_weights": [], "linear_weight": 0.0}),
    )
}

/// The high-speed-axis hysteresis parameters from an ASPI model (its `g` linear); a warning
/// for its constant.
fn aspi_params(input: &str, aspi: &AspiModel, warnings: &mut Vec<String>) -> Result<Value, Error> {
    check_contraction_input(input)?;
    let g = &aspi.g;
    if g.iter().skip(2).any(|c| *c != 0.0) {
        return Err(Error::invalid(
            "--model",
            "the rig's ASPI has g(z) = g_1 z; fit with --g-degree 1",
        ));
    }
    if g.first().is_some_and(|c| *c != 0.0) {
        warnings.push(format!(
            "g_0 = {} dropped: the rig's hysteresis force has no constant",
            g[0]
        ));
    }
    Ok(
        json!({"play_thresholds": aspi.play_thresholds, "play_weights": aspi.play_weights,
              "shift_factors": aspi.shift_factors, "shift_weights": aspi.shift_weights,
              "linear_weight": g.get(1).copied().unwrap_or(0.0)}),
    )
}

impl RigParams {
    /// Writes the fitted `model` into these parameters, validated as a parameter file:
    ///
    /// | model kind | rig field(s) |
    /// |---|---|
    /// | `force` | `muscle.force_n` (linear-axis, high-speed-axis, ikerlan-arm) |
    /// | `volume` | `muscle.volume_m3` |
    /// | `pressure` | `gas.polytropic_exponent`; with a valve fit also `valve.nominal_flow_l_per_min` and `valve.critical_pressure_ratio` |
    /// | `pma` | `mass_kg`, `spring_*`, `damping_*` (carbonell-pma) |
    /// | `hysteresis`, `aspi` | `hysteresis` (high-speed-axis; the input must be the contraction in m) |
    ///
    /// Returns the warnings for what the rig cannot hold. On an error the parameters are unchanged: a
    /// model the rig has no field for (a `dynamic-hysteresis` model, a `pma` model on a
    /// muscle rig), a hysteresis model whose input is not a contraction in m, merged
    /// parameters that do not validate.
    pub fn apply(&mut self, model: &FittedModel) -> Result<Vec<String>, Error> {
        self.apply_as(model, Path::new("merged"))
    }

    /// [`RigParams::apply`] with the merged parameters named `origin` in validation errors
    /// (`pamkit fit merge` names its `--out` file).
    pub fn apply_as(&mut self, model: &FittedModel, origin: &Path) -> Result<Vec<String>, Error> {
        let rig = self.name();
        let mut params: Value =
            serde_json::from_str(&self.to_json()).expect("rig parameters are JSON");
        let mut warnings = Vec::new();
        let poly = |p: &pamkit_poly::Poly| serde_json::to_value(p).expect("polynomials serialise");
        match model {
            FittedModel::Force { force_n } => {
                set(&mut params, &["muscle", "force_n"], poly(force_n), rig)?
            }
            FittedModel::Volume { volume_m3 } => {
                set(&mut params, &["muscle", "volume_m3"], poly(volume_m3), rig)?
            }
            FittedModel::Pressure {
                polytropic_exponent,
                valve,
            } => {
                set(
                    &mut params,
                    &["gas", "polytropic_exponent"],
                    Value::from(*polytropic_exponent),
                    rig,
                )?;
                if let Some(valve) = valve {
                    for (field, v) in [
                        ("nominal_flow_l_per_min", valve.nominal_flow_l_per_min),
                        ("critical_pressure_ratio", valve.critical_pressure_ratio),
                    ] {
                        set(&mut params, &["valve", field], Value::from(v), rig)?;
                    }
                }
            }
            FittedModel::Pma {
                mass_kg,
                spring_inflation,
                spring_deflation,
                damping_inflation,
                damping_deflation,
            } => {
                set(&mut params, &["mass_kg"], Value::from(*mass_kg), rig)?;
                for (field, v) in [
                    ("spring_inflation", spring_inflation),
                    ("spring_deflation", spring_deflation),
                    ("damping_inflation", damping_inflation),
                    ("damping_deflation", damping_deflation),
                ] {
                    set(&mut params, &[field], json!(v), rig)?;
                }
            }
            FittedModel::Hysteresis {
                input_column, pi, ..
            } => {
                let h = pi_params(input_column, pi, &mut warnings)?;
                set(&mut params, &["hysteresis"], h, rig)?;
            }
            FittedModel::Aspi {
                input_column, aspi, ..
            } => {
                let h = aspi_params(input_column, aspi, &mut warnings)?;
                set(&mut params, &["hysteresis"], h, rig)?;
            }
            FittedModel::DynamicHysteresis { .. } => {
                return Err(Error::UnknownName {
                    what: "model kind",
                    name: model.kind().to_string(),
                    valid: "force, volume, hysteresis, aspi, pma, pressure".into(),
                })
            }
        }
        let merged_text = serde_json::to_string_pretty(&params).expect("JSON values serialise");
        *self = RigParams::from_json(rig, &merged_text, origin)?;
        Ok(warnings)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::ValveModel;

    fn pressure(valve: Option<ValveModel>) -> FittedModel {
        FittedModel::Pressure {
            polytropic_exponent: 1.31,
            valve,
        }
    }

    #[test]
    fn a_pressure_model_sets_the_exponent_and_the_valve_and_nothing_else() {
        let base = RigParams::default_for(RigName::LinearAxis);
        let mut rig = base.clone();
        assert!(rig.apply(&pressure(None)).unwrap().is_empty());
        let RigParams::LinearAxis(p) = &rig else {
            panic!("linear axis")
        };
        let RigParams::LinearAxis(b) = &base else {
            panic!("linear axis")
        };
        assert_eq!(p.gas.polytropic_exponent, 1.31);
        assert_eq!(p.valve, b.valve);
        let valve = ValveModel {
            conductance_kg_per_s_pa: 1.0e-8,
            critical_pressure_ratio: 0.4,
            nominal_flow_l_per_min: 500.0,
        };
        rig.apply(&pressure(Some(valve))).unwrap();
        let RigParams::LinearAxis(p) = &rig else {
            panic!("linear axis")
        };
        assert_eq!(p.valve.nominal_flow_l_per_min, 500.0);
        assert_eq!(p.valve.critical_pressure_ratio, 0.4);
        assert_eq!(p.muscle, b.muscle);
    }

    #[test]
    fn a_model_the_rig_cannot_hold_is_an_error_and_leaves_the_parameters_unchanged() {
        let base = RigParams::default_for(RigName::CarbonellPma);
        let mut rig = base.clone();
        let e = rig.apply(&pressure(None)).unwrap_err().to_string();
        assert!(
            e.contains("carbonell-pma has no `gas.polytropic_exponent`"),
            "{e}"
        );
        assert_eq!(rig, base);
    }
}
