//! The design of the dynamic hysteresis fit: the columns that do not depend on the time
//! constants (`z^m`, the knot hinges `max(z - c_l, 0)`, plays), the relaxation states
//! `x_i(k) = a_i x_i(k-1) + z(k) - z(k-1)` and the stacked design of all runs.

use crate::operators::play;
use faer::Mat;
use std::borrow::Cow;

/// The columns that do not depend on the time constants: `z^m`, the hinges at the knots and
/// the plays, in this order.
pub(super) struct Columns {
    pub(super) z: Vec<f64>,
    pub(super) fixed: Vec<Vec<f64>>,
    /// The samples that enter the fit (all but the held-out ones); the states run through
    /// every sample.
    pub(super) rows: Vec<usize>,
}

impl Columns {
    pub(super) fn new(
        input: &[f64],
        scale: f64,
        degree: usize,
        knots: &[f64],
        thresholds: &[f64],
    ) -> Columns {
        let z: Vec<f64> = input.iter().map(|v| v / scale).collect();
        let mut fixed: Vec<Vec<f64>> = (0..=degree)
            .map(|m| z.iter().map(|v| v.powi(m as i32)).collect())
            .collect();
        fixed.extend(
            knots
                .iter()
                .map(|&c| z.iter().map(|&v| (v - c).max(0.0)).collect()),
        );
        for &r in thresholds {
            let mut y = z.first().copied().unwrap_or(0.0);
            fixed.push(
                z.iter()
                    .map(|&v| {
                        y = play(v, r, y);
                        y
                    })
                    .collect(),
            );
        }
        let rows = (0..z.len()).collect();
        Columns { z, fixed, rows }
    }

    /// Leaves the samples in `hold_out` (index ranges) out of the fit.
    pub(super) fn hold_out(mut self, hold_out: &[std::ops::Range<usize>]) -> Columns {
        self.rows
            .retain(|k| !hold_out.iter().any(|r| r.contains(k)));
        self
    }

    /// `column` at the fitted samples.
    pub(super) fn fitted<'a>(&'a self, column: &'a [f64]) -> impl Iterator<Item = f64> + 'a {
        self.rows.iter().map(move |&k| column[k])
    }
}

/// The relaxation states for `tau_i = exp(theta_i)` (state 0 at the first sample).
pub(super) fn relaxation(z: &[f64], dt: f64, theta: &[f64]) -> Vec<Vec<f64>> {
    theta
        .iter()
        .map(|th| {
            let a = pole(dt, th.exp());
            let (mut x, mut prev) = (0.0, z.first().copied().unwrap_or(0.0));
            z.iter()
                .map(|&v| {
                    x = a * x + (v - prev);
                    prev = v;
                    x
                })
                .collect()
        })
        .collect()
}

/// What the design holds beyond the fixed and relaxation columns.
#[derive(Clone, Copy, Debug)]
pub(super) struct Structure {
    /// One column per run more: the free decay `a^k` of the slowest state from that run's
    /// unknown initial value.
    pub(super) start: bool,
    /// The last `theta` is `ln tau_F` of the force lag `F(k) = a F(k-1) + (1 - a) H(k)`: every
    /// column is filtered by it (from its first value, at rest).
    pub(super) force_lag: bool,
}

impl Structure {
    /// The relaxation part of `theta` (all but the force lag's).
    pub(super) fn relaxation<'a>(&self, theta: &'a [f64]) -> &'a [f64] {
        &theta[..theta.len() - usize::from(self.force_lag)]
    }

    /// The force lag's pole `exp(-dt / tau_F)`, if any.
    pub(super) fn force_pole(&self, dt: f64, theta: &[f64]) -> Option<f64> {
        self.force_lag
            .then(|| pole(dt, theta[theta.len() - 1].exp()))
    }
}

/// The pole `exp(-dt / tau)` of a first-order state with time constant `tau`: in `(0, 1)` for
/// every `tau > 0`.
pub(super) fn pole(dt: f64, tau: f64) -> f64 {
    (-dt / tau).exp()
}

/// The force lag `F(k) = a F(k-1) + (1 - a) h(k)` applied to `h` in place, at rest at `h(0)`:
/// the output stays between the extremes of `h`.
pub(super) fn force_lag(h: &mut [f64], a: f64) {
    let mut f = h.first().copied().unwrap_or(0.0);
    for v in h.iter_mut() {
        f = a * f + (1.0 - a) * *v;
        *v = f;
    }
}

/// `h` through the force lag of pole `lag`, or `h` itself without one (no copy).
fn lagged(h: &[f64], lag: Option<f64>) -> Cow<'_, [f64]> {
    match lag {
        Some(a) => {
            let mut f = h.to_vec();
            force_lag(&mut f, a);
            Cow::Owned(f)
        }
        None => Cow::Borrowed(h),
    }
}

/// The unit decay `a^k`, `k = 0..n` (by repeated multiplication).
pub(super) fn unit_decay(a: f64, n: usize) -> Vec<f64> {
    let mut g = 1.0;
    (0..n)
        .map(|_| {
            let v = g;
            g *= a;
            v
        })
        .collect()
}

/// The stacked design of all runs for `theta` (the columns of [`Structure`] included).
pub(super) fn design(runs: &[Columns], dt: f64, theta: &[f64], structure: Structure) -> Mat<f64> {
    let relaxation_theta = structure.relaxation(theta);
    let lag = structure.force_pole(dt, theta);
    let n: usize = runs.iter().map(|r| r.rows.len()).sum();
    let shared = runs[0].fixed.len() + relaxation_theta.len();
    let p = shared + if structure.start { runs.len() } else { 0 };
    let mut phi = Mat::<f64>::zeros(n, p);
    let mut row = 0;
    let a = slowest_pole(dt, relaxation_theta);
    for (ri, r) in runs.iter().enumerate() {
        let relax = relaxation(&r.z, dt, relaxation_theta);
        for (j, c) in r.fixed.iter().chain(&relax).enumerate() {
            let c = lagged(c, lag);
            for (i, v) in r.fitted(&c).enumerate() {
                phi[(row + i, j)] = v;
            }
        }
        if structure.start {
            let decay = unit_decay(a, r.z.len());
            for (i, v) in r.fitted(&lagged(&decay, lag)).enumerate() {
                phi[(row + i, shared + ri)] = v;
            }
        }
        row += r.rows.len();
    }
    phi
}

/// The pole of the slowest relaxation state (0 without states).
pub(super) fn slowest_pole(dt: f64, theta: &[f64]) -> f64 {
    theta.iter().map(|t| pole(dt, t.exp())).fold(0.0, f64::max)
}
