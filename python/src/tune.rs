//! `tune` and `tunables`: a controller's declared tunables searched in closed loop on one
//! cost, the tuned file of `pamkit tune --out F` as Python objects (`pamkit::api::tune`), and
//! the declared tunables of `pamkit tune --list`.

use crate::convert::{err, invalid, released, to_py};
use crate::run::{params, rig_name};
use pamkit::api::tune::{search_space, tune_scenario, TuneRequest};
use pamkit::cascade::controller_id::ControllerId;
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::tune::search::TuneSettings;
use pyo3::prelude::*;
use std::collections::BTreeMap;

/// `bounds={"name": (lower, upper)}` as the command line's `NAME=LOWER:UPPER`.
fn bound_texts(bounds: Option<BTreeMap<String, (f64, f64)>>) -> Vec<String> {
    bounds
        .unwrap_or_default()
        .into_iter()
        .map(|(name, (lo, hi))| format!("{name}={lo}:{hi}"))
        .collect()
}

/// Tunes `controller` on `scenario`, a name or a list of names (`pamkit tune --scenario S
/// [--scenario S2 ...] --controller C --out F`): the tuned file as a dict. `objective` is `--objective`'s `KEY=VALUE,...`, `spreads` the
/// `FIELD=PERCENT` of `--spread`, `bounds` `{name: (lower, upper)}`.
#[pyfunction]
#[pyo3(signature = (scenario, controller, budget = 200, seed = 1, samples = 1, spreads = None, objective = "", bounds = None, threads = None, duration_s = None, sample_time_s = None, rig_params = None))]
#[allow(clippy::too_many_arguments)]
pub fn tune<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    controller: &str,
    budget: usize,
    seed: u64,
    samples: u64,
    spreads: Option<Vec<String>>,
    objective: &str,
    bounds: Option<BTreeMap<String, (f64, f64)>>,
    threads: Option<usize>,
    duration_s: Option<f64>,
    sample_time_s: Option<f64>,
    rig_params: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let names: Vec<String> = match scenario.extract::<String>() {
        Ok(one) => vec![one],
        Err(_) => scenario.extract()?,
    };
    let scenarios = names
        .iter()
        .map(|n| n.parse::<ScenarioName>().map(Scenario::builtin))
        .collect::<Result<Vec<_>, _>>()
        .map_err(err)?;
    let first = scenarios
        .first()
        .ok_or_else(|| invalid("scenario", "a tune needs a scenario"))?;
    let params = params(first.rig, rig_params)?;
    let (controller, objective) = (controller.to_string(), objective.to_string());
    let (spreads, bounds) = (spreads.unwrap_or_default(), bound_texts(bounds));
    let tuned = released(py, move || {
        let request = TuneRequest {
            params: &params,
            scenarios: &scenarios,
            controller: &controller,
            duration_s,
            sample_time_s,
            outer_sample_time_s: None,
            faults: &[],
            samples,
            spreads: &spreads,
            objective: &objective,
            bounds: &bounds,
            settings: TuneSettings {
                budget,
                seed,
                threads,
            },
        };
        tune_scenario(&request, &|_, _| {})
    })?;
    let value = serde_json::to_value(&tuned).map_err(|e| invalid("tuned", e.to_string()))?;
    to_py(py, &value)
}

/// The declared tunables of `controller` on `rig` (`pamkit tune --list`): a list of
/// `{"name", "unit", "about", "default", "lower", "upper", "scale", "integer", "valid"}`.
#[pyfunction]
pub fn tunables<'py>(py: Python<'py>, rig: &str, controller: &str) -> PyResult<Bound<'py, PyAny>> {
    let name = rig_name(rig)?;
    let rig_params = pamkit::plant::RigParams::default_for(name);
    let id = ControllerId::parse_on(controller, name).map_err(err)?;
    let space = search_space(id, &rig_params, &[]).map_err(err)?;
    let value = serde_json::to_value(&space).map_err(|e| invalid("tunables", e.to_string()))?;
    to_py(py, &value)
}
