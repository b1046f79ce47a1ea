//! [`FitOptions`]: every option of a fit, whatever its kind (each kind reads its own), with
//! the documented defaults; the flags of `pamkit fit KIND` and the keyword arguments of
//! Python's `pamkit.fit` map onto it.

use crate::error::Error;
use crate::limits::{check, FIT_DEGREE, FIT_OPERATORS};
use crate::plant::RigName;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::collections::BTreeMap;
use std::fmt;
use std::path::PathBuf;
use std::str::FromStr;

/// Whether a pressure column holds gauge or absolute pressure.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PressureReference {
    /// Above the atmosphere.
    Gauge,
    /// Absolute (how the rigs log pressure; the default).
    #[default]
    Absolute,
}

impl PressureReference {
    /// The name (`gauge`, `absolute`).
    pub fn as_str(self) -> &'static str {
        match self {
            PressureReference::Gauge => "gauge",
            PressureReference::Absolute => "absolute",
        }
    }
}

impl fmt::Display for PressureReference {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for PressureReference {
    type Err = Error;
    fn from_str(s: &str) -> Result<PressureReference, Error> {
        match s {
            "gauge" => Ok(PressureReference::Gauge),
            "absolute" => Ok(PressureReference::Absolute),
            other => Err(Error::UnknownName {
                what: "pressure reference",
                name: other.into(),
                valid: "gauge, absolute".into(),
            }),
        }
    }
}

/// The options of a fit. Each kind reads its own and ignores the rest; a field left out takes
/// the default given in its documentation (the command line's). Deserialised from JSON (or a
/// Python dict) with every field optional and an unknown field an error naming it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FitOptions {
    /// Column renames, role to column name (`{"p": "pressure_kpa"}`; the roles are
    /// [`crate::fit::FitKind::roles`]); default none: every role reads its default column.
    /// `column` is accepted as an alias (Python's `column={...}`, the CLI's `--column`).
    #[serde(alias = "column")]
    pub columns: BTreeMap<String, String>,
    /// force, volume, pressure: whether the pressure column is gauge or absolute; default
    /// absolute (how the rigs log it).
    pub pressure_reference: PressureReference,
    /// force, volume, pressure: nominal muscle length, m, by which a relative contraction
    /// column (shortening / nominal length) is multiplied; needed when the contraction
    /// column's unit is not `_m`; default none.
    pub nominal_length_m: Option<f64>,
    /// force: `separable` (seed 001 eq. 4, the default) or `double-sum` (seed 003 eq. 4);
    /// volume: `product` (seed 001 eq. 2, the default) or `bivariate`.
    pub form: Option<String>,
    /// force separable: degree of `F1`; default 3.
    pub f1_degree: u32,
    /// force separable: degree of `F2`; default 5.
    pub f2_degree: u32,
    /// force double-sum: highest pressure power (default 3); volume: degree in `p` (default
    /// 1).
    pub p_degree: Option<u32>,
    /// force double-sum: highest contraction power (default 4); volume: degree in `dl`
    /// (default 3).
    pub dl_degree: Option<u32>,
    /// hysteresis: number of plays (default 10); aspi, dynamic-hysteresis: number of plays
    /// (default 4).
    pub operators: Option<usize>,
    /// hysteresis, aspi: explicit play thresholds, input units; default none (spread over the
    /// input's range).
    pub thresholds: Option<Vec<f64>>,
    /// hysteresis, aspi: operator weights of either sign (plain least squares) instead of
    /// `>= 0`; default false.
    pub free_weights: bool,
    /// dynamic-hysteresis: initial relaxation time constants, s; default those of
    /// `DynamicSettings` (0.3, 5).
    pub time_constants_s: Option<Vec<f64>>,
    /// dynamic-hysteresis: sample time, s, of a log without time column; default none (the
    /// time column's mean step).
    pub sample_time_s: Option<f64>,
    /// hysteresis: no constant offset; default false.
    pub no_offset: bool,
    /// aspi: shift factors; default 0.5, 0.7, 0.9.
    pub shift_factors: Option<Vec<f64>>,
    /// aspi: no shift operators (with `operators = 0`: the static polynomial `g` alone);
    /// default false; excludes `shift_factors`.
    pub no_shifts: bool,
    /// aspi, dynamic-hysteresis: degree of `g(z)`; default 3.
    pub g_degree: Option<usize>,
    /// dynamic-hysteresis: number of knots of the static curve's hinges; default that of
    /// `DynamicSettings` (6; 0 is the plain cubic).
    pub knots: Option<usize>,
    /// dynamic-hysteresis: initial time constant of the force lag, s; default none (no force
    /// lag, `DynamicSettings::force_time_constant_s`).
    pub force_time_constant_s: Option<f64>,
    /// dynamic-hysteresis: time windows `[t0, t1]`, s from the start of each fitted log, left
    /// out of the fit and scored in the free run (the report's `solver.hold_out`); default
    /// none.
    pub hold_out_s: Option<Vec<[f64; 2]>>,
    /// pma: known driven mass, kg; default none (estimated).
    pub mass_kg: Option<f64>,
    /// pma: leave out samples slower than this, m/s; default 0.005.
    pub min_speed_mps: Option<f64>,
    /// pma, pressure: Savitzky-Golay half window, samples; default 10.
    pub half_window: Option<usize>,
    /// pressure: the rig whose muscle volume, gas temperature and valve the pressure log
    /// belongs to; default `linear-axis`.
    #[serde(serialize_with = "serialize_rig", deserialize_with = "deserialize_rig")]
    pub rig: RigName,
    /// pressure: that rig's parameter file; default none (the embedded parameters).
    pub rig_file: Option<PathBuf>,
}

