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
//! # Example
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

pub mod api;
pub mod cascade;
pub mod cli;
pub mod control;
pub mod error;
pub mod export;
pub mod fit;
pub mod interrupt;
pub mod limits;
pub mod log;
pub mod plant;
pub mod plot;
pub mod robustness;
#[cfg(test)]
mod scratch_file;
pub mod table;

pub use error::Error;
