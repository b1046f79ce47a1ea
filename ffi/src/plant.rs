//! The plant handle: `pamkit::export::ExportedPlant`, the simulated rig of an exported
//! configuration, integrated one sample at a time as `pamkit sim` does between samples.

use crate::controller::MEASUREMENT_C;
use crate::{array, array_mut, free_handle, guard, name_at, new_handle, PamkitStatus};
use pamkit::export::ExportedPlant;
use std::ffi::c_char;

/// A simulated plant (opaque).
pub struct PamkitPlant(ExportedPlant);

/// Builds the plant of an exported configuration (NUL-terminated JSON text of
/// `pamkit export`), at rest at the reference's start: the nominal model for `seed001`, the
/// perturbed rig with its seeded sensor model for `seed001-mismatch`. Returns NULL on error
/// with the message in `err` (as `pamkit_controller_new`). Free with `pamkit_plant_free`.
#[no_mangle]
pub unsafe extern "C" fn pamkit_plant_new(
    json: *const c_char,
    err: *mut c_char,
    err_len: usize,
) -> *mut PamkitPlant {
    // SAFETY: forwarded contract.
    unsafe {
        new_handle(json, err, err_len, |text| {
            ExportedPlant::from_json(text)
                .map(PamkitPlant)
                .map_err(|e| e.to_string())
        })
    }
}

/// Frees a plant (NULL is ignored).
#[no_mangle]
pub unsafe extern "C" fn pamkit_plant_free(plant: *mut PamkitPlant) {
    // SAFETY: forwarded contract.
    unsafe { free_handle(plant) }
}

/// Number of measurement entries: 4, as the controller's; 0 for NULL.
#[no_mangle]
pub extern "C" fn pamkit_plant_measurement_len(plant: *const PamkitPlant) -> usize {
    if plant.is_null() {
        0
    } else {
        MEASUREMENT_C.len()
    }
}

/// Name of measurement entry `index` (as the controller's), a static string; NULL out of range.
#[no_mangle]
pub extern "C" fn pamkit_plant_measurement_name(
    plant: *const PamkitPlant,
    index: usize,
) -> *const c_char {
    if plant.is_null() {
        return std::ptr::null();
    }
    name_at(&MEASUREMENT_C, index)
}

/// Number of input entries: 2 valve commands, V; 0 for NULL.
#[no_mangle]
pub extern "C" fn pamkit_plant_input_len(plant: *const PamkitPlant) -> usize {
    if plant.is_null() {
        0
    } else {
        2
    }
}

/// The current sample's time, s (`k * sample_time_s` after `k` steps); NaN for NULL.
#[no_mangle]
pub unsafe extern "C" fn pamkit_plant_time_s(plant: *const PamkitPlant) -> f64 {
    // SAFETY: the caller passes a live handle or NULL.
    guard(f64::NAN, || {
        unsafe { plant.as_ref() }.map_or(f64::NAN, |p| p.0.t_s())
    })
}

/// The current sample's measurement into `out` (`out_len` = 4, SI): through the sensor model
/// on `seed001-mismatch` (drawn once per sample: repeated calls return the same values).
#[no_mangle]
pub unsafe extern "C" fn pamkit_plant_measure(
    plant: *const PamkitPlant,
    out: *mut f64,
    out_len: usize,
) -> PamkitStatus {
    // SAFETY: the caller passes a live handle (or NULL) and `out_len` doubles.
    unsafe { fill(plant, out, out_len, ExportedPlant::measure) }
}

/// The true state `x_m, v_mps, p_l_pa, p_r_pa` into `out` (`out_len` = 4), without the
/// sensor model (what `pamkit sim` resets its controller with).
#[no_mangle]
pub unsafe extern "C" fn pamkit_plant_state(
    plant: *const PamkitPlant,
    out: *mut f64,
    out_len: usize,
) -> PamkitStatus {
    // SAFETY: as `pamkit_plant_measure`.
    unsafe { fill(plant, out, out_len, ExportedPlant::state) }
}

unsafe fn fill(
    plant: *const PamkitPlant,
    out: *mut f64,
    out_len: usize,
    get: fn(&ExportedPlant) -> [f64; 4],
) -> PamkitStatus {
    guard(PamkitStatus::Panic, || {
        // SAFETY: forwarded contract.
        let Some(p) = (unsafe { plant.as_ref() }) else {
            return PamkitStatus::NullArgument;
        };
        // SAFETY: as above.
        match unsafe { array_mut::<4>(out, out_len) } {
            Ok(o) => {
                *o = get(&p.0);
                PamkitStatus::Ok
            }
            Err(s) => s,
        }
    })
}

/// Holds `input` (`input_len` = 2 valve commands, V) over one sample and advances the plant
/// to the next sample. Allocates nothing. Returns `PAMKIT_STATUS_OK`, `..._DIVERGED` (the
/// state became non-finite, e.g. from a NaN input; the plant keeps its last state),
/// `..._NULL_ARGUMENT` or `..._WRONG_LENGTH`.
#[no_mangle]
pub unsafe extern "C" fn pamkit_plant_step(
    plant: *mut PamkitPlant,
    input: *const f64,
    input_len: usize,
) -> PamkitStatus {
    guard(PamkitStatus::Panic, || {
        // SAFETY: the caller passes a live handle (or NULL) and `input_len` doubles.
        let Some(p) = (unsafe { plant.as_mut() }) else {
            return PamkitStatus::NullArgument;
        };
        // SAFETY: as above.
        match unsafe { array::<2>(input, input_len) } {
            Ok(u) => match p.0.step(u) {
                Ok(()) => PamkitStatus::Ok,
                Err(_) => PamkitStatus::Diverged,
            },
            Err(s) => s,
        }
    })
}
