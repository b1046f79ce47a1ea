//! `pamkit fit merge`: writes a fitted model (the `--out` of `pamkit fit KIND`) into a rig's
//! parameter file, validated, for `pamkit sim --rig-file`.
//!
//! | model kind | rig field(s) |
//! |---|---|
//! | `force` | `muscle.force_n` (linear-axis, high-speed-axis, ikerlan-arm) |
//! | `volume` | `muscle.volume_m3` |
//! | `pressure` | `gas.polytropic_exponent`; with a valve fit also `valve.nominal_flow_l_per_min` and `valve.critical_pressure_ratio` |
//! | `pma` | `mass_kg`, `spring_*`, `damping_*` (carbonell-pma) |
//! | `hysteresis`, `aspi` | `hysteresis` (high-speed-axis; the input must be the contraction in m) |

use crate::error::Error;
use crate::plant::{RigName, RigParams};
use crate::table::write_atomically;
use crate::units::unit_of;
use clap::Args;
use serde_json::{json, Value};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub(crate) struct MergeArgs {
    /// Rig whose parameters receive the model (see `pamkit rigs`).
    #[arg(long)]
    rig: String,
    /// Base parameter file (default: the rig's embedded parameters).
    #[arg(long, value_name = "FILE")]
    rig_file: Option<PathBuf>,
    /// The fitted model (`pamkit fit KIND --out`).
    #[arg(long, value_name = "FILE")]
    model: PathBuf,
    /// The merged parameter file to write.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
}

fn set(target: &mut Value, path: &[&str], value: Value, rig: RigName) -> Result<(), Error> {
    let mut node = target;
    for key in &path[..path.len() - 1] {
        node = node.get_mut(*key).ok_or_else(|| {
            Error::invalid(
                "--rig",
                format!("{} has no `{}` field", rig.as_str(), path.join(".")),
            )
        })?;
    }
    let last = path[path.len() - 1];
    match node.get_mut(last) {
        Some(slot) => {
            *slot = value;
            Ok(())
        }
        None => Err(Error::invalid(
            "--rig",
            format!("{} has no `{}` field", rig.as_str(), path.join(".")),
        )),
    }
}

/// The high-speed-axis hysteresis parameters from a PI or ASPI model; warnings for what the
/// rig cannot hold.
fn hysteresis_params(
    model: &Value,
    kind: &str,
    warnings: &mut Vec<String>,
) -> Result<Value, Error> {
    let input = model["input_column"].as_str().unwrap_or("");
    if unit_of(input) != "m" {
        return Err(Error::invalid(
            "--model",
            format!(
                "the high-speed-axis hysteresis input is the muscle contraction in m; this model's \
                 input is `{input}` (fit with --column input=<contraction column>_m)"
            ),
        ));
    }
    let num = |v: &Value| v.as_f64().unwrap_or(f64::NAN);
    if kind == "hysteresis" {
        let pi = &model["pi"];
        if num(&pi["offset"]) != 0.0 {
            warnings.push(format!(
                "offset {} dropped: the rig's hysteresis force has no constant",
                pi["offset"]
            ));
        }
        return Ok(
            json!({"play_thresholds": pi["thresholds"], "play_weights": pi["weights"],
                         "shift_factors": [], "shift_weights": [], "linear_weight": 0.0}),
        );
    }
    let a = &model["aspi"];
    let g: Vec<f64> = a["g"]
        .as_array()
        .map(|g| g.iter().map(num).collect())
        .unwrap_or_default();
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
        json!({"play_thresholds": a["play_thresholds"], "play_weights": a["play_weights"],
              "shift_factors": a["shift_factors"], "shift_weights": a["shift_weights"],
              "linear_weight": g.get(1).copied().unwrap_or(0.0)}),
    )
}

pub(crate) fn run(args: MergeArgs) -> Result<(), Error> {
    let rig: RigName = args.rig.parse()?;
    let base = match &args.rig_file {
        Some(path) => RigParams::from_file(rig, path)?,
        None => RigParams::default_for(rig),
    };
    let text = std::fs::read_to_string(&args.model).map_err(|e| Error::io(&args.model, e))?;
    let model: Value = serde_json::from_str(&text).map_err(|e| Error::json(&args.model, &e))?;
    let kind = model["kind"].as_str().unwrap_or("");
    let (merged, warnings) = merge_model(rig, &base, &model, &args.out)?;
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let out = merged.to_json();
    write_atomically(&args.out, |w| {
        w.write_all(out.as_bytes())?;
        w.write_all(b"\n")
    })?;
    say!(
        "wrote {} ({} with the fitted {kind} model)",
        args.out.display(),
        rig.as_str()
    );
    Ok(())
}

/// The rig parameters `base` with the fitted `model` (a `pamkit fit KIND` model JSON) written
/// in (the table in the module docs), validated as a parameter file named `origin`; with the
/// warnings for what the rig cannot hold.
pub(crate) fn merge_model(
    rig: RigName,
    base: &RigParams,
    model: &Value,
    origin: &std::path::Path,
) -> Result<(RigParams, Vec<String>), Error> {
    let mut params: Value = serde_json::from_str(&base.to_json()).expect("rig parameters are JSON");
    let kind = model["kind"].as_str().unwrap_or("");
    let mut warnings = Vec::new();
    match kind {
        "force" => set(
            &mut params,
            &["muscle", "force_n"],
            model["force_n"].clone(),
            rig,
        )?,
        "volume" => set(
            &mut params,
            &["muscle", "volume_m3"],
            model["volume_m3"].clone(),
            rig,
        )?,
        "pressure" => {
            set(
                &mut params,
                &["gas", "polytropic_exponent"],
                model["polytropic_exponent"].clone(),
                rig,
            )?;
            if let Some(valve) = model.get("valve") {
                for field in ["nominal_flow_l_per_min", "critical_pressure_ratio"] {
                    set(&mut params, &["valve", field], valve[field].clone(), rig)?;
                }
            }
        }
        "pma" => {
            for field in [
                "mass_kg",
                "spring_inflation",
                "spring_deflation",
                "damping_inflation",
                "damping_deflation",
            ] {
                set(&mut params, &[field], model[field].clone(), rig)?;
            }
        }
        "hysteresis" | "aspi" => {
            let h = hysteresis_params(model, kind, &mut warnings)?;
            set(&mut params, &["hysteresis"], h, rig)?;
        }
        other => {
            return Err(Error::UnknownName {
                what: "model kind",
                name: other.to_string(),
                valid: "force, volume, hysteresis, aspi, pma, pressure".into(),
            })
        }
    }
    let merged_text = serde_json::to_string_pretty(&params).expect("JSON values serialise");
    let merged = RigParams::from_json(rig, &merged_text, origin)?;
    Ok((merged, warnings))
}
