//! A controller written in Python: `pamkit.run(rig, scenario, controller=callable)` runs
//! `callable(t_s, measurement, reference) -> input` once per sample as a pamkit
//! [`Controller`], through the closed loop the built-in controllers run in
//! (`pamkit::cascade::closed_loop::run_closed_loop_streamed`), so the run has their sensors,
//! faults, summary, effort and log.
//!
//! The vectors ([`vectors`], `pamkit.rig(name)["measurement"]`, `["reference"]`, `["input"]`):
//! the measurement is what the rig's built-in controllers see (SI: m, m/s, Pa, N, rad); the
//! reference is every flat output's jet flattened, the output and its first four time
//! derivatives (`x_m`, `x_m/s`, ..., `x_m/s^4`), SI; the input is the rig's input slots.
//!
//! Per sample nothing is allocated on the Rust side but the call's arguments (a float and the
//! argument tuple): the measurement and reference arrays are made once and written in place
//! every sample (a callable that keeps them must copy them), and a returned float64 array is
//! read where it lies. The GIL is held for the whole run.

use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pamkit::control::controller::{Controller, StepStatus};
use pamkit::plant::RigName;
use pamkit::Error;
use pamkit_flatness::{Jet, JET_LEN};
use pyo3::prelude::*;

/// The controller's name in the summary (`"controller": "python"`).
pub const NAME: &str = "python";

/// The names (units in them, SI) of the vectors a Python controller of a rig sees and returns.
#[derive(Clone, Copy, Debug)]
pub struct Vectors {
    /// The measurement's entries.
    pub measurement: &'static [&'static str],
    /// The flat outputs of the rig's built-in scenarios (each a jet of [`JET_LEN`] entries in
    /// the reference vector).
    pub outputs: &'static [&'static str],
    /// The input slots the callable returns.
    pub input: &'static [&'static str],
}

/// The vectors of `rig`'s built-in closed loops (`pamkit::cascade::closed_loop`). The arm's
/// are those of the nonlinear arm on one 5/3 valve; on its linear models (the `-linear`
/// scenarios) the measurement is `theta_rad` alone.
pub fn vectors(rig: RigName) -> Vectors {
    match rig {
        RigName::CarbonellPma => Vectors {
            measurement: &["x_m", "v_mps"],
            outputs: &["x_m"],
            input: &["u_n"],
        },
        RigName::IkerlanArm => Vectors {
            measurement: &["theta_rad", "omega_radps", "p_1_pa", "p_2_pa"],
            outputs: &["theta_rad"],
            input: &["du_v"],
        },
        RigName::HighSpeedAxis => Vectors {
            measurement: &["z_m", "v_mps", "p_l_pa", "p_r_pa", "f_l_n", "f_r_n"],
            outputs: &["z_m", "p_mean_pa"],
            input: &["u_l_v", "u_r_v", "d_hat_n"],
        },
        RigName::LinearAxis => Vectors {
            measurement: &["x_m", "v_mps", "p_l_pa", "p_r_pa"],
            outputs: &["x_m", "p_mean_pa"],
            input: &["u_l_v", "u_r_v"],
        },
    }
}

/// The reference vector's names: each output, then its derivatives `output/s^k`.
pub fn reference_names(outputs: &[&str]) -> Vec<String> {
    outputs
        .iter()
        .flat_map(|o| {
            (0..JET_LEN).map(move |k| match k {
                0 => o.to_string(),
                1 => format!("{o}/s"),
                _ => format!("{o}/s^{k}"),
            })
        })
        .collect()
}

/// `callable` as a [`Controller`]: see the module docs. An exception in the callable, or a
/// return that is not `input` finite values, ends the run after that sample
/// ([`Controller::take_error`]); the exception itself is kept in [`PyController::raised`].
pub struct PyController<'py> {
    callable: Bound<'py, PyAny>,
    input: &'static [&'static str],
    measurement: Bound<'py, PyArray1<f64>>,
    reference: Bound<'py, PyArray1<f64>>,
    error: Option<Error>,
    /// The exception the callable raised, if it did.
    pub raised: Option<PyErr>,
}

