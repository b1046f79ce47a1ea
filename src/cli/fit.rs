//! `pamkit fit KIND`: fit a model class of the seeds to a CSV log, write the model (JSON), a
//! report (the DESIGN.md fit-report contract) and a plot; `pamkit fit merge` writes a fitted
//! model into a rig parameter file for `--rig-file`.

use crate::cli::fit_kinds::{fit_kind, FitOutcome, KindArgs};
use crate::error::Error;
use crate::plot::plot_xy;
use crate::table::{write_atomically, Table};
use clap::{Args, Subcommand};
use pamkit_identification::{residual_autocorrelation, train_count, FitError, FitMetrics};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

#[derive(Subcommand, Debug)]
pub(crate) enum FitAction {
    /// Muscle force F(dl, p) = F1(dl) p - F2(dl) (seed 001 eq. 4) or the double sum of seed 003
    /// eq. 4, on the samples with F > 0. Columns: dl_m, p_bar, force_n.
    Force(Box<FitArgs>),
    /// Muscle volume V(dl, p): product form of seed 001 eq. 2 or a general bivariate
    /// polynomial. Columns: dl_m, p_bar, volume_m3.
    Volume(Box<FitArgs>),
    /// Prandtl-Ishlinskii hysteresis (plays, weights >= 0) with its inverse. Columns: input,
    /// output.
    Hysteresis(Box<FitArgs>),
    /// Asymmetric shifted PI hysteresis (seed 003 eq. 6-10). Columns: input, output.
    Aspi(Box<FitArgs>),
    /// Single-muscle M, K(x), B(x') per inflation/deflation mode (seed 000 eq. 1-3).
    /// Columns: t_s, x_m, u_n.
    Pma(Box<FitArgs>),
    /// Polytropic exponent of the pressure dynamics (seed 001 eq. 3). Columns: t_s, p_bar,
    /// dl_m, mdot_kgps; with a valve-command column (role u, default u_v, optional) also the
    /// valve's ISO 6358 conductance C and critical pressure ratio b (seed 001 section 5.2).
    Pressure(Box<FitArgs>),
    /// Write a fitted model into a rig's parameters (for `pamkit sim --rig-file`).
    Merge(Box<crate::cli::fit_merge::MergeArgs>),
}

/// The arguments every fit shares.
#[derive(Args, Debug)]
pub(crate) struct FitArgs {
    /// The log to fit (CSV with a header row).
    #[arg(long, value_name = "FILE")]
    log: PathBuf,
    /// Rename a column: ROLE=NAME (roles: see the kind's help), repeatable.
    #[arg(long = "column", value_name = "ROLE=NAME")]
    columns: Vec<String>,
    /// Output model file (JSON).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Output report file (JSON).
    #[arg(long, value_name = "FILE")]
    report: PathBuf,
    /// A separate validation log (same columns): the report's `validation` is scored there.
    #[arg(long, value_name = "FILE")]
    validate: Option<PathBuf>,
    /// Fit on the leading FRACTION of the log and validate on the rest (instead of --validate).
    #[arg(long, value_name = "FRACTION", conflicts_with = "validate")]
    split: Option<f64>,
    /// Plot of measured against model (.png or .svg); for hysteresis, the loop.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) kind: KindArgs,
}

/// The kinds and their column roles with the default names (DESIGN.md).
pub(crate) fn roles(kind: &str) -> &'static [(&'static str, &'static str)] {
    match kind {
        "force" => &[("dl", "dl_m"), ("p", "p_bar"), ("force", "force_n")],
        "volume" => &[("dl", "dl_m"), ("p", "p_bar"), ("volume", "volume_m3")],
        "hysteresis" | "aspi" => &[("input", "input"), ("output", "output")],
        "pma" => &[("t", "t_s"), ("x", "x_m"), ("u", "u_n")],
        _ => &[
            ("t", "t_s"),
            ("p", "p_bar"),
            ("dl", "dl_m"),
            ("mdot", "mdot_kgps"),
            ("u", "u_v"),
        ],
    }
}

