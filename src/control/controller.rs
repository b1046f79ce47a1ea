//! The sampled feedback law every closed loop of pamkit runs: the [`Controller`] trait (the
//! seeds' classical controllers, the NMPC cascades, the C ABI's wrapped controllers), its
//! [`StepStatus`], and the memoryless [`StatelessLaw`]s that are controllers by a blanket
//! implementation.

use crate::error::Error;
use crate::plant::ikerlan_arm_circuit::ValveCircuit;
use pamkit_flatness::Jet;

/// What one controller step did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepStatus {
    /// The law was evaluated; `u` holds it.
    Ok,
    /// The law could not be evaluated (e.g. a non-finite measurement); `u` holds a fallback.
    Failed,
}

/// A sampled feedback law. `reset` may allocate; `step` must not (it runs every sample).
pub trait Controller {
    /// The controller's name (as on the command line).
    fn name(&self) -> &str;
    /// Prepares a run that starts at `t_s` from the measured state `measurement` (clears
    /// integrators and filters).
    fn reset(&mut self, t_s: f64, measurement: &[f64]);
    /// One sample at `t_s`: `reference` holds one jet per flat output (SI), `measurement` the
    /// rig's state (SI); writes the rig's inputs into `u`.
    fn step(
        &mut self,
        t_s: f64,
        reference: &[Jet],
        measurement: &[f64],
        u: &mut [f64],
    ) -> StepStatus;
    /// Names of the internal signals the controller reports for the log (units in the
    /// names); none by default.
    fn signal_names(&self) -> &[&'static str] {
        &[]
    }
    /// Writes the internal signals of the last step, in the order of
    /// [`Controller::signal_names`]. Allocates nothing.
    fn signals(&self, _out: &mut [f64]) {}
    /// For a multi-rate controller with an outer solver: the wall time of every outer solve
    /// (us), its budget (us) and its failures, which then replace the per-step timing in the
    /// summary. `None` by default.
    fn outer_solves(&self) -> Option<(&[f64], f64, u64)> {
        None
    }
    /// Fault injection (`crate::cascade::faults`): while `on`, every outer solve of a
    /// multi-rate controller fails, so that its fallback runs. Ignored by default.
    fn force_outer_failure(&mut self, _on: bool) {}
    /// Fault injection: while `on`, every outer solve of a multi-rate controller overruns its
    /// budget, so that its late result is discarded and the previously planned input applied.
    /// Ignored by default.
    fn force_outer_overrun(&mut self, _on: bool) {}
    /// The valve circuit the controller drives on a rig that offers a choice (the Ikerlan
    /// arm: one 5/3 valve for both muscles, input `du`, or one valve per muscle, inputs
    /// `(u_1, u_2)`); the closed loop builds the plant for it. One valve by default.
    fn valve_circuit(&self) -> ValveCircuit {
        ValveCircuit::Single
    }
    /// An error that ends the run after the step that met it (a solver that cannot go on,
    /// e.g. a target it rejects): the engine stops there and reports it. `None` by default.
    fn take_error(&mut self) -> Option<Error> {
        None
    }
}

/// A controller step as a closure: time, reference jets, measurement, input slots.
pub type ControllerStep<'a> = dyn FnMut(f64, &[Jet], &[f64], &mut [f64]) + 'a;

/// A closure as a [`Controller`] (`closure`; every step succeeds, reset does nothing): an
/// open-loop input signal, or a law written in place.
pub struct StepFn<'s, 'a>(pub &'s mut ControllerStep<'a>);

impl Controller for StepFn<'_, '_> {
    fn name(&self) -> &str {
        "closure"
    }
    fn reset(&mut self, _t_s: f64, _measurement: &[f64]) {}
    fn step(&mut self, t: f64, r: &[Jet], m: &[f64], u: &mut [f64]) -> StepStatus {
        (self.0)(t, r, m, u);
        StepStatus::Ok
    }
}

/// A memoryless single-input law `u = law(r, x)` of the first output's reference jet and the
/// measured state; every such law is a [`Controller`] (a non-finite value is a failure and
/// applies `u = 0`).
pub trait StatelessLaw {
    /// The law's name (as on the command line).
    fn law_name(&self) -> &str;
    /// The input at reference jet `r` and state `x`.
    fn law(&self, r: &Jet, x: &[f64]) -> f64;
}

impl<L: StatelessLaw> Controller for L {
    fn name(&self) -> &str {
        self.law_name()
    }
    fn reset(&mut self, _t_s: f64, _measurement: &[f64]) {}
    fn step(&mut self, _t_s: f64, reference: &[Jet], x: &[f64], u: &mut [f64]) -> StepStatus {
        let v = self.law(&reference[0], x);
        u[0] = if v.is_finite() { v } else { 0.0 };
        if v.is_finite() {
            StepStatus::Ok
        } else {
            StepStatus::Failed
        }
    }
}
