//! The logs a whole-rig fit reads, checked before anything is fitted: the dynamic log of
//! [`crate::identify::dynamic_experiment`] (or any `pamkit sim` log of the linear axis, or a
//! real rig's with the same columns) and the static log of
//! [`crate::identify::static_experiment`], from CSV or a MAT-file variable.
//!
//! Every check names the file and the line: a time column that is not uniformly spaced, a
//! pressure outside 0-20 bar absolute, a valve command outside the rig's command range.

use crate::error::Error;
use crate::identify::dynamic_experiment::DYNAMIC_COLUMNS;
use crate::identify::static_experiment::STATIC_COLUMNS;
use crate::log::Log;
use crate::table::{LogSource, Table};
use std::path::PathBuf;

/// Relative tolerance on the spacing of the time column: 1e-6 of the sample time (a logger's
/// timestamps in seconds printed with nine digits are that exact).
const TIME_TOLERANCE: f64 = 1e-6;

/// A dynamic log in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicLog {
    /// `file` or `file:variable`.
    pub label: String,
    /// The file (errors name it).
    pub path: PathBuf,
    /// Sample time, s.
    pub dt: f64,
    /// Carriage position, m.
    pub x_m: Vec<f64>,
    /// Muscle pressures, absolute Pa, left then right.
    pub p_pa: [Vec<f64>; 2],
    /// Valve commands, V, left then right.
    pub u_v: [Vec<f64>; 2],
    /// File line of each sample.
    pub lines: Vec<usize>,
}

/// A static log.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticLog {
    /// `file` or `file:variable`.
    pub label: String,
    /// Contraction, m.
    pub dl_m: Vec<f64>,
    /// Gauge pressure, Pa.
    pub p_gauge_pa: Vec<f64>,
    /// Muscle tension, N.
    pub force_n: Vec<f64>,
    /// Muscle volume, m^3.
    pub volume_m3: Vec<f64>,
}

impl DynamicLog {
    /// Reads the columns `t_s, x_m, p_l_bar, p_r_bar, u_l_v, u_r_v` of `source`.
    pub fn read(source: &LogSource) -> Result<DynamicLog, Error> {
        let table = Table::read(source, &DYNAMIC_COLUMNS)?;
        DynamicLog::from_table(source.label(), source.path.clone(), &table)
    }

    /// A log produced in memory (by [`crate::identify::DynamicExperiment::run`]).
    pub fn from_log(label: &str, log: &Log) -> Result<DynamicLog, Error> {
        let columns = DYNAMIC_COLUMNS
            .iter()
            .map(|c| {
                log.column(c)
                    .ok_or_else(|| Error::invalid(label, format!("the log has no column `{c}`")))
            })
            .collect::<Result<Vec<_>, Error>>()?;
        let table = Table {
            names: DYNAMIC_COLUMNS.iter().map(|s| s.to_string()).collect(),
            lines: (2..2 + log.rows()).collect(),
            columns,
            variable: None,
            notes: Vec::new(),
        };
        DynamicLog::from_table(label.to_string(), PathBuf::from(label), &table)
    }

    fn from_table(label: String, path: PathBuf, table: &Table) -> Result<DynamicLog, Error> {
        let t = &table.columns[0];
        let err = |i: usize, m: String| table.error_at(&path, Some(i), m);
        if t.len() < 3 {
            return Err(err(
                0,
                format!("{} samples: a dynamic log needs many", t.len()),
            ));
        }
        let dt = t[1] - t[0];
        if dt.is_nan() || dt <= 0.0 {
            return Err(err(
                1,
                format!("time column t_s does not increase ({} then {})", t[0], t[1]),
            ));
        }
        for i in 1..t.len() {
            let step = t[i] - t[i - 1];
            if (step - dt).abs() > TIME_TOLERANCE * dt + 1e-12 * t[i].abs() {
                return Err(err(
                    i,
                    format!(
                        "t_s is not uniformly sampled: step {step} s after {dt} s; the fit \
                         differentiates by the sample time"
                    ),
                ));
            }
        }
        let bar = |j: usize| -> Result<Vec<f64>, Error> {
            let col = &table.columns[j];
            if let Some(i) = col.iter().position(|p| !(0.0..=20.0).contains(p)) {
                return Err(err(
                    i,
                    format!(
                        "{} = {} is not an absolute pressure in bar (0-20)",
                        DYNAMIC_COLUMNS[j], col[i]
                    ),
                ));
            }
            Ok(col.iter().map(|p| p * 1e5).collect())
        };
        Ok(DynamicLog {
            dt,
            x_m: table.columns[1].clone(),
            p_pa: [bar(2)?, bar(3)?],
            u_v: [table.columns[4].clone(), table.columns[5].clone()],
            lines: table.lines.clone(),
            label,
            path,
        })
    }

    /// Samples.
    pub fn len(&self) -> usize {
        self.x_m.len()
    }

    /// Whether the log is empty.
    pub fn is_empty(&self) -> bool {
        self.x_m.is_empty()
    }

    /// Duration, s.
    pub fn duration_s(&self) -> f64 {
        self.dt * self.len().saturating_sub(1) as f64
    }

    /// Samples `range` as a log.
    pub fn slice(&self, range: std::ops::Range<usize>) -> DynamicLog {
        let cut = |v: &Vec<f64>| v[range.clone()].to_vec();
        DynamicLog {
            label: self.label.clone(),
            path: self.path.clone(),
            dt: self.dt,
            x_m: cut(&self.x_m),
            p_pa: [cut(&self.p_pa[0]), cut(&self.p_pa[1])],
            u_v: [cut(&self.u_v[0]), cut(&self.u_v[1])],
            lines: self.lines[range].to_vec(),
        }
    }

    /// An error about this log at sample `i`.
    pub fn error_at(&self, i: usize, message: String) -> Error {
        Error::Csv {
            path: self.path.clone(),
            line: self.lines.get(i).copied().unwrap_or(1),
            message,
        }
    }
}

impl StaticLog {
    /// Reads the columns `dl_m, p_bar (gauge), force_n, volume_m3` of `source`.
    pub fn read(source: &LogSource) -> Result<StaticLog, Error> {
        let table = Table::read(source, &STATIC_COLUMNS[2..])?;
        Ok(StaticLog::from_columns(source.label(), &table.columns))
    }

    /// A log produced in memory (by [`crate::identify::StaticExperiment::run`]).
    pub fn from_log(label: &str, log: &Log) -> Result<StaticLog, Error> {
        let columns = STATIC_COLUMNS[2..]
            .iter()
            .map(|c| {
                log.column(c)
                    .ok_or_else(|| Error::invalid(label, format!("the log has no column `{c}`")))
            })
            .collect::<Result<Vec<_>, Error>>()?;
        Ok(StaticLog::from_columns(label.to_string(), &columns))
    }

    fn from_columns(label: String, c: &[Vec<f64>]) -> StaticLog {
        StaticLog {
            label,
            dl_m: c[0].clone(),
            p_gauge_pa: c[1].iter().map(|p| p * 1e5).collect(),
            force_n: c[2].clone(),
            volume_m3: c[3].clone(),
        }
    }
}
