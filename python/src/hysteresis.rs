//! `DynamicHysteresis`: a fitted `dynamic-hysteresis` model (the model `pamkit.fit` returns or
//! `pamkit fit dynamic-hysteresis --out` writes), run sample by sample from Python: the free
//! run, one step, and the inverse (the input for a desired output at the next sample), as
//! `pamkit_identification::dynamic` computes them. Units are the fit's (input and output
//! columns as logged: kPa and N on the DMSP-20 logs).

use crate::convert::{array, call, from_py, invalid, vector};
use numpy::PyArray1;
use pamkit::Error;
use pamkit_identification::dynamic::{DynamicHysteresisModel, DynamicState};
use pyo3::prelude::*;

/// A fitted dynamic hysteresis model with its state.
#[pyclass(module = "pamkit")]
pub struct DynamicHysteresis {
    model: DynamicHysteresisModel,
    state: DynamicState,
}

/// `value` as a finite number named `what`.
fn finite(what: &str, value: f64) -> PyResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(invalid(what, format!("must be finite, got {value}")))
    }
}

#[pymethods]
impl DynamicHysteresis {
    /// From the model dict (`pamkit.fit("dynamic-hysteresis", ...)[0]`, or its `"dynamic"`
    /// entry), at rest at the input `input0`.
    #[new]
    fn new(model: &Bound<'_, PyAny>, input0: f64) -> PyResult<Self> {
        let mut value = from_py("model", model)?;
        if let Some(inner) = value.get("dynamic").cloned() {
            value = inner;
        }
        let input0 = finite("input0", input0)?;
        call(|| {
            let model: DynamicHysteresisModel = serde_json::from_value(value)
                .map_err(|e| Error::invalid("model", e.to_string()))?;
            model
                .validate()
                .map_err(|e| Error::invalid("model", e.to_string()))?;
            let state = model.initial_state(input0);
            Ok(DynamicHysteresis { model, state })
        })
    }

    /// Back at rest at the input `input0`.
    fn reset(&mut self, input0: f64) -> PyResult<()> {
        self.state = self.model.initial_state(finite("input0", input0)?);
        Ok(())
    }

    /// The output if `input` is applied at the next sample (the state is kept).
    fn output_at(&self, input: f64) -> PyResult<f64> {
        Ok(self.model.output_at(&self.state, finite("input", input)?))
    }

    /// Applies `input` for one sample; returns the output.
    fn advance(&mut self, input: f64) -> PyResult<f64> {
        let input = finite("input", input)?;
        Ok(self.model.advance(&mut self.state, input))
    }

    /// `(input, output, exact)`: the input in `[input_min, input_max]` at which the next
    /// output is `desired` (the state is kept; apply it with `advance`). `exact` is false
    /// when `desired` is out of reach: then `input` is where the output comes closest.
    fn inverse(&self, desired: f64, input_min: f64, input_max: f64) -> PyResult<(f64, f64, bool)> {
        let desired = finite("desired", desired)?;
        let (lo, hi) = (
            finite("input_min", input_min)?,
            finite("input_max", input_max)?,
        );
        if lo >= hi {
            return Err(invalid(
                "input_min",
                format!("must be below input_max ({lo} >= {hi})"),
            ));
        }
        let step = self.model.inverse(&self.state, desired, (lo, hi));
        Ok((step.input, step.output, step.exact))
    }

    /// The free-run output for a whole input series, from rest at its first sample (the
    /// object's state is not used or changed).
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        input: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let input = vector("input", input)?;
        Ok(array(py, &self.model.simulate(&input)))
    }
}
