//! The search: argmin's particle swarm over the unit cube of the declared tunables
//! (`crate::control::tunable::Parameter::value_at`), each candidate one closed loop per
//! scenario and plant (the controller designed once on the design model, run along each
//! scenario on each of `samples` plants drawn as `pamkit robustness` draws them,
//! `crate::robustness::sweep`), judged by the objective over all of them.
//!
//! - Swarm: `P = min(budget, 10 + 2 n)` particles for `n` tunables (the usual 10-40), the first
//!   at the defaults (evaluated first, alone and at their exact values, so that the tuned
//!   point is never worse than the untuned one), the others uniform from the generator of the
//!   seed; `budget / P - 1` iterations of argmin's update
//!   (inertia `1 / (2 ln 2)`, cognitive and social `1/2 + ln 2`, its defaults). The budget is
//!   counted in candidates; each costs `samples` closed-loop runs.
//! - Parallel: a swarm's candidates are evaluated on a rayon pool of `threads`; their costs
//!   return in particle order and the swarm's random draws come from its own seeded
//!   generator, so the result does not depend on the thread count.
//! - Stopping: when the front end's stop flag (`crate::interrupt`) is raised, the candidates
//!   under way finish or stop, and the search returns the best candidate evaluated so far
//!   with [`TuneStatus::Stopped`].
//! - Failure: a candidate whose design is refused, whose run errs, diverges or panics is a
//!   rejected candidate ([`crate::tune::objective::FAILED`]), never an error of the search.

use crate::cascade::controller_design::ControllerDesign;
use crate::cascade::controller_id::ControllerId;
use crate::cascade::scenario::Scenario;
use crate::control::tunable::{Parameter, Tuning};
use crate::error::Error;
use crate::plant::simulate::SimOptions;
use crate::robustness::plan::SweepPlan;
use crate::robustness::sweep::SweepLoop;
use crate::tune::figures::{figures_of, Figures};
use crate::tune::objective::{Objective, FAILED};
use argmin::core::{CostFunction, Executor, SendAlias, SyncAlias};
use argmin::solver::particleswarm::{Particle, ParticleSwarm};
use rand::{RngExt, SeedableRng};
use rand_xorshift::XorShiftRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

/// Initial particle speed, unit-cube widths per iteration, each coordinate uniform in
/// `[-a, a]`: a fifth of the box, so that the first iterations explore without throwing every
/// particle against a bound.
const INITIAL_SPEED: f64 = 0.2;

/// What is tuned, on what.
pub struct TuneProblem<'a> {
    /// The plants: `plan.nominal` is the design model every candidate's controller is built
    /// on; sample `i` of `plan` is plant `i`.
    pub plan: &'a SweepPlan,
    /// Plants per candidate, at least 1: samples `0..samples` of `plan` (with no spread, the
    /// nominal).
    pub samples: u64,
    /// The scenarios with their simulation options (at least one; several: the same
    /// controller judged on all of them, as on several plants).
    pub runs: &'a [(Scenario, SimOptions)],
    /// The controller.
    pub controller: ControllerId,
    /// The cascades' outer sample time, if not the default.
    pub outer_sample_time_s: Option<f64>,
    /// The cost.
    pub objective: &'a Objective,
    /// The tunables searched (declared, bounds possibly narrowed).
    pub space: &'a [Parameter],
}

/// How long and how.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TuneSettings {
    /// Candidates to evaluate, at least 1 (default 200).
    pub budget: usize,
    /// Seed of the swarm's generator (default 1).
    pub seed: u64,
    /// Worker threads (`None`: rayon's default, one per core).
    pub threads: Option<usize>,
}

impl Default for TuneSettings {
    fn default() -> Self {
        TuneSettings {
            budget: 200,
            seed: 1,
            threads: None,
        }
    }
}

/// One evaluated candidate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    /// Its values, by tunable name.
    pub parameters: BTreeMap<String, f64>,
    /// Its cost (`crate::tune::objective`).
    pub cost: f64,
    /// Why it was rejected, if it was.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rejected: Option<String>,
    /// The figures its runs measured (`None` when a run failed).
    pub figures: Option<Figures>,
}

impl Candidate {
    /// A candidate whose design or run failed, `why`.
    fn failed(parameters: BTreeMap<String, f64>, why: String) -> Candidate {
        Candidate {
            parameters,
            cost: FAILED,
            rejected: Some(why),
            figures: None,
        }
    }
}

/// Whether the search used its budget.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TuneStatus {
    /// Every iteration ran.
    Finished,
    /// Stopped by the stop flag: the best so far.
    Stopped,
}

