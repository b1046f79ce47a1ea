//! `pamkit bench cascade`: the whole seed 001 scenario in closed loop, timed end to end: the
//! set-up (inner tables synthesised, NMPC built) and the simulation (plant, sensors, cascade,
//! log in memory), repeated, with the real-time factor `simulated time / wall time` and the
//! outer solver's timing against its budget over all runs.

use super::sim::progress_bar;
use clap::Args;
use pamkit::cascade::closed_loop::run_closed_loop;
use pamkit::cascade::controllers::controller_for_scenario;
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::error::Error;
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::{RigName, RigParams};
use pamkit::table::write_atomically;
use pamkit_nmpc::TimingStats;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug)]
pub(crate) struct CascadeArgs {
    /// Scenario: seed001-mismatch or seed001 (linear axis).
    #[arg(long, default_value = "seed001-mismatch")]
    scenario: String,
    /// Controller: nmpc-hjb or one of its ablations.
    #[arg(long, default_value = "nmpc-hjb")]
    controller: String,
    /// Repetitions of the whole scenario.
    #[arg(long, default_value_t = 5)]
    runs: usize,
    /// Write the figures as JSON.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
}

pub(crate) fn cascade(args: CascadeArgs) -> Result<(), Error> {
    let scenario = Scenario::builtin(args.scenario.parse::<ScenarioName>()?);
    if scenario.rig != RigName::LinearAxis || args.runs == 0 {
        return Err(Error::invalid(
            "scenario",
            "bench cascade runs a linear-axis scenario (seed001, seed001-mismatch) at least once",
        ));
    }
    pamkit::limits::check(&pamkit::limits::BENCH_RUNS, "runs", args.runs)?;
    // Every run is a simulation that stops between samples on SIGINT/SIGTERM.
    crate::signals::install()?;
    let params = RigParams::default_for(RigName::LinearAxis);
    let sample_time_s = 1e-3;
    let options = SimOptions {
        duration_s: scenario.duration_s,
        sample_time_s,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: params.simulator()?.default_substeps(sample_time_s),
        },
    };
    let bar = progress_bar(args.runs as u64);
    let (mut setup_s, mut sim_s, mut solves) = (Vec::new(), Vec::new(), Vec::new());
    let mut failures = 0;
    for k in 0..args.runs {
        let started = Instant::now();
        let mut c = controller_for_scenario(&args.controller, &params, &scenario, &options, None)?;
        setup_s.push(started.elapsed().as_secs_f64());
        let started = Instant::now();
        let run = run_closed_loop(&params, &scenario, c.as_mut(), &options, &mut |_, _| {})?;
        sim_s.push(started.elapsed().as_secs_f64());
        if let Some((us, _, f)) = c.outer_solves() {
            solves.extend_from_slice(us);
            failures += f;
        }
        std::hint::black_box(run.summary);
        bar.set_position(k as u64 + 1);
    }
    bar.finish_and_clear();
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (setup, sim) = (median(&mut setup_s.clone()), median(&mut sim_s.clone()));
    let factor = scenario.duration_s / sim;
    let budget_us = 5000.0;
    let misses = solves.iter().filter(|us| **us > budget_us).count();
    let stats = TimingStats::from_samples(&mut solves)
        .ok_or_else(|| Error::invalid("controller", "the controller timed no outer solves"))?;
    say!(
        "{} on {}, {} runs of {} s: simulation median {:.3} s ({factor:.0} x real time), set-up median {:.3} s",
        args.controller,
        scenario.name,
        args.runs,
        scenario.duration_s,
        sim,
        setup
    );
    say!(
        "  outer solves: {} of them, median {:.2} us, p99 {:.2} us ({:.3} % of the {budget_us} us budget), max {:.2} us; {misses} deadline misses, {failures} failures",
        stats.samples,
        stats.median_us,
        stats.p99_us,
        100.0 * stats.p99_us / budget_us,
        stats.max_us
    );
    if let Some(path) = &args.json {
        let report = json!({
            "scenario": scenario.name,
            "controller": args.controller,
            "runs": args.runs,
            "simulated_s": scenario.duration_s,
            "simulation_wall_s": sim_s,
            "setup_wall_s": setup_s,
            "real_time_factor": factor,
            "solver": {
                "budget_us": budget_us,
                "samples": stats.samples,
                "median_us": stats.median_us,
                "p99_us": stats.p99_us,
                "max_us": stats.max_us,
                "deadline_misses": misses,
                "failures": failures,
            }
        });
        let text = serde_json::to_string_pretty(&report).expect("the report serialises");
        write_atomically(path, |w| writeln!(w, "{text}"))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}
