//! `synth_hjb` and `Law`: the Lukes power-series synthesis of `pamkit synth hjb` and the law
//! file's evaluation (`pamkit eval`).

use crate::convert::array;
use crate::convert::{call, from_py, invalid, released, to_py, vector};
use numpy::PyArray1;
use pamkit::Error;
use pamkit_hjb::{synthesise, HjbError, SystemFile};
use pyo3::prelude::*;

/// An HJB error about the Python value `what`.
fn about(what: &str, e: HjbError) -> Error {
    match e {
        HjbError::Invalid { field, reason } => Error::invalid(format!("{what}: {field}"), reason),
        other => Error::invalid(what, other.to_string()),
    }
}

/// A feedback law `u = feedback(x)` with its value function `V = value(x)` (the law JSON of
/// DESIGN.md).
#[pyclass(module = "pamkit", frozen)]
pub struct Law {
    law: pamkit_hjb::Law,
}

#[pymethods]
impl Law {
    /// `(u, V)` at the state `x` (length n, finite).
    fn eval<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, f64)> {
        let x = vector("x", x)?;
        if x.len() != self.law.nstates() {
            return Err(invalid(
                "x",
                format!(
                    "has {} entries, the law has {} states",
                    x.len(),
                    self.law.nstates()
                ),
            ));
        }
        let mut u = vec![0.0; self.law.ninputs()];
        let v = call(|| {
            self.law.control(&x, &mut u)?;
            Ok(self.law.value_at(&x)?)
        })?;
        Ok((array(py, &u), v))
    }

    /// The law as the JSON object `pamkit synth hjb --out` writes.
    fn to_json<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = call(|| Ok(self.law.to_json()?))?;
        let value: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| invalid("law", e.to_string()))?;
        to_py(py, &value)
    }

    /// A law from its JSON object (as `to_json` returns or a law file holds).
    #[staticmethod]
    fn from_json(law: &Bound<'_, PyAny>) -> PyResult<Law> {
        let text = from_py("law", law)?.to_string();
        let law = call(|| pamkit_hjb::Law::from_json(&text).map_err(|e| about("law", e)))?;
        Ok(Law { law })
    }

    /// Number of states.
    #[getter]
    fn nstates(&self) -> usize {
        self.law.nstates()
    }

    /// Number of inputs.
    #[getter]
    fn ninputs(&self) -> usize {
        self.law.ninputs()
    }

    /// Degree of the feedback.
    #[getter]
    fn degree(&self) -> u32 {
        self.law.degree
    }

    fn __repr__(&self) -> String {
        format!(
            "pamkit.Law(degree={}, nstates={}, ninputs={})",
            self.law.degree,
            self.law.nstates(),
            self.law.ninputs()
        )
    }
}

/// The power-series HJB law of degree `degree` of `system` (the `--system` JSON object of
/// `pamkit synth hjb`).
#[pyfunction]
pub fn synth_hjb(py: Python<'_>, system: &Bound<'_, PyAny>, degree: u32) -> PyResult<Law> {
    let value = from_py("system", system)?;
    let law = released(py, move || {
        let file: SystemFile =
            serde_json::from_value(value).map_err(|e| Error::invalid("system", e.to_string()))?;
        let system = file.into_system().map_err(|e| about("system", e))?;
        let syn = synthesise(&system, degree).map_err(|e| about("system", e))?;
        Ok(syn.law)
    })?;
    Ok(Law { law })
}
