//! Controllers that pamkit composes around the rigs. Each implements a solver crate's traits
//! for one rig; the solver crates know nothing of rigs.

pub mod linear_axis_nmpc;
pub mod open_peer;
pub mod plant_dynamics;
pub mod pressure_loop;
