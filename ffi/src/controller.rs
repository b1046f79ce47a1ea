//! The controller handle: `pamkit::export::ExportedController`, the cascade of an exported
//! configuration (the same `Controller` object `pamkit sim` closes its loop with, fed with the
//! file's reference at each step's `t_s`).

use crate::{array, array_mut, free_handle, guard, name_at, new_handle, PamkitStatus};
use pamkit::export::{ExportStatus, ExportedController, INPUT_NAMES, MEASUREMENT_NAMES};
use std::ffi::{c_char, CStr};

/// An exported controller (opaque).
pub struct PamkitController(ExportedController);

/// The measurement entries' names as C strings (equal to `MEASUREMENT_NAMES`; a test checks).
pub(crate) const MEASUREMENT_C: [&CStr; MEASUREMENT_NAMES.len()] =
    [c"x_m", c"v_mps", c"p_l_pa", c"p_r_pa"];
/// The input entries' names as C strings (equal to `INPUT_NAMES`).
pub(crate) const INPUT_C: [&CStr; INPUT_NAMES.len()] = [c"u_l_v", c"u_r_v"];

/// Builds the controller from the NUL-terminated JSON text of `pamkit export` (no synthesis:
/// a few milliseconds). Returns NULL on error and writes the message the CLI would print into
/// `err` (`err_len` bytes including the NUL; `err` may be NULL, a short buffer gets the cut
/// message, always NUL-terminated; on success `err` gets the empty string).
/// Free the handle with `pamkit_controller_free`.
#[no_mangle]
pub unsafe extern "C" fn pamkit_controller_new(
    json: *const c_char,
    err: *mut c_char,
    err_len: usize,
) -> *mut PamkitController {
    // SAFETY: forwarded contract.
    unsafe {
        new_handle(json, err, err_len, |text| {
            ExportedController::from_json(text)
                .map(PamkitController)
                .map_err(|e| e.to_string())
        })
    }
}

/// Frees a controller (NULL is ignored). The handle must not be used afterwards.
#[no_mangle]
pub unsafe extern "C" fn pamkit_controller_free(ctrl: *mut PamkitController) {
    // SAFETY: forwarded contract.
    unsafe { free_handle(ctrl) }
}

/// Number of measurement entries: 4 (`x_m`, `v_mps`, `p_l_pa`, `p_r_pa`); 0 for NULL.
#[no_mangle]
pub extern "C" fn pamkit_controller_measurement_len(ctrl: *const PamkitController) -> usize {
    if ctrl.is_null() {
        0
    } else {
        MEASUREMENT_C.len()
    }
}

/// Number of input entries: 2 (`u_l_v`, `u_r_v`, valve commands in V); 0 for NULL.
#[no_mangle]
pub extern "C" fn pamkit_controller_input_len(ctrl: *const PamkitController) -> usize {
    if ctrl.is_null() {
        0
    } else {
        INPUT_C.len()
    }
}

/// Name (with its unit) of measurement entry `index`, a static string; NULL out of range.
#[no_mangle]
pub extern "C" fn pamkit_controller_measurement_name(
    ctrl: *const PamkitController,
    index: usize,
) -> *const c_char {
    if ctrl.is_null() {
        return std::ptr::null();
    }
    name_at(&MEASUREMENT_C, index)
}

/// Name (with its unit) of input entry `index`, a static string; NULL out of range.
#[no_mangle]
pub extern "C" fn pamkit_controller_input_name(
    ctrl: *const PamkitController,
    index: usize,
) -> *const c_char {
    if ctrl.is_null() {
        return std::ptr::null();
    }
    name_at(&INPUT_C, index)
}

/// The sample time the controller was exported for, s (step it every this often); NaN for
/// NULL.
#[no_mangle]
pub unsafe extern "C" fn pamkit_controller_sample_time_s(ctrl: *const PamkitController) -> f64 {
    // SAFETY: the caller passes a live handle or NULL.
    guard(f64::NAN, || {
        unsafe { ctrl.as_ref() }.map_or(f64::NAN, |c| c.0.sample_time_s())
    })
}

/// The exported scenario's duration, s; NaN for NULL.
#[no_mangle]
pub unsafe extern "C" fn pamkit_controller_duration_s(ctrl: *const PamkitController) -> f64 {
    // SAFETY: the caller passes a live handle or NULL.
    guard(f64::NAN, || {
        unsafe { ctrl.as_ref() }.map_or(f64::NAN, |c| c.0.duration_s())
    })
}

