//! The regularisation of `S = J J^T + mu I` (seed 001 eq. 27-28): `mu` relative to the largest
//! diagonal of `J J^T` (plus an absolute floor for the fixed form), raised x100 when the
//! Cholesky factorisation fails, and adapted Levenberg-Marquardt style between samples.

use crate::cholesky::factor;
use crate::settings::{NmpcSettings, Regularisation};
use crate::workspace::Workspace;

/// Raising the regularisation this many times (x100 each) before giving up on `S`.
const FACTOR_RETRIES: u32 = 4;

/// Levenberg-Marquardt update of the relative regularisation (no-op for a fixed one).
pub(super) fn adapt_mu(regularisation: &Regularisation, mu_relative: &mut f64, full_step: bool) {
    if let Regularisation::Adaptive {
        min,
        max,
        decrease,
        increase,
        ..
    } = *regularisation
    {
        *mu_relative = if full_step {
            (*mu_relative * decrease).max(min)
        } else {
            (*mu_relative * increase).min(max)
        };
    }
}

/// Forms `S = J J^T`, adds `mu I` and factors it, raising `mu` by 100x on failure; returns
/// the `mu` used.
pub(super) fn factor_regularised<const N: usize, const M: usize>(
    w: &mut Workspace<N, M>,
    s: &NmpcSettings<N, M>,
    mu_relative: f64,
) -> Option<f64> {
    let absolute = match s.regularisation {
        Regularisation::Fixed { absolute, .. } => absolute,
        Regularisation::Adaptive { .. } => 0.0,
    };
    let (rows, ld) = (w.rows, w.max_rows);
    let mut mu = f64::NAN;
    for attempt in 0..=FACTOR_RETRIES {
        // (Re)build S's lower triangle from J: a failed factorisation overwrote it.
        let max_diag = w.gram();
        if attempt == 0 {
            mu = (mu_relative * max_diag + absolute).max(f64::MIN_POSITIVE);
        }
        for a in 0..rows {
            w.s[a * ld + a] += mu;
        }
        if factor(&mut w.s, rows, ld).is_ok() {
            return Some(mu);
        }
        mu *= 100.0;
    }
    None
}