/// Trailing roles of `roles(kind)` that a log may lack (unless renamed by `--column`): the
/// pressure log's valve command.
fn optional_roles(kind: &str) -> usize {
    usize::from(kind == "pressure")
}

/// One log read for a fit: the columns by role, their names, file and lines.
pub(crate) struct LogData {
    /// The file.
    pub path: PathBuf,
    /// Column names, in role order.
    pub names: Vec<String>,
    /// The table (columns in role order).
    pub table: Table,
    /// Warnings (repeated timestamps and the like).
    pub warnings: Vec<String>,
    /// Sample time when the kind has a time column.
    pub dt: Option<f64>,
}

impl LogData {
    /// Column of role index `j`.
    pub fn col(&self, j: usize) -> &[f64] {
        &self.table.columns[j]
    }

    /// Rows `range` of this log as a new log (for --split).
    fn slice(&self, range: std::ops::Range<usize>) -> LogData {
        LogData {
            path: self.path.clone(),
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
            },
            warnings: Vec::new(),
            dt: self.dt,
        }
    }

    /// An error about this log at sample `index` (or its last line).
    pub fn error_at(&self, index: Option<usize>, message: String) -> Error {
        let last = self.table.lines.last().copied().unwrap_or(1);
        Error::Csv {
            path: self.path.clone(),
            line: index
                .and_then(|i| self.table.lines.get(i).copied())
                .unwrap_or(last),
            message,
        }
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

/// Reads the kind's columns (renamed by `--column`), checks time where there is one.
pub(crate) fn read_log(path: &Path, kind: &str, renames: &[String]) -> Result<LogData, Error> {
    let roles = roles(kind);
    let mut names: Vec<String> = roles.iter().map(|(_, n)| n.to_string()).collect();
    let required = roles.len() - optional_roles(kind);
    let mut renamed = vec![false; roles.len()];
    for r in renames {
        let (role, name) = r
            .split_once('=')
            .ok_or_else(|| Error::invalid("--column", format!("`{r}` is not ROLE=NAME")))?;
        let j = roles
            .iter()
            .position(|(ro, _)| *ro == role)
            .ok_or_else(|| Error::UnknownName {
                what: "column role",
                name: role.to_string(),
                valid: roles.iter().map(|(r, _)| *r).collect::<Vec<_>>().join(", "),
            })?;
        names[j] = name.to_string();
        renamed[j] = true;
    }
    // Optional columns the header lacks are dropped (one at a time, from the last).
    let table = loop {
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        match Table::read_columns(path, &refs) {
            Err(Error::Csv {
                line: 1, message, ..
            }) if names.len() > required
                && !renamed[names.len() - 1]
                && message.starts_with(&format!("missing column `{}`", names[names.len() - 1])) =>
            {
                names.pop();
            }
            other => break other?,
        }
    };
    let mut data = LogData {
        path: path.to_path_buf(),
        names,
        table,
        warnings: Vec::new(),
        dt: None,
    };
    if roles[0].0 == "t" {
        check_time(&mut data)?;
    }
    Ok(data)
}

/// Time must not decrease; repeated timestamps are counted as a warning; the sample time is
/// the mean step.
fn check_time(data: &mut LogData) -> Result<(), Error> {
    let t = data.col(0).to_vec();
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
            data.path.display()
        ));
    }
    if t.len() >= 2 && t[t.len() - 1] > t[0] {
        data.dt = Some((t[t.len() - 1] - t[0]) / (t.len() - 1) as f64);
    } else {
        return Err(data.error_at(None, "the time column does not advance".into()));
    }
    Ok(())
}

