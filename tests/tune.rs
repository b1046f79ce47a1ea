//! `pamkit::tune`: the swarm finds a closed-form optimum (the LQR gain of a discrete plant,
//! from the Riccati equation iterated independently), is deterministic for a seed whatever
//! the thread count, keeps the defaults as its first candidate, and turns diverging and
//! refused candidates into rejected ones instead of errors.

mod common;

use common::tune_request::request;
use pamkit::api::tune::{search_space, tune_scenario, TuneRequest};
use pamkit::cascade::controller_id::ControllerId;
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::control::tunable::{Parameter, Scale};
use pamkit::plant::{RigName, RigParams};
use pamkit::tune::objective::FAILED;
use pamkit::tune::search::{tune, Candidate, Evaluate, TuneSettings};
use std::collections::BTreeMap;

/// `x+ = A x + B u` (a discretised double integrator with a little instability) under
/// `u = -K x`, cost `sum x'x + r u^2` from `x0`.
struct Lqr {
    space: Vec<Parameter>,
}

const A: [[f64; 2]; 2] = [[1.0, 0.1], [0.05, 1.0]];
const B: [f64; 2] = [0.005, 0.1];
const R: f64 = 0.5;

fn gain(name: &str, lower: f64, upper: f64) -> Parameter {
    Parameter {
        name: name.into(),
        unit: "1".into(),
        about: "state-feedback gain".into(),
        default: 0.5 * (lower + upper),
        lower,
        upper,
        scale: Scale::Linear,
        integer: false,
        valid: [lower, upper],
    }
}

impl Lqr {
    fn new() -> Lqr {
        Lqr {
            space: vec![gain("k1", 0.0, 10.0), gain("k2", 0.0, 10.0)],
        }
    }

    /// The cost of `k` by simulation (2000 steps: the stable loops have decayed to rounding).
    fn cost(k: [f64; 2]) -> f64 {
        let mut x = [1.0, 0.0];
        let mut j = 0.0;
        for _ in 0..2000 {
            let u = -(k[0] * x[0] + k[1] * x[1]);
            j += x[0] * x[0] + x[1] * x[1] + R * u * u;
            x = [
                A[0][0] * x[0] + A[0][1] * x[1] + B[0] * u,
                A[1][0] * x[0] + A[1][1] * x[1] + B[1] * u,
            ];
            if !j.is_finite() || j > 1e12 {
                return FAILED;
            }
        }
        j
    }
}

impl Evaluate for Lqr {
    fn space(&self) -> &[Parameter] {
        &self.space
    }

    fn evaluate(&self, parameters: BTreeMap<String, f64>) -> Candidate {
        let cost = Lqr::cost([parameters["k1"], parameters["k2"]]);
        Candidate {
            parameters,
            cost,
            rejected: (cost >= FAILED).then(|| "diverged".into()),
            figures: None,
        }
    }
}

/// The LQR gain by iterating the discrete Riccati equation `P = Q + A'PA - A'PB (R +
/// B'PB)^-1 B'PA` to convergence (an algorithm independent of the swarm).
fn riccati_gain() -> [f64; 2] {
    let mut p = [[1.0, 0.0], [0.0, 1.0]];
    let mut k = [0.0; 2];
    for _ in 0..100_000 {
        // PB, B'PB, B'PA.
        let pb = [
            p[0][0] * B[0] + p[0][1] * B[1],
            p[1][0] * B[0] + p[1][1] * B[1],
        ];
        let bpb = B[0] * pb[0] + B[1] * pb[1];
        let bpa = [
            pb[0] * A[0][0] + pb[1] * A[1][0],
            pb[0] * A[0][1] + pb[1] * A[1][1],
        ];
        k = [bpa[0] / (R + bpb), bpa[1] / (R + bpb)];
        // Closed loop Acl = A - B K; P = Q + K'RK + Acl' P Acl.
        let acl = [
            [A[0][0] - B[0] * k[0], A[0][1] - B[0] * k[1]],
            [A[1][0] - B[1] * k[0], A[1][1] - B[1] * k[1]],
        ];
        let mut next = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                let mut v = if i == j { 1.0 } else { 0.0 } + R * k[i] * k[j];
                for a in 0..2 {
                    for b in 0..2 {
                        v += acl[a][i] * p[a][b] * acl[b][j];
                    }
                }
                next[i][j] = v;
            }
        }
        p = next;
    }
    k
}

