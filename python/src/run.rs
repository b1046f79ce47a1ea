//! `rigs`, `rig`, `simulate`, `run` and `fit`: the rigs, open-loop runs, scenario runs and
//! fits of the command line, on Python values.

use crate::callback::{self, reference_names, vectors, PyController};
use crate::convert::{call, column, err, from_py, invalid, log_dict, matrix, released, to_py};
use pamkit::api::fit_columns::fit_columns;
use pamkit::api::open_loop::{
    generated, integrator_named, run_open_loop, OPEN_LOOP_DURATION_S, STEP_TIME_S,
};
use pamkit::api::scenario_run::{prepare_scenario, run_scenario, ScenarioRequest};
use pamkit::cascade::closed_loop::run_closed_loop_streamed;
use pamkit::cascade::scenario::Scenario;
use pamkit::cascade::summary::SimSummary;
use pamkit::control::tunable::Tuning;
use pamkit::fit::{FitKind, FitOptions, FittedModel};
use pamkit::log::Log;
use pamkit::plant::signal::{InputSource, InputTable, Waveform};
use pamkit::plant::simulate::SimOptions;
use pamkit::plant::{RigName, RigParams};
use pamkit::run_outcome::{RunOutcome, StoppedRun};
use pamkit::tune::outcome::tuning_from_json;
use pamkit::Error;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use serde_json::Value;
use std::path::Path;

pub fn rig_name(name: &str) -> PyResult<RigName> {
    name.parse::<RigName>().map_err(err)
}

/// The keys [`rig`] adds to the rig's parameters, the names of a Python controller's vectors
/// (`measurement`, `reference`, `input`), as JSON.
fn vectors_json(rig: RigName) -> [(&'static str, Value); 3] {
    let v = vectors(rig);
    [
        ("measurement", Value::from(v.measurement.to_vec())),
        ("reference", Value::from(reference_names(v.outputs))),
        ("input", Value::from(v.input.to_vec())),
    ]
}

/// The rig's parameters: `rig_params` (a dict as `pamkit rig show` prints, checked like a
/// `--rig-file`; the descriptive keys of [`rig`] are dropped when they hold the rig's names)
/// or the embedded default.
pub fn params(rig: RigName, rig_params: Option<&Bound<'_, PyAny>>) -> PyResult<RigParams> {
    match rig_params {
        None => Ok(RigParams::default_for(rig)),
        Some(obj) => {
            let mut value = from_py("rig_params", obj)?;
            if let Some(map) = value.as_object_mut() {
                for (key, names) in vectors_json(rig) {
                    match map.remove(key) {
                        Some(given) if given != names => {
                            return Err(invalid(
                                &format!("rig_params.{key}"),
                                format!(
                                    "describes the rig (pamkit.rig(\"{}\")[\"{key}\"]), it is \
                                     not a parameter: leave it out or as shown",
                                    rig.as_str()
                                ),
                            ))
                        }
                        _ => {}
                    }
                }
            }
            let text = value.to_string();
            call(|| RigParams::from_json(rig, &text, Path::new("rig_params")))
        }
    }
}

/// The built-in rigs' names (as `pamkit rigs`).
#[pyfunction]
pub fn rigs() -> Vec<&'static str> {
    RigName::ALL.map(RigName::as_str).to_vec()
}

/// The rig's parameters as `pamkit rig show NAME` prints them, and the names of a Python
/// controller's vectors: `measurement`, `reference` and `input` (`crate::callback`).
#[pyfunction]
pub fn rig<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    let rig = rig_name(name)?;
    let text = RigParams::default_for(rig).to_json();
    let dict = py.import("json")?.call_method1("loads", (text,))?;
    for (key, names) in vectors_json(rig) {
        dict.set_item(key, to_py(py, &names)?)?;
    }
    Ok(dict)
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
        run_open_loop(sim.as_mut(), source, &options, &mut |_, _| {})?.completed()
    })?;
    log_dict(py, &log)
}

/// The checked scenario of a run of `controller` and its simulation options (RK4 with the
/// rig's substeps, as `pamkit sim`).
fn scenario_setup(
    params: &RigParams,
    request: &ScenarioRequest<'_>,
    duration_s: Option<f64>,
) -> Result<(Scenario, SimOptions), Error> {
    let scenario = prepare_scenario(request)?;
    let sim = params.simulator()?;
    let ts = request.sample_time_s;
    let options = SimOptions {
        duration_s: duration_s.unwrap_or(scenario.duration_s),
        sample_time_s: ts,
        integrator: integrator_named("rk4", None, sim.as_ref(), ts)?,
    };
    Ok((scenario, options))
}

