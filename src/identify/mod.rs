//! Identification of a rig pamkit has never seen: the experiments, the whole-rig fit and its
//! validation (the chain of `docs/identify-then-control.md`).
//!
//! 1. [`StaticExperiment`]: the carriage clamped, the pressures stepped, each muscle's force
//!    and volume measured (seed 001 section 2: "identified by measurement").
//! 2. [`DynamicExperiment`]: the free carriage excited through a simple stabilising loop,
//!    logged with the rig's sensors.
//! 3. [`fit_linear_axis`]: every model the seed 001 cascade uses, from those logs, into a
//!    complete rig file, with standard errors and a free-run validation.
//!
//! What the logs can and cannot determine is stated in [`rig_fit`].

pub mod dynamic_experiment;
pub mod excitation;
pub mod free_run;
pub mod instruments;
pub mod mechanics_fit;
pub mod muscle_fit;
pub mod pressure_fit;
pub mod rig_fit;
pub mod rig_logs;
pub mod rig_report;
pub mod static_experiment;

pub use dynamic_experiment::{DynamicExperiment, DynamicRun};
pub use rig_fit::{fit_linear_axis, RigFit, RigFitSettings};
pub use rig_logs::{DynamicLog, StaticLog};
pub use rig_report::RigFitReport;
pub use static_experiment::StaticExperiment;
