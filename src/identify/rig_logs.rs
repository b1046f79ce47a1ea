//! The logs a whole-rig fit reads, checked before anything is fitted: the dynamic log of
//! [`crate::identify::dynamic_experiment`] (or any `pamkit sim` log of the linear axis, or a
//! real rig's with the same columns) and the static log of
//! [`crate::identify::static_experiment`], from CSV or a MAT-file variable.
//!
//! Every check names the file and the line (or MAT-file variable and row): a time column that
//! is not uniformly spaced, a pressure outside 0-20 bar absolute; against the rig
//! ([`DynamicLog::check_against`]) a position outside the stroke, a valve command outside its
//! range and a pressure below the atmosphere's (a gauge log).

use crate::error::Error;
use crate::identify::dynamic_experiment::DYNAMIC_COLUMNS;
use crate::identify::static_experiment::STATIC_COLUMNS;
use crate::log::Log;
use crate::plant::linear_axis::LinearAxisParams;
use crate::table::{LogSource, Table};
use std::path::{Path, PathBuf};

/// Relative tolerance on the spacing of the time column: 1e-6 of the sample time (a logger's
/// timestamps in seconds printed with nine digits are that exact).
const TIME_TOLERANCE: f64 = 1e-6;

/// Lowest absolute pressure a muscle log can hold, Pa: 0.8 bar (the exhaust's 1 bar less a
/// sensor's offset; a gauge log reads 0 at rest).
const MIN_ABSOLUTE_PA: f64 = 0.8e5;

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
    /// File line of each sample (a MAT-file variable's row).
    pub lines: Vec<usize>,
    /// The MAT-file variable the log comes from (`None` for CSV).
    pub variable: Option<String>,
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

/// Every column of `log` by name.
fn columns_of(log: &Log) -> Vec<(String, Vec<f64>)> {
    log.columns()
        .iter()
        .map(|c| (c.clone(), log.column(c).unwrap_or_default()))
        .collect()
}

impl DynamicLog {
    /// Reads the columns `t_s, x_m, p_l_bar, p_r_bar, u_l_v, u_r_v` of `source`.
    pub fn read(source: &LogSource) -> Result<DynamicLog, Error> {
        let table = Table::read(source, &DYNAMIC_COLUMNS)?;
        DynamicLog::from_table(source.label(), source.path.clone(), &table)
    }

    /// A log in memory (from [`crate::identify::DynamicExperiment::run`], or a front end's
    /// columns), checked as a file's columns are (finite values, units plausible for their
    /// names, equal lengths).
    pub fn from_log(label: &str, log: &Log) -> Result<DynamicLog, Error> {
        let table = Table::from_columns(Path::new(label), &columns_of(log), &DYNAMIC_COLUMNS)?;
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
            variable: table.variable.clone(),
            label,
            path,
        })
    }

    /// Checks the log against the rig it is fitted for: positions inside `[0, dl_max]`,
    /// commands inside the valve's range, pressures not below 0.8 bar absolute (a log in
    /// gauge pressure reads near 0 there), each error naming the line.
    pub fn check_against(&self, rig: &LinearAxisParams) -> Result<(), Error> {
        let (lo, hi) = (
            rig.valve.neutral_v - rig.valve.full_scale_v,
            rig.valve.neutral_v + rig.valve.full_scale_v,
        );
        if let Some(i) = self
            .x_m
            .iter()
            .position(|x| !(0.0..=rig.max_contraction_m).contains(x))
        {
            return Err(self.error_at(
                i,
                format!(
                    "x_m = {} m lies outside the stroke [0, {}] m of the rig (max_contraction_m)",
                    self.x_m[i], rig.max_contraction_m
                ),
            ));
        }
        for (side, u) in ["u_l_v", "u_r_v"].iter().zip(&self.u_v) {
            if let Some(i) = u.iter().position(|v| !(lo - 1e-9..=hi + 1e-9).contains(v)) {
                return Err(self.error_at(
                    i,
                    format!("{side} = {} V lies outside the valve's {lo}-{hi} V", u[i]),
                ));
            }
        }
        for (side, p) in ["p_l_bar", "p_r_bar"].iter().zip(&self.p_pa) {
            if let Some(i) = p.iter().position(|v| *v < MIN_ABSOLUTE_PA) {
                return Err(self.error_at(
                    i,
                    format!(
                        "{side} = {} bar is below 0.8 bar absolute: the log looks like gauge \
                         pressure, and the fit reads absolute",
                        p[i] * 1e-5
                    ),
                ));
            }
        }
        Ok(())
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
            variable: self.variable.clone(),
        }
    }

    /// An error about this log at sample `i`: its file and line, or MAT-file variable and row.
    pub fn error_at(&self, i: usize, message: String) -> Error {
        let line = self.lines.get(i).copied().unwrap_or(1);
        match &self.variable {
            Some(v) => {
                crate::table::mat::mat_error(&self.path, Some(v), format!("row {line}: {message}"))
            }
            None => Error::Csv {
                path: self.path.clone(),
                line,
                message,
            },
        }
    }
}

impl StaticLog {
    /// Reads the columns `dl_m, p_bar (gauge), force_n, volume_m3` of `source`.
    pub fn read(source: &LogSource) -> Result<StaticLog, Error> {
        let table = Table::read(source, &STATIC_COLUMNS[2..])?;
        Ok(StaticLog::from_columns(source.label(), &table.columns))
    }

    /// A log in memory (from [`crate::identify::StaticExperiment::run`], or a front end's
    /// columns), checked as a file's columns are.
    pub fn from_log(label: &str, log: &Log) -> Result<StaticLog, Error> {
        let table = Table::from_columns(Path::new(label), &columns_of(log), &STATIC_COLUMNS[2..])?;
        Ok(StaticLog::from_columns(label.to_string(), &table.columns))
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
