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
//! ```
//! use pamkit::fit::{fit, FitData, FitKind, FitOptions, FittedModel};
//!
//! // F = F1(dl) p - F2(dl) sampled on a grid: dl in m, p absolute in bar, F in N.
//! let (mut dl, mut p, mut force) = (Vec::new(), Vec::new(), Vec::new());
//! for i in 0..12 {
//!     for k in 1..8 {
//!         let (x, p_bar) = (0.01 * i as f64, 1.0 + k as f64);
//!         let gauge_pa = (p_bar - 1.0) * 1e5;
//!         dl.push(x);
//!         p.push(p_bar);
//!         force.push((2.0e-3 - 1.0e-2 * x) * gauge_pa - 40.0 * x);
//!     }
//! }
//! let data = vec![
//!     ("dl_m".to_string(), dl),
//!     ("p_bar".to_string(), p),
//!     ("force_n".to_string(), force),
//! ];
//! let options = FitOptions { f1_degree: 1, f2_degree: 1, ..FitOptions::default() };
//! let train = FitData::from_columns(FitKind::Force, &options, "data", &data)?;
//! let result = fit(FitKind::Force, &options, &train, None)?;
//! assert!(result.report.fit_percent > 99.9);
//! assert!(matches!(result.model, FittedModel::Force { .. }));
//! # Ok::<(), pamkit::Error>(())
//! ```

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
