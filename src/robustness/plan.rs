//! What a sweep samples and how sample `i` gets its plant: the rig file's parameters with the
//! fitted force characteristic (the nominal model, which the controller keeps), and per
//! sample the force coefficients drawn from the fit's normal, then each `--spread` field in
//! the order given, from the generator of `(seed, i)` alone ([`crate::robustness::rng`]).

use crate::error::Error;
use crate::plant::{RigName, RigParams};
use crate::robustness::force_fit::ForceFit;
use crate::robustness::rng::sample_rng;
use crate::robustness::spread::Spread;
use serde_json::Value;

/// The sampled parameters of a sweep.
#[derive(Clone, Debug)]
pub struct SweepPlan {
    /// The rig.
    pub rig: RigName,
    /// The nominal parameters (with the fitted force, if any): the controller's model, and
    /// the plant the samples are drawn about unless [`SweepPlan::about_plant`] set another.
    pub nominal: RigParams,
    nominal_json: Value,
    /// The force fit whose coefficients are drawn.
    pub force: Option<ForceFit>,
    /// The spreads with the nominal value of each field.
    pub spreads: Vec<(Spread, f64)>,
    /// The sweep's seed.
    pub seed: u64,
}

/// One sample's parameters: the values drawn (in [`SweepPlan::parameter_names`] order) and
/// the plant's parameters, or why they are not a valid rig.
#[derive(Debug)]
pub struct Draw {
    /// The drawn values.
    pub values: Vec<f64>,
    /// The sampled plant.
    pub plant: Result<RigParams, Error>,
}

impl SweepPlan {
    /// A plan on `base` (the rig file's parameters), with the force of `force` as the nominal
    /// characteristic.
    pub fn new(
        rig: RigName,
        base: RigParams,
        force: Option<ForceFit>,
        spreads: Vec<(Spread, f64)>,
        seed: u64,
    ) -> Result<SweepPlan, Error> {
        let json = json_with_force(rig, &base, force.as_ref())?;
        let nominal = params_from(rig, &json, "the nominal rig with the fitted force")?;
        Ok(SweepPlan {
            rig,
            nominal,
            nominal_json: json,
            force,
            spreads,
            seed,
        })
    }

    /// This plan with the samples drawn about the plant `plant` (`--plant-file`) instead of
    /// the nominal model, which the controller keeps; a force fit's draws replace the plant's
    /// force as they replace the model's.
    pub fn about_plant(mut self, plant: &RigParams) -> Result<SweepPlan, Error> {
        plant.require_rig(self.rig, "plant")?;
        self.nominal_json = json_with_force(self.rig, plant, self.force.as_ref())?;
        Ok(self)
    }

    /// The rig's parameter JSON the samples are drawn about (the nominal model's, or the
    /// plant's of [`SweepPlan::about_plant`]).
    pub fn nominal_json(&self) -> &Value {
        &self.nominal_json
    }

    /// Names of the drawn values: `force_n[dl^a p^b]` per coefficient, then the spread fields.
    pub fn parameter_names(&self) -> Vec<String> {
        let force = self.force.iter().flat_map(|f| &f.names);
        force
            .map(|n| format!("force_n[{n}]"))
            .chain(self.spreads.iter().map(|(s, _)| s.field.clone()))
            .collect()
    }

    /// The parameters of sample `index`.
    pub fn draw(&self, index: u64) -> Draw {
        let mut rng = sample_rng(self.seed, index);
        let mut json = self.nominal_json.clone();
        let mut values = Vec::new();
        let mut force_error = None;
        if let Some(f) = &self.force {
            let z = rng.normals(f.distribution.dim());
            let mut theta = vec![0.0; z.len()];
            f.distribution.transform(&z, &mut theta);
            match f.polynomial(&theta) {
                Ok(poly) => {
                    json["muscle"]["force_n"] = serde_json::to_value(&poly).expect("serialises")
                }
                Err(e) => force_error = Some(e),
            }
            values.extend(theta);
        }
        for (s, v0) in &self.spreads {
            let v = v0 * (1.0 + s.percent / 100.0 * rng.normal());
            s.set(&mut json, v);
            values.push(v);
        }
        let plant = match force_error {
            Some(e) => Err(e),
            None => params_from(self.rig, &json, &format!("sample {index}")),
        };
        Draw { values, plant }
    }
}

/// The JSON of `params` with the nominal characteristic of `force`, if any, as its muscle
/// force (a rig without `muscle.force_n` is an error).
fn json_with_force(
    rig: RigName,
    params: &RigParams,
    force: Option<&ForceFit>,
) -> Result<Value, Error> {
    let mut json: Value = serde_json::from_str(&params.to_json()).expect("rig parameters are JSON");
    if let Some(f) = force {
        let slot = json
            .get_mut("muscle")
            .and_then(|m| m.get_mut("force_n"))
            .ok_or_else(|| {
                Error::invalid(
                    "model",
                    format!("{} has no muscle.force_n for a force fit", rig.as_str()),
                )
            })?;
        *slot = serde_json::to_value(&f.nominal).expect("polynomials serialise");
    }
    Ok(json)
}

/// Validated rig parameters from JSON; `what` names them in errors.
fn params_from(rig: RigName, json: &Value, what: &str) -> Result<RigParams, Error> {
    let text = serde_json::to_string(json).expect("JSON values serialise");
    RigParams::from_json(rig, &text, std::path::Path::new(what))
}
