//! `rigs`, `rig`, `simulate`, `run` and `fit`: the rigs, open-loop runs, scenario runs and
//! fits of the command line, on Python values.

use crate::convert::{call, column, err, from_py, invalid, log_dict, matrix, released, to_py};
use pamkit::api::fit_columns::fit_columns;
use pamkit::api::open_loop::{
    generated, integrator_named, run_open_loop, OPEN_LOOP_DURATION_S, STEP_TIME_S,
};
use pamkit::api::scenario_run::{prepare_scenario, run_scenario, ScenarioRequest};
use pamkit::fit::{FitKind, FitOptions, FittedModel};
use pamkit::plant::signal::{InputSource, InputTable, Waveform};
use pamkit::plant::simulate::SimOptions;
use pamkit::plant::{RigName, RigParams};
use pamkit::Error;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::path::Path;

fn rig_name(name: &str) -> PyResult<RigName> {
    name.parse::<RigName>().map_err(err)
}

/// The rig's parameters: `rig_params` (a dict as `pamkit rig show` prints, checked like a
/// `--rig-file`) or the embedded default.
fn params(rig: RigName, rig_params: Option<&Bound<'_, PyAny>>) -> PyResult<RigParams> {
    match rig_params {
        None => Ok(RigParams::default_for(rig)),
        Some(obj) => {
            let text = from_py("rig_params", obj)?.to_string();
            call(|| RigParams::from_json(rig, &text, Path::new("rig_params")))
        }
    }
}

/// The built-in rigs' names (as `pamkit rigs`).
#[pyfunction]
pub fn rigs() -> Vec<&'static str> {
    RigName::ALL.map(RigName::as_str).to_vec()
}

/// The rig's parameters as `pamkit rig show NAME` prints them.
#[pyfunction]
pub fn rig<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    let rig = rig_name(name)?;
    let text = RigParams::default_for(rig).to_json();
    py.import("json")?.call_method1("loads", (text,))
}

/// Open-loop simulation; `input` is `"step"`, `"sine"`, `"chirp"` or an array of shape
/// `(samples, inputs)`, row `k` held from `k * sample_time_s` (interpolated linearly between
/// rows, as the CSV input of `pamkit sim --input FILE`).
#[pyfunction]
#[pyo3(signature = (rig, input = None, duration_s = None, sample_time_s = 1e-3, rig_params = None))]
pub fn simulate<'py>(
    py: Python<'py>,
    rig: &str,
    input: Option<&Bound<'py, PyAny>>,
    duration_s: Option<f64>,
    sample_time_s: f64,
    rig_params: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let name = rig_name(rig)?;
    let params = params(name, rig_params)?;
    let excitation = call(|| params.simulator())?.excitation();
    let duration = duration_s.unwrap_or(OPEN_LOOP_DURATION_S);
    let waveform = |kind: &str| match kind {
        "step" => Ok(Waveform::Step { at_s: STEP_TIME_S }),
        "sine" => Ok(Waveform::Sine {
            frequency_hz: excitation.frequency_hz,
        }),
        "chirp" => Ok(Waveform::Chirp {
            start_hz: 0.1,
            end_hz: 5.0,
            duration_s: duration,
        }),
        other => Err(err(Error::UnknownName {
            what: "input",
            name: other.to_string(),
            valid: "step, sine, chirp or an array (samples, inputs)".into(),
        })),
    };
    let source = match input {
        None => call(|| generated(Waveform::Step { at_s: STEP_TIME_S }, excitation.amplitude))?,
        Some(obj) => match obj.extract::<String>() {
            Ok(kind) => {
                let w = waveform(&kind)?;
                call(|| generated(w, excitation.amplitude))?
            }
            Err(_) => {
                let what = format!("input (columns {})", excitation.input_columns.join(", "));
                let rows = matrix(&what, obj, excitation.input_columns.len())?;
                InputSource::Table(call(|| InputTable::from_samples(sample_time_s, rows))?)
            }
        },
    };
    let log = released(py, move || {
        let mut sim = params.simulator()?;
        let options = SimOptions {
            duration_s: duration,
            sample_time_s,
            integrator: integrator_named("rk4", None, sim.as_ref(), sample_time_s)?,
        };
        run_open_loop(sim.as_mut(), source, &options, &mut |_, _| {})
    })?;
    log_dict(py, &log)
}

