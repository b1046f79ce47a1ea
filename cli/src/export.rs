//! `pamkit export`: the self-contained controller configuration of a scenario
//! (`pamkit::export::controller_file`), and `pamkit export c`: C99 source of a law or a table
//! (`pamkit::export::c_source`).

use clap::{Args, Subcommand};
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::control::tunable::Tuning;
use pamkit::error::Error;
use pamkit::export::c_source::{law_source, table_source, CSource};
use pamkit::export::ControllerFile;
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::{RigName, RigParams};
use pamkit::table::write_atomically;
use pamkit::tune::outcome::read_tuning;
use pamkit_hjb::{Law, ScheduledTable};
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub(crate) struct ExportArgs {
    #[command(subcommand)]
    action: Option<ExportAction>,
    /// Rig (the linear axis's cascades are exported).
    #[arg(long, default_value = "linear-axis")]
    rig: String,
    /// Rig parameter file (JSON, as printed by `pamkit rig show NAME`); default: embedded.
    #[arg(long, value_name = "FILE")]
    rig_file: Option<PathBuf>,
    /// Scenario whose reference (and plant: seed001 nominal, seed001-mismatch) is exported.
    #[arg(long, default_value = "seed001")]
    scenario: String,
    /// Controller: nmpc-hjb or one of its ablations.
    #[arg(long, default_value = "nmpc-hjb")]
    controller: String,
    /// Inner sample time, seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = 1e-3)]
    sample_time_s: f64,
    /// Plant integrator steps per sample (RK4); default: the rig's own, as `pamkit sim`.
    #[arg(long)]
    substeps: Option<u32>,
    /// Output configuration JSON.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Tuned values of the cascade (the --out of `pamkit tune`); default: as declared.
    #[arg(long, value_name = "FILE")]
    tuned: Option<PathBuf>,
    /// The plant the file's simulated plant is built from, when it is not the --rig-file
    /// (which stays the controller's model): `plant_params` in the file.
    #[arg(long, value_name = "FILE")]
    plant_file: Option<PathBuf>,
}

#[derive(Subcommand, Debug)]
enum ExportAction {
    /// Dependency-free C99 source (.c and .h beside it) of a law or a scheduled table.
    C(CArgs),
}

#[derive(Args, Debug)]
struct CArgs {
    /// Law file of `pamkit synth hjb`.
    #[arg(
        long,
        value_name = "FILE",
        conflicts_with = "table",
        required_unless_present = "table"
    )]
    law: Option<PathBuf>,
    /// Table file of `pamkit synth pressure-table`.
    #[arg(long, value_name = "FILE")]
    table: Option<PathBuf>,
    /// Output .c file; the header is written beside it with the extension .h.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Prefix of the generated C symbols; default: the output file's stem.
    #[arg(long)]
    name: Option<String>,
}

/// Runs `pamkit export ...`.
pub(crate) fn run(args: ExportArgs) -> Result<(), Error> {
    match args.action {
        Some(ExportAction::C(c)) => run_c(c),
        None => run_controller(&args),
    }
}

fn run_controller(args: &ExportArgs) -> Result<(), Error> {
    let out = args
        .out
        .as_ref()
        .ok_or_else(|| Error::invalid("out", "give --out FILE"))?;
    let rig: RigName = args.rig.parse()?;
    let scenario = Scenario::builtin(args.scenario.parse::<ScenarioName>()?);
    if scenario.rig != rig {
        return Err(Error::invalid(
            "rig",
            format!(
                "scenario {} runs on {}",
                args.scenario,
                scenario.rig.as_str()
            ),
        ));
    }
    let params = RigParams::from_file_or_default(rig, args.rig_file.as_deref())?;
    let RigParams::LinearAxis(p) = &params else {
        return Err(Error::invalid(
            "rig",
            "export covers the linear axis's cascades",
        ));
    };
    let substeps = match args.substeps {
        Some(s) => s,
        None => params.simulator()?.default_substeps(args.sample_time_s),
    };
    let options = SimOptions {
        duration_s: scenario.duration_s,
        sample_time_s: args.sample_time_s,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps,
        },
    };
    let tuning = match &args.tuned {
        Some(path) => read_tuning(path, &args.controller)?,
        None => Tuning::none(),
    };
    let mut file =
        ControllerFile::export_tuned(p, &scenario, (&args.controller, &tuning), &options)?;
    if let Some(path) = &args.plant_file {
        match RigParams::from_file(RigName::LinearAxis, path)? {
            RigParams::LinearAxis(plant) => file.plant_params = Some(plant),
            other => {
                return Err(Error::invalid(
                    "plant-file",
                    format!(
                        "{} holds {} parameters",
                        path.display(),
                        other.name().as_str()
                    ),
                ))
            }
        }
        file.validate()?;
    }
    let json = file.to_json()?;
    write_atomically(out, |w| writeln!(w, "{json}"))?;
    say!(
        "wrote {} ({} on {}, {} bytes)",
        out.display(),
        args.controller,
        scenario.name,
        json.len() + 1
    );
    Ok(())
}

fn read(path: &Path) -> Result<String, Error> {
    std::fs::read_to_string(path).map_err(|e| Error::io(path, e))
}

fn run_c(args: CArgs) -> Result<(), Error> {
    let header_path = args.out.with_extension("h");
    let header_name = header_path
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| Error::invalid("out", "needs a file name"))?
        .to_string();
    let prefix = match &args.name {
        Some(n) => n.clone(),
        None => args
            .out
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default()
            .replace(['-', '.'], "_"),
    };
    let in_file = |path: &Path, e: pamkit_hjb::HjbError| {
        Error::invalid(path.display().to_string(), e.to_string())
    };
    let CSource { header, source } = match (&args.law, &args.table) {
        (Some(path), _) => {
            let law = Law::from_json(&read(path)?).map_err(|e| in_file(path, e))?;
            law_source(&law, &prefix, &header_name)?
        }
        (None, Some(path)) => {
            let table = ScheduledTable::from_json(&read(path)?).map_err(|e| in_file(path, e))?;
            table_source(&table, &prefix, &header_name)?
        }
        (None, None) => return Err(Error::invalid("law", "give --law FILE or --table FILE")),
    };
    write_atomically(&header_path, |w| w.write_all(header.as_bytes()))?;
    write_atomically(&args.out, |w| w.write_all(source.as_bytes()))?;
    say!("wrote {} and {}", args.out.display(), header_path.display());
    Ok(())
}
