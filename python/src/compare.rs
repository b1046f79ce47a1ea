//! `compare`: every controller of a scenario's rig on the scenario, the comparison JSON of
//! `pamkit compare --scenario S --json F` as Python objects.

use crate::convert::{err, invalid, released, to_py};
use crate::run::params;
use pamkit::api::compare::compare_scenario;
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pyo3::prelude::*;

/// The comparison of every controller of `scenario`'s rig on it: `{"scenario", "rows":
/// [{"controller", "metrics"}]}` as `pamkit compare --scenario S --json F` writes it, for
/// `duration_s` (default the scenario's) at `sample_time_s` (default 1 ms, 2 ms on the arm).
#[pyfunction]
#[pyo3(signature = (scenario, duration_s = None, sample_time_s = None, rig_params = None))]
pub fn compare<'py>(
    py: Python<'py>,
    scenario: &str,
    duration_s: Option<f64>,
    sample_time_s: Option<f64>,
    rig_params: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let scenario = Scenario::builtin(scenario.parse::<ScenarioName>().map_err(err)?);
    let params = params(scenario.rig, rig_params)?;
    let comparison = released(py, move || {
        compare_scenario(
            &params,
            &scenario,
            duration_s,
            sample_time_s,
            &Default::default(),
        )
        .map(|(c, _, _)| c)
    })?;
    let value =
        serde_json::to_value(&comparison).map_err(|e| invalid("comparison", e.to_string()))?;
    to_py(py, &value)
}
