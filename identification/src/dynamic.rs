//! A dynamic hysteresis model: ASPI-type static and play terms plus relaxation states,
//! stable by construction, fitted by variable projection (Nelder-Mead from `argmin` on the
//! time constants, least squares on everything else).
//!
//! ```text
//!   F(k)   = g(z(k)) + sum_j w_j y_j(k) + sum_i b_i x_i(k),      z = input / s
//!   g(z)   = sum_(m<=d) g_m z^m                                  static curve
//!   y_j(k) = play(z(k), r_j, y_j(k-1))                           seed 003 eq. 6
//!   x_i(k) = a_i x_i(k-1) + z(k) - z(k-1),  a_i = exp(-dt/tau_i)  relaxation (Prony) state
//! ```
//!
//! **Why relaxation states** (the data, `docs/identification-mat.md`): on the DMSP-20 MAT logs
//! the pressure is not a slow ramp but a staircase rise (about 6 s on the 10 cm log, sampled
//! every 1.94 ms), a hold near 855 kPa for about 25 s, a fast fall and a second hold. During
//! the first hold the force of run 1 falls from 587 N to 576 N at constant pressure, and the
//! residual of the cubic-plus-plays model fitted on run 10 decays on run 1 from 48 N to 12 N
//! over about 29 s. A rate-independent operator
//! (play, shift, Duhem in `dz`) is constant while its input is, so no number of them can make
//! that decay; it is stress relaxation of the braid and bladder, a time effect. A Prony series
//! (generalised Maxwell model) adds it: each state is the pressure step response of a first-
//! order high-pass, and its weight `b_i` the relaxing part of the force.
//!
//! **Stable by construction**: `tau_i > 0` is parametrised as `tau_i = exp(theta_i)`, so every
//! pole `a_i = exp(-dt exp(theta_i))` lies in `(0, 1)` for every real `theta_i`: each state is
//! bounded by `2 max|z| / (1 - a_i)`, the plays by `max|z| + r_j`, and the output is a finite
//! sum of bounded terms (BIBO) whatever the weights. The free-run simulation has no output
//! feedback, so no fitted value can make it diverge.
//!
//! **Fit**: for fixed `theta` the model is linear in `(g, w, b)` (least squares by QR,
//! [`crate::least_squares()`]); `theta` minimises the projected residual `||F - Phi(theta) c||`
//! (Golub-Pereyra variable projection) by Nelder-Mead. Several runs are fitted jointly: each
//! run's states start afresh (plays at the first input, relaxation states at 0) and the rows
//! are stacked. Standard errors: the regression of the residual on the Jacobian
//! `[Phi | dPhi/dtheta c]` (as in [`crate::separable`]), time constants by the delta method.

use crate::error::FitError;
use crate::hysteresis::{check_series, spread_thresholds};
use crate::least_squares::{least_squares, LsSettings};
use crate::metrics::FitMetrics;
use crate::operators::play;
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use faer::Mat;
use serde::{Deserialize, Serialize};

/// The fitted model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicHysteresisModel {
    /// Input scale `s` (max |input| of the fitting runs), input units.
    pub input_scale: f64,
    /// `g_0 .. g_d` of the static curve in `z = input / s`.
    pub g: Vec<f64>,
    /// Play thresholds `r_j` in `z`.
    pub play_thresholds: Vec<f64>,
    /// Play weights `w_j`.
    pub play_weights: Vec<f64>,
    /// Relaxation time constants `tau_i`, s.
    pub time_constants_s: Vec<f64>,
    /// Relaxation weights `b_i`.
    pub relaxation_weights: Vec<f64>,
    /// Sample time `dt`, s.
    pub dt_s: f64,
    /// Samples at the start of a run whose measured output sets the slowest state's initial
    /// value in [`DynamicHysteresisModel::simulate_from`] (0: states start at rest).
    pub start_samples: usize,
}