/// What a search found.
#[derive(Clone, Debug, PartialEq)]
pub struct TuneOutcome {
    /// The defaults' candidate (the first evaluated).
    pub at_default: Candidate,
    /// The lowest cost evaluated (the first of equals).
    pub best: Candidate,
    /// Every candidate, in evaluation order.
    pub evaluations: Vec<Candidate>,
    /// Swarm size.
    pub particles: usize,
    /// Swarm iterations after the first population.
    pub iterations: u64,
    /// Finished or stopped.
    pub status: TuneStatus,
}

/// What the swarm searches: the tunables, and the candidate at a set of their values. The
/// closed loops of a scenario are [`TuneProblem`]; a test can give a problem with a known
/// optimum.
pub trait Evaluate: Sync {
    /// The tunables searched.
    fn space(&self) -> &[Parameter];
    /// The candidate at `parameters` (one value per tunable of [`Evaluate::space`]).
    fn evaluate(&self, parameters: BTreeMap<String, f64>) -> Candidate;
}

/// The values at `u` of the unit cube of `space`.
fn values_at(space: &[Parameter], u: &[f64]) -> BTreeMap<String, f64> {
    space
        .iter()
        .zip(u)
        .map(|(p, &x)| (p.name.clone(), p.value_at(x)))
        .collect()
}

impl Evaluate for TuneProblem<'_> {
    fn space(&self) -> &[Parameter] {
        self.space
    }

    fn evaluate(&self, parameters: BTreeMap<String, f64>) -> Candidate {
        let tuning = Tuning {
            parameters: parameters.clone(),
        };
        // One design per candidate, shared by its plants.
        let design = std::panic::catch_unwind(|| {
            ControllerDesign::new(self.controller, &self.plan.nominal, &tuning)
        })
        .unwrap_or_else(|_| Err(Error::invalid("design", "panicked")));
        let design = match design {
            Ok(d) => d,
            Err(e) => return Candidate::failed(parameters, format!("design: {e}")),
        };
        let mut all = Vec::new();
        for (scenario, options) in self.runs {
            let sweep = SweepLoop {
                scenario,
                design: &design,
                options,
                outer_sample_time_s: self.outer_sample_time_s,
            };
            for i in 0..self.samples {
                match sweep.run(self.plan, i) {
                    (_, Some(run)) => all.push(figures_of(&run, scenario)),
                    (row, None) => {
                        let why = row.failure.unwrap_or_else(|| "the run failed".into());
                        let why = format!("{}, plant {i}: {why}", scenario.name);
                        return Candidate::failed(parameters, why);
                    }
                }
            }
        }
        let (cost, rejected, figures) = self.objective.judge(&all);
        Candidate {
            parameters,
            cost,
            rejected,
            figures: Some(figures),
        }
    }
}

/// The candidates evaluated so far, shared by the swarm's cost calls.
struct Record<'a> {
    problem: &'a dyn Evaluate,
    evaluations: Mutex<Vec<Candidate>>,
    done: AtomicU64,
    total: u64,
    progress: &'a (dyn Fn(u64, u64) + Sync),
}

/// Raised through argmin when the stop flag ends the search.
const STOPPED: &str = "stopped by request";

impl Record<'_> {
    /// Evaluates the candidates `values` in parallel, records them in order and returns their
    /// costs.
    fn bulk(&self, values: Vec<BTreeMap<String, f64>>) -> Result<Vec<f64>, argmin::core::Error> {
        if crate::interrupt::requested() {
            return Err(argmin::core::Error::msg(STOPPED));
        }
        let wanted = values.len();
        let candidates: Vec<Option<Candidate>> = values
            .into_par_iter()
            .map(|v| {
                if crate::interrupt::requested() {
                    return None;
                }
                let c = self.problem.evaluate(v);
                let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
                (self.progress)(done, self.total);
                // A run cut short by the stop is not a measurement of the candidate.
                Some(c).filter(|_| !crate::interrupt::requested())
            })
            .collect();
        let costs: Vec<f64> = candidates.iter().flatten().map(|c| c.cost).collect();
        let complete = costs.len() == wanted;
        self.evaluations
            .lock()
            .expect("no evaluation panics while holding the record")
            .extend(candidates.into_iter().flatten());
        if complete {
            Ok(costs)
        } else {
            Err(argmin::core::Error::msg(STOPPED))
        }
    }

    /// [`Record::bulk`] of the points `points` of the unit cube.
    fn bulk_at(&self, points: &[Vec<f64>]) -> Result<Vec<f64>, argmin::core::Error> {
        let space = self.problem.space();
        self.bulk(points.iter().map(|u| values_at(space, u)).collect())
    }
}

