//! The full control structure of seed 001 on the linear axis, composed from its pieces:
//!
//! ```text
//!   reference ──> flatness feedforward (p_iff, p_iff')            crate::control::drive_inverse
//!       │                     │
//!       └──> NMPC outer loop ─┼─> p_id (+ observer compensation)  pamkit_nmpc, linear_axis_nmpc
//!            every 5 ms       │        │                          disturbance_observer
//!                             v        v
//!            HJB inner pressure loops + eq. 16 feedforward        inner_pressure_loops
//!            every 1 ms ──> inverse valve characteristic ──> valve ──> plant
//! ```
//!
//! - **Outer loop** (section 5.1, every `outer_sample_time_s`): the NMPC of position and mean
//!   pressure (Newton-Raphson, or the constrained Gauss-Newton QP with the back end its settings
//!   name, dense box by default)
//!   from the measured carriage state to the reference at the end of its horizon, its tail
//!   input from the inverse model (eq. 47). Its first input is the pair of desired pressures.
//! - **Flatness feedforward** (section 3.2): the inverse dynamics along the reference give
//!   the pressures `p_iff(t)` and their rates. Between outer samples the desired pressure
//!   follows the feedforward's shape, `p_id(t) = p_i,NMPC + p_iff(t) - p_iff(t_k)`, with rate
//!   `p_id' = p_iff'(t)`: the inner loops see a smooth reference instead of a 5 ms staircase.
//! - **Disturbance observer** (section 5.2, every inner sample): its estimate is compensated
//!   by a pressure difference added after the NMPC ("after an appropriate input
//!   transformation"), [`crate::control::disturbance_observer::pressure_compensation`].
//! - **Velocity filter** (every inner sample): the measured velocity through the model-based
//!   filter of [`crate::control::velocity_filter`] before the NMPC and the inner loops see it
//!   (the observer works on the measurement itself, as the seed's reduced-order design does).
//! - **Pressure estimate** (every inner sample, not in the seed): the measured pressures
//!   through the model-based estimator of [`crate::control::pressure_estimator`] (the pressure
//!   equation driven by the commanded valve flow, corrected at 80 rad/s); the inner loops, the
//!   observer and the velocity filter see the estimate, so the sensors' noise does not reach
//!   the valves through the stiff inner laws.
//! - **Inner loops** (section 3, every inner sample): eq. 16 with the synthesised HJB tables and
//!   the inverse valve characteristic at the (estimated) pressures. Their weight is a pressure
//!   tolerance of 0.5 bar instead of the seed's Bryson 0.1 bar
//!   ([`DEFAULT_INNER_TOLERANCE_BAR`] says why); `nmpc-hjb-stiff` keeps the seed's tuning on
//!   the raw measurements.
//!
//! The ablations of `pamkit compare --scenario seed001-mismatch` switch pieces off: without the
//! observer the compensation is zero; without feedforward the desired pressures are the NMPC's
//! held over the outer sample with zero rate, and eq. 16 has no `u_FF` term; `linear` replaces
//! the degree-3 tables by degree-1 ones (the LQR of the same expansion); `qp` replaces the
//! Newton solver.
//!
//! Measurement `(x_s, x_s', p_l, p_r)` (SI); input: the two valve commands, V.

use crate::cascade::closed_loop::{Controller, StepStatus};
use crate::cascade::reference::Reference;
use crate::control::disturbance_observer::{
    pressure_compensation, DisturbanceObserver, DEFAULT_OBSERVER_GAIN,
};
use crate::control::drive_inverse::DriveInverse;
use crate::control::inner_pressure_loops::{InnerPressureLoops, DEFAULT_TABLE_GRID};
use crate::control::linear_axis_nmpc::{
    linear_axis_nmpc, linear_axis_qp_nmpc, outer_loop_qp_settings, outer_loop_settings,
    outer_target, pressure_bounds, LinearAxisNmpc, LinearAxisQpNmpc, OUTER_SAMPLE_TIME_S,
};
use crate::control::pressure_estimator::{PressureEstimator, DEFAULT_ESTIMATOR_BANDWIDTH_RADPS};
use crate::control::pressure_loop::PressureLoopSettings;
use crate::control::velocity_filter::{VelocityFilter, DEFAULT_VELOCITY_GAIN};
use crate::error::{require_positive, Error};
use crate::plant::linear_axis::LinearAxisParams;
use nalgebra::SVector;
use pamkit_flatness::{first_infeasible, Jet, JET_LEN};
use pamkit_nmpc::{QpBackendKind, Status};
use std::time::Instant;