/// Settings of [`fit_dynamic_hysteresis`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DynamicSettings {
    /// Degree `d` of `g` (3: the static cubic of the data README's baselines).
    pub g_degree: usize,
    /// Number of plays (4, seed 003's count), at `r_j = j / (2 (N + 1))`, `j = 1..N`: within
    /// the lower half of the range, where the loops of the DMSP-20 logs open.
    pub plays: usize,
    /// Initial time constants, s, one relaxation state each: 0.3 s and 5 s, spanning the
    /// fast settling after a pressure step and the slow relaxation over a 25 s hold.
    pub initial_time_constants_s: Vec<f64>,
    /// Nelder-Mead iterations (150: the cost settles within about 60 for two constants).
    pub max_iterations: u64,
    /// Time constants are kept within `[2 dt, max_time_constant_s]` (100 s: several times
    /// the longest hold in the logs (about 25 s); longer is indistinguishable from a constant).
    pub max_time_constant_s: f64,
    /// Samples at the start of each run from which the slowest state's initial value is
    /// estimated (a NARX free run, too, starts from measured outputs); 0 (default) starts every
    /// state at rest. The DMSP-20 runs start 14 N to 115 N apart at the same pressure, but on
    /// their run-to-run validation 200 samples (about 0.4 s) lowered the mean fit (30 cm 98.15 % to
    /// 97.72 %, 10 cm 97.10 % to 96.95 %): the start of a run does not tell its relaxation.
    pub start_samples: usize,
}

impl Default for DynamicSettings {
    fn default() -> Self {
        DynamicSettings {
            g_degree: 3,
            plays: 4,
            initial_time_constants_s: vec![0.3, 5.0],
            max_iterations: 150,
            max_time_constant_s: 100.0,
            start_samples: 0,
        }
    }
}

/// One run: input and output series of one log.
#[derive(Clone, Copy, Debug)]
pub struct Run<'a> {
    /// Input (pressure).
    pub input: &'a [f64],
    /// Output (force).
    pub output: &'a [f64],
}

/// A fit with its diagnostics.
#[derive(Clone, Debug)]
pub struct DynamicFit {
    /// The model.
    pub model: DynamicHysteresisModel,
    /// Coefficient names, in the order of `coefficients`.
    pub names: Vec<String>,
    /// `g`, `w`, `b`, then `tau_i` (s).
    pub coefficients: Vec<f64>,
    /// Their standard errors.
    pub std_errors: Vec<f64>,
    /// Free-run metrics on the fitting runs (stacked).
    pub metrics: FitMetrics,
    /// Residuals on the fitting runs (stacked).
    pub residuals: Vec<f64>,
    /// Condition number of the linear design at the optimum.
    pub condition: f64,
    /// Nelder-Mead iterations and cost evaluations.
    pub iterations: u64,
    /// Cost function evaluations.
    pub evaluations: u64,
    /// argmin's termination reason of the Nelder-Mead search, as it words it (`"Solver
    /// converged"`, `"Maximum number of iterations reached"`), or `"not run"` without time
    /// constants.
    pub termination: String,
}

impl DynamicHysteresisModel {
    /// Checks lengths and ranges (a model read from a file).
    pub fn validate(&self) -> Result<(), FitError> {
        let bad = |field: &'static str, reason: String| FitError::InvalidSetting { field, reason };
        if !(self.input_scale > 0.0 && self.input_scale.is_finite()) {
            return Err(bad(
                "input_scale",
                format!("must be > 0, got {}", self.input_scale),
            ));
        }
        if !(self.dt_s > 0.0 && self.dt_s.is_finite()) {
            return Err(bad("dt_s", format!("must be > 0, got {}", self.dt_s)));
        }
        if self
            .time_constants_s
            .iter()
            .any(|t| !(*t > 0.0 && t.is_finite()))
        {
            return Err(bad("time_constants_s", "must be finite and > 0".into()));
        }
        for (what, a, b) in [
            ("play_weights", &self.play_weights, &self.play_thresholds),
            (
                "relaxation_weights",
                &self.relaxation_weights,
                &self.time_constants_s,
            ),
        ] {
            if a.len() != b.len() {
                return Err(FitError::LengthMismatch {
                    what,
                    expected: b.len(),
                    found: a.len(),
                });
            }
        }
        Ok(())
    }

    /// The poles `a_i = exp(-dt / tau_i)` of the relaxation states, all in `(0, 1)`.
    pub fn poles(&self) -> Vec<f64> {
        poles(self.dt_s, &self.time_constants_s)
    }

    /// Free-run output for one run's input, the slowest state's initial value estimated from
    /// the first `start_samples` of `measured` (least squares on the decay `a^k`); the rest of
    /// the run is simulated from the input alone.
    pub fn simulate_from(&self, input: &[f64], measured: &[f64]) -> Vec<f64> {
        let mut y = self.simulate(input);
        let m = self.start_samples.min(measured.len()).min(y.len());
        let theta: Vec<f64> = self.time_constants_s.iter().map(|t| t.ln()).collect();
        let a = slowest_pole(self.dt_s, &theta);
        if m == 0 || a == 0.0 {
            return y;
        }
        let (mut num, mut den, mut g) = (0.0, 0.0, 1.0);
        for k in 0..m {
            num += (measured[k] - y[k]) * g;
            den += g * g;
            g *= a;
        }
        let d = num / den;
        let mut g = 1.0;
        for v in y.iter_mut() {
            *v += d * g;
            g *= a;
        }
        y
    }

