//! `experiment` and `fit_rig`: the identification experiments and the whole-rig fit of
//! `pamkit experiment` and `pamkit fit rig` (`pamkit::identify`), on Python values: the logs
//! as dicts of 1-D arrays with the CLI's CSV columns, the rig as the dict `pamkit rig show`
//! prints.

use crate::convert::{call, column, invalid, log_dict, released, to_py};
use crate::run::params;
use pamkit::identify::dynamic_experiment::DYNAMIC_COLUMNS;
use pamkit::identify::static_experiment::STATIC_COLUMNS;
use pamkit::identify::{
    fit_linear_axis, DynamicExperiment, DynamicLog, RigFitSettings, StaticExperiment, StaticLog,
};
use pamkit::log::Log;
use pamkit::plant::{RigName, RigParams};
use pamkit::Error;
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};

/// The linear axis of `rig_params` (default: the embedded one).
fn linear_axis(
    rig_params: Option<&Bound<'_, PyAny>>,
) -> PyResult<pamkit::plant::linear_axis::LinearAxisParams> {
    match params(RigName::LinearAxis, rig_params)? {
        RigParams::LinearAxis(p) => Ok(p),
        _ => Err(invalid("rig_params", "must hold linear-axis parameters")),
    }
}

/// One of the identification experiments on the linear axis `rig_params` (the true plant):
/// the log's columns, as `pamkit experiment --kind KIND --log` writes them. The dynamic
/// experiment's `plan` is returned beside it when `plan=True`.
#[pyfunction]
#[pyo3(signature = (kind, rig_params = None, duration_s = 120.0, sample_time_s = 1e-3, differential_bar = 1.0, dither_v = 0.4, seed = 1, plan = false))]
#[allow(clippy::too_many_arguments)]
pub fn experiment<'py>(
    py: Python<'py>,
    kind: &str,
    rig_params: Option<&Bound<'py, PyAny>>,
    duration_s: f64,
    sample_time_s: f64,
    differential_bar: f64,
    dither_v: f64,
    seed: u64,
    plan: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let rig = linear_axis(rig_params)?;
    match kind {
        "static" => {
            let log = released(py, move || {
                StaticExperiment {
                    seed,
                    ..StaticExperiment::default()
                }
                .run(&rig)
            })?;
            Ok(log_dict(py, &log)?.into_any())
        }
        "dynamic" => {
            let run = released(py, move || {
                DynamicExperiment {
                    duration_s,
                    sample_time_s,
                    differential_bar,
                    dither_v,
                    seed,
                    ..DynamicExperiment::default()
                }
                .run(&rig, &mut |_, _| {})
            })?;
            let log = log_dict(py, &run.log)?.into_any();
            if plan {
                Ok(PyTuple::new(py, [log, log_dict(py, &run.plan)?.into_any()])?.into_any())
            } else {
                Ok(log)
            }
        }
        other => Err(crate::convert::err(Error::UnknownName {
            what: "experiment kind",
            name: other.into(),
            valid: "static, dynamic".into(),
        })),
    }
}

/// A log of the columns `names` from the mapping `data` (every column the same length).
fn log_of(what: &str, data: &Bound<'_, PyAny>, names: &[&str]) -> PyResult<Log> {
    let columns = names
        .iter()
        .map(|name| {
            let item = data
                .get_item(name)
                .map_err(|_| invalid(what, format!("has no column `{name}`")))?;
            column(&format!("{what}: column {name}"), &item)
        })
        .collect::<PyResult<Vec<_>>>()?;
    let rows = columns[0].len();
    if let Some((j, c)) = columns.iter().enumerate().find(|(_, c)| c.len() != rows) {
        return Err(invalid(
            what,
            format!(
                "column {} has {} samples, column {} {rows}",
                names[j],
                c.len(),
                names[0]
            ),
        ));
    }
    let mut log = Log::new(names.iter().map(|s| s.to_string()).collect());
    log.reserve_rows(rows);
    let mut row = vec![0.0; names.len()];
    for k in 0..rows {
        for (r, c) in row.iter_mut().zip(&columns) {
            *r = c[k];
        }
        log.push_row(&row);
    }
    Ok(log)
}

/// The whole-rig fit of `pamkit fit rig`: `dynamic` a log dict (or a list of them) with the
/// columns of the dynamic experiment, `static_log` the static experiment's; returns
/// `(rig_params, report)` as `--out` and `--report` hold them.
#[pyfunction]
#[pyo3(signature = (dynamic, static_log = None, mass_kg = None, rig_params = None, validation_fraction = 0.25, allow_uncertain = false))]
pub fn fit_rig<'py>(
    py: Python<'py>,
    dynamic: &Bound<'py, PyAny>,
    static_log: Option<&Bound<'py, PyAny>>,
    mass_kg: Option<f64>,
    rig_params: Option<&Bound<'py, PyAny>>,
    validation_fraction: f64,
    allow_uncertain: bool,
) -> PyResult<Bound<'py, PyTuple>> {
    let base = linear_axis(rig_params)?;
    let dicts: Vec<Bound<'py, PyAny>> = match dynamic.cast::<PyList>() {
        Ok(list) => list.iter().collect(),
        Err(_) => vec![dynamic.clone()],
    };
    let logs = dicts
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let label = format!("dynamic[{i}]");
            let log = log_of(&label, d, &DYNAMIC_COLUMNS)?;
            call(|| DynamicLog::from_log(&label, &log))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let stat = static_log
        .map(|d| {
            let log = log_of("static_log", d, &STATIC_COLUMNS[2..])?;
            call(|| StaticLog::from_log("static_log", &log))
        })
        .transpose()?;
    let settings = RigFitSettings {
        mass_kg,
        validation_fraction,
        allow_uncertain,
        ..RigFitSettings::default()
    };
    let fit = released(py, move || {
        fit_linear_axis(&base, &logs, stat.as_ref(), &settings)
    })?;
    let rig = serde_json::to_value(&fit.params).expect("the parameters serialise");
    let report = serde_json::to_value(&fit.report).expect("the report serialises");
    PyTuple::new(py, [to_py(py, &rig)?, to_py(py, &report)?])
}
