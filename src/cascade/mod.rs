//! Closed loops: references, controllers and plants composed.

pub mod closed_loop;
pub mod compare;
pub mod controllers;
pub mod effort;
pub mod faults;
pub mod feedforward;
pub mod high_speed_loop;
pub mod linear_axis_cascade;
pub mod linear_axis_loop;
pub mod motion_metrics;
pub mod outer_loop;
pub mod phase_compare;
pub mod reference;
pub mod scenario;
pub mod seed001_figures;
pub mod seed001_mismatch;
pub mod seed003_mismatch;
pub mod setpoints;
pub mod summary;
pub mod waypoint_file;
