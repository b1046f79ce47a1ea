//! The design of the dynamic hysteresis fit: the columns that do not depend on the time
//! constants (`z^m`, plays), the relaxation states `x_i(k) = a_i x_i(k-1) + z(k) - z(k-1)` and
//! the stacked design of all runs.

use crate::operators::play;
use faer::Mat;

/// The columns that do not depend on the time constants: `z^m` and the plays.
pub(super) struct Columns {
    pub(super) z: Vec<f64>,
    pub(super) fixed: Vec<Vec<f64>>,
}

impl Columns {
    pub(super) fn new(input: &[f64], scale: f64, degree: usize, thresholds: &[f64]) -> Columns {
        let z: Vec<f64> = input.iter().map(|v| v / scale).collect();
        let mut fixed: Vec<Vec<f64>> = (0..=degree)
            .map(|m| z.iter().map(|v| v.powi(m as i32)).collect())
            .collect();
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
        Columns { z, fixed }
    }
}

/// The relaxation states for `tau_i = exp(theta_i)` (state 0 at the first sample).
pub(super) fn relaxation(z: &[f64], dt: f64, theta: &[f64]) -> Vec<Vec<f64>> {
    theta
        .iter()
        .map(|th| {
            let a = (-dt / th.exp()).exp();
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

/// The stacked design of all runs for `theta`; with `start`, one column per run more: the
/// free decay `a^k` of the slowest state from that run's unknown initial value.
pub(super) fn design(runs: &[Columns], dt: f64, theta: &[f64], start: bool) -> Mat<f64> {
    let n: usize = runs.iter().map(|r| r.z.len()).sum();
    let shared = runs[0].fixed.len() + theta.len();
    let p = shared + if start { runs.len() } else { 0 };
    let mut phi = Mat::<f64>::zeros(n, p);
    let mut row = 0;
    let a = slowest_pole(dt, theta);
    for (ri, r) in runs.iter().enumerate() {
        let relax = relaxation(&r.z, dt, theta);
        for (j, c) in r.fixed.iter().chain(&relax).enumerate() {
            for (k, v) in c.iter().enumerate() {
                phi[(row + k, j)] = *v;
            }
        }
        if start {
            let mut g = 1.0;
            for k in 0..r.z.len() {
                phi[(row + k, shared + ri)] = g;
                g *= a;
            }
        }
        row += r.z.len();
    }
    phi
}

/// The pole of the slowest relaxation state (0 without states).
pub(super) fn slowest_pole(dt: f64, theta: &[f64]) -> f64 {
    theta
        .iter()
        .map(|t| (-dt / t.exp()).exp())
        .fold(0.0, f64::max)
}
