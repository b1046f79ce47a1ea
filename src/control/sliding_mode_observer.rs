//! Seed 002's sliding-mode controller with a sliding-mode observer (section IV.C, eq. 2-11,
//! appendix matrices), designed on the nominal model G3N:
//!
//! ```text
//!   x_r'  = r - y                                                  (eq. 3)
//!   x~    = (x_r, x),  s = S x~ - S_r r                            (eq. 4)
//!   u     = L x~ + L_r r + L_rdot r' - K sgn(s)                    (eq. 5, 6, 8)
//!   L     = -(S B~)^-1 (S A~ - phi S),  A~ = [0 -C; 0 A],  B~ = (0, B)   (eq. 7)
//!   L_r   = -(S B~)^-1 phi S_r,  L_rdot = (S B~)^-1 S_r            (eq. 7, S_2 M = 0)
//!   x^'   = A x^ + B u - G (C x^ - y) + F B v,  v = K_obs sgn(C x^ - y)   (eq. 9)
//! ```
//!
//! `A, B, C` are the appendix's controllable canonical form of G3N, `x = (xi'', xi', xi)`,
//! `y = C x` in degrees, `u` in V (the appendix's `A` has `-0.0044` where G3N gives
//! `-0.0438`: the printed value is kept, the pole it moves is at 3.5e-5 instead of 3.5e-4
//! rad/s). With `S = (0, -1, -9.28, -33.64)`, `S B~ = -1`.
//!
//! The appendix is not consistent as printed; this module uses the reading under which it is
//! (`tests/sliding_mode_observer_control.rs` checks each point):
//! - `phi = -20`, not the printed `-0.2`: eq. 7 with `phi = -20` reproduces the printed `L`
//!   to all its digits except the sign of its third entry, and `L_r = -phi S_r = 0.2863` to
//!   all four digits; `phi = -0.2` gives `L = (0, -3.7624, 90.1944, -6.7236)` and
//!   `L_r = 0.0029`. The third entry of `L` is `-93.5496` (eq. 7); with the printed `+93.5496`
//!   the state-feedback loop's poles move to `-0.15 +- 4.8j` and `-29` (the reaching and
//!   surface dynamics mix) and the loop is all but undamped.
//! - `F = B^T P = 0.025` (eq. 11 with the scalar `P = 0.025`, `|B| = 1`), not the printed
//!   `F = 14.3243`: with the printed value the observer's switching injection
//!   `F K_obs = -28.6` chatters at the 2 ms sampling (input total variation 2346 V on
//!   `seed002-ramp-10deg`) and the ramp ends 1.7 degrees short of its target.
//!
//! What the reading does not repair (left as printed): `S` weighs the integral state `x_r`
//! by 0 (and `L` too), so the integral action of eq. 3 has no effect, and the loop relies on
//! the model for its steady state; the printed `G` places the observer's poles at G3N's two
//! zeros (-139.1, -5.9) and at -0.10, not at the `A22s = -1/(2P) = -20` of eq. 11. The
//! closed loop therefore tracks on the nominal G3N but leaves large errors on G0 and G6.
//!
//! Saturation: the command is limited to the valve's full scale (5 V about neutral).

use crate::cascade::closed_loop::{Controller, StepStatus};
use crate::error::{require_positive, Error};
use crate::plant::linear_system::StateSpace;
use nalgebra::{DMatrix, Matrix3, RowVector3, RowVector4, Vector3};
use pamkit_flatness::Jet;

/// The design of seed 002's appendix (module docs for the two corrected values).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlidingModeObserverDesign {
    /// First row of the canonical `A` (the other rows shift), appendix.
    pub a_row: [f64; 3],
    /// `C`, deg per state unit, appendix.
    pub c: [f64; 3],
    /// Sliding surface `S` on `(x_r, x)`, appendix.
    pub s: [f64; 4],
    /// `S_r`, appendix.
    pub s_r: f64,
    /// Reaching rate `phi`, 1/s (-20: module docs; printed -0.2).
    pub phi: f64,
    /// Switching gain `K`, V, appendix.
    pub k: f64,
    /// Observer gain `G`, appendix.
    pub g: [f64; 3],
    /// Observer injection `F` (`B^T P = 0.025`: module docs; printed 14.3243).
    pub f: f64,
    /// Observer switching constant `K(obs)`, appendix.
    pub k_obs: f64,
}

impl SlidingModeObserverDesign {
    /// The appendix's values with `phi` and `F` as the module docs read them.
    pub const SEED: SlidingModeObserverDesign = SlidingModeObserverDesign {
        a_row: [-5.7176, -125.6904, -0.0044],
        c: [2.9, 415.3, 2350.0],
        s: [0.0, -1.0, -9.28, -33.64],
        s_r: -0.0143,
        phi: -20.0,
        k: 0.02,
        g: [-1.9609, 0.3491, 0.0],
        f: 0.025,
        k_obs: -2.0,
    };

    /// `A` of the appendix.
    pub fn a(&self) -> Matrix3<f64> {
        let r = self.a_row;
        Matrix3::new(r[0], r[1], r[2], 1.0, 0.0, 0.0, 0.0, 1.0, 0.0)
    }

