//! From offline synthesis to the real-time target (issue 21).
//!
//! - [`controller_file`]: `pamkit export`'s self-contained configuration of the linear axis's
//!   cascade (seed 001: the NMPC outer loop of section 4-5, the HJB inner pressure loops of
//!   section 3 with their synthesised tables, eq. 13-16, the disturbance observer of section
//!   5.2), validated field by field and loaded without re-synthesis;
//! - [`controller`] and [`plant`]: the controller and the simulated plant built from it, one
//!   sample at a time, as `ffi/` hands them to C (the same arithmetic as `pamkit sim`);
//! - [`reference_file`]: the flat-output reference as data;
//! - [`c_source`]: portable C99 source of a law or a scheduled table.
//!
//! User documentation: `docs/c-api.md`.

pub mod c_source;
pub mod controller;
pub mod controller_file;
pub mod plant;
pub mod reference_file;

pub use controller::{ExportStatus, ExportedController, INPUT_NAMES, MEASUREMENT_NAMES};
pub use controller_file::{Configuration, ControllerFile, PlantKind};
pub use plant::ExportedPlant;
