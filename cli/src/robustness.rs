//! `pamkit robustness`: closed-loop Monte Carlo over a fit's uncertainty and parameter
//! spreads (`pamkit::robustness`), with `--shard K/N` and `pamkit robustness merge`.

use crate::robustness_output::write_outputs;
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use pamkit::cascade::controller_design::ControllerDesign;
use pamkit::cascade::controller_id::ControllerId;
use pamkit::cascade::controllers::{controller_names, controller_names_of, controllers_for};
use pamkit::cascade::scenario::Scenario;
use pamkit::control::tunable::Tuning;
use pamkit::error::Error;
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::{RigName, RigParams};
use pamkit::robustness::force_fit::ForceFit;
use pamkit::robustness::plan::SweepPlan;
use pamkit::robustness::report::{merge, Report, Shard, SweepSpec};
use pamkit::robustness::spread::parse_spreads;
use pamkit::robustness::sweep::SweepLoop;
use pamkit::tune::outcome::read_tuning;
use std::path::PathBuf;

/// Most samples of one sweep: 10^6 runs of 0.3 s are about four core-days, beyond which a
/// sweep should be planned in shards anyway; the cap keeps the index list bounded.
pub const MAX_SAMPLES: u64 = 1_000_000;

#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub(crate) struct RobustnessArgs {
    #[command(subcommand)]
    action: Option<RobustnessAction>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(Subcommand, Debug)]
enum RobustnessAction {
    /// Combine the reports of every shard of one sweep (`--shard K/N`) into the report of the
    /// whole sweep, equal to a single run's (the worst sample's Fig. 4 is drawn by the shard
    /// that ran it).
    Merge(MergeArgs),
}

#[derive(Args, Debug)]
struct MergeArgs {
    /// The shards' report files (`robustness.json` of each shard's --out).
    #[arg(required = true, value_name = "SHARD.json")]
    shards: Vec<PathBuf>,
    /// Output folder of the merged report, CSV and histograms.
    #[arg(long, value_name = "DIR", default_value = "pamkit-robustness")]
    out: PathBuf,
}

#[derive(Args, Debug)]
struct RunArgs {
    /// Rig (see `pamkit rigs`).
    #[arg(long, default_value = "linear-axis")]
    rig: String,
    /// Rig parameter file (as printed by `pamkit rig show`); default: embedded.
    #[arg(long, value_name = "FILE")]
    rig_file: Option<PathBuf>,
    /// Built-in scenario (see `pamkit sim --help`).
    #[arg(long, required = true)]
    scenario: Option<String>,
    /// Closed-loop controller (see `pamkit sim --help`).
    #[arg(long, required = true)]
    controller: Option<String>,
    /// Samples of the sweep (over all shards).
    #[arg(long, default_value_t = 100)]
    samples: u64,
    /// Seed: sample i draws from a generator seeded by (seed, i) alone.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Force model of `pamkit fit force --out`: the controller's nominal characteristic.
    #[arg(long, value_name = "FILE", requires = "report")]
    model: Option<PathBuf>,
    /// That fit's report (`--report`): coefficients and covariance, from which each sample's
    /// plant characteristic is drawn.
    #[arg(long, value_name = "FILE", requires = "model")]
    report: Option<PathBuf>,
    /// FIELD=PERCENT: a rig parameter drawn as value (1 + PERCENT/100 z), z standard normal
    /// (PERCENT is one sigma); FIELD is a dotted path of `pamkit rig show`, e.g.
    /// carriage_mass_kg, friction.viscous, friction.coulomb, valve.supply_pa,
    /// valve.nominal_flow_l_per_min. Repeatable.
    #[arg(long, value_name = "FIELD=PERCENT")]
    spread: Vec<String>,
    /// Run only shard K of N: the samples i with i % N == K - 1 (K from 1).
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Simulated time per run, seconds; default: the scenario's.
    #[arg(long, value_name = "SECONDS")]
    duration: Option<f64>,
    /// Sample time, seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = 1e-3)]
    sample_time_s: f64,
    /// Linear-axis cascades: outer (NMPC) sample time, seconds.
    #[arg(long, value_name = "SECONDS")]
    outer_sample_time_s: Option<f64>,
    /// Worker threads (default: rayon's, one per core); the results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Tuned values of the controller (the --out of `pamkit tune`); default: as declared.
    #[arg(long, value_name = "FILE")]
    tuned: Option<PathBuf>,
    /// The plant the samples are drawn about, when it is not the --rig-file (which stays the
    /// controller's model); same format.
    #[arg(long, value_name = "FILE")]
    plant_file: Option<PathBuf>,
    /// Output folder: robustness.json, samples.csv, moving-error.png, effort.png,
    /// worst-fig4.png.
    #[arg(long, value_name = "DIR", default_value = "pamkit-robustness")]
    out: PathBuf,
}

