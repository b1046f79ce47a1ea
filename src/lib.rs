//! # pamkit
//!
//! Optimisation-centric control of pneumatic-muscle rigs. This package holds the rigs of the
//! seeds as simulation models ([`plant`]), logs and plots, and the `pamkit` command line
//! ([`cli`]). The algebra and the fits live in the member crates `pamkit-poly` and
//! `pamkit-identification`.
//!
//! Conventions: SI units inside the code; absolute pressures in the states; pressures in bar
//! at the edges (logs, plots, command line), because that is how rigs are read.
//!
//! The closed loops ([`cascade`]) compose the solver crates: `pamkit-nmpc` (the NMPC of seed
//! 001 sections 4-5), `pamkit-hjb` (Lukes' HJB synthesis, seed 001 section 3),
//! `pamkit-flatness` (references and inverse dynamics, seed 001 eq. 16 and 41-47, seed 003
//! eq. 13-31) with the controllers of seeds 000, 002 and 003 in [`control`].
//!
//! Fitting ([`fit`]) is typed: a [`fit::FitKind`], [`fit::FitOptions`] (serde, every field
//! optional with a documented default), the samples ([`fit::FitData`], from a table or
//! columns in memory), and the [`fit::FittedModel`] and [`fit::FitReport`] that `pamkit fit`
//! writes; [`plant::RigParams::apply`] writes a fitted model into a rig's parameters.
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
pub mod interrupt;
pub mod limits;
pub mod log;
pub mod plant;
pub mod robustness;
pub mod run_outcome;
#[cfg(test)]
mod scratch_file;
pub mod table;
pub mod units;

pub use error::Error;
