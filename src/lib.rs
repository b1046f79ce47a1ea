//! # pamkit
//!
//! Optimisation-centric control of pneumatic-muscle rigs. This package holds the rigs of the
//! seeds as simulation models ([`plant`]), logs and plots, and the `pamkit` command line
//! ([`cli`]). The algebra and the fits live in the member crates `pamkit-poly` and
//! `pamkit-identification`.
//!
//! Conventions: SI units inside the code; absolute pressures in the states; pressures in bar
//! at the edges (logs, plots, command line), because that is how rigs are read.

pub mod cascade;
pub mod cli;
pub mod control;
pub mod error;
pub mod interrupt;
pub mod limits;
pub mod log;
pub mod plant;
pub mod plot;
pub mod robustness;
pub mod table;

pub use error::Error;
