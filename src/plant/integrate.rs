//! ODE integrators for `x' = f(t, x)` on fixed-size states [`SVector<f64, N>`].
//!
//! The right-hand side is a generic `F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>`
//! taken by `&mut F` (no boxing, no `dyn`); all work is on the stack, so the
//! fixed-step path never allocates.
//!
//! # Fixed-step schemes ([`FixedMethod`], [`step_fixed`], [`advance_fixed`])
//!
//! Butcher tableaux written `c | a ; … ; | b`, with step `h`:
//! * **Euler**, order 1, `0 | ; | 1`: `x₁ = x + h·f(t, x)`.
//! * **Heun** (explicit trapezoid), order 2, `0 | ; 1 | 1 ; | 1/2 1/2`:
//!   `k₁ = f(t, x)`, `k₂ = f(t + h, x + h·k₁)`, `x₁ = x + h/2·(k₁ + k₂)`.
//! * **Rk4** (classic), order 4, `0 | ; 1/2 | 1/2 ; 1/2 | 0 1/2 ; 1 | 0 0 1 ; | 1/6 1/3 1/3 1/6`:
//!   `k₁ = f(t, x)`, `k₂ = f(t + h/2, x + h/2·k₁)`, `k₃ = f(t + h/2, x + h/2·k₂)`,
//!   `k₄ = f(t + h, x + h·k₃)`, `x₁ = x + h/6·(k₁ + 2k₂ + 2k₃ + k₄)`.
//!
//! These return no `Result` (hot path): a non-finite state or derivative propagates
//! as NaN/Inf into the result, and the caller checks [`all_finite`]
//! (`x.iter().all(|v| v.is_finite())`) where it matters.
//!
//! # Adaptive Dormand-Prince 5(4) ([`integrate_adaptive`])
//!
//! ```text
//!  0    |
//!  1/5  | 1/5
//!  3/10 | 3/40        9/40
//!  4/5  | 44/45      -56/15       32/9
//!  8/9  | 19372/6561 -25360/2187  64448/6561 -212/729
//!  1    | 9017/3168  -355/33      46732/5247  49/176  -5103/18656
//!  1    | 35/384      0           500/1113    125/192 -2187/6784    11/84
//!  -----+-----------------------------------------------------------------------
//!  b    | 35/384      0           500/1113    125/192 -2187/6784    11/84     0
//!  b*   | 5179/57600  0           7571/16695  393/640 -92097/339200 187/2100  1/40
//! ```
//!
//! `b` (order 5) advances the solution, `b*` (order 4) is embedded. The last row of
//! `a` equals `b`, so `k₇ = f(t + h, x_new)` is the next step's `k₁` (FSAL: 6 new
//! evaluations per attempt). With `e = h·Σ_j (b_j − b*_j)·k_j`, the error norm is
//! `err = sqrt((1/N)·Σ_i (e_i / (atol + rtol·max(|x_i|, |x_new_i|)))²)` (RMS), and a
//! step is accepted iff `err ≤ 1`. Step size (Hairer's PI controller, `α = 0.17`,
//! `β = 0.04`, `err_prev` = last accepted `err` floored at `1e-4`): on acceptance
//! `h ← h·clamp(0.9·err^(−α)·err_prev^β, 0.2, 10)` (at most 1 right after a
//! rejection), then clamped into `[h_min, h_max]`; on rejection
//! `h ← h·max(0.9·err^(−α), 0.2)`, failing with [`IntegrateError::StepTooSmall`] if
//! that is below `h_min`. The last step is cut (or stretched by ≤ 1%) to hit `t1`.

use nalgebra::SVector;
use std::{fmt, str::FromStr};

mod adaptive;

pub use adaptive::{integrate_adaptive, AdaptiveSettings, AdaptiveStats};

/// Fixed-step explicit Runge-Kutta methods.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FixedMethod {
    /// Forward Euler: order 1, one evaluation per step.
    Euler,
    /// Heun (explicit trapezoid): order 2, two evaluations per step.
    Heun,
    /// Classic Runge-Kutta: order 4, four evaluations per step.
    Rk4,
}

impl FixedMethod {
    /// Order of accuracy: the global error is `O(h^order)`.
    pub fn order(self) -> u32 {
        [1, 2, 4][self as usize]
    }
    /// All methods, by increasing order.
    pub fn all() -> [FixedMethod; 3] {
        [Self::Euler, Self::Heun, Self::Rk4]
    }
    /// Lower-case name, as parsed by [`FromStr`] and used by serde.
    pub fn name(self) -> &'static str {
        ["euler", "heun", "rk4"][self as usize]
    }
}

