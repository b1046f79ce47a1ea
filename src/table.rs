//! Reading numeric tables with named columns from CSV files or MAT-file v5 variables
//! (`mat`), with errors that name the file, line (or variable and row) and column; and writing
//! files atomically (a temporary file renamed into place, so a failed run
//! never leaves a half-written output or destroys the previous one).

pub mod mat;
mod mat_table;
mod mat_value;
mod units;

use crate::error::Error;
use std::io::Write;
use std::path::{Path, PathBuf};

pub use mat_table::LogSource;

/// Selected numeric columns of a CSV file or of a MAT-file variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Column names, in the order asked for.
    pub names: Vec<String>,
    /// `columns[j][k]`: column `j`, data row `k`.
    pub columns: Vec<Vec<f64>>,
    /// 1-based file line of each data row (the header is line 1); for a MAT-file variable, the
    /// 1-based matrix row.
    pub lines: Vec<usize>,
    /// The MAT-file variable the columns come from (`None` for CSV).
    pub variable: Option<String>,
    /// What the reader skipped (MATLAB objects in the same MAT-file, ...).
    pub notes: Vec<String>,
}

impl Table {
    /// An error about `path` (the file this table was read from) at data row `index` (or the
    /// last row): `file: line N: ...` for CSV, `file: variable V: row N: ...` for MAT.
    pub fn error_at(&self, path: &Path, index: Option<usize>, message: String) -> Error {
        let last = self.lines.last().copied().unwrap_or(1);
        let line = index
            .and_then(|i| self.lines.get(i).copied())
            .unwrap_or(last);
        match &self.variable {
            Some(v) => mat::mat_error(path, Some(v), format!("row {line}: {message}")),
            None => Error::Csv {
                path: PathBuf::from(path),
                line,
                message,
            },
        }
    }

    /// Reads the columns `wanted` (by header name) from `path`. Every value must parse as a
    /// finite number; at least one data row is required; each wanted column must appear once
    /// in the header; values must be plausible in the unit the column's name carries
    /// (`_bar`, `_kpa`, `_m`: see `units`).
    pub fn read_columns(path: &Path, wanted: &[&str]) -> Result<Table, Error> {
        let csv_err = |line: usize, message: String| Error::Csv {
            path: path.to_path_buf(),
            line,
            message,
        };
        let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
        // Read whole into memory: bounded by its size before the first row is parsed.
        let bytes = file.metadata().map_err(|e| Error::io(path, e))?.len();
        crate::limits::check(
            &crate::limits::CSV_BYTES,
            &format!("{}: size", path.display()),
            bytes,
        )?;
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(file);
        let headers = reader
            .headers()
            .map_err(|e| csv_err(1, format!("cannot read the header: {e}")))?
            .clone();
        let index = locate_columns(headers.iter(), wanted).map_err(|m| csv_err(1, m))?;
        let mut columns = vec![Vec::new(); wanted.len()];
        let mut lines = Vec::new();
        for record in reader.records() {
            let record = record.map_err(|e| {
                let line = e.position().map_or(0, |p| p.line() as usize);
                csv_err(line, e.to_string())
            })?;
            let line = record.position().map_or(0, |p| p.line() as usize);
            for (j, &i) in index.iter().enumerate() {
                let field = record.get(i).unwrap_or("");
                let v: f64 = field.parse().map_err(|_| {
                    let what = if field.is_empty() {
                        "an empty cell is not a number".to_string()
                    } else {
                        format!("`{field}` is not a number")
                    };
                    csv_err(line, format!("column `{}`: {what}", wanted[j]))
                })?;
                if !v.is_finite() {
                    return Err(csv_err(
                        line,
                        format!("column `{}`: {v} is not finite", wanted[j]),
                    ));
                }
                columns[j].push(v);
            }
            lines.push(line);
        }
        if lines.is_empty() {
            return Err(csv_err(2, "no data rows".to_string()));
        }
        for (name, values) in wanted.iter().zip(&columns) {
            if let Some((k, message)) = units::implausible(name, values) {
                return Err(csv_err(lines[k], message));
            }
        }
        Ok(Table {
            names: wanted.iter().map(|s| s.to_string()).collect(),
            columns,
            lines,
            variable: None,
            notes: Vec::new(),
        })
    }
}

/// The position of each `wanted` column in `headers`; the message says what is wrong with
/// the header otherwise (empty file, a column missing or given twice, another delimiter).
fn locate_columns<'h>(
    headers: impl IntoIterator<Item = &'h str>,
    wanted: &[&str],
) -> Result<Vec<usize>, String> {
    let headers: Vec<&str> = headers.into_iter().collect();
    if headers.iter().all(|h| h.is_empty()) {
        return Err("the file is empty: no header row".into());
    }
    let found = || headers.join(", ");
    wanted
        .iter()
        .map(|name| {
            let at: Vec<usize> = (0..headers.len())
                .filter(|&i| headers[i] == *name)
                .collect();
            match at[..] {
                [i] => Ok(i),
                [] => {
                    let delimiter = [';', '\t', '|']
                        .into_iter()
                        .find(|d| headers.iter().any(|h| h.contains(*d)));
                    Err(match delimiter {
                        Some(d) => format!(
                            "missing column `{name}`: the header is separated by {d:?}, \
                             but pamkit reads comma-separated files (found: {})",
                            found()
                        ),
                        None => format!("missing column `{name}` (found: {})", found()),
                    })
                }
                _ => Err(format!(
                    "column `{name}` appears {} times (columns {}): which one is meant?",
                    at.len(),
                    at.iter()
                        .map(|i| (i + 1).to_string())
                        .collect::<Vec<_>>()
                        .join(" and ")
                )),
            }
        })
        .collect()
}

