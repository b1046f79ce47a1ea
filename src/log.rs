//! Simulation logs: named columns with units in their names (`t_s`, `x_m`, `p_l_bar`, ...),
//! one row per sample, written as CSV.

use crate::error::Error;
use crate::table::write_atomically;
use std::path::Path;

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
