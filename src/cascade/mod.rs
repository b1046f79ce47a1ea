//! Closed loops: references, controllers and plants composed.

pub mod outer_loop;
pub mod setpoints;