#[test]
fn the_swarm_finds_the_lqr_gain_of_a_plant_whose_optimum_is_known() {
    let k_star = riccati_gain();
    let problem = Lqr::new();
    let settings = TuneSettings {
        budget: 600,
        seed: 7,
        threads: Some(2),
    };
    let outcome = tune(&problem, &settings, &|_, _| {}).unwrap();
    let best = &outcome.best.parameters;
    let optimum = Lqr::cost(k_star);
    assert!(
        outcome.best.cost <= optimum * (1.0 + 1e-4),
        "J {} against the Riccati optimum {optimum}",
        outcome.best.cost
    );
    for (name, k) in [("k1", k_star[0]), ("k2", k_star[1])] {
        assert!(
            (best[name] - k).abs() <= 0.02 * k.abs(),
            "{name} = {} against the Riccati gain {k} (K* = {k_star:?})",
            best[name]
        );
    }
    // No candidate beats the optimum: the Riccati gain is the global minimiser.
    assert!(outcome
        .evaluations
        .iter()
        .all(|c| c.cost >= optimum * (1.0 - 1e-9)));
    // The first candidate is the defaults, and the budget is whole swarms of it.
    assert_eq!(outcome.at_default.parameters["k1"], 5.0);
    assert_eq!(outcome.evaluations.len(), 600 - 600 % outcome.particles);
}

#[test]
fn a_tune_is_the_same_on_one_and_two_threads_and_never_worse_than_the_defaults() {
    let scenario = Scenario::builtin(ScenarioName::Seed000);
    let params = RigParams::default_for(RigName::CarbonellPma);
    let run = |threads| {
        let settings = TuneSettings {
            budget: 32,
            seed: 3,
            threads: Some(threads),
        };
        tune_scenario(
            &request(&params, &scenario, "sliding-mode-sat", &[], settings),
            &|_, _| {},
        )
        .unwrap()
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.evaluations, two.evaluations);
    assert_eq!(one.parameters, two.parameters);
    assert!(one.at_optimum.cost <= one.at_default.cost);
    // The defaults' candidate is the untuned controller: the comparison's figures.
    let f = one.at_default.figures.as_ref().unwrap();
    let (comparison, _, _) =
        pamkit::api::compare::compare_scenario(&params, &scenario, None, None, &Default::default())
            .unwrap();
    let row = comparison
        .rows
        .iter()
        .find(|r| r.controller == "sliding-mode-sat")
        .unwrap();
    assert!((f.tracking - 1e3 * row.metrics.tracking_max_abs).abs() < 1e-12);
    assert!((f.input_hf_rms - row.metrics.input_hf_rms).abs() < 1e-12);
}

#[test]
fn diverging_candidates_are_rejected_and_the_search_goes_on() {
    // Robust damping a hundred times the default's and more: the 1 ms loop diverges
    // (controllers.rs, `high_gains`), every candidate fails, the tune still returns.
    let scenario = Scenario::builtin(ScenarioName::Seed000);
    let params = RigParams::default_for(RigName::CarbonellPma);
    let bounds = vec!["gamma=2e6:2e8".to_string(), "k1=200:2000".to_string()];
    let settings = TuneSettings {
        budget: 16,
        seed: 1,
        threads: Some(2),
    };
    let tuned = tune_scenario(
        &request(&params, &scenario, "backstepping", &bounds, settings),
        &|_, _| {},
    )
    .unwrap();
    let failed: Vec<_> = tuned
        .evaluations
        .iter()
        .filter(|c| c.cost >= FAILED)
        .collect();
    assert!(!failed.is_empty(), "no candidate diverged");
    assert!(failed.iter().all(|c| c.rejected.is_some()));
}