pub(crate) fn run(args: RobustnessArgs) -> Result<(), Error> {
    match args.action {
        Some(RobustnessAction::Merge(m)) => run_merge(m),
        None => run_sweep(args.run),
    }
}

fn run_merge(args: MergeArgs) -> Result<(), Error> {
    let reports = args
        .shards
        .iter()
        .map(|p| Report::read(p))
        .collect::<Result<Vec<_>, Error>>()?;
    let names: Vec<String> = args
        .shards
        .iter()
        .map(|p| p.display().to_string())
        .collect();
    let report = merge(reports, &names)?;
    write_outputs(&report, &args.out, None)?;
    print_report(&report);
    Ok(())
}

/// The scenario `name` on `rig` with a closed-loop controller that fits it.
fn scenario_for(rig: RigName, name: &str, controller: &str) -> Result<Scenario, Error> {
    let scenario = pamkit::api::scenario_run::builtin_on(rig, name)?;
    let fitting = controller_names_of(&controllers_for(&scenario));
    if !fitting.contains(&controller) {
        let known = controller_names(rig).contains(&controller);
        return Err(Error::invalid(
            "controller",
            format!(
                "{controller} {} scenario {name} (closed loops: {})",
                if known {
                    "does not fit"
                } else {
                    "is not a closed-loop controller of"
                },
                fitting.join(", ")
            ),
        ));
    }
    Ok(scenario)
}

