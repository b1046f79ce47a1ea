//! Gain-scheduled LQR with integral action for the single muscle (seed 000 section 5,
//! eq. 19-25), scheduled on the reference `x1d`.
//!
//! ```text
//!   equilibrium:  X(x1d0) = (x1d0, 0),  U(x1d0) = K(x1d0) x1d0                 (eq. 19)
//!   linearised:   dx' = A(x1d0) dx + B du,  y = C dx,  C = [1 0]                (eq. 20)
//!                 A = [[0, 1], [-(K + x1 K')/M, -b_0^+/M]],  B = [0, 1/M]'
//!   integral:     sigma' = x1 - x1d0,   xi = (dx, sigma),   du = -K_lqr xi     (eq. 21-22)
//!   cost:         J = integral xi' Q xi + du' R du                             (eq. 23)
//!   gain:         K_lqr = R^-1 B_bar' P,  A_bar' P + P A_bar - P B_bar R^-1 B_bar' P + Q = 0  (eq. 24-25)
//! ```
//!
//! One Riccati solution per point of a grid of `x1d0` (each checked: `(A, B)` controllable,
//! `(A, C)` observable, `[[A, B], [C, 0]]` of rank 3); at run time the gains and the
//! equilibrium input are interpolated linearly at `x1d(t)`. The nominal model is the
//! mode-averaged one with the nominal mass and `d = 0` (Assumptions 5-6). The law treats the
//! reference as constant (`dx = x - (x1d, 0)`, no `x1d'` or `x1d''`): it is designed for slowly
//! varying references (Theorem 3), the reason for its lag on the 0.1 Hz sine.

use crate::control::controller::{Controller, StepStatus};
use crate::control::pma_bounds::PmaBounds;
use crate::error::{require_positive, Error};
use nalgebra::DMatrix;
use pamkit_flatness::Jet;
use pamkit_hjb::{care, CareSolution};
use serde::{Deserialize, Serialize};

/// Weights (Bryson's rule: one over the square of each acceptable excursion) and the grid.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GainScheduleSettings {
    /// Acceptable position error, m (`Q_11 = 1 / e^2`).
    pub position_scale_m: f64,
    /// Acceptable velocity, m/s (`Q_22`).
    pub velocity_scale_mps: f64,
    /// Acceptable integral of the position error, m s (`Q_33`).
    pub integral_scale_ms: f64,
    /// Acceptable input excursion, N (`R = 1 / u^2`).
    pub input_scale_n: f64,
    /// Lowest scheduling point `x1d0`, m.
    pub schedule_min_m: f64,
    /// Highest scheduling point, m.
    pub schedule_max_m: f64,
    /// Number of scheduling points (at least 2).
    pub points: usize,
}

impl Default for GainScheduleSettings {
    /// The seed gives no weights. 1 mm of position error, 0.1 m/s of velocity (the largest
    /// velocity of the seed000 transient), 1 mm s of integrated error and 100 N of input (a
    /// tenth of the holding force at 40 mm) as Bryson's scales; the grid spans 10-70 mm, the
    /// seed000 sine (20-60 mm) with margin, every 5 mm (13 points; the stiffness changes by
    /// less than 20 % between points).
    fn default() -> Self {
        GainScheduleSettings {
            position_scale_m: 1e-3,
            velocity_scale_mps: 0.1,
            integral_scale_ms: 1e-3,
            input_scale_n: 100.0,
            schedule_min_m: 0.01,
            schedule_max_m: 0.07,
            points: 13,
        }
    }
}

impl GainScheduleSettings {
    /// Validates: positive scales, an increasing grid of at least two points.
    pub fn validate(&self) -> Result<(), Error> {
        require_positive("position_scale_m", self.position_scale_m)?;
        require_positive("velocity_scale_mps", self.velocity_scale_mps)?;
        require_positive("integral_scale_ms", self.integral_scale_ms)?;
        require_positive("input_scale_n", self.input_scale_n)?;
        if self.schedule_max_m.partial_cmp(&self.schedule_min_m)
            != Some(std::cmp::Ordering::Greater)
            || self.points < 2
        {
            return Err(Error::invalid(
                "schedule",
                "needs schedule_max_m > schedule_min_m and at least 2 points",
            ));
        }
        crate::limits::check(&crate::limits::SCHEDULE_POINTS, "points", self.points)
    }
}

/// One scheduling point.
#[derive(Clone, Debug)]
pub struct SchedulePoint {
    /// `x1d0`, m.
    pub x1d0_m: f64,
    /// Equilibrium input `U(x1d0)`, N.
    pub u0_n: f64,
    /// Extended `A_bar` (3 x 3).
    pub a: DMatrix<f64>,
    /// Extended `B_bar` (3 x 1).
    pub b: DMatrix<f64>,
    /// The Riccati solution (gain `K_lqr`, 1 x 3).
    pub care: CareSolution,
}

/// The scheduled LQR.
#[derive(Clone, Debug)]
pub struct GainScheduledLqr {
    points: Vec<SchedulePoint>,
    gains: Vec<[f64; 3]>,
    integral: f64,
    last_t_s: f64,
}