    /// The gains of eq. 7: `(L, L_r, L_rdot)`, with `B = (1, 0, 0)`.
    pub fn gains(&self) -> (RowVector4<f64>, f64, f64) {
        let s = RowVector4::from_row_slice(&self.s);
        let sb = s[1]; // S B~ with B~ = (0, 1, 0, 0)
        let (a, c) = (self.a(), self.c);
        // S A~ = (0, -S_1 C + S_2 A) with S_1 the x_r weight, S_2 the x weights.
        let s2 = RowVector3::new(s[1], s[2], s[3]);
        let s2a = s2 * a;
        let sa = RowVector4::new(0.0, s2a[0], s2a[1], s2a[2])
            - RowVector4::new(0.0, c[0], c[1], c[2]) * s[0];
        let l = -(sa - s * self.phi) / sb;
        (l, -self.phi * self.s_r / sb, self.s_r / sb)
    }
}

fn sgn(v: f64) -> f64 {
    if v == 0.0 {
        0.0
    } else {
        v.signum()
    }
}

/// The sliding-mode controller with its observer, sampled every `ts_s` (the observer's linear
/// part `A - G C` by a zero-order hold of `u`, `y` and `v`).
#[derive(Clone, Debug)]
pub struct SlidingModeObserver {
    design: SlidingModeObserverDesign,
    l: RowVector4<f64>,
    l_r: f64,
    l_rdot: f64,
    ad: Matrix3<f64>,
    bd: Matrix3<f64>,
    c: RowVector3<f64>,
    ts_s: f64,
    limit_v: f64,
    estimate: Vector3<f64>,
    integral: f64,
}

impl SlidingModeObserver {
    /// The controller of `design`, its command limited to `+-limit_v`.
    pub fn new(design: SlidingModeObserverDesign, ts_s: f64, limit_v: f64) -> Result<Self, Error> {
        require_positive("sample_time_s", ts_s)?;
        require_positive("limit_v", limit_v)?;
        let c = RowVector3::from_row_slice(&design.c);
        let g = Vector3::from_row_slice(&design.g);
        let ao = design.a() - g * c;
        // Inputs of the observer: (u, y, v) through (B, G, F B).
        let inputs =
            DMatrix::from_row_slice(3, 3, &[1.0, g[0], design.f, 0.0, g[1], 0.0, 0.0, g[2], 0.0]);
        let ss = StateSpace::new(
            DMatrix::from_fn(3, 3, |i, j| ao[(i, j)]),
            inputs,
            DMatrix::from_fn(1, 3, |_, j| c[j]),
            DMatrix::zeros(1, 3),
        )
        .and_then(|ss| ss.discretize_zoh(ts_s))
        .map_err(|e| Error::invalid("sliding_mode_observer", e.to_string()))?;
        let (l, l_r, l_rdot) = design.gains();
        Ok(SlidingModeObserver {
            design,
            l,
            l_r,
            l_rdot,
            ad: Matrix3::from_fn(|i, j| ss.ad[(i, j)]),
            bd: Matrix3::from_fn(|i, j| ss.bd[(i, j)]),
            c,
            ts_s,
            limit_v,
            estimate: Vector3::zeros(),
            integral: 0.0,
        })
    }

    /// The gains of eq. 7 in use: `(L, L_r, L_rdot)`.
    pub fn gains(&self) -> (RowVector4<f64>, f64, f64) {
        (self.l, self.l_r, self.l_rdot)
    }
}

impl Controller for SlidingModeObserver {
    fn name(&self) -> &str {
        "sliding-mode-observer"
    }

    fn reset(&mut self, _t_s: f64, measurement: &[f64]) {
        // At rest on the measured angle: xi = y / C_3, no speed.
        let y = measurement.first().copied().unwrap_or(0.0).to_degrees();
        let y = if y.is_finite() { y } else { 0.0 };
        self.estimate = Vector3::new(0.0, 0.0, y / self.design.c[2]);
        self.integral = 0.0;
    }

    fn step(&mut self, _t_s: f64, reference: &[Jet], y: &[f64], u: &mut [f64]) -> StepStatus {
        let d = &self.design;
        let theta = y[0].to_degrees();
        let (r, r_dot) = (reference[0][0].to_degrees(), reference[0][1].to_degrees());
        if !(theta.is_finite() && r.is_finite() && r_dot.is_finite()) {
            u[0] = 0.0;
            return StepStatus::Failed;
        }
        let x = self.estimate;
        let state = RowVector4::new(self.integral, x[0], x[1], x[2]);
        let surface = RowVector4::from_row_slice(&d.s).dot(&state) - d.s_r * r;
        let command = self.l.dot(&state) + self.l_r * r + self.l_rdot * r_dot - d.k * sgn(surface);
        let limited = command.clamp(-self.limit_v, self.limit_v);
        let v = d.k_obs * sgn(self.c.dot(&x.transpose()) - theta);
        self.estimate = self.ad * x + self.bd * Vector3::new(limited, theta, v);
        self.integral += self.ts_s * (r - theta);
        u[0] = limited;
        StepStatus::Ok
    }
}