/// Starts a run at `t_s` from `measurement` (`measurement_len` = 4): clears the observer,
/// the filters and the outer plan. Optional: without it the first step with a finite
/// measurement does it. Returns `PAMKIT_STATUS_OK`, `..._NULL_ARGUMENT`, `..._WRONG_LENGTH`
/// or `..._INVALID_MEASUREMENT` (nothing reset).
#[no_mangle]
pub unsafe extern "C" fn pamkit_controller_reset(
    ctrl: *mut PamkitController,
    t_s: f64,
    measurement: *const f64,
    measurement_len: usize,
) -> PamkitStatus {
    guard(PamkitStatus::Panic, || {
        // SAFETY: the caller passes a live handle (or NULL) and `measurement_len` doubles.
        let Some(c) = (unsafe { ctrl.as_mut() }) else {
            return PamkitStatus::NullArgument;
        };
        // SAFETY: as above.
        let m = match unsafe { array::<4>(measurement, measurement_len) } {
            Ok(m) => m,
            Err(s) => return s,
        };
        if !(t_s.is_finite() && m.iter().all(|v| v.is_finite())) {
            return PamkitStatus::InvalidMeasurement;
        }
        c.0.reset(t_s, m);
        PamkitStatus::Ok
    })
}

/// One sample at `t_s` (s, the sample's time on the configuration's grid): reads
/// `measurement` (`measurement_len` = 4, SI: `x_m`, `v_mps`, `p_l_pa`, `p_r_pa`), writes the
/// valve commands into `input` (`input_len` = 2, V). Allocates nothing, never unwinds.
///
/// Returns `PAMKIT_STATUS_OK`; `..._FALLBACK` (the outer solver fell back),
/// `..._DEADLINE_MISSED` (the outer solve overran the outer sample time; its result was
/// applied) or `..._INVALID_MEASUREMENT` (a NaN or infinity: valves neutral), all with `input`
/// written; `..._NULL_ARGUMENT` or `..._WRONG_LENGTH` with nothing written.
#[no_mangle]
pub unsafe extern "C" fn pamkit_controller_step(
    ctrl: *mut PamkitController,
    t_s: f64,
    measurement: *const f64,
    measurement_len: usize,
    input: *mut f64,
    input_len: usize,
) -> PamkitStatus {
    guard(PamkitStatus::Panic, || {
        // SAFETY: the caller passes a live handle (or NULL) and the arrays it describes.
        let Some(c) = (unsafe { ctrl.as_mut() }) else {
            return PamkitStatus::NullArgument;
        };
        // SAFETY: as above.
        let (m, u) = match unsafe {
            (
                array::<4>(measurement, measurement_len),
                array_mut::<2>(input, input_len),
            )
        } {
            (Ok(m), Ok(u)) => (m, u),
            (Err(s), _) | (_, Err(s)) => return s,
        };
        match c.0.step(t_s, m, u) {
            ExportStatus::Ok => PamkitStatus::Ok,
            ExportStatus::Fallback => PamkitStatus::Fallback,
            ExportStatus::DeadlineMissed => PamkitStatus::DeadlineMissed,
            ExportStatus::InvalidMeasurement => PamkitStatus::InvalidMeasurement,
        }
    })
}

/// The configuration's reference at `t_s` into `out` (`out_len` = 2): `x_ref_m` and
/// `p_mean_ref_pa` (what the tracking errors of `pamkit sim` are measured against).
#[no_mangle]
pub unsafe extern "C" fn pamkit_controller_reference(
    ctrl: *mut PamkitController,
    t_s: f64,
    out: *mut f64,
    out_len: usize,
) -> PamkitStatus {
    guard(PamkitStatus::Panic, || {
        // SAFETY: the caller passes a live handle (or NULL) and `out_len` doubles.
        let Some(c) = (unsafe { ctrl.as_mut() }) else {
            return PamkitStatus::NullArgument;
        };
        // SAFETY: as above.
        match unsafe { array_mut::<2>(out, out_len) } {
            Ok(o) => {
                *o = c.0.reference(t_s);
                PamkitStatus::Ok
            }
            Err(s) => s,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_c_names_are_the_library_names() {
        for (c, r) in MEASUREMENT_C.iter().zip(MEASUREMENT_NAMES) {
            assert_eq!(c.to_str().unwrap(), r);
        }
        for (c, r) in INPUT_C.iter().zip(INPUT_NAMES) {
            assert_eq!(c.to_str().unwrap(), r);
        }
    }
}