/// The outer loop's solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OuterVariant {
    /// Newton-Raphson NMPC, bounds by penalty (seed 001 section 4).
    Newton,
    /// Constrained Gauss-Newton QP NMPC, hard pressure bounds, the back end
    /// [`CascadeSettings::qp_backend`].
    Qp,
}

/// What the cascade is made of (defaults: the full structure of seed 001).
#[derive(Clone, Debug, PartialEq)]
pub struct CascadeSettings {
    /// Outer-loop sample time, s: 5 ms (seed 001 section 6).
    pub outer_sample_time_s: f64,
    /// Prediction horizon, outer samples: 15 (seed 001 section 6).
    pub horizon: usize,
    /// The outer solver: Newton-Raphson (seed 001).
    pub solver: OuterVariant,
    /// The QP back end of [`OuterVariant::Qp`]: the dense box active set (the pressure box is
    /// the only constraint, and at `M = 15` it is as fast as the Riccati one; `riccati` grows
    /// linearly with a longer horizon, see docs/nmpc-sparse.md).
    pub qp_backend: QpBackendKind,
    /// Disturbance observer and its compensation on (seed 001 section 5.2).
    pub observer: bool,
    /// Observer gain, 1/s ([`DEFAULT_OBSERVER_GAIN`]).
    pub observer_gain: f64,
    /// Flatness feedforward in the inner loops on (seed 001 section 3.2, eq. 16).
    pub feedforward: bool,
    /// Degree of the inner HJB laws: 3 (seed 001 section 3.1).
    pub inner_degree: u32,
    /// Pressure error worth a fully open valve in the inner laws' cost, bar
    /// ([`DEFAULT_INNER_TOLERANCE_BAR`]; seed 001's Bryson value of 0.1 bar in `nmpc-hjb-stiff`).
    pub pressure_tolerance_bar: f64,
    /// Bandwidth of the model-based pressure estimate the inner loops, the observer and the
    /// velocity filter use instead of the measured pressures, rad/s
    /// ([`DEFAULT_ESTIMATOR_BANDWIDTH_RADPS`]); `None`: the measurements themselves.
    pub pressure_estimator_bandwidth_radps: Option<f64>,
    /// The disturbance observer reads the filtered velocity instead of the measured one: its
    /// estimate contains `l m_s v`, so 3 mm/s of velocity noise is 4.5 N of estimate noise at
    /// the default gain, passed to the valves through the compensation; the filtered velocity
    /// carries a third of it and lags by the filter's 5 ms, a quarter of the observer's
    /// 20 ms time constant. On (`nmpc-hjb-stiff`: off, as the seed).
    pub observer_on_filtered_velocity: bool,
}

/// Default inner-loop tolerance, bar: 0.5. At seed 001's Bryson value of 0.1 bar the law's
/// gain is about 140 V/bar on the default rig, and with the valve's flow gain (about 5 bar/s
/// per volt in the 4 bar muscle) that closes the pressure loop near 700 rad/s: 0.7 rad per
/// 1 ms sample, beyond what a 1 ms loop with a 1.6 ms spool lag carries, and 1 kPa of sensor
/// noise becomes 1.4 V on the valve. The gain falls with the tolerance (a scalar LQR's gain is
/// `sqrt(q / r)`, `q = 1 / tol^2`): 0.5 bar gives about 28 V/bar, a loop near 140 rad/s, a
/// decade below the 1 ms Nyquist rate and ten times faster than the outer loop. The sweep of
/// `examples/effort_tradeoff.rs` shows the trade against tracking.
pub const DEFAULT_INNER_TOLERANCE_BAR: f64 = 0.5;

impl Default for CascadeSettings {
    fn default() -> Self {
        CascadeSettings {
            outer_sample_time_s: OUTER_SAMPLE_TIME_S,
            horizon: 15,
            solver: OuterVariant::Newton,
            qp_backend: QpBackendKind::Box,
            observer: true,
            observer_gain: DEFAULT_OBSERVER_GAIN,
            feedforward: true,
            inner_degree: 3,
            pressure_tolerance_bar: DEFAULT_INNER_TOLERANCE_BAR,
            pressure_estimator_bandwidth_radps: Some(DEFAULT_ESTIMATOR_BANDWIDTH_RADPS),
            observer_on_filtered_velocity: true,
        }
    }
}

