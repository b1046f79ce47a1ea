//! `pamkit tune`: a controller's declared tunables searched in closed loop on one cost
//! (`pamkit::tune`), `--list` to print them; the tuned file, a table of the figures at the
//! defaults and tuned, and the plot of every candidate (tracking against input HF RMS, the
//! non-dominated front drawn through them).

use crate::plot::plot_xy_scaled;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use pamkit::api::tune::{search_space, tune_scenario, TuneRequest};
use pamkit::cascade::controller_id::ControllerId;
use pamkit::cascade::scenario::Scenario;
use pamkit::control::tunable::Parameter;
use pamkit::error::Error;
use pamkit::figure::{XySeries, XyStyle};
use pamkit::plant::{RigName, RigParams};
use pamkit::tune::outcome::TunedFile;
use pamkit::tune::search::{Candidate, TuneSettings, TuneStatus};
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub(crate) struct TuneArgs {
    /// Print the controller's declared tunables (name, unit, default, bounds, scale) and exit.
    #[arg(long)]
    list: bool,
    /// Rig (default: the scenario's; with --list, the one rig the controller runs on).
    #[arg(long)]
    rig: Option<String>,
    /// Rig parameter file: the controller's design model and the plant (JSON, as printed by
    /// `pamkit rig show NAME`); default: embedded.
    #[arg(long, value_name = "FILE")]
    rig_file: Option<PathBuf>,
    /// Built-in scenario to tune on (as `pamkit compare --scenario`). Repeatable: the
    /// controller is then judged over all of them (for example the arm's 0, 3 and 6 kg).
    #[arg(long)]
    scenario: Vec<String>,
    /// Controller to tune (see `pamkit sim --help`).
    #[arg(long)]
    controller: String,
    /// Candidates to evaluate (each one closed-loop run per plant).
    #[arg(long, default_value_t = 200)]
    budget: usize,
    /// Seed of the swarm: the same seed gives the same result on any number of threads.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Plants per candidate, drawn with --spread as `pamkit robustness` draws them (the cost
    /// is over the worst of them, or the mean with --objective over=mean).
    #[arg(long, default_value_t = 1)]
    samples: u64,
    /// FIELD=PERCENT: a rig parameter of the plants drawn as value (1 + PERCENT/100 z), as
    /// `pamkit robustness --spread`. Repeatable.
    #[arg(long, value_name = "FIELD=PERCENT")]
    spread: Vec<String>,
    /// Changes to the default cost J = tracking + weight * input HF RMS and its limits:
    /// KEY=VALUE,... with weight, max-saturated (fraction), max-hf-rms, max-tv, max-peak,
    /// settled (true/false), max-failures, over (worst/mean); see docs/tuning.md.
    #[arg(long, value_name = "KEY=VALUE,...", default_value = "")]
    objective: String,
    /// NAME=LOWER:UPPER: search bounds of one tunable instead of its declared ones.
    /// Repeatable.
    #[arg(long, value_name = "NAME=LOWER:UPPER")]
    bound: Vec<String>,
    /// Worker threads (default: one per core); the result does not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Simulated time per run, seconds; default: the scenario's.
    #[arg(long, value_name = "SECONDS")]
    duration: Option<f64>,
    /// Controller sample time, seconds; default: the scenario's (as `pamkit compare`).
    #[arg(long, value_name = "SECONDS")]
    sample_time_s: Option<f64>,
    /// Linear-axis cascades: outer (NMPC) sample time, seconds.
    #[arg(long, value_name = "SECONDS")]
    outer_sample_time_s: Option<f64>,
    /// Linear-axis scenarios: a fault injected into every run, KIND@START[:DURATION] (as
    /// `pamkit sim --fault`). Repeatable.
    #[arg(long, value_name = "KIND@START[:DURATION]")]
    fault: Vec<String>,
    /// The tuned file: parameters at the optimum, figures at the defaults and tuned, the
    /// budget used, every candidate (read back by --tuned of sim, compare, robustness, export).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Every candidate's tracking against input HF RMS, with the non-dominated front, .png or
    /// .svg.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

/// The rig of a tune: `--rig`, else the scenario's, else the one rig `controller` runs on.
fn rig_of(
    rig: Option<&str>,
    scenario: Option<&Scenario>,
    controller: &str,
) -> Result<RigName, Error> {
    if let Some(r) = rig {
        return r.parse();
    }
    if let Some(s) = scenario {
        return Ok(s.rig);
    }
    let id: ControllerId = controller.parse()?;
    let rigs: Vec<RigName> = RigName::ALL
        .iter()
        .copied()
        .filter(|r| id.runs_on(*r))
        .collect();
    match rigs.as_slice() {
        [one] => Ok(*one),
        _ => Err(Error::invalid(
            "rig",
            format!("{controller} runs on several rigs: give --rig or --scenario"),
        )),
    }
}

pub(crate) fn run(args: TuneArgs) -> Result<(), Error> {
    let scenarios = args
        .scenario
        .iter()
        .map(|s| s.parse().map(Scenario::builtin))
        .collect::<Result<Vec<Scenario>, Error>>()?;
    let rig = rig_of(args.rig.as_deref(), scenarios.first(), &args.controller)?;
    let params = RigParams::from_file_or_default(rig, args.rig_file.as_deref())?;
    let id = ControllerId::parse_on(&args.controller, rig)?;
    if args.list {
        say!(
            "{}",
            parameter_table(&search_space(id, &params, &args.bound)?)
        );
        return Ok(());
    }
    if scenarios.is_empty() {
        return Err(Error::invalid("scenario", "a tune needs --scenario"));
    }
    let out = args
        .out
        .clone()
        .ok_or_else(|| Error::invalid("out", "a tune needs --out FILE"))?;
    let request = TuneRequest {
        params: &params,
        scenarios: &scenarios,
        controller: &args.controller,
        duration_s: args.duration,
        sample_time_s: args.sample_time_s,
        outer_sample_time_s: args.outer_sample_time_s,
        faults: &args.fault,
        samples: args.samples,
        spreads: &args.spread,
        objective: &args.objective,
        bounds: &args.bound,
        settings: TuneSettings {
            budget: args.budget,
            seed: args.seed,
            threads: args.threads,
        },
    };
    crate::signals::install()?;
    let started = std::time::Instant::now();
    let tuned = tune_with_bar(&request, &format!("tune {id}"))?;
    let elapsed = started.elapsed().as_secs_f64();
    eprintln!(
        "{} candidates ({} closed-loop runs) in {elapsed:.1} s on {} threads{}",
        tuned.budget.candidates_evaluated,
        tuned.budget.closed_loop_runs,
        args.threads.unwrap_or_else(rayon::current_num_threads),
        match tuned.status {
            TuneStatus::Finished => "",
            TuneStatus::Stopped => ", stopped: the best so far",
        }
    );
    tuned.write_json(&out)?;
    eprintln!("wrote {}", out.display());
    say!("{}", result_table(&tuned));
    if let Some(path) = &args.plot {
        plot_front(std::slice::from_ref(&tuned), path)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// Runs the tune of `request` under a progress bar labelled `label`.
pub(crate) fn tune_with_bar(request: &TuneRequest<'_>, label: &str) -> Result<TunedFile, Error> {
    let bar = ProgressBar::new(request.settings.budget as u64);
    bar.set_style(
        ProgressStyle::with_template(&format!(
            "{{spinner}} {label} [{{bar:40}}] {{pos}}/{{len}} candidates {{eta}}"
        ))
        .expect("static template")
        .progress_chars("=> "),
    );
    let progress = |done: u64, total: u64| {
        bar.set_length(total);
        bar.set_position(done);
    };
    let tuned = tune_scenario(request, &progress);
    bar.finish_and_clear();
    tuned
}

/// The declared tunables as a Markdown table.
fn parameter_table(space: &[Parameter]) -> String {
    let mut s = String::from(
        "| tunable | unit | default | lower | upper | scale | what it sets |\n|---|---|---|---|---|---|---|\n",
    );
    for p in space {
        s += &format!(
            "| {} | {} | {} | {} | {} | {}{} | {} |\n",
            p.name,
            p.unit,
            num(p.default),
            num(p.lower),
            num(p.upper),
            match p.scale {
                pamkit::control::tunable::Scale::Log => "log",
                pamkit::control::tunable::Scale::Linear => "linear",
            },
            if p.integer { ", whole" } else { "" },
            p.about
        );
    }
    s
}

/// A number in 4 significant digits.
fn num(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e4 || v.abs() < 1e-3) {
        format!("{v:.3e}")
    } else {
        format!("{}", (v * 1e4).round() / 1e4)
    }
}

/// The figures of a candidate as table cells: tracking, HF RMS, saturated, TV, cost, verdict.
pub(crate) fn figure_cells(c: &Candidate) -> String {
    match &c.figures {
        Some(f) => format!(
            "{:.4} | {:.4} | {:.2} | {:.4e} | {:.4} | {}",
            f.tracking,
            f.input_hf_rms,
            100.0 * f.saturated_fraction,
            f.input_total_variation,
            c.cost,
            c.rejected.as_deref().unwrap_or("ok")
        ),
        None => format!(
            "- | - | - | - | {:.3e} | {}",
            c.cost,
            c.rejected.as_deref().unwrap_or("failed")
        ),
    }
}

/// The tracking and input units of `tuned` (its defaults' figures; empty if they failed).
fn units(tuned: &TunedFile) -> (&str, &str) {
    tuned.at_default.figures.as_ref().map_or(("", ""), |f| {
        (f.tracking_unit.as_str(), f.input_unit.as_str())
    })
}

/// The header of [`figure_cells`] in the units of `tuned`.
pub(crate) fn figure_header(tuned: &TunedFile) -> String {
    let (t, i) = units(tuned);
    format!("tracking ({t}) | input HF RMS ({i}) | saturated (%) | input TV ({i}) | cost | verdict")
}

/// The parameters and the figures at the defaults and tuned.
fn result_table(tuned: &TunedFile) -> String {
    let mut s = String::from("| tunable | unit | default | tuned |\n|---|---|---|---|\n");
    for p in &tuned.declared {
        s += &format!(
            "| {} | {} | {} | {} |\n",
            p.name,
            p.unit,
            num(p.default),
            num(tuned.parameters.get(&p.name).copied().unwrap_or(p.default))
        );
    }
    s += &format!(
        "\n| {} on {} | {} |\n|---|---|---|---|---|---|---|\n",
        tuned.controller,
        tuned.scenario,
        figure_header(tuned)
    );
    s += &format!("| defaults | {} |\n", figure_cells(&tuned.at_default));
    s += &format!("| tuned | {} |\n", figure_cells(&tuned.at_optimum));
    s
}

/// Points `(input HF RMS, tracking)`.
type Points = Vec<(f64, f64)>;

/// The feasible candidates' (HF RMS, tracking) and their non-dominated front, sorted by
/// effort.
pub(crate) fn front(evaluations: &[Candidate]) -> (Points, Points) {
    let mut points: Vec<(f64, f64)> = evaluations
        .iter()
        .filter(|c| c.rejected.is_none())
        .filter_map(|c| c.figures.as_ref())
        .map(|f| (f.input_hf_rms, f.tracking))
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut best = f64::INFINITY;
    let front = points
        .iter()
        .filter(|p| {
            let keep = p.1 < best;
            best = best.min(p.1);
            keep
        })
        .copied()
        .collect();
    (points, front)
}

/// The fronts of `tunes` (one per controller) into `path`; of one tune, its feasible
/// candidates too. The tracking axis is logarithmic: a front spans decades, from the stiff end
/// to the soft one.
pub(crate) fn plot_front(tunes: &[TunedFile], path: &Path) -> Result<(), Error> {
    let mut series = Vec::new();
    for t in tunes {
        let (points, front) = front(&t.evaluations);
        series.push(XySeries {
            label: format!("{} front", t.controller),
            points: front,
            style: XyStyle::Line,
        });
        if tunes.len() == 1 {
            series.push(XySeries {
                label: format!("{} candidates", t.controller),
                points,
                style: XyStyle::Points,
            });
        }
    }
    let first = &tunes[0];
    let (t, i) = units(first);
    plot_xy_scaled(
        &series,
        path,
        &format!(
            "{}: tracking against effort of the feasible candidates",
            first.scenario
        ),
        (&format!("input HF RMS ({i})"), &format!("tracking ({t})")),
        true,
    )
}
