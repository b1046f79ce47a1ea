//! `pamkit fit merge`: writes a fitted model (the `--out` of `pamkit fit KIND`) into a rig's
//! parameter file, validated, for `pamkit sim --rig-file` ([`RigParams::apply`] says which
//! fields each kind writes).

use clap::Args;
use pamkit::error::Error;
use pamkit::fit::FittedModel;
use pamkit::plant::{RigName, RigParams};
use pamkit::table::write_atomically;
use serde_json::Value;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub(crate) struct MergeArgs {
    /// Rig whose parameters receive the model (see `pamkit rigs`).
    #[arg(long)]
    rig: String,
    /// Base parameter file (default: the rig's embedded parameters).
    #[arg(long, value_name = "FILE")]
    rig_file: Option<PathBuf>,
    /// The fitted model (`pamkit fit KIND --out`).
    #[arg(long, value_name = "FILE")]
    model: PathBuf,
    /// The merged parameter file to write.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
}

pub(crate) fn run(args: MergeArgs) -> Result<(), Error> {
    let rig: RigName = args.rig.parse()?;
    let mut params = RigParams::from_file_or_default(rig, args.rig_file.as_deref())?;
    let text = std::fs::read_to_string(&args.model).map_err(|e| Error::io(&args.model, e))?;
    let model: Value = serde_json::from_str(&text).map_err(|e| Error::json(&args.model, &e))?;
    let model = FittedModel::from_json(model, &args.model)?;
    let kind = model.kind();
    let warnings = params.apply_as(&model, &args.out)?;
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let out = params.to_json();
    write_atomically(&args.out, |w| {
        w.write_all(out.as_bytes())?;
        w.write_all(b"\n")
    })?;
    say!(
        "wrote {} ({} with the fitted {kind} model)",
        args.out.display(),
        rig.as_str()
    );
    Ok(())
}