/// The inner pressure-loop synthesis settings of a cascade: the seed's defaults with the
/// cascade's degree and pressure tolerance.
pub fn inner_loop_settings(settings: &CascadeSettings) -> PressureLoopSettings {
    PressureLoopSettings {
        degree: settings.inner_degree,
        pressure_tolerance_bar: settings.pressure_tolerance_bar,
        ..PressureLoopSettings::default()
    }
}

/// The controller names of the cascade and its ablations, with their settings.
pub const CASCADE_NAMES: [&str; 6] = [
    "nmpc-hjb",
    "nmpc-hjb-no-observer",
    "nmpc-hjb-no-feedforward",
    "nmpc-hjb-linear",
    "nmpc-qp-hjb",
    "nmpc-hjb-stiff",
];

/// The settings of the cascade named `name` (one of [`CASCADE_NAMES`]).
pub fn cascade_settings(name: &str) -> Option<CascadeSettings> {
    let full = CascadeSettings::default();
    Some(match name {
        "nmpc-hjb" => full,
        "nmpc-hjb-no-observer" => CascadeSettings {
            observer: false,
            ..full
        },
        "nmpc-hjb-no-feedforward" => CascadeSettings {
            feedforward: false,
            ..full
        },
        "nmpc-hjb-linear" => CascadeSettings {
            inner_degree: 1,
            ..full
        },
        "nmpc-qp-hjb" => CascadeSettings {
            solver: OuterVariant::Qp,
            ..full
        },
        // Seed 001's inner tuning on the raw measurements (the cascade before issue 16).
        "nmpc-hjb-stiff" => CascadeSettings {
            pressure_tolerance_bar: 0.1,
            pressure_estimator_bandwidth_radps: None,
            observer_on_filtered_velocity: false,
            ..full
        },
        _ => return None,
    })
}

/// Internal signals of the cascade written to the log, in this order.
pub const CASCADE_SIGNALS: [&str; 15] = [
    "p_l_d_bar",
    "p_r_d_bar",
    "p_l_nmpc_bar",
    "p_r_nmpc_bar",
    "d_hat_n",
    "dp_comp_bar",
    "u_ff_l_w",
    "u_ff_r_w",
    "outer_solve_us",
    "outer_status",
    "v_filt_mps",
    "u_fb_l_w",
    "u_fb_r_w",
    "p_l_hat_bar",
    "p_r_hat_bar",
];

/// Per-solve records of the outer loop.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OuterRecord {
    /// Wall time of every outer solve, us.
    pub solve_us: Vec<f64>,
    /// Solves that fell back (the shifted previous solution applied).
    pub failures: u64,
    /// Inner samples whose measurement was not finite (valves held closed).
    pub bad_measurements: u64,
}

enum Outer {
    Newton,
    Qp(Box<LinearAxisQpNmpc>),
}

/// The cascade (see the module docs).
pub struct LinearAxisCascade {
    name: &'static str,
    settings: CascadeSettings,
    reference: Reference,
    nmpc: LinearAxisNmpc,
    outer: Outer,
    inverse: DriveInverse,
    inner: InnerPressureLoops,
    observer: DisturbanceObserver,
    velocity: VelocityFilter,
    pressures: Option<PressureEstimator>,
    bounds: (f64, f64),
    ratio: u64,
    samples: u64,
    p_nmpc: [f64; 2],
    p_ff_at_outer: [f64; 2],
    last_ff: ([f64; 2], [f64; 2]),
    preview: Vec<Jet>,
    signals: [f64; CASCADE_SIGNALS.len()],
    record: OuterRecord,
    forced_failure: bool,
    forced_overrun: bool,
}

impl LinearAxisCascade {
    /// Builds the cascade `name` with `settings` on the nominal model `params` for `reference`
    /// (position `x_m` and mean pressure), with inner samples of `inner_sample_time_s`
    /// (the outer sample time must be a whole multiple of it). Synthesises the inner tables.
    pub fn new(
        name: &'static str,
        params: &LinearAxisParams,
        settings: CascadeSettings,
        reference: &Reference,
        inner_sample_time_s: f64,
    ) -> Result<LinearAxisCascade, Error> {
        let inner = InnerPressureLoops::synthesise(
            params,
            &inner_loop_settings(&settings),
            DEFAULT_TABLE_GRID,
        )?;
        Self::with_inner_loops(
            name,
            params,
            settings,
            reference,
            inner_sample_time_s,
            inner,
        )
    }