/// Whether `path` exists and is neither a regular file nor a folder: a device or a FIFO
/// (`/dev/null`, `/dev/stdout`). Outputs are written into such a target in place, since a
/// file renamed over it would replace the device itself.
pub fn is_device(path: &Path) -> bool {
    std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// Writes `path` atomically: the content goes to a temporary file in the same folder, which
/// is renamed over `path` only once it is complete. Creates missing parent folders.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), Error> {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent).map_err(|e| Error::io(&parent, e))?;
    if is_device(path) {
        // A device or a FIFO (`--report /dev/null`): written in place. A file renamed over it
        // would replace the device itself (as root, /dev/null became a regular file).
        let result = (|| {
            let file = std::fs::OpenOptions::new().write(true).open(path)?;
            let mut buf = std::io::BufWriter::new(file);
            write(&mut buf)?;
            buf.flush()
        })();
        return result.map_err(|e| Error::io(path, e));
    }
    let file_name = path
        .file_name()
        .ok_or_else(|| Error::io(path, std::io::Error::other("not a file path")))?;
    let tmp = parent.join(format!(".{}.partial", file_name.to_string_lossy()));
    let result = (|| {
        let file = std::fs::File::create(&tmp)?;
        let mut buf = std::io::BufWriter::new(file);
        write(&mut buf)?;
        buf.flush()?;
        buf.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    #[test]
    fn writing_to_a_device_writes_in_place_and_keeps_the_device() {
        // Regression: the temporary file was renamed over /dev/null, replacing the device.
        use std::os::unix::fs::FileTypeExt;
        let null = Path::new("/dev/null");
        write_atomically(null, |w| writeln!(w, "discarded")).unwrap();
        let kind = std::fs::metadata(null).unwrap().file_type();
        assert!(kind.is_char_device(), "/dev/null is no longer a device");
        assert!(!Path::new("/dev/.null.partial").exists());
    }

    #[test]
    fn errors_name_the_line_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("in.csv");
        std::fs::write(&p, "t_s,u_v\n0,1\n0.1,abc\n").unwrap();
        let e = Table::read_columns(&p, &["t_s", "u_v"])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 3") && e.contains("u_v") && e.contains("abc"),
            "{e}"
        );
        std::fs::write(&p, "t_s,u_v\n0,NaN\n").unwrap();
        let e = Table::read_columns(&p, &["t_s", "u_v"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2") && e.contains("not finite"), "{e}");
        let e = Table::read_columns(&p, &["t_s", "x_m"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing column `x_m`"), "{e}");
        std::fs::write(&p, "t_s,u_v\n0,1\n0.1\n").unwrap();
        let e = Table::read_columns(&p, &["t_s", "u_v"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3"), "{e}");
    }

    #[test]
    fn header_errors_say_what_is_wrong() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("in.csv");
        let err = |text: &str| {
            std::fs::write(&p, text).unwrap();
            Table::read_columns(&p, &["t_s", "u_v"])
                .unwrap_err()
                .to_string()
        };
        let e = err("");
        assert!(e.contains("line 1") && e.contains("empty"), "{e}");
        let e = err("t_s;u_v\n0;1\n");
        assert!(e.contains("line 1") && e.contains("';'"), "{e}");
        let e = err("t_s\tu_v\n0\t1\n");
        assert!(e.contains("'\\t'"), "{e}");
        let e = err("t_s,u_v,u_v\n0,1,2\n");
        assert!(e.contains("`u_v` appears 2 times (columns 2 and 3)"), "{e}");
        let e = err("t_s,u_v\n0,\n");
        assert!(e.contains("line 2") && e.contains("empty cell"), "{e}");
        // Columns that are not asked for may repeat.
        std::fs::write(&p, "t_s,u_v,note,note\n0,1,a,b\n").unwrap();
        assert!(Table::read_columns(&p, &["t_s", "u_v"]).is_ok());
    }

    #[test]
    fn values_implausible_in_the_columns_unit_are_errors_at_their_line() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("in.csv");
        std::fs::write(&p, "t_s,p_bar\n0,4\n0.1,400000\n").unwrap();
        let e = Table::read_columns(&p, &["t_s", "p_bar"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3") && e.contains("look like Pa"), "{e}");
    }

    #[test]
    fn failed_writes_keep_the_previous_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.csv");
        write_atomically(&p, |w| w.write_all(b"old")).unwrap();
        let r = write_atomically(&p, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("simulated failure"))
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
