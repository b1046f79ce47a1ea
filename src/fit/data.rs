//! [`FitData`]: the samples a fit reads, by column role of its [`FitKind`] (renamed by
//! [`FitOptions::columns`]), with the time checks of the kinds that have a time column; from
//! a table (a CSV file or MAT-file variable read by the caller) or columns in memory, several
//! joined end to end for a joint fit. Errors name the file (or label) and line.

use crate::error::Error;
use crate::fit::{FitKind, FitOptions};
use crate::table::Table;
use pamkit_identification::FitError;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One log read for a fit: the columns by role, their names, file and lines.
#[derive(Clone, Debug)]
pub struct FitData {
    /// The file.
    pub path: PathBuf,
    /// `file` or `file:variable` (several logs: joined with ` + `).
    pub label: String,
    /// Column names, in role order.
    pub names: Vec<String>,
    /// The table (columns in role order).
    pub table: Table,
    /// Warnings (repeated timestamps, skipped MAT variables and the like).
    pub warnings: Vec<String>,
    /// Sample time when the kind has a time column.
    pub dt: Option<f64>,
    /// For logs joined end to end: each part's first sample and the part itself (errors name
    /// the part's file and line).
    pub parts: Vec<(usize, FitData)>,
}

impl FitData {
    /// Column of role index `j`.
    pub fn col(&self, j: usize) -> &[f64] {
        &self.table.columns[j]
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.table.lines.len()
    }

    /// Whether the log has no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Rows `range` of this log as a new log (for a split into fitting and validation).
    pub fn slice(&self, range: std::ops::Range<usize>) -> FitData {
        FitData {
            path: self.path.clone(),
            label: self.label.clone(),
            names: self.names.clone(),
            table: Table {
                names: self.table.names.clone(),
                columns: self
                    .table
                    .columns
                    .iter()
                    .map(|c| c[range.clone()].to_vec())
                    .collect(),
                lines: self.table.lines[range.clone()].to_vec(),
                variable: self.table.variable.clone(),
                notes: Vec::new(),
            },
            warnings: Vec::new(),
            dt: self.dt,
            parts: Vec::new(),
        }
    }

    /// Several logs (same columns) end to end, as one log; errors still name each part.
    pub fn concat(runs: Vec<FitData>) -> FitData {
        let mut runs = runs;
        if runs.len() == 1 {
            return runs.pop().expect("one run");
        }
        let first = &runs[0];
        let mut table = Table {
            names: first.table.names.clone(),
            columns: vec![Vec::new(); first.names.len()],
            lines: Vec::new(),
            variable: None,
            notes: Vec::new(),
        };
        let mut parts = Vec::new();
        let mut warnings = Vec::new();
        for run in runs.iter() {
            for (c, rc) in table.columns.iter_mut().zip(&run.table.columns) {
                c.extend_from_slice(rc);
            }
            table.lines.extend_from_slice(&run.table.lines);
            warnings.extend(run.warnings.iter().cloned());
        }
        let (path, names, dt) = (first.path.clone(), first.names.clone(), first.dt);
        let label = runs
            .iter()
            .map(|r| r.label.as_str())
            .collect::<Vec<_>>()
            .join(" + ");
        let mut start = 0;
        for run in runs {
            let n = run.len();
            parts.push((start, run));
            start += n;
        }
        FitData {
            path,
            label,
            names,
            table,
            warnings,
            dt,
            parts,
        }
    }

    /// An error about this log at sample `index` (or its last line).
    pub fn error_at(&self, index: Option<usize>, message: String) -> Error {
        if let Some(i) = index {
            if let Some((start, part)) = self.parts.iter().rev().find(|(s, _)| *s <= i) {
                return part.error_at(Some(i - start), message);
            }
        } else if let Some((_, part)) = self.parts.last() {
            return part.error_at(None, message);
        }
        self.table.error_at(&self.path, index, message)
    }

    /// A fit error with this log's file and line.
    pub fn fit_error(&self, e: FitError) -> Error {
        match e {
            FitError::NonFinite { index } => self.error_at(Some(index), e.to_string()),
            FitError::TooFewSamples { .. } | FitError::RankDeficient { .. } => {
                self.error_at(None, format!("{e} (the log ends here)"))
            }
            other => Error::Fit(other),
        }
    }
}

