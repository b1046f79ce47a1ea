//! Law and table handles: `u` and `V` of a synthesised HJB law (`pamkit synth hjb`,
//! `pamkit_hjb::Law`) or of a scheduled table (`pamkit synth pressure-table`,
//! `pamkit_hjb::ScheduledTable`), as the Rust code evaluates them; the reference the C99
//! export of `pamkit export c` is tested against.

use crate::{free_handle, guard, new_handle, slice, slice_mut, PamkitStatus};
use pamkit_hjb::{Law, ScheduledTable};
use std::ffi::c_char;

/// A synthesised HJB law (opaque).
pub struct PamkitLaw(Law);

/// A scheduled table (opaque).
pub struct PamkitTable(ScheduledTable);

/// Reads a law from the NUL-terminated JSON text of `pamkit synth hjb`
/// (`{"degree", "feedback", "value"}`). Returns NULL on error with the message in `err` (as
/// `pamkit_controller_new`). Free with `pamkit_law_free`.
#[no_mangle]
pub unsafe extern "C" fn pamkit_law_from_json(
    json: *const c_char,
    err: *mut c_char,
    err_len: usize,
) -> *mut PamkitLaw {
    // SAFETY: forwarded contract.
    unsafe {
        new_handle(json, err, err_len, |text| {
            Law::from_json(text)
                .map(PamkitLaw)
                .map_err(|e| e.to_string())
        })
    }
}

/// Frees a law (NULL is ignored).
#[no_mangle]
pub unsafe extern "C" fn pamkit_law_free(law: *mut PamkitLaw) {
    // SAFETY: forwarded contract.
    unsafe { free_handle(law) }
}

/// Number of states `n` of the law; 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn pamkit_law_nstates(law: *const PamkitLaw) -> usize {
    // SAFETY: the caller passes a live handle or NULL.
    guard(0, || unsafe { law.as_ref() }.map_or(0, |l| l.0.nstates()))
}

/// Number of inputs `m` of the law; 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn pamkit_law_ninputs(law: *const PamkitLaw) -> usize {
    // SAFETY: the caller passes a live handle or NULL.
    guard(0, || unsafe { law.as_ref() }.map_or(0, |l| l.0.ninputs()))
}

/// The law at state `x` (`x_len` = n): `u(x)` into `u` (`u_len` = m) and `V(x)` into
/// `*value` (`value` may be NULL). Allocates nothing. Returns `PAMKIT_STATUS_OK`,
/// `..._NULL_ARGUMENT` or `..._WRONG_LENGTH` (nothing written).
#[no_mangle]
pub unsafe extern "C" fn pamkit_law_eval(
    law: *const PamkitLaw,
    x: *const f64,
    x_len: usize,
    u: *mut f64,
    u_len: usize,
    value: *mut f64,
) -> PamkitStatus {
    guard(PamkitStatus::Panic, || {
        // SAFETY: the caller passes a live handle (or NULL) and the arrays it describes.
        let Some(l) = (unsafe { law.as_ref() }) else {
            return PamkitStatus::NullArgument;
        };
        if x_len != l.0.nstates() || u_len != l.0.ninputs() {
            return PamkitStatus::WrongLength;
        }
        // SAFETY: as above.
        let (x, u) = match unsafe { (slice(x, x_len), slice_mut(u, u_len)) } {
            (Ok(x), Ok(u)) => (x, u),
            (Err(s), _) | (_, Err(s)) => return s,
        };
        if l.0.control(x, u).is_err() {
            return PamkitStatus::WrongLength;
        }
        // SAFETY: `value` is NULL or points to one writable double.
        if let Some(v) = unsafe { value.as_mut() } {
            *v = l.0.value.eval(x);
        }
        PamkitStatus::Ok
    })
}

/// Reads a scheduled table from the NUL-terminated JSON text of `pamkit synth pressure-table`
/// (validated: axes, exponents, coefficient counts, finite values). Returns NULL on error with
/// the message in `err`. Free with `pamkit_table_free`.
#[no_mangle]
pub unsafe extern "C" fn pamkit_table_from_json(
    json: *const c_char,
    err: *mut c_char,
    err_len: usize,
) -> *mut PamkitTable {
    // SAFETY: forwarded contract.
    unsafe {
        new_handle(json, err, err_len, |text| {
            ScheduledTable::from_json(text)
                .map(PamkitTable)
                .map_err(|e| e.to_string())
        })
    }
}

/// Frees a table (NULL is ignored).
#[no_mangle]
pub unsafe extern "C" fn pamkit_table_free(table: *mut PamkitTable) {
    // SAFETY: forwarded contract.
    unsafe { free_handle(table) }
}

/// Number of states `n` of the table's laws; 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn pamkit_table_nstates(table: *const PamkitTable) -> usize {
    // SAFETY: the caller passes a live handle or NULL.
    guard(0, || unsafe { table.as_ref() }.map_or(0, |t| t.0.nstates))
}

/// Number of inputs `m` of the table's laws; 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn pamkit_table_ninputs(table: *const PamkitTable) -> usize {
    // SAFETY: the caller passes a live handle or NULL.
    guard(0, || unsafe { table.as_ref() }.map_or(0, |t| t.0.ninputs))
}

/// The table at scheduling point `(s0, s1)` (clamped to the grid, bilinear between its
/// points) and state `x` (`x_len` = n): `u` into `u` (`u_len` = m) and `V` into `*value`
/// (`value` may be NULL). Allocates nothing. Returns `PAMKIT_STATUS_OK`,
/// `..._NULL_ARGUMENT` or `..._WRONG_LENGTH` (nothing written).
#[no_mangle]
pub unsafe extern "C" fn pamkit_table_eval(
    table: *const PamkitTable,
    s0: f64,
    s1: f64,
    x: *const f64,
    x_len: usize,
    u: *mut f64,
    u_len: usize,
    value: *mut f64,
) -> PamkitStatus {
    guard(PamkitStatus::Panic, || {
        // SAFETY: the caller passes a live handle (or NULL) and the arrays it describes.
        let Some(t) = (unsafe { table.as_ref() }) else {
            return PamkitStatus::NullArgument;
        };
        if x_len != t.0.nstates || u_len != t.0.ninputs {
            return PamkitStatus::WrongLength;
        }
        // SAFETY: as above.
        let (x, u) = match unsafe { (slice(x, x_len), slice_mut(u, u_len)) } {
            (Ok(x), Ok(u)) => (x, u),
            (Err(s), _) | (_, Err(s)) => return s,
        };
        t.0.control(s0, s1, x, u);
        // SAFETY: `value` is NULL or points to one writable double.
        if let Some(v) = unsafe { value.as_mut() } {
            *v = t.0.value(s0, s1, x);
        }
        PamkitStatus::Ok
    })
}
