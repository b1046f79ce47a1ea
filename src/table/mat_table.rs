//! A log given on the command line (`--log FILE [--variable NAME] [--columns a,b,c]`) read
//! into a [`Table`], from CSV or from a MAT-file variable alike.

use crate::error::Error;
use crate::table::mat::{dims_text, is_mat_path, mat_error, MatFile, MatValue};
use crate::table::{locate_columns, units, Table};
use std::path::PathBuf;

/// Where a log's columns come from.
#[derive(Clone, Debug, PartialEq)]
pub struct LogSource {
    /// The file (CSV with a header row, or a MAT-file v5 by its `.mat` extension).
    pub path: PathBuf,
    /// The MAT-file variable (required for MAT-files).
    pub variable: Option<String>,
    /// Names of an unnamed MAT matrix's columns, in order (one per column).
    pub columns: Option<Vec<String>>,
}

impl LogSource {
    /// A CSV file (or a MAT-file without variable, which is an error when read).
    pub fn file(path: impl Into<PathBuf>) -> LogSource {
        LogSource {
            path: path.into(),
            variable: None,
            columns: None,
        }
    }

    /// True when the log is a MAT-file.
    pub fn is_mat(&self) -> bool {
        self.variable.is_some() || is_mat_path(&self.path)
    }

    /// `file` or `file:variable`, for reports and messages.
    pub fn label(&self) -> String {
        match &self.variable {
            Some(v) => format!("{}:{v}", self.path.display()),
            None => self.path.display().to_string(),
        }
    }
}

impl Table {
    /// Reads the columns `wanted` from `source`: a CSV file's header names them
    /// ([`Table::read_columns`]); a MAT-file's variable is either a numeric matrix whose columns
    /// `source.columns` names, or a struct of numeric vectors named by its fields. The same
    /// checks hold for both (finite values, units plausible for the names).
    pub fn read(source: &LogSource, wanted: &[&str]) -> Result<Table, Error> {
        if !source.is_mat() {
            if source.columns.is_some() {
                return Err(Error::invalid(
                    "--columns",
                    format!(
                        "names the columns of a MAT-file matrix; {} is CSV, whose header names them",
                        source.path.display()
                    ),
                ));
            }
            return Table::read_columns(&source.path, wanted);
        }
        let path = &source.path;
        let file = MatFile::open(path)?;
        let Some(variable) = source.variable.as_deref() else {
            return Err(mat_error(
                path,
                None,
                format!(
                    "a MAT-file log needs --variable NAME (readable: {})",
                    file.readable_list()
                ),
            ));
        };
        let err = |m: String| mat_error(path, Some(variable), m);
        let (names, mut columns): (Vec<String>, Vec<&[f64]>) = match file.value(variable)? {
            MatValue::Matrix { rows, cols, data } => {
                let Some(names) = &source.columns else {
                    return Err(err(format!(
                        "an unnamed {rows}x{cols} matrix: name its {cols} columns with --columns a,b,..."
                    )));
                };
                if names.len() != *cols {
                    let hint = if names.len() == *rows {
                        " (its channels are in rows: transpose it in MATLAB)"
                    } else {
                        ""
                    };
                    return Err(err(format!(
                        "--columns names {} columns, but the matrix is {rows}x{cols}{hint}",
                        names.len()
                    )));
                }
                let split = (0..*cols)
                    .map(|j| &data[j * rows..(j + 1) * rows])
                    .collect();
                (names.clone(), split)
            }
            MatValue::Columns(fields) => {
                if source.columns.is_some() {
                    return Err(err(format!(
                        "a struct whose fields name its columns ({}): --columns is for unnamed matrices",
                        fields.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(", ")
                    )));
                }
                fields
                    .iter()
                    .map(|(n, c)| (n.clone(), c.as_slice()))
                    .unzip()
            }
        };
        let index = locate_columns(names.iter().map(String::as_str), wanted).map_err(err)?;
        columns = index.iter().map(|&i| columns[i]).collect();
        let rows = columns.first().map_or(0, |c| c.len());
        if rows == 0 {
            return Err(err("no rows".into()));
        }
        for (name, c) in wanted.iter().zip(&columns) {
            if let Some(k) = c.iter().position(|v| !v.is_finite()) {
                return Err(err(format!(
                    "row {}: column `{name}`: {} is not finite",
                    k + 1,
                    c[k]
                )));
            }
            if let Some((k, message)) = units::implausible(name, c) {
                return Err(err(format!("row {}: {message}", k + 1)));
            }
        }
        let skipped: Vec<String> = file
            .variables
            .iter()
            .filter(|v| v.value.is_none())
            .map(|v| format!("{} ({} {})", v.name, dims_text(&v.dims), v.class))
            .collect();
        let mut notes = file.notes.clone();
        if !skipped.is_empty() {
            notes.push(format!(
                "{}: skipped {} variables that are not logs: {}",
                path.display(),
                skipped.len(),
                skipped.join(", ")
            ));
        }
        Ok(Table {
            names: wanted.iter().map(|s| s.to_string()).collect(),
            columns: columns.into_iter().map(<[f64]>::to_vec).collect(),
            lines: (1..=rows).collect(),
            variable: Some(variable.to_string()),
            notes,
        })
    }
}
