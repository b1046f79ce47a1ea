//! # pamkit
//!
//! Optimisation-centric control of pneumatic-muscle rigs, as a library: the rigs of the seeds
//! as simulation models, typed fits of their models to logs, their controllers, and the one
//! closed-loop engine that runs any controller (pamkit's or yours) on any plant (pamkit's or
//! yours) with sensors, faults, a log and the summary with its effort figures. The command
//! line (`pamkit`, crate `pamkit-cli`), the Python package and the C ABI are front ends over
//! this library; it links none of them (no argument parsing, progress bars, signal handlers
//! or plots here: [`interrupt`] is only a stop flag a front end may set).
//!
//! Conventions: SI units inside the code; absolute pressures in the states; pressures in bar
//! at the edges (logs, plots, command line), because that is how rigs are read.
//!
//! The closed loops ([`cascade`]) compose the solver crates: `pamkit-nmpc` (the NMPC of seed
//! 001 sections 4-5), `pamkit-hjb` (Lukes' HJB synthesis, seed 001 section 3),
//! `pamkit-flatness` (references and inverse dynamics, seed 001 eq. 16 and 41-47, seed 003
//! eq. 13-31) with the controllers of seeds 000, 002 and 003 in [`control`]. The algebra and
//! the estimators live in the member crates `pamkit-poly` and `pamkit-identification`.
//!
//! Fitting ([`fit`]) is typed: a [`fit::FitKind`], [`fit::FitOptions`] (serde, every field
//! optional with a documented default), the samples ([`fit::FitData`], from a table or
//! columns in memory), and the [`fit::FittedModel`] and [`fit::FitReport`] that `pamkit fit`
//! writes; [`plant::RigParams::apply`] writes a fitted model into a rig's parameters.
//!
//! # The public surface
//!
//! The types most programs need are re-exported at the root:
//!
//! | layer | items |
//! |---|---|
//! | rigs and their parameters | [`RigName`], [`RigParams`] (`plant`: models, muscle, valve, sensors, integrators) |
//! | fitting | [`FitKind`], [`FitOptions`], [`FitData`], [`FittedModel`], [`FitReport`], [`fit::fit`] |
//! | controllers | the [`Controller`] trait and its [`StepStatus`]; [`ControllerId`], the registry of the built-in ones (`cascade::controllers` builds them) |
//! | scenarios | [`Scenario`] (reference, plant and mismatch, sensors, initial state, load, sample time as fields), [`ScenarioName`] |
//! | running | [`SimOptions`]; [`run_closed_loop`] (a built-in rig under any controller), [`Rig`] and [`run_rig`] (your own plant under any controller), [`SimSummary`] |
//! | errors | [`Error`]: misuse and bad input, naming the field, file or line |
//!
//! Below them, by layer (each imports only those above it; `tests/layers.rs` checks it):
//! [`units`], [`figure`], [`interrupt`], [`error`], [`limits`], [`table`] and [`log`] (the
//! leaves: units, figure data, the stop flag, errors, size limits, CSV/MAT input and logs);
//! [`plant`] (the rigs); [`fit`] (fits into rig parameters); [`control`] (the controllers);
//! [`cascade`] (the engine, scenarios, summaries, comparisons); [`export`] (the
//! self-contained controller file and the handles of the C ABI), [`robustness`] (Monte
//! Carlo) and [`api`] (the workflows the front ends share).
//!
//! # Examples
//!
//! The first 2 s of the seed 001 experiment with the full cascade (`nmpc-hjb`, what
//! `pamkit sim --rig linear-axis --scenario seed001 --controller nmpc-hjb --duration 2` runs)
//! on the nominal linear axis, held to the seed's 0.5 mm:
//!
//! ```
//! use pamkit::cascade::closed_loop::run_closed_loop;
//! use pamkit::cascade::controllers::controller_for_scenario;
//! use pamkit::cascade::scenario::{Scenario, ScenarioName};
//! use pamkit::plant::linear_axis::LinearAxisParams;
//! use pamkit::plant::rig::RigParams;
//! use pamkit::plant::simulate::SimOptions;
//!
//! let scenario = Scenario::builtin(ScenarioName::Seed001);
//! let rig = RigParams::LinearAxis(LinearAxisParams::default());
//! let options = SimOptions { duration_s: 2.0, ..SimOptions::default() };
//! let mut controller = controller_for_scenario("nmpc-hjb", &rig, &scenario, &options, None)?;
//! let run = run_closed_loop(&rig, &scenario, controller.as_mut(), &options, &mut |_, _| {})?;
//! assert_eq!(run.summary.samples, 2001);
//! assert!(run.summary.tracking.position_max_abs_m < 0.5e-3);
//! assert_eq!(run.summary.solver.failures, 0);
//! # Ok::<(), pamkit::Error>(())
//! ```
//!
//! A force polynomial `F = F1(dl) p - F2(dl)` (seed 001 eq. 4, here both of degree 1) fitted
//! to columns in memory, as `pamkit fit force` fits a log:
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
//! assert_eq!(result.report.coefficients.len(), 4);
//! let FittedModel::Force { force_n } = &result.model else { panic!("a force model") };
//! // The polynomial is in the rigs' variables: contraction in m, gauge pressure in Pa.
//! let expected: f64 = (2.0e-3 - 1.0e-2 * 0.05) * 3.0e5 - 40.0 * 0.05;
//! assert!((force_n.eval(&[0.05, 3.0e5]) - expected).abs() < 1e-6 * expected);
//! # Ok::<(), pamkit::Error>(())
//! ```

pub mod api;
pub mod cascade;
pub mod control;
pub mod error;
pub mod export;
pub mod figure;
pub mod fit;
pub mod identify;
pub mod interrupt;
pub mod limits;
pub mod log;
pub mod plant;
pub mod robustness;
pub mod run_outcome;
#[cfg(test)]
mod scratch_file;
pub mod study;
pub mod table;
pub mod tune;
pub mod units;

pub use cascade::closed_loop::run_closed_loop;
pub use cascade::controller_id::ControllerId;
pub use cascade::engine::Rig;
pub use cascade::rig_run::run_rig;
pub use cascade::scenario::{Scenario, ScenarioName};
pub use cascade::summary::SimSummary;
pub use control::controller::{Controller, StepStatus};
pub use error::Error;
pub use fit::{FitData, FitKind, FitOptions, FitReport, FittedModel};
pub use plant::simulate::SimOptions;
pub use plant::{RigName, RigParams};
