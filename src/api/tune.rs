//! `pamkit tune` as a library call (the command line, `compare --tune-budget` and
//! `pamkit.tune` in Python): the request, checked, then the search of `crate::tune::search` on
//! the scenario with the simulation options of `pamkit compare`, and the tuned file.

use crate::api::compare::compare_options;
use crate::api::scenario_run::add_faults;
use crate::cascade::controller_id::ControllerId;
use crate::cascade::scenario::Scenario;
use crate::cascade::tunables::tunables;
use crate::control::tunable::Parameter;
use crate::error::Error;
use crate::plant::RigParams;
use crate::robustness::plan::SweepPlan;
use crate::robustness::spread::parse_spreads;
use crate::tune::objective::Objective;
use crate::tune::outcome::{TunedFile, TunedOn};
use crate::tune::search::{tune, TuneProblem, TuneSettings};

/// What a tune asks for.
#[derive(Clone, Debug)]
pub struct TuneRequest<'a> {
    /// The controller's design model (the rig file, or the embedded rig).
    pub params: &'a RigParams,
    /// The scenarios, at least one, all on `params`'s rig (several: the candidate is judged
    /// over all of them, e.g. the arm's three loads).
    pub scenarios: &'a [Scenario],
    /// The controller.
    pub controller: &'a str,
    /// Simulated time, s (default the scenario's).
    pub duration_s: Option<f64>,
    /// Controller sample time, s (default as `pamkit compare`).
    pub sample_time_s: Option<f64>,
    /// Linear-axis cascades: outer sample time, s.
    pub outer_sample_time_s: Option<f64>,
    /// Faults injected into every run, `KIND@START[:DURATION]` (linear axis, as `pamkit sim
    /// --fault`).
    pub faults: &'a [String],
    /// Plants per candidate: samples `0..samples` drawn with `spreads` (1 without: the
    /// scenario's plant).
    pub samples: u64,
    /// `FIELD=PERCENT` spreads of the plants, as `pamkit robustness --spread`.
    pub spreads: &'a [String],
    /// Changes to the rig's default objective, `KEY=VALUE,...` (`Objective::with`).
    pub objective: &'a str,
    /// `NAME=LOWER:UPPER` search bounds replacing declared ones.
    pub bounds: &'a [String],
    /// Budget, seed, threads.
    pub settings: TuneSettings,
}

/// The declared tunables of `controller` on `params`'s rig with the `NAME=LOWER:UPPER`
/// bounds of `bounds` applied; an unknown name or a bound outside the valid range is an
/// error naming it.
pub fn search_space(
    controller: ControllerId,
    params: &RigParams,
    bounds: &[String],
) -> Result<Vec<Parameter>, Error> {
    let mut space = tunables(controller, params.name())?;
    for text in bounds {
        let field = format!("bound {text}");
        let (name, range) = text
            .split_once('=')
            .ok_or_else(|| Error::invalid(&field, "expected NAME=LOWER:UPPER"))?;
        let (lo, hi) = range
            .split_once(':')
            .and_then(|(a, b)| Some((a.trim().parse().ok()?, b.trim().parse().ok()?)))
            .ok_or_else(|| Error::invalid(&field, "expected NAME=LOWER:UPPER, two numbers"))?;
        let known: Vec<String> = space.iter().map(|p| p.name.clone()).collect();
        let slot = space
            .iter_mut()
            .find(|p| p.name == name.trim())
            .ok_or_else(|| {
                Error::invalid(
                    &field,
                    format!(
                        "{controller} has no tunable {name} (it has: {})",
                        known.join(", ")
                    ),
                )
            })?;
        *slot = slot.clone().with_bounds(lo, hi)?;
    }
    Ok(space)
}

/// Runs the tune of `request`, `progress(done, total)` after each candidate.
pub fn tune_scenario(
    request: &TuneRequest<'_>,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<TunedFile, Error> {
    let params = request.params;
    let id = ControllerId::parse_on(request.controller, params.name())?;
    if request.scenarios.is_empty() {
        return Err(Error::invalid("scenario", "a tune needs a scenario"));
    }
    let mut runs = Vec::new();
    for scenario in request.scenarios {
        if scenario.rig != params.name() {
            return Err(Error::invalid(
                "scenario",
                format!(
                    "{} runs on {}, not {}",
                    scenario.name,
                    scenario.rig.as_str(),
                    params.name().as_str()
                ),
            ));
        }
        if !crate::cascade::controllers::controllers_for(scenario).contains(&id) {
            return Err(Error::invalid(
                "controller",
                format!("{id} does not run on scenario {}", scenario.name),
            ));
        }
        let options = compare_options(params, scenario, request.duration_s, request.sample_time_s)?;
        let mut scenario = scenario.clone();
        add_faults(&mut scenario, request.faults, options.sample_time_s)?;
        runs.push((scenario, options));
    }
    let space = search_space(id, params, request.bounds)?;
    let objective = Objective::default_for(params.name()).with(request.objective)?;
    crate::limits::check(&crate::limits::TUNE_SAMPLES, "samples", request.samples)?;
    let json: serde_json::Value =
        serde_json::from_str(&params.to_json()).expect("rig parameters are JSON");
    let spreads = parse_spreads(request.spreads, &json)?;
    if request.samples > 1 && spreads.is_empty() {
        return Err(Error::invalid(
            "samples",
            "several plants need --spread FIELD=PERCENT to draw them from",
        ));
    }
    let plan = SweepPlan::new(
        params.name(),
        params.clone(),
        None,
        spreads,
        request.settings.seed,
    )?;
    let problem = TuneProblem {
        plan: &plan,
        samples: request.samples.max(1),
        runs: &runs,
        controller: id,
        outer_sample_time_s: request.outer_sample_time_s,
        objective: &objective,
        space: &space,
    };
    let outcome = tune(&problem, &request.settings, progress)?;
    let names: Vec<&str> = request.scenarios.iter().map(|s| s.name.as_str()).collect();
    let scenario = names.join(",");
    let on = TunedOn {
        rig: params.name().as_str(),
        scenario: &scenario,
        controller: id.as_str(),
    };
    let run = (
        problem.samples,
        problem.samples * runs.len() as u64,
        request.settings.seed,
        request.settings.budget,
    );
    Ok(TunedFile::new(on, &objective, &space, run, outcome))
}
