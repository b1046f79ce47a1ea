//! The boundary: errors and panics into `PamkitError`, JSON values to and from Python
//! objects (through Python's `json`, so that a summary is the same object as the CLI's file),
//! logs into dicts of NumPy arrays, and NumPy arrays into checked vectors.

use crate::PamkitError;
use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pamkit::log::Log;
use pamkit::Error;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::Value;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A pamkit error as the Python exception (the CLI's message).
pub fn err(e: Error) -> PyErr {
    PamkitError::new_err(e.to_string())
}

/// A `PamkitError` about `field`.
pub fn invalid(field: &str, reason: impl Into<String>) -> PyErr {
    err(Error::invalid(field, reason))
}

/// Runs `f`, turning a panic into an error message (a panic is a bug; it must not abort the
/// interpreter).
fn guarded<T>(f: impl FnOnce() -> Result<T, Error>) -> Result<T, String> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(e.to_string()),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(format!(
                "internal error (a bug in pamkit, please report): {what}"
            ))
        }
    }
}

/// Runs `f` with the GIL held, panics caught.
pub fn call<T>(f: impl FnOnce() -> Result<T, Error>) -> PyResult<T> {
    guarded(f).map_err(PamkitError::new_err)
}

/// Runs `f` with the GIL released (long calls), panics caught.
pub fn released<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> Result<T, Error> + Send,
) -> PyResult<T> {
    py.detach(|| guarded(f)).map_err(PamkitError::new_err)
}

/// A JSON value as the Python object `json.loads` makes of it.
pub fn to_py<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|e| invalid("json", e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// A Python object (dict, list, numbers) as JSON; `what` names it in errors. NaN and
/// infinities are refused (JSON has none).
pub fn from_py(what: &str, obj: &Bound<'_, PyAny>) -> PyResult<Value> {
    let json = obj.py().import("json")?;
    let kwargs = PyDict::new(obj.py());
    kwargs.set_item("allow_nan", false)?;
    let text: String = json
        .call_method("dumps", (obj,), Some(&kwargs))
        .map_err(|e| invalid(what, format!("not a JSON object: {e}")))?
        .extract()?;
    serde_json::from_str(&text).map_err(|e| invalid(what, e.to_string()))
}

/// The log's columns as a dict of 1-D float64 arrays, keys the column names.
pub fn log_dict<'py>(py: Python<'py>, log: &Log) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for name in log.columns() {
        let column = log.column(name).unwrap_or_default();
        dict.set_item(name, PyArray1::from_vec(py, column))?;
    }
    Ok(dict)
}

/// `obj` as a C-contiguous float64 array (NumPy converts lists, other dtypes, strided
/// views); `what` names it in errors.
fn contiguous<'py>(
    what: &str,
    obj: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
    let np = obj.py().import("numpy")?;
    let a = np
        .call_method1("ascontiguousarray", (obj, "float64"))
        .map_err(|e| invalid(what, format!("not an array of numbers: {e}")))?;
    a.cast_into::<numpy::PyArrayDyn<f64>>()
        .map_err(|e| invalid(what, e.to_string()))
}

/// A 1-D float array (any float dtype or sequence NumPy converts) as a vector, every entry
/// finite; `what` names it in errors.
pub fn vector(what: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let values = column(what, obj)?;
    if let Some(k) = values.iter().position(|v| !v.is_finite()) {
        return Err(invalid(
            what,
            format!("entry {k} is {} (must be finite)", values[k]),
        ));
    }
    Ok(values)
}

/// A 1-D float array as a vector, values unchecked (a fit's column: the fit checks them with
/// the command line's messages); `what` names it in errors.
pub fn column(what: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let a = contiguous(what, obj)?;
    if a.ndim() != 1 {
        return Err(invalid(
            what,
            format!("must be 1-D, got shape {:?}", a.shape()),
        ));
    }
    a.to_vec().map_err(|e| invalid(what, e.to_string()))
}

/// A 2-D float array `(rows, columns)` as rows, every entry finite; `what` names it.
pub fn matrix(what: &str, obj: &Bound<'_, PyAny>, columns: usize) -> PyResult<Vec<Vec<f64>>> {
    let np = obj.py().import("numpy")?;
    let a = np
        .call_method1("asarray", (obj, "float64"))
        .map_err(|e| invalid(what, format!("not an array of numbers: {e}")))?;
    let a = a
        .cast_into::<numpy::PyArrayDyn<f64>>()
        .map_err(|e| invalid(what, e.to_string()))?;
    let shape = a.shape().to_vec();
    if shape.len() != 2 || shape[1] != columns || shape[0] == 0 {
        return Err(invalid(
            what,
            format!("must have shape (samples, {columns}) with samples >= 1, got {shape:?}"),
        ));
    }
    let flat = a.to_vec().map_err(|e| invalid(what, e.to_string()))?;
    if let Some(k) = flat.iter().position(|v| !v.is_finite()) {
        return Err(invalid(
            what,
            format!(
                "entry [{}, {}] is {} (must be finite)",
                k / columns,
                k % columns,
                flat[k]
            ),
        ));
    }
    Ok(flat.chunks(columns).map(<[f64]>::to_vec).collect())
}

/// A 1-D float64 array of `values`.
pub fn array<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, values)
}
