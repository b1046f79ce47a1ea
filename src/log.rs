//! Simulation logs: named columns with units in their names (`t_s`, `x_m`, `p_l_bar`, ...),
//! one row per sample, written as CSV: at once from memory ([`Log::write_csv`], atomically) or
//! streamed while a run goes ([`LogWriter`]: every row flushed to `<path>.partial`, renamed to
//! `<path>` when the run finishes, so a crash or a kill leaves every sample up to the last one
//! on disk and never a half-written file under the target name).

use crate::error::Error;
use crate::table::write_atomically;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A table of samples with named columns.
#[derive(Clone, Debug, PartialEq)]
pub struct Log {
    columns: Vec<String>,
    data: Vec<f64>,
}

impl Log {
    /// An empty log with the given column names.
    pub fn new(columns: Vec<String>) -> Log {
        Log {
            columns,
            data: Vec::new(),
        }
    }

    /// Reserves room for `rows` rows.
    pub fn reserve_rows(&mut self, rows: usize) {
        self.data.reserve(rows * self.columns.len());
    }

    /// Appends a row; it must have one value per column.
    pub fn push_row(&mut self, row: &[f64]) {
        debug_assert_eq!(row.len(), self.columns.len());
        self.data.extend_from_slice(row);
    }

    /// Column names.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.data.len() / self.columns.len().max(1)
    }

    /// Row `k`.
    pub fn row(&self, k: usize) -> &[f64] {
        let n = self.columns.len();
        &self.data[k * n..(k + 1) * n]
    }

    /// A column by name.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.columns.iter().position(|c| c == name)?;
        Some((0..self.rows()).map(|k| self.row(k)[j]).collect())
    }

    /// Appends columns computed row by row: `fill(row, out)` writes one value per new name.
    pub fn append_columns(&mut self, names: &[String], mut fill: impl FnMut(&[f64], &mut [f64])) {
        let (old, new) = (self.columns.len(), names.len());
        let rows = self.rows();
        let mut data = Vec::with_capacity(rows * (old + new));
        let mut extra = vec![0.0; new];
        for k in 0..rows {
            let row = &self.data[k * old..(k + 1) * old];
            fill(row, &mut extra);
            data.extend_from_slice(row);
            data.extend_from_slice(&extra);
        }
        self.data = data;
        self.columns.extend(names.iter().cloned());
    }

    /// Writes the log as CSV (atomically).
    pub fn write_csv(&self, path: &Path) -> Result<(), Error> {
        write_atomically(path, |w| {
            writeln!(w, "{}", self.columns.join(","))?;
            for k in 0..self.rows() {
                for (j, v) in self.row(k).iter().enumerate() {
                    if j > 0 {
                        w.write_all(b",")?;
                    }
                    write!(w, "{v}")?;
                }
                w.write_all(b"\n")?;
            }
            Ok(())
        })
    }
}

/// A CSV log streamed to disk row by row (see the module docs). Writing a row allocates
/// nothing; each row is flushed to the operating system, so it survives the process.
#[derive(Debug)]
pub struct LogWriter {
    path: PathBuf,
    partial: PathBuf,
    out: BufWriter<File>,
    columns: usize,
    rows: u64,
}

impl LogWriter {
    /// The file that holds the rows until [`LogWriter::finish`]: `<path>.partial`.
    pub fn partial_path(path: &Path) -> PathBuf {
        let mut name = path.as_os_str().to_owned();
        name.push(".partial");
        PathBuf::from(name)
    }

