//! [`FittedModel`]: the model a fit produces, as the model file of `pamkit fit KIND --out`
//! holds it (and `pamkit fit merge` / [`crate::plant::RigParams::apply`] reads it).

use crate::error::Error;
use crate::fit::FitKind;
use pamkit_identification::aspi::AspiModel;
use pamkit_identification::dynamic::DynamicHysteresisModel;
use pamkit_identification::hysteresis::PiModel;
use pamkit_poly::Poly;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::Path;

/// A fitted model of one [`FitKind`], tagged by `kind` in its JSON. [`FittedModel::to_json`]
/// gives the model file's JSON (keys in sorted order, as `pamkit fit` writes it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum FittedModel {
    /// `force`: the muscle force.
    Force {
        /// `F(dl, p)`, N, of the contraction `dl` (m) and the gauge pressure `p` (Pa).
        force_n: Poly,
    },
    /// `volume`: the muscle volume.
    Volume {
        /// `V(dl, p)`, m^3, of the contraction `dl` (m) and the gauge pressure `p` (Pa).
        volume_m3: Poly,
    },
    /// `hysteresis`: a Prandtl-Ishlinskii model and its inverse.
    Hysteresis {
        /// The input column's name (its unit is the input's).
        input_column: String,
        /// The output column's name.
        output_column: String,
        /// The model, output of input.
        pi: PiModel,
        /// Its inverse, input of output (none where the weights have none).
        inverse: Option<PiModel>,
    },
    /// `aspi`: an asymmetric shifted Prandtl-Ishlinskii model.
    Aspi {
        /// The input column's name (its unit is the input's).
        input_column: String,
        /// The output column's name.
        output_column: String,
        /// The model.
        aspi: AspiModel,
    },
    /// `dynamic-hysteresis`: the stable dynamic hysteresis model.
    DynamicHysteresis {
        /// The input column's name.
        input_column: String,
        /// The output column's name.
        output_column: String,
        /// The model.
        dynamic: DynamicHysteresisModel,
        /// The discrete poles of its relaxation states.
        poles: Vec<f64>,
    },
    /// `pma`: the single-muscle mass, spring and damper of seed 000 eq. 1-3.
    Pma {
        /// Driven mass, kg.
        mass_kg: f64,
        /// Spring `K(x)` coefficients while inflating, as the `carbonell-pma` rig holds them.
        spring_inflation: [f64; 3],
        /// Spring `K(x)` coefficients while deflating.
        spring_deflation: [f64; 3],
        /// Damper `B(x')` coefficients while inflating.
        damping_inflation: [f64; 3],
        /// Damper `B(x')` coefficients while deflating.
        damping_deflation: [f64; 3],
    },
    /// `pressure`: the pressure dynamics of seed 001 eq. 3.
    Pressure {
        /// The polytropic exponent `n`.
        polytropic_exponent: f64,
        /// The valve's flow characteristic, when the log had a valve command.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        valve: Option<ValveModel>,
    },
}

/// The ISO 6358 flow characteristic of a valve fitted by a `pressure` fit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValveModel {
    /// Sonic conductance `C`, kg/(s Pa).
    pub conductance_kg_per_s_pa: f64,
    /// Critical pressure ratio `b`.
    pub critical_pressure_ratio: f64,
    /// The nominal flow, l/min, that gives this `C` at this `b` (the rig's parameterisation).
    pub nominal_flow_l_per_min: f64,
}

impl FittedModel {
    /// The kind.
    pub fn kind(&self) -> FitKind {
        match self {
            FittedModel::Force { .. } => FitKind::Force,
            FittedModel::Volume { .. } => FitKind::Volume,
            FittedModel::Hysteresis { .. } => FitKind::Hysteresis,
            FittedModel::Aspi { .. } => FitKind::Aspi,
            FittedModel::DynamicHysteresis { .. } => FitKind::DynamicHysteresis,
            FittedModel::Pma { .. } => FitKind::Pma,
            FittedModel::Pressure { .. } => FitKind::Pressure,
        }
    }

    /// The model file's JSON (keys sorted, as `pamkit fit KIND --out` writes it).
    pub fn to_json(&self) -> Value {
        serde_json::to_value(self).expect("fitted models serialise")
    }

    /// A model from its JSON (a model file read from `origin`, named in errors): a `kind`
    /// that is no [`FitKind`] is an error naming the valid ones.
    pub fn from_json(value: Value, origin: &Path) -> Result<FittedModel, Error> {
        let kind = value["kind"].as_str().unwrap_or("");
        if kind.parse::<FitKind>().is_err() {
            return Err(Error::UnknownName {
                what: "model kind",
                name: kind.to_string(),
                valid: FitKind::ALL.map(FitKind::as_str).join(", "),
            });
        }
        serde_json::from_value(value).map_err(|e| Error::json(origin, &e))
    }
}
