//! One closed-loop run of an arm controller on a built-in seed 002 scenario at the seed's
//! 2 ms sampling, with its comparison metrics.

use pamkit::cascade::closed_loop::{run_closed_loop, ClosedLoopRun};
use pamkit::cascade::compare::{metrics_of, Metrics};
use pamkit::cascade::controllers::controller_for;
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::plant::simulate::SimOptions;
use pamkit::plant::{RigName, RigParams};

/// Seed 002's sample time, s (section V).
pub const TS: f64 = 2e-3;

/// A finished run: its metrics, the scenario and the run itself.
pub struct ArmRun {
    /// The comparison metrics.
    pub metrics: Metrics,
    /// The scenario it ran.
    pub scenario: Scenario,
    /// The log and summary.
    pub run: ClosedLoopRun,
}

impl ArmRun {
    /// The size of the scenario's single move, rad.
    pub fn span(&self) -> f64 {
        self.scenario.reference.moves().moves()[0].targets[0]
    }
}

/// Runs `controller` on the default arm along `scenario`.
pub fn arm_run(controller: &str, scenario: ScenarioName) -> ArmRun {
    let params = RigParams::default_for(RigName::IkerlanArm);
    let scenario = Scenario::builtin(scenario);
    let options = SimOptions {
        duration_s: scenario.duration_s,
        sample_time_s: TS,
        ..SimOptions::default()
    };
    let mut c = controller_for(controller, &params, TS).unwrap();
    let run = run_closed_loop(&params, &scenario, c.as_mut(), &options, &mut |_, _| {}).unwrap();
    ArmRun {
        metrics: metrics_of(&run, &scenario),
        scenario,
        run,
    }
}