pub(crate) fn run(action: FitAction) -> Result<(), Error> {
    let (kind, args) = match action {
        FitAction::Force(a) => ("force", a),
        FitAction::Volume(a) => ("volume", a),
        FitAction::Hysteresis(a) => ("hysteresis", a),
        FitAction::Aspi(a) => ("aspi", a),
        FitAction::Pma(a) => ("pma", a),
        FitAction::Pressure(a) => ("pressure", a),
        FitAction::Merge(m) => return crate::cli::fit_merge::run(*m),
    };
    args.kind.check_sizes()?;
    let full = read_log(&args.log, kind, &args.columns)?;
    let (train, validation) = match (&args.validate, args.split) {
        (Some(path), _) => (full, Some(read_log(path, kind, &args.columns)?)),
        (None, Some(fraction)) => {
            if !(fraction > 0.0 && fraction < 1.0) {
                return Err(Error::invalid(
                    "--split",
                    format!("must be in (0, 1), got {fraction}"),
                ));
            }
            let n = full.table.lines.len();
            let k = train_count(n, fraction);
            let mut train = full.slice(0..k);
            train.warnings = full.warnings.clone();
            (train, Some(full.slice(k..n)))
        }
        (None, None) => (full, None),
    };
    for w in train
        .warnings
        .iter()
        .chain(validation.iter().flat_map(|v| &v.warnings))
    {
        eprintln!("warning: {w}");
    }
    let outcome = fit_kind(kind, &args.kind, &train, validation.as_ref())?;
    let report = report_json(kind, &train, validation.as_ref(), &outcome);
    write_json(&args.out, &outcome.model)?;
    write_json(&args.report, &report)?;
    say!(
        "{kind}: {} samples, NRMSE {:.4}, fit {:.2} %, R^2 {:.5}{}",
        outcome.metrics.samples,
        outcome.metrics.nrmse,
        outcome.metrics.fit_percent,
        outcome.metrics.r2,
        outcome
            .validation
            .as_ref()
            .map_or(String::new(), |v| format!(
                "; validation {} samples, fit {:.2} %",
                v.samples, v.fit_percent
            ))
    );
    say!("wrote {} and {}", args.out.display(), args.report.display());
    if let Some(plot) = &args.plot {
        let p = &outcome.plot;
        plot_xy(&p.series, plot, &p.title, &p.x_label, &p.y_label)?;
        say!("wrote {}", plot.display());
    }
    Ok(())
}

/// The fit report (DESIGN.md contract plus uncertainty and diagnostics).
fn report_json(kind: &str, train: &LogData, validation: Option<&LogData>, o: &FitOutcome) -> Value {
    let m: &FitMetrics = &o.metrics;
    let acf = residual_autocorrelation(&o.residuals, 10);
    let validation = match (&o.validation, validation) {
        (Some(v), Some(log)) => json!({
            "log": log.path.display().to_string(),
            "samples": v.samples,
            "nrmse": v.nrmse,
            "fit_percent": v.fit_percent,
            "r2": v.r2,
            "rmse": v.rmse,
        }),
        _ => Value::Null,
    };
    json!({
        "kind": kind,
        "log": train.path.display().to_string(),
        "columns": train.names,
        "samples": m.samples,
        "nrmse": m.nrmse,
        "fit_percent": m.fit_percent,
        "r2": m.r2,
        "rmse": m.rmse,
        "coefficient_names": o.names,
        "coefficients": o.coefficients,
        "std_errors": o.std_errors,
        "condition_number": o.condition,
        "residual_autocorrelation": acf,
        "autocorrelation_band_95": 1.96 / (o.residuals.len().max(1) as f64).sqrt(),
        "solver": o.solver,
        "warnings": train.warnings.iter().chain(o.warnings.iter()).collect::<Vec<_>>(),
        "validation": validation,
    })
}

fn write_json(path: &Path, value: &Value) -> Result<(), Error> {
    let text = serde_json::to_string_pretty(value).expect("JSON values serialise");
    write_atomically(path, |w| {
        w.write_all(text.as_bytes())?;
        w.write_all(b"\n")
    })
}
