//! The adaptive Dormand-Prince 5(4) integrator with Hairer's PI step-size controller (the
//! tableau, error norm and controller are stated in the module docs of [`super`]).

use super::{all_finite, invalid, IntegrateError};
use nalgebra::SVector;

/// Settings of [`integrate_adaptive`]; fields missing on deserialization take defaults.
///
/// Defaults: `rtol = 1e-8`, `atol = 1e-10`, `h_initial = 1e-4`, `h_min = 1e-12`,
/// `h_max = +inf` (omit it in JSON, which cannot spell infinity), `max_steps = 1e7`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AdaptiveSettings {
    /// Relative tolerance, finite and `> 0`.
    pub rtol: f64,
    /// Absolute tolerance, finite and `> 0`.
    pub atol: f64,
    /// First trial step magnitude, finite and within `[h_min, h_max]`.
    pub h_initial: f64,
    /// Smallest allowed step magnitude, finite and `> 0`.
    pub h_min: f64,
    /// Largest allowed step magnitude, `>= h_min` (may be `+inf`).
    pub h_max: f64,
    /// Maximum number of step attempts (accepted + rejected), `>= 1`.
    pub max_steps: u64,
}

impl Default for AdaptiveSettings {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-10,
            h_initial: 1e-4,
            h_min: 1e-12,
            h_max: f64::INFINITY,
            max_steps: 10_000_000,
        }
    }
}

impl AdaptiveSettings {
    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), IntegrateError> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        let (h0, lo, hi) = (self.h_initial, self.h_min, self.h_max);
        let checks = [
            (pos(self.rtol), "rtol", "must be finite and > 0"),
            (pos(self.atol), "atol", "must be finite and > 0"),
            (pos(lo), "h_min", "must be finite and > 0"),
            (hi > 0.0, "h_max", "must be > 0 (may be infinite)"),
            (lo <= hi, "h_min", "must not exceed h_max"),
            (pos(h0), "h_initial", "must be finite and > 0"),
            (
                lo <= h0 && h0 <= hi,
                "h_initial",
                "must lie in [h_min, h_max]",
            ),
            (self.max_steps > 0, "max_steps", "must be >= 1"),
        ];
        match checks.into_iter().find(|c| !c.0) {
            Some((_, field, reason)) => Err(invalid(field, reason)),
            None => Ok(()),
        }
    }
}

/// Counters of an adaptive run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AdaptiveStats {
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected step attempts.
    pub rejected: u64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
}

// Dormand-Prince 5(4) coefficients (module docs); E = b − b*; PI-controller constants.
#[rustfmt::skip]
mod dp {
    pub const C: [f64; 4] = [1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0];
    pub const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
    pub const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
    pub const A5: [f64; 4] = [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0];
    pub const A6: [f64; 5] =
        [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0];
    pub const B: [f64; 6] = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0];
    pub const E: [f64; 7] = [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0,
                             -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];
    pub const SAFETY: f64 = 0.9;
    pub const ALPHA: f64 = 0.17;
    pub const BETA: f64 = 0.04;
}
use dp::*;

/// Integrates from `(t0, x0)` to `t1` (which may lie before `t0`) with adaptive
/// Dormand-Prince 5(4); returns the state at exactly `t1` and the run's counters.
///
/// Fails with [`IntegrateError::InvalidSetting`] for bad `settings` or non-finite
/// `t0`/`t1`, [`IntegrateError::NonFinite`] as soon as `x0`, a stage derivative or a
/// trial state is NaN/Inf, [`IntegrateError::StepTooSmall`] when a step below
/// `h_min` is needed and [`IntegrateError::TooManySteps`] after `max_steps`
/// attempts. Never panics, always terminates.
pub fn integrate_adaptive<const N: usize, F>(
    f: &mut F,
    t0: f64,
    t1: f64,
    x0: &SVector<f64, N>,
    settings: &AdaptiveSettings,
) -> Result<(SVector<f64, N>, AdaptiveStats), IntegrateError>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let s = settings;
    s.validate()?;
    for (v, field) in [(t0, "t0"), (t1, "t1")] {
        if !v.is_finite() {
            return Err(invalid(field, "must be finite"));
        }
    }
    let mut stats = AdaptiveStats::default();
    if !all_finite(x0) {
        return Err(IntegrateError::NonFinite { t: t0 });
    }
    if t0 == t1 {
        return Ok((*x0, stats));
    }
    let (mut t, mut x, dir) = (t0, *x0, (t1 - t0).signum());
    let mut k1 = f(t, &x);
    stats.evaluations += 1;
    if !all_finite(&k1) {
        return Err(IntegrateError::NonFinite { t });
    }
    let (mut h, mut err_prev, mut last_rejected) = (s.h_initial, 1e-4_f64, false);
    while t != t1 {
        if stats.accepted + stats.rejected >= s.max_steps {
            return Err(IntegrateError::TooManySteps { t });
        }
        let remaining = (t1 - t) * dir;
        let last = 1.01 * h >= remaining;
        h = if last { remaining } else { h };
        let hs = h * dir;
        if t + hs == t {
            return Err(IntegrateError::StepTooSmall { t, h });
        }
        let k2 = f(t + C[0] * hs, &(x + k1 * (0.2 * hs)));
        let k3 = f(t + C[1] * hs, &(x + (k1 * A3[0] + k2 * A3[1]) * hs));
        let d4 = k1 * A4[0] + k2 * A4[1] + k3 * A4[2];
        let k4 = f(t + C[2] * hs, &(x + d4 * hs));
        let d5 = k1 * A5[0] + k2 * A5[1] + k3 * A5[2] + k4 * A5[3];
        let k5 = f(t + C[3] * hs, &(x + d5 * hs));
        let d6 = k1 * A6[0] + k2 * A6[1] + k3 * A6[2] + k4 * A6[3] + k5 * A6[4];
        let k6 = f(t + hs, &(x + d6 * hs));
        let x_new = x + (k1 * B[0] + k3 * B[2] + k4 * B[3] + k5 * B[4] + k6 * B[5]) * hs;
        let k7 = f(t + hs, &x_new);
        stats.evaluations += 6;
        let e = (k1 * E[0] + k3 * E[2] + k4 * E[3] + k5 * E[4] + k6 * E[5] + k7 * E[6]) * hs;
        let scaled = (0..N).map(|i| e[i] / (s.atol + s.rtol * x[i].abs().max(x_new[i].abs())));
        let err = (scaled.map(|r| r * r).sum::<f64>() / N.max(1) as f64).sqrt();
        let stages_finite = [&k2, &k3, &k4, &k5, &k6, &k7, &x_new]
            .iter()
            .all(|v| all_finite(v));
        if !(err.is_finite() && stages_finite) {
            return Err(IntegrateError::NonFinite { t });
        }
        if err <= 1.0 {
            stats.accepted += 1;
            (t, x, k1) = (if last { t1 } else { t + hs }, x_new, k7);
            let fac = SAFETY * err.max(1e-10).powf(-ALPHA) * err_prev.powf(BETA);
            let fac = fac.clamp(0.2, 10.0);
            let fac = if last_rejected { fac.min(1.0) } else { fac };
            h = (h * fac).clamp(s.h_min, s.h_max);
            (err_prev, last_rejected) = (err.max(1e-4), false);
        } else {
            stats.rejected += 1;
            h *= (SAFETY * err.powf(-ALPHA)).max(0.2);
            if h < s.h_min {
                return Err(IntegrateError::StepTooSmall { t, h });
            }
            last_rejected = true;
        }
    }
    Ok((x, stats))
}