#[test]
fn bad_requests_are_errors_naming_what_is_wrong() {
    let scenario = Scenario::builtin(ScenarioName::Seed003Mismatch);
    let params = RigParams::default_for(RigName::HighSpeedAxis);
    let id = ControllerId::AdaptiveBacksteppingAspi;
    let bound = |b: &str| {
        search_space(id, &params, &[b.to_string()])
            .unwrap_err()
            .to_string()
    };
    assert!(bound("nope=1:2").contains("has no tunable nope"));
    assert!(bound("outer_pole_per_s=-1:2").contains("outer_pole_per_s"));
    assert!(bound("outer_pole_per_s=5:2").contains("lower < upper"));
    assert!(bound("outer_pole_per_s").contains("NAME=LOWER:UPPER"));
    let arm = RigParams::default_for(RigName::IkerlanArm);
    let e = search_space(ControllerId::Hinf, &arm, &[]).unwrap_err();
    assert!(e.to_string().contains("nothing to tune"), "{e}");
    let zero = TuneSettings {
        budget: 0,
        ..TuneSettings::default()
    };
    let e = tune_scenario(
        &request(&params, &scenario, id.as_str(), &[], zero),
        &|_, _| {},
    )
    .unwrap_err();
    assert!(e.to_string().contains("budget"), "{e}");
    let past = TuneSettings {
        budget: pamkit::limits::TUNE_BUDGET.max as usize + 1,
        ..TuneSettings::default()
    };
    let e = tune_scenario(
        &request(&params, &scenario, id.as_str(), &[], past),
        &|_, _| {},
    )
    .unwrap_err();
    assert!(e.to_string().contains("at most"), "{e}");
    let spreads = ["carriage_mass_kg=5".to_string()];
    let e = tune_scenario(
        &TuneRequest {
            samples: pamkit::limits::TUNE_SAMPLES.max + 1,
            spreads: &spreads,
            ..request(
                &params,
                &scenario,
                id.as_str(),
                &[],
                TuneSettings::default(),
            )
        },
        &|_, _| {},
    )
    .unwrap_err();
    assert!(e.to_string().contains("samples"), "{e}");
    let e = tune_scenario(
        &TuneRequest {
            objective: "wieght=3",
            ..request(
                &params,
                &scenario,
                id.as_str(),
                &[],
                TuneSettings::default(),
            )
        },
        &|_, _| {},
    )
    .unwrap_err();
    assert!(e.to_string().contains("unknown key wieght"), "{e}");
}

#[test]
fn a_tune_on_several_plants_judges_each_candidate_by_its_worst_plant() {
    let scenario = Scenario::builtin(ScenarioName::Seed000);
    let params = RigParams::default_for(RigName::CarbonellPma);
    let spreads = vec!["mass_kg=20".to_string()];
    let settings = TuneSettings {
        budget: 8,
        seed: 4,
        threads: Some(2),
    };
    let several = TuneRequest {
        samples: 3,
        spreads: &spreads,
        ..request(&params, &scenario, "gain-scheduling", &[], settings)
    };
    let tuned = tune_scenario(&several, &|_, _| {}).unwrap();
    assert_eq!(
        tuned.budget.closed_loop_runs,
        3 * tuned.evaluations.len() as u64
    );
    // The defaults' worst error over the three plants is at least each plant's own, and the
    // plants differ (the spread is drawn), so it exceeds the nominal plant's.
    let worst = tuned.at_default.figures.as_ref().unwrap().tracking;
    let nominal = tune_scenario(
        &request(&params, &scenario, "gain-scheduling", &[], settings),
        &|_, _| {},
    )
    .unwrap();
    let alone = nominal.at_default.figures.as_ref().unwrap().tracking;
    assert!(
        worst > alone,
        "worst {worst} mm against the nominal plant's {alone} mm"
    );
}
