//! `pamkit._native`: the Python module over the pamkit Rust core (PyO3, built by maturin;
//! the package `pamkit` re-exports it). Every function calls the library: the scenario runs
//! and fits of `pamkit::api`, the rigs of `pamkit::plant`, the HJB synthesis of `pamkit-hjb`
//! the seed 001 outer-loop NMPC of `pamkit::control::linear_axis_nmpc`, a fitted dynamic
//! hysteresis model stepped and inverted (`pamkit_identification::dynamic`), the tunes of
//! `pamkit::api::tune`, and the identification experiments and whole-rig fit of
//! `pamkit::identify`.
//!
//! Errors: a `pamkit::Error` becomes `pamkit.PamkitError` (a `ValueError`) with the message
//! the command line prints after `error: `; a panic is caught at the boundary and raised as
//! `PamkitError` too. Long calls run with the GIL released.

mod callback;
mod compare;
mod convert;
mod hjb;
mod hysteresis;
mod identify;
mod nmpc;
mod run;
mod tune;

use pyo3::prelude::*;

pyo3::create_exception!(
    pamkit,
    PamkitError,
    pyo3::exceptions::PyValueError,
    "A bad input or a failed run of pamkit (the message is the command line's)."
);

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("PamkitError", m.py().get_type::<PamkitError>())?;
    m.add_function(wrap_pyfunction!(run::rigs, m)?)?;
    m.add_function(wrap_pyfunction!(run::rig, m)?)?;
    m.add_function(wrap_pyfunction!(run::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(compare::compare, m)?)?;
    m.add_function(wrap_pyfunction!(tune::tune, m)?)?;
    m.add_function(wrap_pyfunction!(tune::tunables, m)?)?;
    m.add_function(wrap_pyfunction!(run::fit, m)?)?;
    m.add_function(wrap_pyfunction!(run::merge, m)?)?;
    m.add_function(wrap_pyfunction!(identify::experiment, m)?)?;
    m.add_function(wrap_pyfunction!(identify::fit_rig, m)?)?;
    m.add_function(wrap_pyfunction!(hjb::synth_hjb, m)?)?;
    m.add_class::<hjb::Law>()?;
    m.add_class::<nmpc::Nmpc>()?;
    m.add_class::<hysteresis::DynamicHysteresis>()?;
    m.add_function(wrap_pyfunction!(panic_for_test, m)?)?;
    Ok(())
}

/// Panics inside the boundary, for the test that a panic surfaces as `PamkitError`.
#[pyfunction]
#[pyo3(name = "_panic_for_test")]
fn panic_for_test() -> PyResult<()> {
    convert::call(|| -> Result<(), pamkit::Error> { panic!("boundary test") })
}