/// The rank of `m` (singular values above `1e-12` of the largest).
fn rank(m: &DMatrix<f64>) -> usize {
    let sv = m.clone().svd(false, false).singular_values;
    let top = sv.max();
    sv.iter().filter(|s| **s > 1e-12 * top).count()
}

impl GainScheduledLqr {
    /// Linearises, checks and solves the Riccati equation at every point of the grid.
    pub fn new(settings: &GainScheduleSettings, model: &PmaBounds) -> Result<Self, Error> {
        settings.validate()?;
        let s = settings;
        let m = model.mass_kg;
        let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
            s.position_scale_m.powi(-2),
            s.velocity_scale_mps.powi(-2),
            s.integral_scale_ms.powi(-2),
        ]));
        let r = DMatrix::from_element(1, 1, s.input_scale_n.powi(-2));
        let mut points = Vec::with_capacity(s.points);
        for i in 0..s.points {
            let x = s.schedule_min_m
                + (s.schedule_max_m - s.schedule_min_m) * i as f64 / (s.points - 1) as f64;
            let (k, dk) = model.nominal_stiffness(x);
            let (a2, b2) = ((k + x * dk) / m, model.damping[0] / m);
            let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, -a2, -b2, 0.0, 1.0, 0.0, 0.0]);
            let b = DMatrix::from_row_slice(3, 1, &[0.0, 1.0 / m, 0.0]);
            // [B AB], [C; CA] and [[A, B], [C, 0]] of the 2-state linearisation (eq. 20).
            let a_lin = a.view((0, 0), (2, 2)).into_owned();
            let b_lin = b.view((0, 0), (2, 1)).into_owned();
            let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
            let ab = &a_lin * &b_lin;
            let ca = &c * &a_lin;
            let controllable = DMatrix::from_fn(2, 2, |i, j| if j == 0 { b_lin[i] } else { ab[i] });
            let observable = DMatrix::from_fn(2, 2, |i, j| if i == 0 { c[j] } else { ca[j] });
            let augmented = DMatrix::from_fn(3, 3, |i, j| match (i < 2, j < 2) {
                (true, true) => a_lin[(i, j)],
                (true, false) => b_lin[i],
                (false, true) => c[j],
                (false, false) => 0.0,
            });
            if rank(&controllable) < 2 || rank(&observable) < 2 || rank(&augmented) < 3 {
                return Err(Error::invalid(
                    "schedule",
                    format!("the linearisation at x1d0 = {x} m is not controllable/observable"),
                ));
            }
            let solution = care(&a, &b, &q, &r, None)
                .map_err(|e| Error::invalid("schedule", format!("Riccati at {x} m: {e}")))?;
            points.push(SchedulePoint {
                x1d0_m: x,
                u0_n: model.nominal_force(x, 0.0),
                a,
                b,
                care: solution,
            });
        }
        let gains = points
            .iter()
            .map(|p| [p.care.k[(0, 0)], p.care.k[(0, 1)], p.care.k[(0, 2)]])
            .collect();
        Ok(GainScheduledLqr {
            points,
            gains,
            integral: 0.0,
            last_t_s: 0.0,
        })
    }

    /// The scheduling points.
    pub fn points(&self) -> &[SchedulePoint] {
        &self.points
    }

    /// The interpolated `(U(x1d0), K_lqr)` at `x1d0` (clamped to the grid).
    #[inline]
    pub fn scheduled(&self, x1d0: f64) -> (f64, [f64; 3]) {
        let n = self.points.len();
        let (lo, hi) = (self.points[0].x1d0_m, self.points[n - 1].x1d0_m);
        let s = ((x1d0.clamp(lo, hi) - lo) / (hi - lo) * (n - 1) as f64).min((n - 1) as f64);
        let i = (s.floor() as usize).min(n - 2);
        let w = s - i as f64;
        let mix = |a: f64, b: f64| a + w * (b - a);
        let (g0, g1) = (&self.gains[i], &self.gains[i + 1]);
        (
            mix(self.points[i].u0_n, self.points[i + 1].u0_n),
            std::array::from_fn(|j| mix(g0[j], g1[j])),
        )
    }
}

impl Controller for GainScheduledLqr {
    fn name(&self) -> &str {
        "gain-scheduling"
    }
    fn reset(&mut self, t_s: f64, _measurement: &[f64]) {
        self.integral = 0.0;
        self.last_t_s = t_s;
    }
    fn step(&mut self, t_s: f64, reference: &[Jet], x: &[f64], u: &mut [f64]) -> StepStatus {
        let r = reference[0][0];
        if !(r.is_finite() && x[0].is_finite() && x[1].is_finite()) {
            u[0] = 0.0;
            return StepStatus::Failed;
        }
        // sigma' = x1 - x1d0 (eq. 21), integrated over the previous sample (forward Euler).
        let (u0, k) = self.scheduled(r);
        let e = x[0] - r;
        u[0] = u0 - (k[0] * e + k[1] * x[1] + k[2] * self.integral);
        self.integral += e * (t_s - self.last_t_s).max(0.0);
        self.last_t_s = t_s;
        StepStatus::Ok
    }
}