impl<'py> PyController<'py> {
    /// `callable` on a rig whose input slots are named `input`.
    pub fn new(callable: Bound<'py, PyAny>, input: &'static [&'static str]) -> Self {
        let py = callable.py();
        PyController {
            measurement: PyArray1::zeros(py, 0, false),
            reference: PyArray1::zeros(py, 0, false),
            callable,
            input,
            error: None,
            raised: None,
        }
    }

    /// Ends the run at `t_s` because the return `reason`.
    fn bad_return(&mut self, t_s: f64, expected: usize, reason: String) {
        let names = if self.input.len() == expected {
            format!(" ({})", self.input.join(", "))
        } else {
            String::new()
        };
        self.error = Some(Error::invalid(
            "controller",
            format!(
                "at t = {t_s} s the Python controller returned {reason}; expected a 1-D array \
                 of {expected} finite values{names}"
            ),
        ));
    }
}

/// Writes `values` into `array`, reallocating only when the length changes.
fn write(array: &mut Bound<'_, PyArray1<f64>>, values: &[f64]) {
    if array.len() != values.len() {
        *array = PyArray1::zeros(array.py(), values.len(), false);
    }
    // SAFETY: the array was made here, is contiguous and 1-D; the GIL is held and no Rust
    // reference into it is alive (Python code runs only inside the call, after this write).
    let slots = unsafe { array.as_slice_mut() }.expect("a fresh array is contiguous");
    slots.copy_from_slice(values);
}

/// The callable's return copied into `u`: a contiguous 1-D float64 array is read in place,
/// anything else converted by NumPy. `Err`: what it returned instead.
fn read_input(value: &Bound<'_, PyAny>, u: &mut [f64]) -> Result<(), String> {
    let read = |a: &Bound<'_, PyArray1<f64>>, u: &mut [f64]| {
        // SAFETY: read while the GIL is held; nothing writes the array meanwhile.
        let slice = unsafe { a.as_slice() }.ok()?;
        (slice.len() == u.len()).then(|| u.copy_from_slice(slice))
    };
    if value
        .cast::<PyArray1<f64>>()
        .ok()
        .and_then(|a| read(a, u))
        .is_none()
    {
        let converted = value
            .py()
            .import("numpy")
            .and_then(|np| np.call_method1("ascontiguousarray", (value, "float64")))
            .map_err(|_| format!("{}, not an array of numbers", type_name(value)))?;
        let a = converted
            .cast_into::<numpy::PyArrayDyn<f64>>()
            .map_err(|_| format!("{}, not an array of numbers", type_name(value)))?;
        if a.ndim() != 1 || a.len() != u.len() {
            return Err(format!("an array of shape {:?}", a.shape()));
        }
        // SAFETY: NumPy's fresh contiguous array (or the caller's, unchanged while read).
        let slice = unsafe { a.as_slice() }.map_err(|e| e.to_string())?;
        u.copy_from_slice(slice);
    }
    match u.iter().position(|v| !v.is_finite()) {
        Some(k) => Err(format!("entry {k} = {}", u[k])),
        None => Ok(()),
    }
}

/// The Python type name of `value` (for messages).
fn type_name(value: &Bound<'_, PyAny>) -> String {
    value
        .get_type()
        .name()
        .map_or_else(|_| "an object".into(), |n| format!("a {n}"))
}

impl Controller for PyController<'_> {
    fn name(&self) -> &str {
        NAME
    }
    /// Nothing to clear: the callable keeps its own state (the arrays are sized at the first
    /// sample).
    fn reset(&mut self, _t_s: f64, _measurement: &[f64]) {}
    fn step(
        &mut self,
        t_s: f64,
        reference: &[Jet],
        measurement: &[f64],
        u: &mut [f64],
    ) -> StepStatus {
        write(&mut self.measurement, measurement);
        write(&mut self.reference, reference.as_flattened());
        let result = self
            .callable
            .call1((t_s, &self.measurement, &self.reference));
        let outcome = match result {
            Ok(value) => read_input(&value, u),
            Err(e) => {
                self.raised = Some(e);
                self.error = Some(Error::invalid(
                    "controller",
                    format!("the Python controller raised at t = {t_s} s"),
                ));
                u.fill(0.0);
                return StepStatus::Failed;
            }
        };
        match outcome {
            Ok(()) => StepStatus::Ok,
            Err(reason) => {
                self.bad_return(t_s, u.len(), reason);
                u.fill(0.0);
                StepStatus::Failed
            }
        }
    }
    fn take_error(&mut self) -> Option<Error> {
        self.error.take()
    }
}
