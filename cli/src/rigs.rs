//! `pamkit rigs` and `pamkit rig show`.

use clap::Subcommand;
use pamkit::error::Error;
use pamkit::plant::datasheet::fit_datasheet_force;
use pamkit::plant::{RigName, RigParams};
use std::path::PathBuf;

#[derive(Subcommand, Debug)]
pub(crate) enum RigAction {
    /// Print the rig's parameters as JSON (the embedded default, or a validated --rig-file):
    /// copy, edit and pass back with `pamkit sim --rig-file`.
    Show {
        /// Rig name (see `pamkit rigs`).
        name: String,
        /// Parameter file to validate and print instead of the default.
        #[arg(long, value_name = "FILE")]
        rig_file: Option<PathBuf>,
    },
}

pub(crate) fn list() -> Result<(), Error> {
    for rig in RigName::ALL {
        say!("{:<16} {}", rig.as_str(), rig.description());
    }
    let (_, m) = fit_datasheet_force(1.0)?;
    say!();
    say!(
        "Muscle force of every muscle rig: least-squares fit F = F1(dl) p - F2(dl) (cubic F1, quintic F2)\n\
         to the Festo DMSP-20 datasheet ({} points): NRMSE {:.4}, fit {:.1} %, R^2 {:.4}.",
        m.samples, m.nrmse, m.fit_percent, m.r2
    );
    say!("`pamkit rig show NAME` prints a rig's parameters as JSON.");
    Ok(())
}

pub(crate) fn run(action: RigAction) -> Result<(), Error> {
    match action {
        RigAction::Show { name, rig_file } => {
            let rig: RigName = name.parse()?;
            let params = RigParams::from_file_or_default(rig, rig_file.as_deref())?;
            say!("{}", params.to_json());
            Ok(())
        }
    }
}
