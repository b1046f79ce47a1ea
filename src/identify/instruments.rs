//! The instruments of the identification experiments and their noise, each with where its
//! number comes from.
//!
//! - Encoder: 10 um resolution, the `seed001-mismatch` encoder
//!   ([`crate::cascade::seed001_mismatch::ENCODER_M`], seed 003's rig encoder).
//! - Pressure sensors: 1 kPa RMS, the `seed001-mismatch` pressure noise (0.1 % of a 10 bar
//!   piezo-resistive sensor's span, [`crate::cascade::seed001_mismatch::seed001_sensors`]).
//! - Load cell of the static experiment: 2 N RMS, 0.1 % of a 2 kN cell's span (a DMSP-20 pulls
//!   at most 1.5-1.7 kN; 0.05-0.1 % combined error is the catalogue class of strain-gauge
//!   S-type cells).
//! - Volume of the static experiment: 1e-6 m^3 RMS (1 ml; about 0.2 % of a 1.5 m DMSP-20's
//!   0.5 l), what a gas-expansion measurement into a known reservoir with the 0.1 % pressure
//!   sensors above resolves, or a water fill read on a 1 ml graduated burette.
//! - Valve commands are logged as commanded (the controller's own output, no sensor).

use crate::cascade::seed001_mismatch::ENCODER_M;

/// Encoder resolution, m.
pub const ENCODER_RESOLUTION_M: f64 = ENCODER_M;
/// Pressure sensor noise, Pa RMS.
pub const PRESSURE_NOISE_PA: f64 = 1e3;
/// Load cell noise, N RMS.
pub const LOAD_CELL_NOISE_N: f64 = 2.0;
/// Volume measurement noise, m^3 RMS.
pub const VOLUME_NOISE_M3: f64 = 1e-6;
