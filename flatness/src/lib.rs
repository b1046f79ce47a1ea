//! # pamkit-flatness
//!
//! Reference trajectories for flatness-based feedforward (seed 001 section 3.2 and eq. 46-47,
//! seed 003 eq. 13-22): the inverse dynamics of a flat system need the flat outputs and their
//! time derivatives, so every trajectory here returns the value and derivatives up to a
//! requested order at any time.
//!
//! This release holds the rest-to-rest transition of selectable smoothness
//! ([`RestToRest`]): a move from `y0` to `y1` in time `T`,
//!
//! ```text
//!   y(t) = y0 + (y1 - y0) s(tau),  tau = (t - t0) / T,
//!   s(tau) = tau^(k+1) sum_{j=0}^{k} C(k+j, j) (1 - tau)^j      (degree 2k + 1)
//! ```
//!
//! the unique polynomial of degree `2k + 1` with `s(0) = 0`, `s(1) = 1` and its first `k`
//! derivatives zero at both ends, so the trajectory is `C^k` where it joins the rests
//! (`k = 2` is the quintic "minimum jerk" profile). Time derivatives are
//! `y^(n)(t) = (y1 - y0) s^(n)(tau) / T^n`.

mod transition;

pub use transition::{FlatnessError, RestToRest};