    /// Free-run output for one run's input (states start at rest).
    pub fn simulate(&self, input: &[f64]) -> Vec<f64> {
        let theta: Vec<f64> = self.time_constants_s.iter().map(|t| t.ln()).collect();
        let cols = Columns::new(
            input,
            self.input_scale,
            self.g.len() - 1,
            &self.play_thresholds,
        );
        let relax = relaxation(&cols.z, self.dt_s, &theta);
        let coef: Vec<f64> = self
            .g
            .iter()
            .chain(&self.play_weights)
            .chain(&self.relaxation_weights)
            .copied()
            .collect();
        (0..input.len())
            .map(|k| {
                cols.fixed
                    .iter()
                    .chain(&relax)
                    .zip(&coef)
                    .map(|(c, w)| c[k] * w)
                    .sum()
            })
            .collect()
    }
}

fn poles(dt: f64, taus: &[f64]) -> Vec<f64> {
    taus.iter().map(|t| (-dt / t).exp()).collect()
}

/// The columns that do not depend on the time constants: `z^m` and the plays.
struct Columns {
    z: Vec<f64>,
    fixed: Vec<Vec<f64>>,
}

impl Columns {
    fn new(input: &[f64], scale: f64, degree: usize, thresholds: &[f64]) -> Columns {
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
fn relaxation(z: &[f64], dt: f64, theta: &[f64]) -> Vec<Vec<f64>> {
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
fn design(runs: &[Columns], dt: f64, theta: &[f64], start: bool) -> Mat<f64> {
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
fn slowest_pole(dt: f64, theta: &[f64]) -> f64 {
    theta
        .iter()
        .map(|t| (-dt / t.exp()).exp())
        .fold(0.0, f64::max)
}

/// The variable-projection cost `||y - Phi(theta) c(theta)||^2`, evaluated by projection: the
/// columns that do not depend on `theta` (`g`, plays) are orthonormalised once; per `theta`
/// only the relaxation (and start) columns are orthogonalised against them and each other
/// (modified Gram-Schmidt, twice: "twice is enough", Giraud et al., Numer. Math. 101, 2005),
/// and the cost is `||y_perp||^2 - sum_i (q_i^T y_perp)^2`. The same minimum as the QR of the
/// whole design at a fraction of its cost; the final solution uses the QR ([`finish`]).
struct Projected<'a> {
    runs: &'a [Columns],
    start: bool,
    dt: f64,
    log_bounds: (f64, f64),
    basis: Vec<Vec<f64>>,
    y_perp: Vec<f64>,
    evaluations: std::cell::Cell<u64>,
}

/// Removes from `v` its components along the orthonormal `basis`, twice.
fn project_out(v: &mut [f64], basis: &[Vec<f64>]) {
    for _ in 0..2 {
        for q in basis {
            let d: f64 = q.iter().zip(v.iter()).map(|(a, b)| a * b).sum();
            v.iter_mut().zip(q).for_each(|(x, a)| *x -= d * a);
        }
    }
}

/// Appends to `basis` the orthonormalised `cols` that are not (numerically) in its span.
fn extend_basis(basis: &mut Vec<Vec<f64>>, cols: Vec<Vec<f64>>) {
    for mut c in cols {
        let before = c.iter().map(|v| v * v).sum::<f64>().sqrt();
        project_out(&mut c, basis);
        let after = c.iter().map(|v| v * v).sum::<f64>().sqrt();
        if after > 1e-10 * before && after > 0.0 {
            c.iter_mut().for_each(|v| *v /= after);
            basis.push(c);
        }
    }
}

/// The stacked columns of all runs that depend on `theta`: relaxation states, then (with
/// `start`) one decay column per run.
fn varying_columns(runs: &[Columns], dt: f64, theta: &[f64], start: bool) -> Vec<Vec<f64>> {
    let phi = design(runs, dt, theta, start);
    let nfixed = runs[0].fixed.len();
    (nfixed..phi.ncols())
        .map(|j| (0..phi.nrows()).map(|k| phi[(k, j)]).collect())
        .collect()
}

impl<'a> Projected<'a> {
    fn new(runs: &'a [Columns], y: &[f64], dt: f64, start: bool, log_bounds: (f64, f64)) -> Self {
        let fixed: Vec<Vec<f64>> = (0..runs[0].fixed.len())
            .map(|j| {
                runs.iter()
                    .flat_map(|r| r.fixed[j].iter().copied())
                    .collect()
            })
            .collect();
        let mut basis = Vec::new();
        extend_basis(&mut basis, fixed);
        let mut y_perp = y.to_vec();
        project_out(&mut y_perp, &basis);
        Projected {
            runs,
            start,
            dt,
            log_bounds,
            basis,
            y_perp,
            evaluations: std::cell::Cell::new(0),
        }
    }
}

impl CostFunction for Projected<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, theta: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        // Outside the bounds: the cost at the nearest bound, raised with the distance, so the
        // simplex turns back.
        self.evaluations.set(self.evaluations.get() + 1);
        let (lo, hi) = self.log_bounds;
        let clamped: Vec<f64> = theta.iter().map(|t| t.clamp(lo, hi)).collect();
        let excess: f64 = theta.iter().zip(&clamped).map(|(t, c)| (t - c).abs()).sum();
        let mut basis = self.basis.clone();
        let n0 = basis.len();
        extend_basis(
            &mut basis,
            varying_columns(self.runs, self.dt, &clamped, self.start),
        );
        let mut cost: f64 = self.y_perp.iter().map(|v| v * v).sum();
        for q in &basis[n0..] {
            let d: f64 = q.iter().zip(&self.y_perp).map(|(a, b)| a * b).sum();
            cost -= d * d;
        }
        Ok(cost.max(0.0) * (1.0 + 10.0 * excess))
    }
}

/// Fits the model to one or more runs sampled every `dt_s` (module docs).
pub fn fit_dynamic_hysteresis(
    runs: &[Run<'_>],
    dt_s: f64,
    settings: &DynamicSettings,
) -> Result<DynamicFit, FitError> {
    let s = settings;
    if runs.is_empty() {
        return Err(FitError::TooFewSamples {
            samples: 0,
            unknowns: 1,
        });
    }
    if !(dt_s > 0.0 && dt_s.is_finite()) {
        return Err(FitError::InvalidSetting {
            field: "dt_s",
            reason: format!("must be finite and > 0, got {dt_s}"),
        });
    }
    let taus0 = &s.initial_time_constants_s;
    if taus0
        .iter()
        .any(|t| !(*t >= 2.0 * dt_s && *t <= s.max_time_constant_s))
    {
        return Err(FitError::InvalidSetting {
            field: "initial_time_constants_s",
            reason: format!(
                "must lie in [2 dt, {}] s, got {taus0:?}",
                s.max_time_constant_s
            ),
        });
    }
    let unknowns = s.g_degree + 1 + s.plays + taus0.len() * 2;
    let mut offset = 0;
    for r in runs {
        check_series(r.input, r.output, 1)?;
        let bad = r.input.iter().chain(r.output).position(|v| !v.is_finite());
        if let Some(i) = bad {
            return Err(FitError::NonFinite {
                index: offset + i % r.input.len(),
            });
        }
        offset += r.input.len();
    }
    if offset < unknowns {
        return Err(FitError::TooFewSamples {
            samples: offset,
            unknowns,
        });
    }
    let all_inputs: Vec<f64> = runs.iter().flat_map(|r| r.input.iter().copied()).collect();
    let scale = all_inputs.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if scale == 0.0 {
        return Err(FitError::ZeroColumn { column: 1 });
    }
    let thresholds = spread_thresholds(&[1.0], s.plays, 1, 2 * (s.plays + 1));
    let cols: Vec<Columns> = runs
        .iter()
        .map(|r| Columns::new(r.input, scale, s.g_degree, &thresholds))
        .collect();
    let y: Vec<f64> = runs.iter().flat_map(|r| r.output.iter().copied()).collect();
    let start = s.start_samples > 0 && !taus0.is_empty();
    let log_bounds = ((2.0 * dt_s).ln(), s.max_time_constant_s.ln());
    let problem = Projected::new(&cols, &y, dt_s, start, log_bounds);
    let theta0: Vec<f64> = taus0.iter().map(|t| t.ln()).collect();
    let (theta, iterations, evaluations, termination) = if theta0.is_empty() {
        (theta0, 0, 0, "not run".to_string())
    } else {
        minimise(problem, theta0, s.max_iterations)?
    };
    let mut fit = finish(
        &cols,
        &y,
        dt_s,
        scale,
        &thresholds,
        &theta,
        start,
        (iterations, evaluations),
    )?;
    fit.termination = termination;
    fit.model.start_samples = if start { s.start_samples } else { 0 };
    Ok(fit)
}

/// Nelder-Mead over `theta` from a simplex of steps 0.7 (a factor of 2 in each time
/// constant).
fn minimise(
    problem: Projected<'_>,
    theta0: Vec<f64>,
    iterations: u64,
) -> Result<(Vec<f64>, u64, u64, String), FitError> {
    let mut simplex = vec![theta0.clone()];
    for i in 0..theta0.len() {
        let mut v = theta0.clone();
        v[i] += 0.7;
        simplex.push(v);
    }
    let fail = |e: argmin::core::Error| FitError::InvalidSetting {
        field: "nelder_mead",
        reason: e.to_string(),
    };
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-9)
        .map_err(fail)?;
    let res = Executor::new(problem, solver)
        .configure(|st| st.max_iters(iterations))
        .run()
        .map_err(fail)?;
    let evals = res
        .problem
        .problem
        .as_ref()
        .map_or(0, |p| p.evaluations.get());
    let st = res.state();
    let best = st
        .get_best_param()
        .cloned()
        .ok_or(FitError::NoConvergence {
            what: "Nelder-Mead on the time constants",
        })?;
    let termination = st
        .get_termination_reason()
        .map_or("undefined", |r| r.text())
        .to_string();
    Ok((best, st.get_iter(), evals, termination))
}

/// The linear solution at `theta`, the model, metrics and standard errors.
#[allow(clippy::too_many_arguments)]
fn finish(
    cols: &[Columns],
    y: &[f64],
    dt: f64,
    scale: f64,
    thresholds: &[f64],
    theta: &[f64],
    start: bool,
    (iterations, evaluations): (u64, u64),
) -> Result<DynamicFit, FitError> {
    let phi = design(cols, dt, theta, start);
    let ls = least_squares(phi.as_ref(), y, None, &LsSettings::default())?;
    let nfixed = cols[0].fixed.len();
    let degree = nfixed - thresholds.len() - 1;
    // Jacobian columns of the time constants: b_i dx_i/dtheta_i (central differences).
    let h = 1e-4;
    let mut jac = Mat::<f64>::zeros(y.len(), phi.ncols() + theta.len());
    for j in 0..phi.ncols() {
        for k in 0..y.len() {
            jac[(k, j)] = phi[(k, j)];
        }
    }
    for i in 0..theta.len() {
        let (mut up, mut down) = (theta.to_vec(), theta.to_vec());
        up[i] += h;
        down[i] -= h;
        let (pu, pd) = (design(cols, dt, &up, start), design(cols, dt, &down, start));
        for k in 0..y.len() {
            jac[(k, phi.ncols() + i)] = (0..phi.ncols())
                .map(|j| ls.theta[j] * (pu[(k, j)] - pd[(k, j)]) / (2.0 * h))
                .sum();
        }
    }
    let se = least_squares(jac.as_ref(), &ls.residuals, None, &LsSettings::default())
        .map(|r| r.std_errors)
        .unwrap_or_else(|_| vec![f64::NAN; jac.ncols()]);
    let taus: Vec<f64> = theta.iter().map(|t| t.exp()).collect();
    let c = &ls.theta;
    let model = DynamicHysteresisModel {
        input_scale: scale,
        g: c[..=degree].to_vec(),
        play_thresholds: thresholds.to_vec(),
        play_weights: c[degree + 1..nfixed].to_vec(),
        time_constants_s: taus.clone(),
        relaxation_weights: c[nfixed..nfixed + theta.len()].to_vec(),
        dt_s: dt,
        start_samples: 0,
    };
    let mut names: Vec<String> = (0..=degree).map(|m| format!("g_{m}")).collect();
    names.extend((0..thresholds.len()).map(|j| format!("w_{}", j + 1)));
    names.extend((0..taus.len()).map(|i| format!("b_{}", i + 1)));
    names.extend(
        (nfixed + taus.len()..c.len())
            .map(|r| format!("start_run_{}", r - nfixed - taus.len() + 1)),
    );
    names.extend((0..taus.len()).map(|i| format!("tau_{}_s", i + 1)));
    let mut coefficients = c.clone();
    coefficients.extend(&taus);
    let mut std_errors = se[..c.len()].to_vec();
    std_errors.extend(taus.iter().zip(&se[c.len()..]).map(|(t, s)| t * s));
    let metrics = FitMetrics::compute(y, &ls.fitted)?;
    Ok(DynamicFit {
        model,
        names,
        coefficients,
        std_errors,
        metrics,
        residuals: ls.residuals,
        condition: ls.condition,
        iterations,
        evaluations,
        termination: String::new(),
    })
}
