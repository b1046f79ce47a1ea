//! `pamkit bench fit-rig`: the whole-rig fit of `pamkit fit rig`, timed: the default
//! experiments run once on a rig (the embedded linear axis or `--rig-file`), then the fit
//! repeated on their logs (in memory: what is timed is the fit, not the CSV parser).

use super::sim::progress_bar;
use clap::Args;
use pamkit::error::Error;
use pamkit::identify::{
    fit_linear_axis, DynamicExperiment, DynamicLog, RigFitSettings, StaticExperiment, StaticLog,
};
use pamkit::plant::{RigName, RigParams};
use pamkit_nmpc::TimingStats;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug)]
pub(crate) struct FitRigBenchArgs {
    /// The rig the experiments run on (linear-axis parameters; default: embedded).
    #[arg(long, value_name = "FILE")]
    rig_file: Option<PathBuf>,
    /// Duration of the dynamic experiment, s.
    #[arg(long, value_name = "S", default_value_t = 120.0)]
    duration: f64,
    /// Repetitions of the fit.
    #[arg(long, default_value_t = 10)]
    runs: usize,
}

pub(crate) fn fit_rig(args: FitRigBenchArgs) -> Result<(), Error> {
    pamkit::limits::check(&pamkit::limits::BENCH_RUNS, "runs", args.runs)?;
    if args.runs == 0 {
        return Err(Error::invalid("runs", "must be at least 1"));
    }
    let params = RigParams::from_file_or_default(RigName::LinearAxis, args.rig_file.as_deref())?;
    let RigParams::LinearAxis(rig) = params else {
        return Err(Error::invalid(
            "--rig-file",
            "must hold linear-axis parameters",
        ));
    };
    crate::signals::install()?;
    let dynamic = DynamicExperiment {
        duration_s: args.duration,
        ..DynamicExperiment::default()
    }
    .run(&rig, &mut |_, _| {})?;
    let samples = dynamic.log.rows();
    let dynamic = DynamicLog::from_log("dynamic experiment", &dynamic.log)?;
    let stat = StaticLog::from_log("static experiment", &StaticExperiment::default().run(&rig)?)?;
    let bar = progress_bar(args.runs as u64);
    let mut times_us = Vec::with_capacity(args.runs);
    for k in 0..args.runs {
        if pamkit::interrupt::requested() {
            return Err(Error::Interrupted { t_s: 0.0 });
        }
        let started = Instant::now();
        let fit = fit_linear_axis(
            &rig,
            std::slice::from_ref(&dynamic),
            Some(&stat),
            &RigFitSettings::default(),
        )?;
        times_us.push(started.elapsed().as_secs_f64() * 1e6);
        std::hint::black_box(fit);
        bar.set_position(k as u64 + 1);
    }
    bar.finish_and_clear();
    let stats = TimingStats::from_samples(&mut times_us).expect("at least one run");
    say!(
        "fit rig on a {} s log at 1 kHz ({samples} samples) and the 312-point static log, {} runs: \
         min {:.3} s, median {:.3} s, p99 {:.3} s, max {:.3} s",
        args.duration,
        args.runs,
        stats.min_us * 1e-6,
        stats.median_us * 1e-6,
        stats.p99_us * 1e-6,
        stats.max_us * 1e-6
    );
    Ok(())
}
