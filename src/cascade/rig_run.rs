//! Any rig under any controller on the engine: a user's own plant adapter
//! ([`Rig`]) with a built-in or a user's
//! [`Controller`], along a scenario's reference, with the
//! scenario's sensors and faults, and the same log and summary (tracking, controller timing,
//! effort, fault reports) as a built-in rig's run (`examples/custom_rig.rs`).
//!
//! The built-in rigs run through `crate::cascade::closed_loop`, which builds their adapter from
//! `RigParams`; this is the same engine without that step.

use crate::cascade::engine::{run_engine, LoopSpec, Rig};
use crate::cascade::faults::fault_reports_on;
use crate::cascade::scenario::Scenario;
use crate::cascade::summary::{summarise_rig, RigColumns, SimSummary, SummarySpec};
use crate::control::controller::Controller;
use crate::error::Error;
use crate::log::Log;
use crate::plant::simulate::SimOptions;
use crate::run_outcome::RunOutcome;

/// What the summary of a user's rig reads from its log.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigReport<'a> {
    /// The rig's name and its input columns with their ranges (the effort).
    pub columns: RigColumns<'a>,
    /// The log column of the tracking error (reference - output) of the first flat output.
    pub error_column: &'a str,
}

/// A finished run of a user's rig: every sample's log row and the summary.
#[derive(Clone, Debug)]
pub struct RigRun {
    /// The rig's columns ([`Rig::columns`]), then `fault_code` and `step_failed` when the
    /// scenario has faults, then the controller's signals.
    pub log: Log,
    /// The summary of DESIGN.md.
    pub summary: SimSummary,
}

/// Runs `controller` on `rig` along `scenario` for `options.duration_s`: the controller is
/// reset with the rig's measurement at `t = 0`, the measurement passes through the scenario's
/// sensors and its measurement faults, plant-side faults go to [`Rig::prepare`]. A run that
/// stops early (a divergence, a SIGTERM, an error the controller reports) is
/// [`RunOutcome::Stopped`] with the log of every sample before it.
pub fn run_rig(
    rig: &mut dyn Rig,
    controller: &mut dyn Controller,
    scenario: &Scenario,
    options: &SimOptions,
    report: RigReport<'_>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<RunOutcome<RigRun>, Error> {
    options.validate()?;
    let faults = !scenario.faults.faults.is_empty();
    let spec = LoopSpec {
        sensors: scenario.sensors.clone(),
        faults: faults.then_some(&scenario.faults),
        signals: true,
        ..LoopSpec::plain(&scenario.reference, options)
    };
    let run = match run_engine(rig, controller, spec, progress)?.finished() {
        RunOutcome::Completed(run) => run,
        RunOutcome::Stopped(stopped) => return Ok(RunOutcome::Stopped(stopped)),
    };
    let spec = SummarySpec {
        error_column: report.error_column,
        pressure_error_column: None,
        estimate_column: None,
    };
    let mut summary = summarise_rig(&run, report.columns, scenario, controller, options, spec);
    if faults {
        summary.failed_steps = Some(run.failed_steps);
        summary.faults = fault_reports_on(&run.log, &scenario.faults, report.error_column);
    }
    Ok(RunOutcome::Completed(RigRun {
        log: run.log,
        summary,
    }))
}