impl fmt::Display for FixedMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Error from parsing a [`FixedMethod`]; its message lists the valid names.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown fixed-step method {input:?}; valid names: {}", valid_names())]
pub struct ParseMethodError {
    /// The (trimmed) string that failed to parse.
    pub input: String,
}

fn valid_names() -> String {
    FixedMethod::all().map(FixedMethod::name).join(", ")
}

impl FromStr for FixedMethod {
    type Err = ParseMethodError;
    /// Parses `"euler"`, `"heun"` or `"rk4"` (trimmed, ASCII case-insensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let input = s.trim().to_owned();
        let found = Self::all()
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(&input));
        found.ok_or(ParseMethodError { input })
    }
}

/// True when every component of `x` is finite (neither NaN nor ±Inf).
#[inline]
pub fn all_finite<const N: usize>(x: &SVector<f64, N>) -> bool {
    x.iter().all(|v| v.is_finite())
}

/// One step of size `h` from `(t, x)` (formulas in the module docs).
///
/// Non-finite inputs or derivatives propagate as NaN/Inf; check with [`all_finite`].
#[inline]
pub fn step_fixed<const N: usize, F>(
    method: FixedMethod,
    f: &mut F,
    t: f64,
    x: &SVector<f64, N>,
    h: f64,
) -> SVector<f64, N>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    match method {
        FixedMethod::Euler => x + f(t, x) * h,
        FixedMethod::Heun => {
            let k1 = f(t, x);
            let k2 = f(t + h, &(x + k1 * h));
            x + (k1 + k2) * (0.5 * h)
        }
        FixedMethod::Rk4 => {
            let h2 = 0.5 * h;
            let k1 = f(t, x);
            let k2 = f(t + h2, &(x + k1 * h2));
            let k3 = f(t + h2, &(x + k2 * h2));
            let k4 = f(t + h, &(x + k3 * h));
            x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
        }
    }
}

/// Advances one sample of length `dt` from `(t, x)` in `substeps` equal steps, the
/// `i`-th being `step_fixed` at `t + i·dt/substeps` with `h = dt/substeps`.
///
/// `substeps == 0` is treated as 1. Non-finite values propagate (see [`all_finite`]).
#[inline]
pub fn advance_fixed<const N: usize, F>(
    method: FixedMethod,
    f: &mut F,
    t: f64,
    x: &SVector<f64, N>,
    dt: f64,
    substeps: u32,
) -> SVector<f64, N>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let n = substeps.max(1);
    let h = dt / f64::from(n);
    (0..n).fold(*x, |x, i| {
        step_fixed(method, f, t + f64::from(i) * h, &x, h)
    })
}

/// Errors from [`integrate_adaptive`] and [`AdaptiveSettings::validate`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IntegrateError {
    /// The state or a derivative became NaN/Inf in the step starting at `t`.
    #[error("non-finite state or derivative at t = {t}")]
    NonFinite {
        /// Start time of the failing step.
        t: f64,
    },
    /// The controller needed a step `h` below `h_min` (or below time resolution).
    #[error("step size {h:e} too small at t = {t}")]
    StepTooSmall {
        /// Time reached.
        t: f64,
        /// Step size that was needed.
        h: f64,
    },
    /// `max_steps` attempts were used before reaching the end time.
    #[error("maximum number of steps exceeded at t = {t}")]
    TooManySteps {
        /// Time reached.
        t: f64,
    },
    /// A setting (or `t0`/`t1`) is invalid.
    #[error("invalid setting `{field}`: {reason}")]
    InvalidSetting {
        /// The offending field: `"rtol"`, `"atol"`, `"h_min"`, …, `"t0"` or `"t1"`.
        field: &'static str,
        /// Why it was rejected.
        reason: String,
    },
}

