//! `pamkit demo`: the product's main job on the embedded default rig, no files needed:
//! `pamkit sim --rig linear-axis --scenario seed001-mismatch --controller nmpc-hjb`, the full
//! seed 001 cascade on the plant that differs from its model, writing the log, the summary,
//! the Fig. 4 plot and the solve-time histogram into one folder.

use super::sim::SimArgs;
use crate::error::Error;
use clap::{Args, Parser};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub(crate) struct DemoArgs {
    /// Output folder (created if missing): log.csv, summary.json, fig4.png, solve-time.png.
    #[arg(long, value_name = "DIR", default_value = "pamkit-out")]
    out: PathBuf,
    /// Scenario: seed001-mismatch (the rig-like plant) or seed001 (plant = model).
    #[arg(long, default_value = "seed001-mismatch")]
    scenario: String,
    /// Controller: nmpc-hjb or one of its ablations (see `pamkit sim --help`).
    #[arg(long, default_value = "nmpc-hjb")]
    controller: String,
    /// Simulated time, seconds; default: the scenario's 80 s.
    #[arg(long, value_name = "SECONDS")]
    duration: Option<f64>,
}

/// `sim`'s arguments parsed on their own.
#[derive(Parser, Debug)]
struct SimCommand {
    #[command(flatten)]
    args: SimArgs,
}

pub(crate) fn run(demo: DemoArgs) -> Result<(), Error> {
    let out = |name: &str| demo.out.join(name).to_string_lossy().into_owned();
    let mut argv = vec![
        "sim".to_string(),
        "--rig".into(),
        "linear-axis".into(),
        "--scenario".into(),
        demo.scenario.clone(),
        "--controller".into(),
        demo.controller.clone(),
        "--log".into(),
        out("log.csv"),
        "--summary".into(),
        out("summary.json"),
        "--plot".into(),
        out("fig4.png"),
        "--histogram".into(),
        out("solve-time.png"),
    ];
    if let Some(d) = demo.duration {
        argv.extend(["--duration".into(), d.to_string()]);
    }
    eprintln!("pamkit {}", argv.join(" "));
    let sim = SimCommand::try_parse_from(&argv)
        .map_err(|e| Error::invalid("demo", e.to_string().trim().to_string()))?;
    std::fs::create_dir_all(&demo.out).map_err(|e| Error::io(&demo.out, e))?;
    super::sim::run(sim.args)
}
