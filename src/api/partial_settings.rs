//! Settings that name only what they change, for the settings types whose defaults belong to
//! a rig rather than to the type (`pamkit_nmpc::NmpcSettings`: its weights and bounds are the
//! rig's outer loop's): a JSON object is laid over the serialised defaults, field by field, and
//! the result read as the type, so that an unknown field is still an error naming it (the
//! type's `deny_unknown_fields`). Settings types with a `Default` of their own
//! (`pamkit_nmpc::QpSettings`, `crate::control::pressure_loop::PressureLoopSettings`,
//! `crate::cascade::cascade_settings::CascadeSettings`) take `#[serde(default)]` instead and are
//! read directly.

use crate::error::Error;
use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::Value;
use std::path::Path;

/// `partial` over `defaults`: each top-level field `partial` names replaces the default's
/// whole value (a nested struct with a `#[serde(default)]` of its own may then itself be
/// partial), every other field keeps the default's. A `partial` that is not a JSON object is
/// read as the type (and refused with serde's message).
pub fn overlay<T: Serialize + DeserializeOwned>(
    defaults: &T,
    partial: Value,
) -> Result<T, serde_json::Error> {
    let Value::Object(fields) = partial else {
        return serde_json::from_value(partial);
    };
    let mut full = serde_json::to_value(defaults)?;
    match full.as_object_mut() {
        Some(map) => map.extend(fields),
        None => full = Value::Object(fields),
    }
    serde_json::from_value(full)
}

/// The settings file `path` over `defaults` ([`overlay`]): a syntax error names its line, a
/// wrong or unknown field names the field and the file.
pub fn overlay_file<T: Serialize + DeserializeOwned>(
    defaults: &T,
    path: &Path,
) -> Result<T, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let partial: Value = serde_json::from_str(&text).map_err(|e| Error::json(path, &e))?;
    overlay(defaults, partial)
        .map_err(|e| Error::invalid(path.display().to_string(), e.to_string()))
}
