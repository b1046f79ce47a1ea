//! The logs of `pamkit fit KIND`: CSV files or MAT-file variables (`--log F --variable V
//! --columns a,b,c`, several `--log` for a joint fit), read by column role into
//! [`FitData`].

use pamkit::error::Error;
use pamkit::fit::{FitData, FitKind};
use pamkit::table::{LogSource, Table};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// The sources of `--log` (repeatable) with `--variable` and `--columns`, each given once for
/// every log or once per log, in order.
pub(crate) fn sources(
    logs: &[PathBuf],
    variables: &[String],
    columns: &[String],
) -> Result<Vec<LogSource>, Error> {
    let per_log = |flag: &str, n: usize| -> Result<(), Error> {
        if n > 1 && n != logs.len() {
            return Err(Error::invalid(
                flag,
                format!(
                    "given {n} times for {} --log: give it once (for every log) or once per log",
                    logs.len()
                ),
            ));
        }
        Ok(())
    };
    per_log("--variable", variables.len())?;
    per_log("--columns", columns.len())?;
    let pick = |v: &[String], i: usize| v.get(i).or(v.first()).cloned();
    Ok(logs
        .iter()
        .enumerate()
        .map(|(i, path)| LogSource {
            path: path.clone(),
            variable: pick(variables, i),
            columns: pick(columns, i).map(|c| c.split(',').map(|s| s.trim().to_string()).collect()),
        })
        .collect())
}

/// Reads the kind's columns (renamed by `--column`), checks time where there is one.
pub(crate) fn read_log(
    source: &LogSource,
    kind: FitKind,
    renames: &BTreeMap<String, String>,
) -> Result<FitData, Error> {
    let read = |names: &[&str]| Table::read(source, names);
    FitData::read(kind, source.path.clone(), source.label(), renames, read)
}