    /// Creates `<path>.partial` (and missing parent folders) and writes the header.
    pub fn create(path: &Path, columns: &[String]) -> Result<LogWriter, Error> {
        if columns.is_empty() {
            return Err(Error::invalid("columns", "a log needs at least one column"));
        }
        if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
        }
        // A device target (`--log /dev/null`) is written in place: renaming a partial file
        // over it would replace the device.
        let partial = if crate::table::is_device(path) {
            path.to_path_buf()
        } else {
            Self::partial_path(path)
        };
        let file = if partial == path {
            std::fs::OpenOptions::new().write(true).open(path)
        } else {
            File::create(&partial)
        }
        .map_err(|e| Error::io(&partial, e))?;
        let mut writer = LogWriter {
            path: path.to_path_buf(),
            partial,
            out: BufWriter::new(file),
            columns: columns.len(),
            rows: 0,
        };
        let header = columns.join(",");
        writer.io(|out| writeln!(out, "{header}").and_then(|_| out.flush()))?;
        Ok(writer)
    }

    /// Appends one row (one value per column) and flushes it.
    pub fn push_row(&mut self, row: &[f64]) -> Result<(), Error> {
        if row.len() != self.columns {
            return Err(Error::invalid(
                "row",
                format!(
                    "has {} values, the log has {} columns",
                    row.len(),
                    self.columns
                ),
            ));
        }
        self.io(|out| {
            for (j, v) in row.iter().enumerate() {
                if j > 0 {
                    out.write_all(b",")?;
                }
                write!(out, "{v}")?;
            }
            out.write_all(b"\n")?;
            out.flush()
        })?;
        self.rows += 1;
        Ok(())
    }

    /// Rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Syncs the rows to disk and renames `<path>.partial` to `<path>`; returns `<path>`.
    /// Call it also after a run that ended in an error: the log is then complete up to the
    /// last sample.
    pub fn finish(mut self) -> Result<PathBuf, Error> {
        let in_place = self.partial == self.path;
        self.io(|out| {
            out.flush()?;
            // A device cannot be synced (EINVAL on /dev/null); a file must be before the rename.
            if in_place {
                Ok(())
            } else {
                out.get_ref().sync_all()
            }
        })?;
        if !in_place {
            std::fs::rename(&self.partial, &self.path).map_err(|e| Error::io(&self.path, e))?;
        }
        Ok(self.path)
    }

    fn io(
        &mut self,
        f: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
    ) -> Result<(), Error> {
        f(&mut self.out).map_err(|e| Error::io(&self.partial, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(n: &[&str]) -> Vec<String> {
        n.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn rows_are_on_disk_before_finish_and_the_target_appears_only_at_finish() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.csv");
        let mut w = LogWriter::create(&path, &names(&["t_s", "x_m"])).unwrap();
        w.push_row(&[0.0, 0.1]).unwrap();
        w.push_row(&[0.001, 0.25]).unwrap();
        let partial = LogWriter::partial_path(&path);
        assert_eq!(partial, dir.path().join("run.csv.partial"));
        // Flushed: another reader sees every row so far, parsed back exactly.
        let t = crate::table::Table::read_columns(&partial, &["t_s", "x_m"]).unwrap();
        assert_eq!(t.columns, vec![vec![0.0, 0.001], vec![0.1, 0.25]]);
        assert!(!path.exists());
        assert_eq!(w.rows(), 2);
        assert_eq!(w.finish().unwrap(), path);
        assert!(!partial.exists());
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text, "t_s,x_m\n0,0.1\n0.001,0.25\n");
    }

    #[test]
    fn a_wrong_row_length_is_an_error_and_writes_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.csv");
        let mut w = LogWriter::create(&path, &names(&["t_s", "x_m"])).unwrap();
        let e = w.push_row(&[1.0]).unwrap_err().to_string();
        assert!(e.contains("1 values") && e.contains("2 columns"), "{e}");
        w.finish().unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "t_s,x_m\n");
    }

    #[test]
    #[cfg(unix)]
    fn a_device_target_is_written_in_place_and_stays_a_device() {
        // Regression: `finish` renamed `/dev/null.partial` over `/dev/null`, so as root the
        // device became a regular file.
        use std::os::unix::fs::FileTypeExt;
        let null = Path::new("/dev/null");
        let mut w = LogWriter::create(null, &["t_s".to_string()]).unwrap();
        w.push_row(&[0.0]).unwrap();
        assert_eq!(w.finish().unwrap(), null);
        assert!(std::fs::metadata(null)
            .unwrap()
            .file_type()
            .is_char_device());
        assert!(!LogWriter::partial_path(null).exists());
    }

    #[test]
    fn a_target_that_cannot_be_replaced_keeps_the_rows_in_the_partial_file() {
        let dir = tempfile::tempdir().unwrap();
        // The target is a non-empty folder: the rename fails, the rows stay in .partial.
        let path = dir.path().join("busy");
        std::fs::create_dir(&path).unwrap();
        std::fs::write(path.join("inside"), "x").unwrap();
        let mut w = LogWriter::create(&path, &names(&["t_s"])).unwrap();
        w.push_row(&[0.5]).unwrap();
        let e = w.finish().unwrap_err().to_string();
        assert!(e.contains("busy"), "{e}");
        let partial = LogWriter::partial_path(&path);
        assert_eq!(std::fs::read_to_string(partial).unwrap(), "t_s\n0.5\n");
    }
}