/// The message of a "missing column" error from a CSV header or a MAT variable.
fn missing_column(e: &Error) -> Option<&str> {
    match e {
        Error::Csv {
            line: 1, message, ..
        }
        | Error::Mat { message, .. } => Some(message),
        _ => None,
    }
}

impl FitData {
    /// The columns of `kind` (renamed by `options.columns`) from the named columns `columns`
    /// in memory (`(name, values)`; others are ignored), labelled `label` in errors, which
    /// name a row by its line in the same data written as CSV.
    pub fn from_columns(
        kind: FitKind,
        options: &FitOptions,
        label: &str,
        columns: &[(String, Vec<f64>)],
    ) -> Result<FitData, Error> {
        let path = PathBuf::from(label);
        let reader = |names: &[&str]| Table::from_columns(Path::new(label), columns, names);
        FitData::read(kind, path, label.to_string(), &options.columns, reader)
    }
}

impl FitData {
    /// The columns of `kind` (renamed by `renames`, role to name) from `read`, which reads the
    /// named columns of a table (a file, or columns in memory), labelled `label`; time checked
    /// where there is one. An optional role's default column that the table lacks is dropped.
    pub fn read(
        kind: FitKind,
        path: PathBuf,
        label: String,
        renames: &BTreeMap<String, String>,
        read: impl Fn(&[&str]) -> Result<Table, Error>,
    ) -> Result<FitData, Error> {
        let roles = kind.roles();
        let mut names: Vec<String> = roles.iter().map(|(_, n)| n.to_string()).collect();
        let required = roles.len() - kind.optional_roles();
        let mut renamed = vec![false; roles.len()];
        for (role, name) in renames {
            let j = roles
                .iter()
                .position(|(ro, _)| *ro == role.as_str())
                .ok_or_else(|| Error::UnknownName {
                    what: "column role",
                    name: role.clone(),
                    valid: roles.iter().map(|(r, _)| *r).collect::<Vec<_>>().join(", "),
                })?;
            names[j] = name.to_string();
            renamed[j] = true;
        }
        // Optional columns the log lacks are dropped (one at a time, from the last).
        let table = loop {
            let refs: Vec<&str> = names.iter().map(String::as_str).collect();
            match read(&refs) {
                Err(e)
                    if names.len() > required
                        && !renamed[names.len() - 1]
                        && missing_column(&e).is_some_and(|m| {
                            m.starts_with(&format!("missing column `{}`", names[names.len() - 1]))
                        }) =>
                {
                    names.pop();
                }
                other => break other?,
            }
        };
        let mut data = FitData {
            path,
            label,
            names,
            warnings: table.notes.clone(),
            table,
            dt: None,
            parts: Vec::new(),
        };
        if let Some(j) = roles.iter().position(|(r, _)| *r == "t") {
            if j < data.names.len() {
                check_time(&mut data, j)?;
            }
        }
        Ok(data)
    }
}

/// Time must not decrease; repeated timestamps are counted as a warning; the sample time is
/// the mean step.
fn check_time(data: &mut FitData, column: usize) -> Result<(), Error> {
    let t = data.col(column).to_vec();
    let mut repeated = 0;
    for k in 1..t.len() {
        if t[k] < t[k - 1] {
            return Err(data.error_at(
                Some(k),
                format!(
                    "time goes backwards ({} after {}): the log must be in time order",
                    t[k],
                    t[k - 1]
                ),
            ));
        }
        if t[k] == t[k - 1] {
            repeated += 1;
        }
    }
    if repeated > 0 {
        data.warnings.push(format!(
            "{}: {repeated} repeated timestamps (kept; the sample time is the mean step)",
            data.label
        ));
    }
    if t.len() >= 2 && t[t.len() - 1] > t[0] {
        data.dt = Some((t[t.len() - 1] - t[0]) / (t.len() - 1) as f64);
    } else {
        return Err(data.error_at(None, "the time column does not advance".into()));
    }
    Ok(())
}