fn run_sweep(args: RunArgs) -> Result<(), Error> {
    let (name, controller) = match (&args.scenario, &args.controller) {
        (Some(s), Some(c)) => (s.as_str(), c.as_str()),
        _ => {
            return Err(Error::invalid(
                "scenario",
                "needs --scenario and --controller",
            ))
        }
    };
    if args.samples == 0 || args.samples > MAX_SAMPLES {
        return Err(Error::invalid(
            "samples",
            format!("must be in [1, {MAX_SAMPLES}], got {}", args.samples),
        ));
    }
    let rig: RigName = args.rig.parse()?;
    let scenario = scenario_for(rig, name, controller)?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let base = RigParams::from_file_or_default(rig, args.rig_file.as_deref())?;
    let force = match (&args.model, &args.report) {
        (Some(m), Some(r)) => Some(ForceFit::read(m, r)?),
        _ => None,
    };
    let base_json: serde_json::Value =
        serde_json::from_str(&base.to_json()).expect("rig parameters are JSON");
    let plant = args
        .plant_file
        .as_ref()
        .map(|path| RigParams::from_file(rig, path))
        .transpose()?;
    // The spreads are drawn about the plant's values where there is a plant file.
    let spread_base = match &plant {
        Some(p) => serde_json::from_str(&p.to_json()).expect("rig parameters are JSON"),
        None => base_json,
    };
    let spreads = parse_spreads(&args.spread, &spread_base)?;
    let mut plan = SweepPlan::new(rig, base, force, spreads, args.seed)?;
    if let Some(p) = &plant {
        plan = plan.about_plant(p)?;
    }
    // The integrator of `pamkit sim`'s defaults: RK4 with the rig's own substeps.
    let substeps = plan
        .nominal
        .simulator()?
        .default_substeps(args.sample_time_s)
        .max(1);
    let options = SimOptions {
        duration_s: args.duration.unwrap_or(scenario.duration_s),
        sample_time_s: args.sample_time_s,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps,
        },
    };
    options.validate()?;
    let spec = SweepSpec {
        rig: rig.as_str().into(),
        scenario: scenario.name.clone(),
        controller: controller.into(),
        samples: args.samples,
        seed: args.seed,
        duration_s: options.duration_s,
        sample_time_s: options.sample_time_s,
        rig_file: args.rig_file.as_ref().map(|p| p.display().to_string()),
        force_fit: args
            .model
            .as_ref()
            .zip(args.report.as_ref())
            .map(|(m, r)| [m.display().to_string(), r.display().to_string()]),
        spreads: plan
            .spreads
            .iter()
            .map(|(s, _)| format!("{}={}", s.field, s.percent))
            .collect(),
        parameter_names: plan.parameter_names(),
        plant_file: args.plant_file.as_ref().map(|p| p.display().to_string()),
        tuned: args.tuned.as_ref().map(|p| p.display().to_string()),
    };
    let indices: Vec<u64> = match shard {
        Some(s) => s.indices(args.samples).collect(),
        None => (0..args.samples).collect(),
    };
    let tuning = match &args.tuned {
        Some(path) => read_tuning(path, controller)?,
        None => Tuning::none(),
    };
    let id = ControllerId::parse_on(controller, rig)?;
    let design = ControllerDesign::new(id, &plan.nominal, &tuning)?;
    let sweep = SweepLoop {
        scenario: &scenario,
        design: &design,
        options: &options,
        outer_sample_time_s: args.outer_sample_time_s,
    };
    let bar = ProgressBar::new(indices.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{spinner} robustness [{bar:40}] {pos}/{len} runs {eta}")
            .expect("static template")
            .progress_chars("=> "),
    );
    let started = std::time::Instant::now();
    let done = || bar.inc(1);
    let rows = match args.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()
            .map_err(|e| Error::invalid("threads", e.to_string()))?
            .install(|| sweep.run_all(&plan, &indices, &done)),
        None => sweep.run_all(&plan, &indices, &done),
    };
    bar.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();
    let report = Report::from_rows(spec, shard, rows);
    eprintln!(
        "{} runs in {elapsed:.2} s on {} threads: {:.2} runs/s",
        indices.len(),
        args.threads.unwrap_or_else(rayon::current_num_threads),
        indices.len() as f64 / elapsed
    );
    write_outputs(&report, &args.out, Some((&sweep, &plan)))?;
    print_report(&report);
    Ok(())
}

/// The report's headline figures on stdout.
fn print_report(r: &Report) {
    let s = &r.spec;
    say!(
        "{} on {}, controller {}: {} samples{}, {} failed",
        s.scenario,
        s.rig,
        s.controller,
        r.samples,
        r.shard.map_or(String::new(), |k| format!(
            " (shard {}/{} of {})",
            k.k, k.n, s.samples
        )),
        r.failures.len()
    );
    for (name, f) in &r.figures {
        say!(
            "  {name:<38} mean {:.4e}  p50 {:.4e}  p90 {:.4e}  p99 {:.4e}  max {:.4e}",
            f.mean,
            f.p50,
            f.p90,
            f.p99,
            f.max
        );
    }
    for t in &r.targets {
        say!(
            "  target {} {} {}: met by {} ({:.1} %)",
            t.figure,
            t.comparison,
            t.limit,
            t.met,
            100.0 * t.fraction_met
        );
    }
    if let Some(all) = r.all_targets_fraction {
        say!(
            "  every target at once: {:.1} % of the samples",
            100.0 * all
        );
    }
    if let Some(w) = &r.worst {
        say!(
            "  worst sample {} ({} = {:.4e})",
            w.index,
            w.figure,
            w.value
        );
    }
    for f in r.failures.iter().take(5) {
        say!("  failed sample {}: {}", f.index, f.reason);
    }
}
