//! The tuned file (`pamkit tune --out tuned.json`, `pamkit.tune` in Python) and reading it
//! back for `--tuned FILE`: the controller, the values at the optimum, the figures at the
//! defaults and at the optimum, the objective, the budget used and every candidate.
//!
//! `--tuned` reads only `controller` and `parameters`, so a hand-written
//! `{"controller": "pi", "parameters": {"kp": 0.1}}` is a tuned file too.

use crate::control::tunable::{Parameter, Tuning};
use crate::error::Error;
use crate::table::write_atomically;
use crate::tune::objective::Objective;
use crate::tune::search::{Candidate, TuneOutcome, TuneStatus};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// What the search spent.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Budget {
    /// Candidates asked for (`--budget`).
    pub candidates_requested: usize,
    /// Candidates evaluated (fewer when the budget is not a whole number of swarms, or on a
    /// stop).
    pub candidates_evaluated: usize,
    /// Closed-loop runs: candidates evaluated times plants times scenarios.
    pub closed_loop_runs: u64,
    /// Swarm size.
    pub particles: usize,
    /// Swarm iterations after the first population.
    pub iterations: u64,
}

/// The tuned file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TunedFile {
    /// Rig name.
    pub rig: String,
    /// Scenario tuned on (several: comma-separated).
    pub scenario: String,
    /// Controller name.
    pub controller: String,
    /// The values at the optimum, by tunable name: what `--tuned` applies.
    pub parameters: BTreeMap<String, f64>,
    /// Finished, or stopped with the best so far.
    pub status: TuneStatus,
    /// The cost and limits.
    pub objective: Objective,
    /// The tunables searched, with defaults and bounds.
    pub declared: Vec<Parameter>,
    /// Plants per candidate.
    pub samples: u64,
    /// The swarm's seed.
    pub seed: u64,
    /// The budget.
    pub budget: Budget,
    /// The candidate at the defaults.
    pub at_default: Candidate,
    /// The candidate at the optimum.
    pub at_optimum: Candidate,
    /// Every candidate, in evaluation order (the cloud of the front plot).
    pub evaluations: Vec<Candidate>,
}

/// What `--tuned` reads.
#[derive(Deserialize)]
struct TunedPart {
    controller: String,
    parameters: BTreeMap<String, f64>,
}

/// The names of a tuned file: rig, scenario, controller.
#[derive(Clone, Copy, Debug)]
pub struct TunedOn<'a> {
    /// Rig name.
    pub rig: &'a str,
    /// Scenario name.
    pub scenario: &'a str,
    /// Controller name.
    pub controller: &'a str,
}

impl TunedFile {
    /// The tuned file of `outcome`.
    pub fn new(
        on: TunedOn<'_>,
        objective: &Objective,
        declared: &[Parameter],
        (samples, runs_per_candidate, seed, budget): (u64, u64, u64, usize),
        outcome: TuneOutcome,
    ) -> TunedFile {
        let evaluated = outcome.evaluations.len();
        TunedFile {
            rig: on.rig.into(),
            scenario: on.scenario.into(),
            controller: on.controller.into(),
            parameters: outcome.best.parameters.clone(),
            status: outcome.status,
            objective: objective.clone(),
            declared: declared.to_vec(),
            samples,
            seed,
            budget: Budget {
                candidates_requested: budget,
                candidates_evaluated: evaluated,
                closed_loop_runs: evaluated as u64 * runs_per_candidate,
                particles: outcome.particles,
                iterations: outcome.iterations,
            },
            at_default: outcome.at_default,
            at_optimum: outcome.best,
            evaluations: outcome.evaluations,
        }
    }

    /// The tuning `--tuned` applies.
    pub fn tuning(&self) -> Tuning {
        Tuning {
            parameters: self.parameters.clone(),
        }
    }

    /// Writes the file as pretty JSON (atomically).
    pub fn write_json(&self, path: &Path) -> Result<(), Error> {
        let text = serde_json::to_string_pretty(self).expect("the tuned file serialises");
        write_atomically(path, |w| writeln!(w, "{text}"))
    }
}

/// The controller and the tuning of `text` (a tuned file, or any JSON with `controller` and
/// `parameters`); `what` names the source in errors.
fn parse(text: &str, what: &str) -> Result<(String, Tuning), Error> {
    let part: TunedPart = serde_json::from_str(text).map_err(|e| Error::json(what, &e))?;
    let tuning = Tuning {
        parameters: part.parameters,
    };
    Ok((part.controller, tuning))
}

/// `tuning` of `tuned_for` when that is `controller`, else an error naming both.
fn for_controller(
    (tuned_for, tuning): (String, Tuning),
    controller: &str,
    what: &str,
) -> Result<Tuning, Error> {
    if tuned_for != controller {
        return Err(Error::invalid(
            "tuned",
            format!("{what} was tuned for {tuned_for}, not {controller}"),
        ));
    }
    Ok(tuning)
}

/// The tuning in `text` (a tuned file, or any JSON with `controller` and `parameters`) for
/// `controller`; `what` names the source in errors. A file tuned for another controller is
/// an error naming both.
pub fn tuning_from_json(text: &str, controller: &str, what: &str) -> Result<Tuning, Error> {
    for_controller(parse(text, what)?, controller, what)
}

/// The tuning in the file `path` for `controller` ([`tuning_from_json`]).
pub fn read_tuning(path: &Path, controller: &str) -> Result<Tuning, Error> {
    for_controller(read_tuned(path)?, controller, &path.display().to_string())
}

/// The controller the tuned file `path` names, and its tuning.
pub fn read_tuned(path: &Path) -> Result<(String, Tuning), Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse(&text, &path.display().to_string())
}
