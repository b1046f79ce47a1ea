//! The `pamkit` command line over the `pamkit` library: what a front end owns and the library
//! does not: argument parsing (clap), progress bars (indicatif), the SIGINT/SIGTERM handler
//! that sets the library's stop flag (`signals.rs`), plots (plotters, [`plot`]), Markdown
//! tables and the files each subcommand writes. The numbers all come from the library; a
//! subcommand maps its flags onto the library's typed options (`pamkit::fit::FitOptions`,
//! `pamkit::Scenario`, `pamkit::ControllerId`, the settings structs) and writes the results.
//!
//! Public surface: [`main`] (the binary's entry point) and [`plot`] (the figures of the
//! examples that draw them); every subcommand module is private.

/// `println!` that ends the process quietly when stdout is closed (`pamkit ... | head`)
/// instead of panicking on the broken pipe.
macro_rules! say {
    () => {
        $crate::write_stdout(format_args!(""))
    };
    ($($arg:tt)*) => {
        $crate::write_stdout(format_args!($($arg)*))
    };
}

mod bench;
mod bench_cascade;
mod bench_fit_rig;
mod bench_scaling;
mod compare;
mod demo;
mod experiment;
mod export;
pub(crate) mod fit;
mod fit_kinds;
mod fit_log;
mod fit_merge;
mod fit_rig;
mod inspect;
pub mod plot;
mod reference;
mod rigs;
mod robustness;
mod robustness_output;
mod scenario_run;
mod signals;
mod sim;
mod study;
mod synth;
mod tune;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// pamkit: models, simulation and control of pneumatic-muscle rigs.
#[derive(Parser, Debug)]
#[command(name = "pamkit", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// List the built-in rigs.
    Rigs,
    /// Inspect one rig's parameters.
    Rig {
        #[command(subcommand)]
        action: rigs::RigAction,
    },
    /// The main job on the embedded rig: the seed 001 cascade on seed001-mismatch, outputs in
    /// ./pamkit-out/.
    Demo(demo::DemoArgs),
    /// Simulate a rig: open loop (--input), or along a scenario with a controller.
    Sim(sim::SimArgs),
    /// Sample a scenario's reference with its derivatives and the rig's feedforward.
    Reference(reference::ReferenceArgs),
    /// Fit a model class of the seeds to a log (model JSON, report JSON, plot).
    Fit {
        #[command(subcommand)]
        action: fit::FitAction,
    },
    /// Run an identification experiment on a simulated rig (--rig-file: the true plant):
    /// the logs `pamkit fit rig` reads (docs/identify-then-control.md).
    Experiment(experiment::ExperimentArgs),
    /// List the variables of a MAT-file log: names, shapes, classes, which are readable logs.
    Inspect(inspect::InspectArgs),
    /// Run every controller of a scenario: Markdown table, comparison JSON, overlay plot.
    Compare(compare::CompareArgs),
    /// Measure controller solve times against the sampling budget.
    Bench {
        #[command(subcommand)]
        action: bench::BenchAction,
    },
    /// Synthesise controllers offline (HJB power series, scheduled tables).
    Synth {
        #[command(subcommand)]
        action: synth::SynthAction,
    },
    /// Closed-loop Monte Carlo: N runs of a scenario on plants drawn from a fit's
    /// uncertainty and parameter spreads; report, per-sample CSV, plots (`docs/robustness.md`).
    Robustness(robustness::RobustnessArgs),
    /// Tune a controller's declared tunables in closed loop on one cost (tracking + weight x
    /// input HF RMS, within limits); `--list` prints them (`docs/tuning.md`).
    Tune(tune::TuneArgs),
    /// Run a design study of the seeds (`--list`): figures, a table with the verdict against
    /// the seed's statement, and plots.
    Study(study::StudyArgs),
    /// Evaluate a law file (from `pamkit synth hjb`) at a state: prints u and V.
    Eval(synth::EvalArgs),
    /// Export a controller configuration (JSON for the C ABI of ffi/), or a law or table as
    /// C99 source (`export c`).
    Export(export::ExportArgs),
}

/// Runs the command line; returns the process exit code.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Rigs => rigs::list(),
        Command::Rig { action } => rigs::run(action),
        Command::Demo(args) => demo::run(args),
        Command::Sim(args) => sim::run(args),
        Command::Reference(args) => reference::run(args),
        Command::Bench { action } => bench::run(action),
        Command::Synth { action } => synth::run(action),
        Command::Eval(args) => synth::run_eval(args),
        Command::Export(args) => export::run(args),
        Command::Fit { action } => fit::run(action),
        Command::Experiment(args) => experiment::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Inspect(args) => inspect::run(args),
        Command::Robustness(args) => robustness::run(args),
        Command::Tune(args) => tune::run(args),
        Command::Study(args) => study::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Writes one line to stdout; exits with success if the reader has gone away.
pub(crate) fn write_stdout(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(args).and_then(|_| out.write_all(b"\n")) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to stdout: {e}");
        std::process::exit(1);
    }
}