/// A scenario run: `(summary, log)` as `pamkit sim --scenario S --controller C --summary F
/// --log L` writes them.
#[pyfunction]
#[pyo3(signature = (rig, scenario, controller, duration_s = None, faults = None, rig_params = None, sample_time_s = 1e-3))]
#[allow(clippy::too_many_arguments)]
pub fn run<'py>(
    py: Python<'py>,
    rig: &str,
    scenario: &str,
    controller: &str,
    duration_s: Option<f64>,
    faults: Option<Vec<String>>,
    rig_params: Option<&Bound<'py, PyAny>>,
    sample_time_s: f64,
) -> PyResult<Bound<'py, PyTuple>> {
    let name = rig_name(rig)?;
    let params = params(name, rig_params)?;
    let (scenario, controller) = (scenario.to_string(), controller.to_string());
    let faults = faults.unwrap_or_default();
    let run = released(py, move || {
        let scenario = prepare_scenario(&ScenarioRequest {
            rig: name,
            scenario: Some(&scenario),
            reference: None,
            controller: &controller,
            faults: &faults,
            sample_time_s,
        })?;
        let sim = params.simulator()?;
        let options = SimOptions {
            duration_s: duration_s.unwrap_or(scenario.duration_s),
            sample_time_s,
            integrator: integrator_named("rk4", None, sim.as_ref(), sample_time_s)?,
        };
        let run = run_scenario(
            &params,
            &scenario,
            &controller,
            &options,
            None,
            None,
            &mut |_, _| {},
        )
        .map_err(|e| match e {
            Error::Stopped { error, .. } => *error,
            other => other,
        })?;
        match run.stopped {
            Some(e) => Err(e),
            None => Ok(run),
        }
    })?;
    let summary =
        serde_json::to_value(&run.summary).map_err(|e| invalid("summary", e.to_string()))?;
    PyTuple::new(
        py,
        [to_py(py, &summary)?, log_dict(py, &run.log)?.into_any()],
    )
}

/// The columns of a mapping (dict, pandas DataFrame) that `keep` names: name and 1-D
/// values each (other columns, which a DataFrame may have many of, are not read).
fn columns(
    what: &str,
    data: &Bound<'_, PyAny>,
    keep: &dyn Fn(&str) -> bool,
) -> PyResult<Vec<(String, Vec<f64>)>> {
    let keys = data
        .call_method0("keys")
        .map_err(|_| invalid(what, "must be a mapping of column names to 1-D arrays"))?;
    let mut out = Vec::new();
    for key in keys.try_iter()? {
        let key = key?;
        let name: String = key.str()?.extract()?;
        if keep(&name) {
            let values = column(&format!("{what}: column {name}"), &data.get_item(&key)?)?;
            out.push((name, values));
        }
    }
    Ok(out)
}

/// A fit of `kind` to the columns `data` (validated on `validate`): `(model, report)` as
/// `pamkit fit KIND --out --report` writes them; `options` a dict of [`FitOptions`] fields
/// (through serde: the fields left out take their defaults, an unknown one is an error).
#[pyfunction]
#[pyo3(signature = (kind, data, validate = None, options = None))]
pub fn fit<'py>(
    py: Python<'py>,
    kind: &str,
    data: &Bound<'py, PyAny>,
    validate: Option<&Bound<'py, PyAny>>,
    options: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyTuple>> {
    let kind: FitKind = kind.parse().map_err(err)?;
    let options = match options {
        Some(o) => FitOptions::from_value(from_py("options", o)?).map_err(err)?,
        None => FitOptions::default(),
    };
    // The kind's default column names and the names its column renames give.
    let keep = |n: &str| {
        kind.roles().iter().any(|(_, d)| *d == n) || options.columns.values().any(|r| r == n)
    };
    let train = columns("data", data, &keep)?;
    let check = validate
        .map(|v| columns("validate", v, &keep))
        .transpose()?;
    let result = released(py, move || {
        fit_columns(kind, &train, check.as_deref(), &options)
    })?;
    PyTuple::new(
        py,
        [
            to_py(py, &result.model.to_json())?,
            to_py(py, &result.report.to_json())?,
        ],
    )
}

/// The rig's parameters (`rig_params`, default the embedded ones) with a fitted `model` (the
/// model dict of `fit`) written in, as `pamkit fit merge` writes them: a dict for
/// `rig_params=`.
#[pyfunction]
#[pyo3(signature = (rig, model, rig_params = None))]
pub fn merge<'py>(
    py: Python<'py>,
    rig: &str,
    model: &Bound<'py, PyAny>,
    rig_params: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let name = rig_name(rig)?;
    let base = params(name, rig_params)?;
    let model = from_py("model", model)?;
    let mut merged = base;
    let warnings = call(|| {
        let model = FittedModel::from_json(model, Path::new("model"))?;
        merged.apply(&model)
    })?;
    if !warnings.is_empty() {
        let text = warnings.join("; ");
        let w = py.import("warnings")?;
        w.call_method1("warn", (text,))?;
    }
    py.import("json")?
        .call_method1("loads", (merged.to_json(),))
}