fn invalid(field: &'static str, reason: &str) -> IntegrateError {
    let reason = reason.to_owned();
    IntegrateError::InvalidSetting { field, reason }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use nalgebra::{Matrix2, Vector1, Vector2};

    /// x' = -x + sin t, x(0) = 1  ⇒  x(t) = 1.5·e^{-t} + (sin t − cos t)/2.
    fn forced(t: f64, x: &Vector1<f64>) -> Vector1<f64> {
        Vector1::new(-x[0] + t.sin())
    }
    fn forced_exact(t: f64) -> f64 {
        1.5 * (-t).exp() + 0.5 * (t.sin() - t.cos())
    }
    /// x'' = -x as (x, v); from (1, 0) the solution is (cos t, −sin t).
    fn oscillator(_t: f64, x: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(x[1], -x[0])
    }
    fn with(edit: impl FnOnce(&mut AdaptiveSettings)) -> AdaptiveSettings {
        let mut s = AdaptiveSettings::default();
        edit(&mut s);
        s
    }
    fn field_of<T>(r: Result<T, IntegrateError>) -> Option<&'static str> {
        match r {
            Err(IntegrateError::InvalidSetting { field, .. }) => Some(field),
            _ => None,
        }
    }
    fn tight() -> AdaptiveSettings {
        with(|s| (s.rtol, s.atol) = (1e-9, 1e-12))
    }

    #[test]
    fn convergence_orders() {
        let err = |m, h: f64| {
            let n = (2.0 / h).round() as u32;
            let x = advance_fixed(m, &mut forced, 0.0, &Vector1::new(1.0), 2.0, n);
            (x[0] - forced_exact(2.0)).abs()
        };
        let bands = [(1.8, 2.2), (3.6, 4.4), (14.0, 18.0)];
        for (m, (lo, hi)) in FixedMethod::all().into_iter().zip(bands) {
            let ratio = err(m, 0.02) / err(m, 0.01);
            assert!(ratio > lo && ratio < hi, "{m}: ratio {ratio}");
            let expected = 2f64.powi(m.order() as i32);
            assert!((ratio / expected - 1.0).abs() < 0.1, "{m}: ratio {ratio}");
        }
    }

    #[test]
    fn advance_equals_repeated_steps() {
        let (t0, dt, x0) = (0.3, 0.05, Vector2::new(1.0, -0.5));
        for m in FixedMethod::all() {
            for k in [1u32, 3, 7] {
                let h = dt / f64::from(k);
                let mut x = x0;
                for i in 0..k {
                    x = step_fixed(m, &mut oscillator, t0 + f64::from(i) * h, &x, h);
                }
                assert_eq!(advance_fixed(m, &mut oscillator, t0, &x0, dt, k), x);
            }
            let one = advance_fixed(m, &mut oscillator, t0, &x0, dt, 1);
            assert_eq!(advance_fixed(m, &mut oscillator, t0, &x0, dt, 0), one);
            let nan = advance_fixed(m, &mut oscillator, t0, &Vector2::new(f64::NAN, 0.0), dt, 3);
            assert!(!all_finite(&nan) && all_finite(&one));
        }
    }

    #[test]
    fn method_names_parse_and_deserialize() {
        use serde::de::{value::Error as DeError, IntoDeserializer};
        use serde::Deserialize;
        for m in FixedMethod::all() {
            assert_eq!(m.name().parse(), Ok(m));
            assert_eq!(m.to_string(), m.name());
            let de = m.name().into_deserializer();
            assert_eq!(FixedMethod::deserialize(de), Ok::<_, DeError>(m));
        }
        assert_eq!(" RK4 ".parse(), Ok(FixedMethod::Rk4));
        let msg = "rk45".parse::<FixedMethod>().unwrap_err().to_string();
        let lists_names = msg.contains("\"rk45\"") && msg.contains("euler, heun, rk4");
        assert!(lists_names, "{msg}");
    }

    #[test]
    fn adaptive_harmonic_oscillator() {
        let x0 = Vector2::new(1.0, 0.0);
        let (x, st) = integrate_adaptive(&mut oscillator, 0.0, 10.0, &x0, &tight()).unwrap();
        assert_abs_diff_eq!(x, Vector2::new(10f64.cos(), -10f64.sin()), epsilon = 1e-7);
        assert!(st.accepted > 0);
        assert_eq!(st.evaluations, 1 + 6 * (st.accepted + st.rejected));
        let (back, _) = integrate_adaptive(&mut oscillator, 10.0, 0.0, &x, &tight()).unwrap();
        assert_abs_diff_eq!(back, x0, epsilon = 1e-7);
        let s = with(|s| s.h_max = 0.1);
        let (_, st) = integrate_adaptive(&mut oscillator, 0.0, 10.0, &x0, &s).unwrap();
        assert!(st.accepted >= 100, "h_max ignored: {st:?}");
    }

    #[test]
    fn adaptive_linear_matrix_exponential() {
        // A = [[-2, 1], [0, -3]]  ⇒  e^{At} = [[e^{-2t}, e^{-2t} − e^{-3t}], [0, e^{-3t}]].
        let a = Matrix2::new(-2.0, 1.0, 0.0, -3.0);
        let (x0, t) = (Vector2::new(0.7, -1.3), 1.5f64);
        let (e2, e3) = ((-2.0 * t).exp(), (-3.0 * t).exp());
        let expm = Matrix2::new(e2, e2 - e3, 0.0, e3);
        let (x, st) = integrate_adaptive(&mut |_, x| a * x, 0.0, t, &x0, &tight()).unwrap();
        assert_abs_diff_eq!(x, expm * x0, epsilon = 1e-9);
        assert!(st.accepted > 0);
    }

    #[test]
    fn adaptive_stiffish_start_rejects_and_recovers() {
        // x' = -50 (x − cos t), x(0) = 0  ⇒  x = a cos t + b sin t − a e^{-50t},
        // a = 2500/2501, b = 50/2501.
        let mut f = |t: f64, x: &Vector1<f64>| Vector1::new(-50.0 * (x[0] - t.cos()));
        let s = with(|s| s.h_initial = 0.2);
        let (x, st) = integrate_adaptive(&mut f, 0.0, 2.0, &Vector1::new(0.0), &s).unwrap();
        let (a, b) = (2500.0 / 2501.0, 50.0 / 2501.0);
        let exact = a * 2f64.cos() + b * 2f64.sin() - a * (-100f64).exp();
        assert_abs_diff_eq!(x[0], exact, epsilon = 1e-7);
        assert!(st.rejected > 0 && st.accepted > 0, "{st:?}");
    }

    #[test]
    fn adaptive_non_finite() {
        let (s, one) = (AdaptiveSettings::default(), Vector1::new(1.0));
        let r = integrate_adaptive(&mut |_, _| Vector1::new(f64::NAN), 0.0, 1.0, &one, &s);
        assert_eq!(r, Err(IntegrateError::NonFinite { t: 0.0 }));
        let mut late = |t: f64, x: &Vector1<f64>| if t > 0.5 { x * f64::INFINITY } else { -x };
        match integrate_adaptive(&mut late, 0.0, 1.0, &one, &s) {
            Err(IntegrateError::NonFinite { t }) => assert!(t > 0.0 && t <= 0.5, "{t}"),
            other => panic!("{other:?}"),
        }
        let r = integrate_adaptive(&mut forced, 0.0, 1.0, &Vector1::new(f64::NAN), &s);
        assert_eq!(r, Err(IntegrateError::NonFinite { t: 0.0 }));
    }

    #[test]
    fn invalid_settings_name_the_field() {
        assert_eq!(AdaptiveSettings::default().validate(), Ok(()));
        let cases = [
            (with(|s| s.rtol = 0.0), "rtol"),
            (with(|s| s.rtol = -1e-6), "rtol"),
            (with(|s| s.rtol = f64::NAN), "rtol"),
            (with(|s| s.atol = f64::NAN), "atol"),
            (with(|s| (s.h_min, s.h_max) = (1.0, 0.5)), "h_min"),
            (with(|s| s.h_max = f64::NAN), "h_max"),
            (with(|s| s.h_initial = f64::NAN), "h_initial"),
            (with(|s| s.max_steps = 0), "max_steps"),
        ];
        let one = Vector1::new(1.0);
        for (s, name) in cases {
            let r = integrate_adaptive(&mut forced, 0.0, 1.0, &one, &s);
            assert_eq!(field_of(r), Some(name), "{s:?}");
        }
        let d = AdaptiveSettings::default();
        let r = integrate_adaptive(&mut forced, 0.0, f64::NAN, &one, &d);
        assert_eq!(field_of(r), Some("t1"));
    }

    #[test]
    fn step_too_small_and_too_many_steps_terminate() {
        let x0 = Vector2::new(1.0, 0.0);
        let s = with(|s| (s.rtol, s.atol, s.h_min, s.h_initial) = (1e-12, 1e-14, 0.5, 0.5));
        let r = integrate_adaptive(&mut oscillator, 0.0, 10.0, &x0, &s);
        let too_small = matches!(r, Err(IntegrateError::StepTooSmall { h, .. }) if h < 0.5);
        assert!(too_small, "{r:?}");
        let s = with(|s| s.max_steps = 10);
        let r = integrate_adaptive(&mut oscillator, 0.0, 10.0, &x0, &s);
        assert!(matches!(r, Err(IntegrateError::TooManySteps { .. })));
        let r = integrate_adaptive(&mut oscillator, 3.0, 3.0, &x0, &s);
        assert_eq!(r, Ok((x0, AdaptiveStats::default())));
    }
}