/// A scenario run: `(summary, log)` as `pamkit sim --scenario S --controller C --summary F
/// --log L` writes them. `controller` is a built-in controller's name or a Python callable
/// `(t_s, measurement, reference) -> input` (`crate::callback`).
#[pyfunction]
#[pyo3(signature = (rig, scenario, controller, duration_s = None, faults = None, rig_params = None, sample_time_s = 1e-3, tuned = None, plant_params = None))]
#[allow(clippy::too_many_arguments)]
pub fn run<'py>(
    py: Python<'py>,
    rig: &str,
    scenario: &str,
    controller: &Bound<'py, PyAny>,
    duration_s: Option<f64>,
    faults: Option<Vec<String>>,
    rig_params: Option<&Bound<'py, PyAny>>,
    sample_time_s: f64,
    tuned: Option<&Bound<'py, PyAny>>,
    plant_params: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyTuple>> {
    let name = rig_name(rig)?;
    let plant = plant_params.map(|p| params(name, Some(p))).transpose()?;
    let tuned = tuned.map(|t| from_py("tuned", t)).transpose()?;
    let params = params(name, rig_params)?;
    let faults = faults.unwrap_or_default();
    let controller_name = match controller.extract::<String>() {
        Ok(n) => n,
        Err(_) if controller.is_callable() => {
            let request = ScenarioRequest {
                rig: name,
                scenario: Some(scenario),
                reference: None,
                controller: callback::NAME,
                faults: &faults,
                sample_time_s,
            };
            let (scenario, options) = call(|| scenario_setup(&params, &request, duration_s))?;
            let on = plant.as_ref().unwrap_or(&params);
            return run_callable(py, controller, name, on, &scenario, &options);
        }
        Err(_) => {
            return Err(invalid(
                "controller",
                format!(
                    "must be a controller's name or a callable (t_s, measurement, reference) \
                     -> input, got {}",
                    controller.get_type().name()?
                ),
            ))
        }
    };
    let scenario = scenario.to_string();
    let tuning = match &tuned {
        Some(value) => call(|| tuning_from_json(&value.to_string(), &controller_name, "tuned"))?,
        None => Tuning::none(),
    };
    let run = released(py, move || {
        let request = ScenarioRequest {
            rig: name,
            scenario: Some(&scenario),
            reference: None,
            controller: &controller_name,
            faults: &faults,
            sample_time_s,
        };
        let (scenario, options) = scenario_setup(&params, &request, duration_s)?;
        let run = run_scenario(
            (&params, plant.as_ref()),
            &scenario,
            (&controller_name, &tuning),
            &options,
            None,
            None,
            &mut |_, _| {},
        )
        .and_then(RunOutcome::completed)?;
        match run.stopped {
            Some(e) => Err(e),
            None => Ok(run),
        }
    })?;
    summary_and_log(py, &run.summary, &run.log)
}

/// `(summary, log)` as Python objects.
fn summary_and_log<'py>(
    py: Python<'py>,
    summary: &SimSummary,
    log: &Log,
) -> PyResult<Bound<'py, PyTuple>> {
    let summary = serde_json::to_value(summary).map_err(|e| invalid("summary", e.to_string()))?;
    PyTuple::new(py, [to_py(py, &summary)?, log_dict(py, log)?.into_any()])
}

/// A run of the Python `callable` ([`PyController`]) along `scenario`, with the GIL held. A
/// run it stops (an exception in it, a bad return) or that stops otherwise (divergence)
/// raises, the exception carrying the log of the samples before the stop as `log`: the
/// callable's own exception, type and traceback kept, or `PamkitError`.
fn run_callable<'py>(
    py: Python<'py>,
    callable: &Bound<'py, PyAny>,
    rig: RigName,
    params: &RigParams,
    scenario: &Scenario,
    options: &SimOptions,
) -> PyResult<Bound<'py, PyTuple>> {
    let mut controller = PyController::new(callable.clone(), vectors(rig).input);
    let outcome = call(|| {
        match run_closed_loop_streamed(
            params,
            scenario,
            &mut controller,
            options,
            None,
            &mut |_, _| {},
        )? {
            RunOutcome::Completed((run, None)) => Ok(Ok(run)),
            RunOutcome::Completed((run, Some(error))) => Ok(Err((error, run.log))),
            RunOutcome::Stopped(StoppedRun { error, log }) => Ok(Err((error, log))),
        }
    })?;
    match outcome {
        Ok(run) => summary_and_log(py, &run.summary, &run.log),
        Err((error, log)) => {
            let exception = controller.raised.take().unwrap_or_else(|| err(error));
            exception.value(py).setattr("log", log_dict(py, &log)?)?;
            Err(exception)
        }
    }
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
