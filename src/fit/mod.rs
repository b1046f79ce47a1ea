//! Typed fitting: the model classes of the seeds fitted to logs, the library behind
//! `pamkit fit KIND` and Python's `pamkit.fit`.
//!
//! - [`FitKind`]: the model class (force, volume, hysteresis, aspi, dynamic-hysteresis, pma,
//!   pressure) with its column roles.
//! - [`FitOptions`]: every option of every kind, with documented defaults (serde: a JSON
//!   object or Python dict may name just what it changes; unknown fields are errors).
//! - [`FitData`]: the samples by role, from a table or from columns in memory.
//! - [`fit`]: fits a kind and scores a validation log, giving a [`Fit`]: the [`FittedModel`]
//!   (the model file), the [`FitReport`] (DESIGN.md's fit-report contract) and a [`FitPlot`].
//! - [`crate::plant::RigParams::apply`] writes a fitted model into a rig's parameters (what
//!   `pamkit fit merge` writes).
//!
//! Reading files (CSV, MAT-file variables, several for a joint fit, `--split`) and drawing
//! the plot stay with the caller (`pamkit fit`).
//!
//! The crate's front page fits a force polynomial from columns in memory; docs/identification.md
//! (tested with the crate's doctests) fits one and writes it into a rig.

mod apply;
mod data;
mod dynamic;
mod hysteresis;
mod kind;
mod model;
mod options;
mod outcome;
mod pma;
mod pressure;
mod report;
mod static_fit;
mod units;

/// docs/identification.md, whose Rust example runs with the doctests.
#[cfg(doctest)]
#[doc = include_str!("../../docs/identification.md")]
pub struct IdentificationDoc;

pub use data::FitData;
pub use kind::FitKind;
pub use model::{FittedModel, ValveModel};
pub use options::{FitOptions, PressureReference};
pub use outcome::FitPlot;
pub use report::{FitReport, ValidationReport};

use crate::error::Error;

/// A fit: the model, its report and its chart.
#[derive(Clone, Debug)]
pub struct Fit {
    /// The fitted model (the model file).
    pub model: FittedModel,
    /// The fit report (the report file).
    pub report: FitReport,
    /// The chart of measured against model.
    pub plot: FitPlot,
}

/// Fits `kind` with `options` to `train` and scores it on `validation` (the same columns)
/// if given. `options` are checked ([`FitOptions::validate`]) first.
pub fn fit(
    kind: FitKind,
    options: &FitOptions,
    train: &FitData,
    validation: Option<&FitData>,
) -> Result<Fit, Error> {
    options.validate()?;
    let outcome = match kind {
        FitKind::Force | FitKind::Volume => static_fit::fit(kind, options, train, validation),
        FitKind::Hysteresis | FitKind::Aspi => hysteresis::fit(kind, options, train, validation),
        FitKind::DynamicHysteresis => dynamic::fit(options, train, validation),
        FitKind::Pma => pma::fit(options, train, validation),
        FitKind::Pressure => pressure::fit(options, train, validation),
    }?;
    let report = FitReport::new(kind, train, validation, &outcome);
    Ok(Fit {
        model: outcome.model,
        report,
        plot: outcome.plot,
    })
}
