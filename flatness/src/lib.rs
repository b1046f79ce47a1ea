//! # pamkit-flatness
//!
//! Reference trajectories and flat systems for flatness-based feedforward (seed 001
//! section 3.2 and eq. 16, 41-47; seed 003 eq. 13-31). The inverse dynamics of a flat system
//! need the flat outputs and their time derivatives, so every trajectory here returns the
//! value and the derivatives up to the fourth ([`Jet`]) at any time, allocation-free.
//!
//! ## Rest-to-rest polynomial transitions ([`RestToRest`])
//! A move from `y0` to `y1` in time `T`,
//!
//! ```text
//!   y(t) = y0 + (y1 - y0) s(tau),  tau = (t - t0) / T,
//!   s(tau) = tau^(k+1) sum_{j=0}^{k} C(k+j, j) (1 - tau)^j      (degree 2k + 1)
//! ```
//!
//! the unique polynomial of degree `2k + 1` with `s(0) = 0`, `s(1) = 1` and its first `k`
//! derivatives zero at both ends, so the trajectory is `C^k` where it joins the rests
//! (`k = 2` is the quintic "minimum jerk" profile). `y^(n)(t) = (y1 - y0) s^(n)(tau) / T^n`.
//!
//! ## Time-optimal moves under velocity, acceleration and jerk bounds ([`JerkLimitedMove`])
//! The seeds' "synchronous time-optimal trajectories": the jerk takes the values
//! `+j, 0, -j, 0, -j, 0, +j` over seven phases of lengths `t_j, t_a - 2 t_j, t_j, t_v, ...`
//! (the classic double-S profile). With `d` the distance and `v, a, j` the bounds:
//!
//! ```text
//!   v j >= a^2:  t_j = a/j,  t_a = t_j + v/a;   else  t_j = sqrt(v/j),  t_a = 2 t_j
//!   t_v = d/v - t_a;  if t_v < 0 (top speed not reached):  t_v = 0 and
//!     d >= 2 a^3/j^2:  t_j = a/j,  t_a = t_j/2 + sqrt(t_j^2/4 + d/a)
//!     else:            t_j = (d/(2j))^(1/3),  t_a = 2 t_j
//!   T = 2 t_a + t_v
//! ```
//!
//! Several outputs are synchronised ([`synchronised`]) by slowing every output's optimal move
//! uniformly to the longest duration `T*`: the time scaling `t -> t T/T*` divides the n-th
//! derivative by `(T*/T)^n >= 1`, so each output's bounds still hold, and all start and end
//! together.
//!
//! ## Move lists and waypoints ([`MoveList`], [`moves_from_waypoints`])
//! A reference is a list of moves, each a transition of all outputs from their previous
//! values, followed by a hold (the reference CSV of DESIGN.md has one row per move).
//! Waypoint lists with hold times become move lists, with each transition's duration given or
//! the synchronised time-optimal one.
//!
//! ## Flat systems ([`FlatSystem`])
//! Flat outputs and their derivatives in, states, state rates and inputs out; a reference the
//! system cannot follow is reported ([`Infeasible`]) with the quantity and its limit, never
//! clipped. The rigs implement the trait in the `pamkit` package.
//!
//! # Example
//!
//! The time-optimal 0.27 m stroke of seed 001's linear axis under 0.3 m/s, 1 m/s^2 and
//! 10 m/s^3: `v j >= a^2`, so `t_j = 0.1 s`, `t_a = 0.4 s`, `t_v = 0.27/0.3 - 0.4 = 0.5 s` and
//! `T = 1.3 s` by the closed form above; the move cruises at the speed bound in the middle:
//!
//! ```
//! use pamkit_flatness::{JerkLimitedMove, MotionBounds};
//!
//! let bounds = MotionBounds { velocity: 0.3, acceleration: 1.0, jerk: 10.0 };
//! let stroke = JerkLimitedMove::new(0.27, bounds)?;
//! assert!((stroke.duration_s() - 1.3).abs() < 1e-12);
//! let mut jet = [0.0; 4]; // position, velocity, acceleration, jerk
//! stroke.sample(0.65, &mut jet);
//! assert!((jet[0] - 0.135).abs() < 1e-12 && (jet[1] - 0.3).abs() < 1e-12);
//! stroke.sample(1.3, &mut jet);
//! assert!((jet[0] - 0.27).abs() < 1e-12 && jet[1].abs() < 1e-12);
//! # Ok::<(), pamkit_flatness::FlatnessError>(())
//! ```

mod error;
mod flat_system;
mod jerk_limited;
mod move_list;
mod transition;
mod waypoints;

pub use error::FlatnessError;
pub use flat_system::{first_infeasible, FlatPoint, FlatSystem, Infeasible};
pub use jerk_limited::{synchronised, JerkLimitedMove, MotionBounds};
pub use move_list::{Jet, Move, MoveList, MoveShape, JET_LEN};
pub use transition::{RestToRest, MAX_SMOOTHNESS};
pub use waypoints::{moves_from_waypoints, Waypoint};
