//! `pamkit compare --scenario S` as a library call (the command line and `pamkit.compare` in
//! Python): the simulation options of a comparison and every controller of the scenario's
//! rig run on it (`crate::cascade::compare`).

use crate::cascade::closed_loop::ClosedLoopRun;
use crate::cascade::compare::{run_comparison_tuned, CompareWith, Comparison};
use crate::cascade::scenario::Scenario;
use crate::error::Error;
use crate::plant::integrate::FixedMethod;
use crate::plant::simulate::{Integrator, SimOptions};
use crate::plant::RigParams;

/// Sample time of a comparison whose scenario prescribes none, s: the 1 ms of seed 003
/// (section 6), the fastest of the seeds' rigs.
pub const DEFAULT_SAMPLE_TIME_S: f64 = 1e-3;

/// The options of a comparison on `scenario`: `duration_s` (default the scenario's), the
/// controller sample time `sample_time_s` (default the scenario's, seed 002's 2 ms on the
/// arm, else [`DEFAULT_SAMPLE_TIME_S`]), RK4 with the rig's default substeps; validated.
pub fn compare_options(
    params: &RigParams,
    scenario: &Scenario,
    duration_s: Option<f64>,
    sample_time_s: Option<f64>,
) -> Result<SimOptions, Error> {
    let sim = params.simulator()?;
    let sample_time_s = sample_time_s
        .or(scenario.sample_time_s)
        .unwrap_or(DEFAULT_SAMPLE_TIME_S);
    let options = SimOptions {
        duration_s: duration_s.unwrap_or(scenario.duration_s),
        sample_time_s,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: sim.default_substeps(sample_time_s),
        },
    };
    options.validate()?;
    Ok(options)
}

/// Every controller of `scenario`'s rig on it with the options of [`compare_options`] and the
/// changes of `with` (tuned values, a separate plant): the comparison (its JSON is `pamkit compare
/// --json`'s), the runs and the options.
pub fn compare_scenario(
    params: &RigParams,
    scenario: &Scenario,
    duration_s: Option<f64>,
    sample_time_s: Option<f64>,
    with: &CompareWith<'_>,
) -> Result<(Comparison, Vec<ClosedLoopRun>, SimOptions), Error> {
    let options = compare_options(params, scenario, duration_s, sample_time_s)?;
    let (comparison, runs) = run_comparison_tuned(params, scenario, &options, with)?;
    Ok((comparison, runs, options))
}