/// The swarm's view of the record.
struct SwarmCost<'a>(&'a Record<'a>);

impl CostFunction for SwarmCost<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        Ok(self.0.bulk_at(std::slice::from_ref(u))?[0])
    }

    fn bulk_cost<P>(&self, params: &[P]) -> Result<Vec<f64>, argmin::core::Error>
    where
        P: std::borrow::Borrow<Vec<f64>> + SyncAlias,
        f64: SendAlias,
        Self: SyncAlias,
    {
        let points: Vec<Vec<f64>> = params.iter().map(|p| p.borrow().clone()).collect();
        self.0.bulk_at(&points)
    }
}

/// Tunes `problem` with `settings`; `progress(done, total)` after each candidate. Errors:
/// a budget of zero, nothing to tune, a thread pool that cannot start; everything a candidate
/// does is its cost.
pub fn tune(
    problem: &dyn Evaluate,
    settings: &TuneSettings,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<TuneOutcome, Error> {
    let n = problem.space().len();
    if n == 0 {
        return Err(Error::invalid("controller", "nothing to tune"));
    }
    if settings.budget == 0 {
        return Err(Error::invalid("budget", "at least one candidate"));
    }
    crate::limits::check(&crate::limits::TUNE_BUDGET, "budget", settings.budget)?;
    let particles = settings.budget.min(10 + 2 * n);
    let iterations = (settings.budget / particles - 1) as u64;
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = settings.threads {
        pool = pool.num_threads(t.max(1));
    }
    let pool = pool
        .build()
        .map_err(|e| Error::invalid("threads", e.to_string()))?;
    let record = Record {
        problem,
        evaluations: Mutex::new(Vec::new()),
        done: AtomicU64::new(0),
        total: particles as u64 * (iterations + 1),
        progress,
    };
    let status = pool.install(|| search(&record, particles, iterations, settings.seed));
    let evaluations = record
        .evaluations
        .into_inner()
        .expect("no evaluation panics while holding the record");
    let at_default = evaluations
        .first()
        .cloned()
        .ok_or_else(|| Error::invalid("tune", "stopped before the first candidate"))?;
    let best = evaluations
        .iter()
        .fold(&at_default, |b, c| if c.cost < b.cost { c } else { b })
        .clone();
    Ok(TuneOutcome {
        at_default,
        best,
        evaluations,
        particles,
        iterations,
        status: status?,
    })
}

/// The swarm: the first population (the defaults and uniform draws), then argmin's
/// iterations.
fn search(
    record: &Record<'_>,
    particles: usize,
    iterations: u64,
    seed: u64,
) -> Result<TuneStatus, Error> {
    let space = record.problem.space();
    let n = space.len();
    let mut rng = XorShiftRng::seed_from_u64(seed);
    let mut positions = vec![space.iter().map(|p| p.unit_of(p.default)).collect()];
    positions.extend((1..particles).map(|_| (0..n).map(|_| rng.random::<f64>()).collect()));
    let velocities: Vec<Vec<f64>> = (0..particles)
        .map(|_| {
            (0..n)
                .map(|_| INITIAL_SPEED * (2.0 * rng.random::<f64>() - 1.0))
                .collect()
        })
        .collect();
    // The defaults first and alone, at their exact values (the cube's point may round them,
    // or lie on a bound that excludes them), so that `at_default` is the untuned controller.
    let defaults = space.iter().map(|p| (p.name.clone(), p.default)).collect();
    let first = record
        .bulk(vec![defaults])
        .and_then(|c0| Ok([c0, record.bulk_at(&positions[1..])?].concat()));
    let costs = match first {
        Ok(c) => c,
        Err(_) => return Ok(TuneStatus::Stopped),
    };
    let population: Vec<Particle<Vec<f64>, f64>> = positions
        .into_iter()
        .zip(velocities)
        .zip(costs)
        .map(|((p, v), c)| Particle::new(p, c, v))
        .collect();
    let swarm = ParticleSwarm::new((vec![0.0; n], vec![1.0; n]), particles).with_rng_generator(
        <Xoshiro256PlusPlus as rand_xoshiro::rand_core::SeedableRng>::seed_from_u64(seed),
    );
    let run = Executor::new(SwarmCost(record), swarm)
        .configure(|state| state.population(population).max_iters(iterations))
        .run();
    match run {
        Ok(_) => Ok(TuneStatus::Finished),
        Err(e) if e.to_string() == STOPPED => Ok(TuneStatus::Stopped),
        Err(e) => Err(Error::invalid("tune", e.to_string())),
    }
}
