//! The exported controller at run time: the cascade rebuilt from a [`Configuration`] (no
//! synthesis) as the same [`Controller`] trait object `pamkit sim` closes its loop with, fed
//! with the configuration's reference sampled at each step's `t_s`, so that a loop written
//! in C (through `ffi/`) runs the same arithmetic as `pamkit sim`.
//!
//! Measurement `x_m, v_mps, p_l_pa, p_r_pa` (SI, as the cascade and the plant's state hold
//! them: converting the pressures to bar and back would not be exact); input `u_l_v, u_r_v`.

use crate::cascade::linear_axis_cascade::LinearAxisCascade;
use crate::cascade::reference::Reference;
use crate::control::controller::{Controller, StepStatus};
use crate::control::inner_pressure_loops::InnerPressureLoops;
use crate::error::Error;
use crate::export::controller_file::{Configuration, ControllerFile};
use pamkit_flatness::{Jet, JET_LEN};

/// Names of the measurement entries, in order (units in the names).
pub const MEASUREMENT_NAMES: [&str; 4] = ["x_m", "v_mps", "p_l_pa", "p_r_pa"];
/// Names of the input entries, in order.
pub const INPUT_NAMES: [&str; 2] = ["u_l_v", "u_r_v"];
/// Names of the reference entries of [`ExportedController::reference`].
pub const REFERENCE_NAMES: [&str; 2] = ["x_ref_m", "p_mean_ref_pa"];

/// What one step did, most severe first when several apply.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportStatus {
    /// The cascade ran normally.
    Ok,
    /// The outer solver fell back (the shifted previous plan applied).
    Fallback,
    /// This step's outer solve took longer than the outer sample time (its result was still
    /// applied; on a real-time target the caller decides what a miss means).
    DeadlineMissed,
    /// The measurement was not finite: the valves were set to neutral, the sample counted.
    InvalidMeasurement,
}

/// The cascade of an exported configuration (see the module docs).
pub struct ExportedController {
    controller: Box<dyn Controller>,
    reference: Reference,
    jets: [Jet; 2],
    started: bool,
    budget_us: f64,
    signals: Vec<f64>,
    solve_us: Option<usize>,
    sample_time_s: f64,
    duration_s: f64,
}

impl ExportedController {
    /// Builds the controller from the JSON text of an exported file.
    pub fn from_json(text: &str) -> Result<ExportedController, Error> {
        ExportedController::new(&ControllerFile::from_json(text)?)
    }

    /// Builds the controller from a validated configuration (no synthesis).
    pub fn new(c: &Configuration) -> Result<ExportedController, Error> {
        let inner = InnerPressureLoops::with_tables(&c.params, c.tables.clone())?;
        let cascade = LinearAxisCascade::with_inner_loops(
            c.controller,
            &c.params,
            c.settings.clone(),
            &c.reference,
            c.options.sample_time_s,
            inner,
        )?;
        let names = cascade.signal_names();
        Ok(ExportedController {
            signals: vec![0.0; names.len()],
            solve_us: names.iter().position(|n| *n == "outer_solve_us"),
            controller: Box::new(cascade),
            reference: c.reference.clone(),
            jets: [[0.0; JET_LEN]; 2],
            started: false,
            budget_us: c.settings.outer_sample_time_s * 1e6,
            sample_time_s: c.options.sample_time_s,
            duration_s: c.options.duration_s,
        })
    }

    /// Starts a run at `t_s` from `measurement` (clears the observer, the filters and the
    /// outer plan). Without it, the first step with a finite measurement does it.
    pub fn reset(&mut self, t_s: f64, measurement: &[f64; 4]) {
        self.controller.reset(t_s, measurement);
        self.started = true;
    }

    /// One sample at `t_s`: writes the valve commands into `input`. Allocates nothing.
    pub fn step(&mut self, t_s: f64, measurement: &[f64; 4], input: &mut [f64; 2]) -> ExportStatus {
        let finite = measurement.iter().all(|v| v.is_finite()) && t_s.is_finite();
        if finite && !self.started {
            self.reset(t_s, measurement);
        }
        self.reference.sample_si(t_s, &mut self.jets);
        let status = self.controller.step(t_s, &self.jets, measurement, input);
        self.controller.signals(&mut self.signals);
        let late = self
            .solve_us
            .is_some_and(|k| self.signals[k] > self.budget_us);
        match (finite, status, late) {
            (false, _, _) => ExportStatus::InvalidMeasurement,
            (_, StepStatus::Failed, _) => ExportStatus::Fallback,
            (_, _, true) => ExportStatus::DeadlineMissed,
            _ => ExportStatus::Ok,
        }
    }

    /// The reference at `t_s`: position, m, and mean pressure, Pa ([`REFERENCE_NAMES`]).
    pub fn reference(&mut self, t_s: f64) -> [f64; 2] {
        self.reference.sample_si(t_s, &mut self.jets);
        [self.jets[0][0], self.jets[1][0]]
    }

    /// The sample time the controller was built for, s.
    pub fn sample_time_s(&self) -> f64 {
        self.sample_time_s
    }

    /// The exported scenario's duration, s.
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    /// The controller's name.
    pub fn name(&self) -> &str {
        self.controller.name()
    }
}