    /// As [`LinearAxisCascade::new`], with already synthesised inner loops (e.g. the tables of
    /// an exported configuration, `crate::export`): nothing is synthesised.
    pub fn with_inner_loops(
        name: &'static str,
        params: &LinearAxisParams,
        settings: CascadeSettings,
        reference: &Reference,
        inner_sample_time_s: f64,
        inner: InnerPressureLoops,
    ) -> Result<LinearAxisCascade, Error> {
        require_positive("sample_time_s", inner_sample_time_s)?;
        require_positive("outer_sample_time_s", settings.outer_sample_time_s)?;
        let ratio = (settings.outer_sample_time_s / inner_sample_time_s).round();
        if ratio < 1.0
            || (ratio * inner_sample_time_s - settings.outer_sample_time_s).abs()
                > 1e-9 * settings.outer_sample_time_s
        {
            return Err(Error::invalid(
                "outer_sample_time_s",
                format!(
                    "{} s must be a whole multiple of the inner sample time {inner_sample_time_s} s",
                    settings.outer_sample_time_s
                ),
            ));
        }
        if reference.columns().len() != 2 {
            return Err(Error::invalid(
                "reference",
                "the cascade needs the flat outputs x_m and p_mean_bar",
            ));
        }
        let mut start = [[0.0; JET_LEN]; 2];
        reference.sample_si(0.0, &mut start);
        let (x0, p0) = (start[0][0], start[1][0]);
        let nmpc_settings = outer_loop_settings(params, settings.horizon);
        let mut nmpc = linear_axis_nmpc(params, nmpc_settings.clone(), x0, p0)?;
        nmpc.model_mut().step_s = settings.outer_sample_time_s;
        let outer = match settings.solver {
            OuterVariant::Newton => Outer::Newton,
            OuterVariant::Qp => {
                let qp = outer_loop_qp_settings(settings.qp_backend);
                let mut q = linear_axis_qp_nmpc(params, nmpc_settings, qp, x0, p0)?;
                q.model_mut().step_s = settings.outer_sample_time_s;
                Outer::Qp(Box::new(q))
            }
        };
        let pressures = settings
            .pressure_estimator_bandwidth_radps
            .map(|w| PressureEstimator::new(params, w, inner_sample_time_s))
            .transpose()?;
        let observer =
            DisturbanceObserver::new(params, settings.observer_gain, inner_sample_time_s)?;
        let mut inverse = DriveInverse::linear_axis(params)?;
        let times = (0..=(reference.end_s() / inner_sample_time_s).ceil() as u64)
            .map(|k| k as f64 * inner_sample_time_s);
        if let Some((t_s, e)) =
            first_infeasible(&mut inverse, |t, y| reference.sample_si(t, y), times)
        {
            return Err(Error::Infeasible {
                t_s,
                detail: e.to_string(),
            });
        }
        let p_start = nmpc.sequence()[0];
        Ok(LinearAxisCascade {
            name,
            reference: reference.clone(),
            nmpc,
            outer,
            inverse,
            inner,
            observer,
            velocity: VelocityFilter::new(
                DEFAULT_VELOCITY_GAIN,
                inner_sample_time_s,
                params.carriage_mass_kg,
                params.friction.viscous,
            )?,
            pressures,
            bounds: pressure_bounds(params),
            ratio: ratio as u64,
            samples: 0,
            p_nmpc: [p_start[0], p_start[1]],
            p_ff_at_outer: [p0; 2],
            last_ff: ([p0; 2], [0.0; 2]),
            preview: vec![[0.0; JET_LEN]; 2],
            signals: [0.0; CASCADE_SIGNALS.len()],
            record: OuterRecord::default(),
            forced_failure: false,
            forced_overrun: false,
            settings,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &CascadeSettings {
        &self.settings
    }

    /// The outer loop's per-solve record.
    pub fn record(&self) -> &OuterRecord {
        &self.record
    }

    /// The feedforward pressures and rates at the reference jets `y` (the last feasible ones,
    /// with zero rate, where the inverse reports the reference infeasible).
    fn feedforward(&mut self, y: &[Jet]) -> ([f64; 2], [f64; 2]) {
        match self.inverse.evaluate(&[y[0], y[1]]) {
            Ok(ff) => {
                self.last_ff = (ff.pressures_pa, ff.pressure_rates_pa_per_s);
                self.last_ff
            }
            Err(_) => (self.last_ff.0, [0.0; 2]),
        }
    }

    /// One outer sample at `t_s` from the measured state `x`; returns the solve's status and
    /// whether the desired pressures were replaced. A fallback status still comes with an input
    /// to apply (the shifted previous solution), which is applied; only a non-finite input
    /// keeps the previous pressures.
    fn outer_step(&mut self, t_s: f64, x: &SVector<f64, 2>, p_mean_now: f64) -> (Status, bool) {
        let ts = self.settings.outer_sample_time_s;
        let horizon_s = self.settings.horizon as f64 * ts;
        self.reference.sample_si(t_s + horizon_s, &mut self.preview);
        let end = (
            self.preview[0][0],
            self.preview[0][1],
            self.preview[0][2],
            self.preview[1][0],
        );
        let now = [p_mean_now];
        let target = outer_target(&self.nmpc, end, &now, self.bounds);
        // A forced failure hands the solver a non-finite state: its own fallback runs.
        let x = if self.forced_failure {
            SVector::from([f64::NAN; 2])
        } else {
            *x
        };
        let x = &x;
        // What the previous solve planned for this sample (its shifted sequence).
        let planned = match &self.outer {
            Outer::Newton => self.nmpc.sequence()[0],
            Outer::Qp(q) => q.sequence()[0],
        };
        let clock = Instant::now();
        let solved = match &mut self.outer {
            Outer::Newton => self.nmpc.solve(x, &target),
            Outer::Qp(q) => q.solve(x, &target),
        };
        let us = clock.elapsed().as_secs_f64() * 1e6;
        if self.record.solve_us.len() < self.record.solve_us.capacity() {
            self.record.solve_us.push(us);
        }
        self.signals[8] = us;
        if self.forced_overrun {
            // The result came too late for this sample: the planned input is applied, as a
            // real-time guard would, and the solve counts as failed (its sequence still
            // serves the next sample).
            self.record.failures += 1;
            self.p_nmpc = [planned[0], planned[1]];
            return (Status::TimeLimit, true);
        }
        match solved {
            Ok((u, info)) => {
                let finite = u.iter().all(|v| v.is_finite());
                if info.status.is_fallback() || !finite {
                    self.record.failures += 1;
                }
                if finite {
                    self.p_nmpc = [u[0], u[1]];
                }
                (info.status, finite)
            }
            Err(_) => {
                self.record.failures += 1;
                (Status::NonFinite, false)
            }
        }
    }

    /// Reserves the per-solve record for a run of `inner_samples` samples (setup, so that
    /// the per-sample path does not allocate).
    pub fn reserve(&mut self, inner_samples: u64) {
        let solves = (inner_samples / self.ratio + 1) as usize;
        self.record.solve_us = Vec::with_capacity(solves);
    }
}

/// The `outer_status` logged in inner samples without an outer solve.
pub const NO_SOLVE: f64 = -1.0;

/// A numeric code of a status for the log (its position in the documented list).
fn status_code(status: Status) -> f64 {
    Status::ALL
        .iter()
        .position(|s| *s == status)
        .map_or(f64::NAN, |i| i as f64)
}

impl Controller for LinearAxisCascade {
    fn name(&self) -> &str {
        self.name
    }

    fn reset(&mut self, _t_s: f64, measurement: &[f64]) {
        self.samples = 0;
        let capacity = self.record.solve_us.capacity();
        self.record = OuterRecord {
            solve_us: Vec::with_capacity(capacity),
            ..OuterRecord::default()
        };
        self.reference.sample_si(0.0, &mut self.preview);
        let (x0, p0) = (self.preview[0][0], self.preview[1][0]);
        let dynamics = &self.nmpc.model().dynamics.model;
        let u0 = dynamics.inverse_pressures(x0, 0.0, 0.0, p0, 0.0, self.bounds);
        self.nmpc.reset(u0);
        if let Outer::Qp(q) = &mut self.outer {
            q.reset(u0);
        }
        self.p_nmpc = [u0[0], u0[1]];
        self.p_ff_at_outer = [p0; 2];
        self.last_ff = ([p0; 2], [0.0; 2]);
        let v0 = measurement.get(1).copied().unwrap_or(0.0);
        if let (Some(e), [_, _, p_l, p_r, ..]) = (&mut self.pressures, measurement) {
            e.reset([*p_l, *p_r]);
        }
        self.observer.reset(0.0, v0);
        self.velocity.reset(v0);
    }

    fn step(&mut self, t_s: f64, reference: &[Jet], m: &[f64], u: &mut [f64]) -> StepStatus {
        let neutral = self.inverse.drive().valve.params().neutral_v;
        if m.len() < 4 || !m[..4].iter().all(|v| v.is_finite()) {
            // The sample still counts, so the outer loop stays on its 5 ms grid; the log shows
            // no solve for it.
            self.samples += 1;
            self.record.bad_measurements += 1;
            self.signals[8] = 0.0;
            self.signals[9] = NO_SOLVE;
            u[..2].fill(neutral);
            return StepStatus::Failed;
        }
        let (x, v_measured) = (m[0], m[1]);
        let p = match &mut self.pressures {
            Some(e) => e.correct([m[2], m[3]]),
            None => [m[2], m[3]],
        };
        // The observer works on the measured velocity (the seed's reduced-order design) or,
        // noise-robust, on the filtered one, corrected first.
        let v_filtered = self.velocity.correct(v_measured);
        let v_observer = if self.settings.observer_on_filtered_velocity {
            v_filtered
        } else {
            v_measured
        };
        let estimate = if self.settings.observer {
            self.observer
                .update(x, v_observer, p[0], p[1])
                .unwrap_or(0.0)
        } else {
            0.0
        };
        let mechanics = self.observer.mechanics();
        self.velocity.predict(mechanics, x, p, estimate);
        let v = v_filtered;
        let (p_ff, p_ff_rate) = self.feedforward(reference);
        let mut status = StepStatus::Ok;
        if self.samples.is_multiple_of(self.ratio) {
            let (outcome, replaced) = self.outer_step(t_s, &SVector::from([x, v]), reference[1][0]);
            if outcome.is_fallback() {
                status = StepStatus::Failed;
            }
            self.signals[9] = status_code(outcome);
            if replaced {
                // Anchored at the sample's start: the desired pressure leads the NMPC's held
                // input by half the interval's feedforward change, which makes up for the
                // inner loops' lag (anchored at the middle instead, seed001-mismatch's moving
                // error rose from 0.338 to 0.360 mm and seed001's from 0.218 to 0.240 mm).
                self.p_ff_at_outer = p_ff;
            }
        } else {
            // No solve in this inner sample: no time, no status.
            self.signals[8] = 0.0;
            self.signals[9] = NO_SOLVE;
        }
        self.samples += 1;
        let (mut p_d, rate) = if self.settings.feedforward {
            (
                [0, 1].map(|i| self.p_nmpc[i] + p_ff[i] - self.p_ff_at_outer[i]),
                p_ff_rate,
            )
        } else {
            (self.p_nmpc, [0.0; 2])
        };
        let dp = pressure_compensation(self.observer.mechanics(), estimate, x, p_d);
        p_d[0] = (p_d[0] + dp).clamp(self.bounds.0, self.bounds.1);
        p_d[1] = (p_d[1] - dp).clamp(self.bounds.0, self.bounds.1);
        let c = self
            .inner
            .command(x, v, p, p_d, rate, self.settings.feedforward);
        u[..2].copy_from_slice(&c.valve_v);
        if let Some(e) = &mut self.pressures {
            e.predict(x, v, c.valve_v);
        }
        let s = &mut self.signals;
        s[0] = p_d[0] * 1e-5;
        s[1] = p_d[1] * 1e-5;
        s[2] = self.p_nmpc[0] * 1e-5;
        s[3] = self.p_nmpc[1] * 1e-5;
        s[4] = estimate;
        s[5] = dp * 1e-5;
        s[6] = c.feedforward_w[0];
        s[7] = c.feedforward_w[1];
        s[10] = v;
        s[11] = c.feedback_w[0];
        s[12] = c.feedback_w[1];
        s[13] = p[0] * 1e-5;
        s[14] = p[1] * 1e-5;
        status
    }

    fn signal_names(&self) -> &[&'static str] {
        &CASCADE_SIGNALS
    }

    fn signals(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.signals);
    }

    fn force_outer_failure(&mut self, on: bool) {
        self.forced_failure = on;
    }

    fn force_outer_overrun(&mut self, on: bool) {
        self.forced_overrun = on;
    }

    fn outer_solves(&self) -> Option<(&[f64], f64, u64)> {
        Some((
            &self.record.solve_us,
            self.settings.outer_sample_time_s * 1e6,
            self.record.failures,
        ))
    }
}