impl Default for FitOptions {
    fn default() -> FitOptions {
        FitOptions {
            columns: BTreeMap::new(),
            pressure_reference: PressureReference::Absolute,
            nominal_length_m: None,
            form: None,
            f1_degree: 3,
            f2_degree: 5,
            p_degree: None,
            dl_degree: None,
            operators: None,
            thresholds: None,
            free_weights: false,
            time_constants_s: None,
            sample_time_s: None,
            no_offset: false,
            shift_factors: None,
            no_shifts: false,
            g_degree: None,
            knots: None,
            force_time_constant_s: None,
            hold_out_s: None,
            mass_kg: None,
            min_speed_mps: None,
            half_window: None,
            rig: RigName::LinearAxis,
            rig_file: None,
        }
    }
}

fn serialize_rig<S: Serializer>(rig: &RigName, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(rig.as_str())
}

fn deserialize_rig<'de, D: Deserializer<'de>>(d: D) -> Result<RigName, D::Error> {
    let name = String::deserialize(d)?;
    name.parse().map_err(serde::de::Error::custom)
}

impl FitOptions {
    /// Options from JSON text (`{"f1_degree": 4}`): the fields left out take their defaults,
    /// an unknown field is an error naming it (as `options`).
    pub fn from_json(text: &str) -> Result<FitOptions, Error> {
        let value =
            serde_json::from_str(text).map_err(|e| Error::invalid("options", e.to_string()))?;
        FitOptions::from_value(value)
    }

    /// Options from a JSON value (a Python dict's), as [`FitOptions::from_json`].
    pub fn from_value(value: serde_json::Value) -> Result<FitOptions, Error> {
        serde_json::from_value(value).map_err(|e| Error::invalid("options", e.to_string()))
    }

    /// The degrees and operator counts against [`crate::limits::FIT_DEGREE`] and
    /// [`crate::limits::FIT_OPERATORS`], before a log is read or a basis built; and
    /// `no_shifts` with `shift_factors`.
    pub fn validate(&self) -> Result<(), Error> {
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
            ("knots", self.knots),
            ("thresholds", self.thresholds.as_ref().map(Vec::len)),
            ("shift_factors", self.shift_factors.as_ref().map(Vec::len)),
        ];
        for (field, n) in counts {
            check(&FIT_OPERATORS, field, n.unwrap_or(0))?;
        }
        if self.no_shifts && self.shift_factors.is_some() {
            return Err(Error::invalid(
                "no_shifts",
                "excludes shift_factors: give one of them",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_empty_object_is_the_default_and_a_field_changes_only_itself() {
        assert_eq!(FitOptions::from_json("{}").unwrap(), FitOptions::default());
        let o = FitOptions::from_json(
            r#"{"f1_degree": 4, "column": {"p": "pressure_kpa"}, "rig": "ikerlan-arm",
                "pressure_reference": "gauge", "thresholds": [0, 1.5]}"#,
        )
        .unwrap();
        assert_eq!(o.f1_degree, 4);
        assert_eq!(o.f2_degree, 5);
        assert_eq!(o.columns["p"], "pressure_kpa");
        assert_eq!(o.rig, RigName::IkerlanArm);
        assert_eq!(o.pressure_reference, PressureReference::Gauge);
        assert_eq!(o.thresholds, Some(vec![0.0, 1.5]));
        let back: FitOptions = serde_json::from_value(serde_json::to_value(&o).unwrap()).unwrap();
        assert_eq!(back, o);
    }

    #[test]
    fn unknown_fields_and_names_are_errors_naming_them() {
        let e = FitOptions::from_json(r#"{"f1_degre": 3}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("f1_degre"), "{e}");
        let e = FitOptions::from_json(r#"{"rig": "gearbox"}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("gearbox") && e.contains("linear-axis"), "{e}");
        let e = FitOptions::from_json(r#"{"pressure_reference": "relative"}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("relative"), "{e}");
    }

    #[test]
    fn validate_checks_sizes_and_the_shift_conflict() {
        assert!(FitOptions::default().validate().is_ok());
        let big = FitOptions {
            f1_degree: 10_000,
            ..FitOptions::default()
        };
        assert!(big
            .validate()
            .unwrap_err()
            .to_string()
            .contains("f1_degree"));
        let both = FitOptions {
            no_shifts: true,
            shift_factors: Some(vec![0.5]),
            ..FitOptions::default()
        };
        assert!(both
            .validate()
            .unwrap_err()
            .to_string()
            .contains("no_shifts"));
    }
}
