//! `pamkit inspect FILE.mat`: the variables of a MAT-file, their shapes and classes, and which
//! of them `pamkit fit --log FILE.mat --variable NAME` can read.

use clap::Args;
use pamkit::error::Error;
use pamkit::table::mat::{dims_text, MatFile, MatValue};
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `pamkit inspect`.
#[derive(Args, Debug)]
pub(crate) struct InspectArgs {
    /// The MAT-file (version 5, compressed or not).
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// Column names of a readable variable: a struct's fields, or `--columns` for a matrix.
fn columns(v: &Option<MatValue>) -> String {
    match v {
        Some(MatValue::Columns(c)) => c
            .iter()
            .map(|(n, _)| n.as_str())
            .collect::<Vec<_>>()
            .join(","),
        Some(MatValue::Matrix { cols, .. }) => format!("unnamed: --columns with {cols} names"),
        None => String::new(),
    }
}

pub(crate) fn run(args: InspectArgs) -> Result<(), Error> {
    let file = MatFile::open(&args.file)?;
    if args.json {
        let vars: Vec<_> = file
            .variables
            .iter()
            .map(|v| {
                json!({"name": v.name, "class": v.class, "dims": v.dims,
                       "readable": v.value.is_some(), "columns": columns(&v.value), "note": v.note})
            })
            .collect();
        let out = json!({"file": args.file.display().to_string(), "header": file.header,
                         "variables": vars, "notes": file.notes});
        say!(
            "{}",
            serde_json::to_string_pretty(&out).expect("JSON values serialise")
        );
        return Ok(());
    }
    say!("{}: {}", args.file.display(), file.header);
    let width = file
        .variables
        .iter()
        .map(|v| v.name.len())
        .max()
        .unwrap_or(4)
        .max(4);
    say!("{:width$}  {:>10}  {:<14}  log?", "name", "size", "class");
    for v in &file.variables {
        let what = match &v.note {
            None => format!("yes ({})", columns(&v.value)),
            Some(n) => format!("no: {n}"),
        };
        say!(
            "{:width$}  {:>10}  {:<14}  {what}",
            v.name,
            dims_text(&v.dims),
            v.class
        );
    }
    for n in &file.notes {
        say!("note: {n}");
    }
    Ok(())
}
