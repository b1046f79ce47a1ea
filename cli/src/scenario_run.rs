//! `pamkit sim --scenario NAME --controller NAME`: a rig along a scenario's reference with a
//! controller, its log, plot and summary.

use super::sim::{integrator, progress_bar, SimArgs};
use crate::plot::{plot_histogram, plot_log};
use pamkit::api::scenario_run::{prepare_scenario, run_scenario, streams_log, ScenarioRequest};
use pamkit::cascade::closed_loop::simulated_s;
use pamkit::cascade::controllers::controller_names;
use pamkit::cascade::seed001_figures::{fig4_log, outer_solve_times};
use pamkit::cascade::summary::SimSummary;
use pamkit::control::tunable::Tuning;
use pamkit::error::Error;
use pamkit::plant::simulate::SimOptions;
use pamkit::plant::{RigName, RigParams};
use pamkit::run_outcome::{RunOutcome, StoppedRun};
use pamkit::tune::outcome::read_tuning;

/// Controllers a scenario run accepts on `rig`.
fn controllers(rig: &str) -> String {
    let closed = rig
        .parse::<RigName>()
        .map(controller_names)
        .unwrap_or_default();
    std::iter::once("feedforward")
        .chain(closed.iter().copied())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Runs the scenario of `args` and returns its summary (also written and printed).
pub(super) fn run(args: &SimArgs) -> Result<SimSummary, Error> {
    let controller = args.controller.as_deref().ok_or_else(|| {
        Error::invalid(
            "controller",
            format!(
                "a scenario run needs --controller ({})",
                controllers(&args.rig)
            ),
        )
    })?;
    let rig: RigName = args.rig.parse()?;
    let scenario = prepare_scenario(&ScenarioRequest {
        rig,
        scenario: args.scenario.as_deref(),
        reference: args.reference.as_deref(),
        controller,
        faults: &args.fault,
        sample_time_s: args.sample_time_s,
    })?;
    let params = RigParams::from_file_or_default(rig, args.rig_file.as_deref())?;
    let sim = params.simulator()?;
    let options = SimOptions {
        duration_s: args.duration.unwrap_or(scenario.duration_s),
        sample_time_s: args.sample_time_s,
        integrator: integrator(args, sim.as_ref())?,
    };
    options.validate()?;
    let bar = progress_bar(options.steps());
    let started = std::time::Instant::now();
    let mut progress = |done, _| bar.set_position(done);
    let streamed = streams_log(rig, controller);
    crate::signals::install()?;
    let tuning = match &args.tuned {
        Some(path) => read_tuning(path, controller)?,
        None => Tuning::none(),
    };
    let plant = args
        .plant_file
        .as_ref()
        .map(|path| RigParams::from_file(rig, path))
        .transpose()?;
    let run = run_scenario(
        (&params, plant.as_ref()),
        &scenario,
        (controller, &tuning),
        &options,
        args.outer_sample_time_s,
        args.log.as_deref().filter(|_| streamed),
        &mut progress,
    );
    bar.finish_and_clear();
    let (log, summary, stopped) = match run? {
        RunOutcome::Completed(r) => (r.log, r.summary, r.stopped),
        // A run that keeps its log in memory stopped early: write what it has, then report.
        RunOutcome::Stopped(StoppedRun { error, log }) => {
            if let Some(path) = &args.log {
                log.write_csv(path)?;
                eprintln!(
                    "wrote {} ({} samples before the stop)",
                    path.display(),
                    log.rows()
                );
            }
            if let Some(path) = &args.summary {
                // The figures need the whole run; the summary records what stopped it.
                let stopped = serde_json::json!({
                    "rig": rig.as_str(),
                    "scenario": scenario.name,
                    "controller": controller,
                    "duration_s": simulated_s(log.rows() as u64, &options),
                    "samples": log.rows(),
                    "error": error.to_string(),
                });
                let text = serde_json::to_string_pretty(&stopped).expect("the summary serialises");
                pamkit::table::write_atomically(path, |w| writeln!(w, "{text}"))?;
                eprintln!("wrote {}", path.display());
            }
            return Err(error);
        }
    };
    eprintln!(
        "{} s simulated in {:.3} s{}",
        summary.duration_s,
        started.elapsed().as_secs_f64(),
        match stopped {
            Some(_) => format!(" (stopped; {} s were asked for)", options.duration_s),
            None => String::new(),
        }
    );
    if let Some(path) = &args.log {
        if !streamed {
            log.write_csv(path)?;
        }
        eprintln!("wrote {}", path.display());
    }
    if let Some(path) = &args.summary {
        summary.write_json(path)?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(e) = stopped {
        // The log and the summary hold every sample before the stop; report it as the error.
        return Err(e);
    }
    let cascade = rig == RigName::LinearAxis && controller != "feedforward";
    if let Some(path) = &args.plot {
        let title = format!("{} on {}, {}", scenario.name, rig.as_str(), controller);
        if cascade {
            plot_log(&fig4_log(&log)?, path, &title)?;
        } else {
            plot_log(&log, path, &title)?;
        }
        eprintln!("wrote {}", path.display());
    }
    if let Some(path) = &args.histogram {
        if !cascade {
            return Err(Error::invalid(
                "histogram",
                "the solve-time histogram is drawn for the linear-axis cascades",
            ));
        }
        let title = format!("{controller}: outer solve time per 5 ms sample");
        let series = [("outer solve", outer_solve_times(&log))];
        plot_histogram(&series, Some(summary.solver.budget_us), path, &title)?;
        eprintln!("wrote {}", path.display());
    }
    print_summary(&summary);
    for f in &summary.faults {
        say!(
            "  fault {} at {} s: {} failed steps, {} solver fallbacks, max error during {}, 1-2 s after {}",
            f.kind,
            f.start_s,
            f.failed_steps,
            f.fallbacks,
            length(f.max_error_during_m),
            f.max_error_after_m.map_or("-".into(), length)
        );
    }
    Ok(summary)
}

fn print_summary(s: &SimSummary) {
    say!(
        "{} on {}, controller {}: {} s, {} samples",
        s.scenario,
        s.rig,
        s.controller,
        s.duration_s,
        s.samples
    );
    let t = &s.tracking;
    // The arm's position is an angle: its `_m` figures are radians, shown in degrees.
    let position = |v: f64| match s.rig.parse::<RigName>() {
        Ok(RigName::IkerlanArm) => format!("{:.4} deg", v.to_degrees()),
        _ => length(v),
    };
    say!(
        "  position error       max {}   rms {}",
        position(t.position_max_abs_m),
        position(t.position_rms_m)
    );
    if let Some(p) = t.mean_pressure_max_abs_bar {
        say!("  mean-pressure error  max {p:.3e} bar");
    }
    if let Some(f) = t.mean_force_max_abs_n {
        say!("  mean-force error     max {f:.3} N");
    }
    if let Some(m) = &s.phases {
        say!(
            "  position error       moving max {}   steady state max {}",
            length(m.max_error_moving_m),
            length(m.steady_state_error_m)
        );
        say!(
            "  disturbance estimate final {:.2} N   peak {:.2} N",
            m.final_estimate_n,
            m.peak_estimate_n
        );
    }
    if let Some(e) = &s.effort {
        for n in &e.inputs {
            let unit = n.input.rsplit('_').next().unwrap_or("");
            let unit = if unit == "v" { "V" } else { "N" };
            say!(
                "  input effort {:<7} HF RMS {:.4} {unit}   mean rate {:.1} {unit}/s   saturated {} %",
                n.input,
                n.effort.input_hf_rms,
                n.effort.input_mean_abs_rate,
                pamkit::cascade::effort::percent_cell(n.effort.saturated_fraction)
            );
        }
    }
    let c = &s.solver;
    let what = if s.rig == "linear-axis" && s.controller != "feedforward" {
        "outer solve time   "
    } else {
        "controller time    "
    };
    say!(
        "  {what}  median {:.2} us   p99 {:.2} us   max {:.2} us   (budget {} us: {} misses, {} failures)",
        c.median_us,
        c.p99_us,
        c.max_us,
        c.budget_us,
        c.deadline_misses,
        c.failures
    );
}

/// A length in mm, or in um below 0.01 mm.
fn length(m: f64) -> String {
    if m.abs() < 1e-5 {
        format!("{:.3} um", m * 1e6)
    } else {
        format!("{:.4} mm", m * 1e3)
    }
}
