//! Controllers that pamkit composes around the rigs: the [`controller::Controller`] trait every
//! closed loop steps (a user's own controller implements it too), and every controller of the
//! seeds. Each implements a solver crate's traits for one rig; the solver crates know nothing
//! of rigs, and nothing here knows the closed-loop engine (`crate::cascade`) that runs them.

pub mod adaptive_backstepping;
pub mod arm_pressure_loops;
pub mod backstepping;
pub mod controller;
pub mod derivative_filter;
pub mod disturbance_observer;
pub mod drive_inverse;
pub mod enhanced_pid;
pub mod flat_guess;
pub mod gain_scheduled_lqr;
pub mod inner_pressure_loops;
pub mod linear_axis_nmpc;
pub mod linear_controller;
#[cfg(feature = "open-peer")]
pub mod open_peer;
pub mod plant_dynamics;
pub mod pma_bounds;
pub mod pma_inverse;
pub mod pressure_estimator;
pub mod pressure_loop;
pub mod seed003_cascade;
pub mod sliding_mode;
pub mod sliding_mode_observer;
pub mod sliding_mode_observer_design;
pub mod tunable;
pub mod velocity_filter;
