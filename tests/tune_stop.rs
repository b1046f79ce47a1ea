//! A tune stopped by the front end's stop flag (Ctrl-C on the command line) returns the best
//! candidate evaluated so far with the status `Stopped`, not an error. Its own test binary:
//! the stop flag is process-wide.

mod common;

use common::tune_request::request;
use pamkit::api::tune::tune_scenario;
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::plant::{RigName, RigParams};
use pamkit::tune::search::{TuneSettings, TuneStatus};

#[test]
fn a_stop_keeps_the_best_candidate_so_far() {
    let scenario = Scenario::builtin(ScenarioName::Seed000);
    let params = RigParams::default_for(RigName::CarbonellPma);
    let settings = TuneSettings {
        budget: 160,
        seed: 2,
        threads: Some(1),
    };
    let request = request(&params, &scenario, "backstepping", &[], settings);
    // Raise the flag after the 20th candidate (one thread: in order).
    let stop_after = |done: u64, _| {
        if done == 20 {
            pamkit::interrupt::request_stop();
        }
    };
    let tuned = tune_scenario(&request, &stop_after).unwrap();
    assert_eq!(tuned.status, TuneStatus::Stopped);
    let n = tuned.evaluations.len();
    assert!((1..=20).contains(&n), "{n} candidates kept");
    let least = tuned
        .evaluations
        .iter()
        .map(|c| c.cost)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(tuned.at_optimum.cost, least);
    assert_eq!(tuned.parameters, tuned.at_optimum.parameters);
}
