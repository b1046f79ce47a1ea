//! A fit of in-memory columns (`pamkit.fit` in Python): the same model classes, column roles,
//! checks, model JSON and fit report as `pamkit fit KIND --log FILE`, with the kind's options
//! given as the command line's flags (`--f1-degree 3`, `--column input=pressure_kpa`, ...).

use crate::cli::fit::{fit_and_report, optional_roles, roles};
use crate::cli::fit_kinds::KindArgs;
use crate::cli::fit_log::{log_data, LogData};
use crate::error::Error;
use crate::plant::{RigName, RigParams};
use crate::table::Table;
use clap::Parser;
use serde_json::Value;
use std::path::PathBuf;

/// The kinds a fit of columns accepts (those of `pamkit fit` that read one log).
pub const FIT_KINDS: [&str; 7] = [
    "force",
    "volume",
    "hysteresis",
    "aspi",
    "dynamic-hysteresis",
    "pma",
    "pressure",
];

/// A column role and its default column name (`("p", "p_bar")`).
pub type Role = (&'static str, &'static str);

/// Named columns in memory: `(name, values)`, one entry per column.
pub type Columns = [(String, Vec<f64>)];

/// The kind's options as the command line's flags, parsed by the same definitions.
#[derive(Parser, Debug)]
#[command(name = "options", no_binary_name = true, disable_help_flag = true)]
struct FitOptions {
    /// Rename a column: ROLE=NAME.
    #[arg(long = "column", value_name = "ROLE=NAME")]
    columns: Vec<String>,
    #[command(flatten)]
    kind: KindArgs,
}

/// The column roles of `kind` with their default column names (DESIGN.md), in role order; the
/// trailing `optional` ones may be absent. Errors on an unknown kind.
pub fn fit_roles(kind: &str) -> Result<(&'static [Role], usize), Error> {
    if !FIT_KINDS.contains(&kind) {
        return Err(Error::UnknownName {
            what: "fit kind",
            name: kind.to_string(),
            valid: FIT_KINDS.join(", "),
        });
    }
    Ok((roles(kind), optional_roles(kind)))
}

/// Fits `kind` to the columns `data` (validated on `validate`, the same columns, if given)
/// with `options` the command line's flags of `pamkit fit KIND` (`["--form", "double-sum"]`);
/// returns the model JSON and the fit report JSON. Errors name the data as `data` or
/// `validate` and a row by its line in the same data written as CSV.
pub fn fit_columns(
    kind: &str,
    data: &Columns,
    validate: Option<&Columns>,
    options: &[String],
) -> Result<(Value, Value), Error> {
    fit_roles(kind)?;
    let options = FitOptions::try_parse_from(options).map_err(|e| {
        let text = e.to_string();
        let first = text
            .lines()
            .next()
            .unwrap_or("")
            .trim_start_matches("error: ");
        Error::invalid("options", first.to_string())
    })?;
    options.kind.check_sizes()?;
    let read = |label: &str, columns: &Columns| -> Result<LogData, Error> {
        let path = PathBuf::from(label);
        let reader = |names: &[&str]| Table::from_columns(&path, columns, names);
        log_data(
            path.clone(),
            label.to_string(),
            kind,
            &options.columns,
            reader,
        )
    };
    let train = read("data", data)?;
    let validation = validate.map(|v| read("validate", v)).transpose()?;
    let (outcome, report) = fit_and_report(kind, &options.kind, &train, validation.as_ref())?;
    Ok((outcome.model, report))
}

/// The rig parameters `base` of `rig` with a fitted `model` (the model JSON of a fit) written
/// in, as `pamkit fit merge` does, validated; with the warnings for what the rig cannot hold.
pub fn merge_model(
    rig: RigName,
    base: &RigParams,
    model: &Value,
) -> Result<(RigParams, Vec<String>), Error> {
    crate::cli::fit_merge::merge_model(rig, base, model, std::path::Path::new("merged"))
}
