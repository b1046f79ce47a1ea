//! Flatness-based inverse dynamics of the antagonistic drives (`linear-axis`, `high-speed-axis`).
//!
//! Flat outputs: the coordinate `q` (carriage position) and either the mean pressure
//! `p_m = (p_1 + p_2)/2` (seed 001 eq. 46, seed 003 eq. 14) or the mean muscle force
//! `F_m = (F_1 + F_2)/2` (seed 003 eq. 27). With `a_i = n_i c_i` (muscles times lever, see
//! `crate::plant::drive`), the motion equation asks the muscles for the generalised force
//!
//! ```text
//!   R = J q'' + F_f(q') - d = a_1 F_1 + a_2 F_2,    F_i = F_st(dl_i, p_i) + F_hys,i(dl_i)
//! ```
//!
//! - mean pressure: `p_2 = 2 p_m - p_1` and `R = a_1 F_1(p_1) + a_2 F_2(2 p_m - p_1)` is solved
//!   for `p_1` by Newton (one step for the gauge-linear force `F_1(dl) p - F_2(dl)`: this is
//!   seed 001 eq. 47 and seed 003 eq. 15, with the hysteresis force of eq. 15 included);
//! - mean force: `F_1 + F_2 = 2 F_m` with `a_1 F_1 + a_2 F_2 = R` gives the forces (eq. 28,
//!   31), and each pressure follows from `F_st(dl_i, p_i) = F_i - F_hys,i` (eq. 36).
//!
//! The pressure rates (eq. 20-22, 29-31) come from the same equations evaluated on dual numbers
//! carrying one time derivative (`q'`, `q'''`, `p_m'` or `F_m'` in the dual parts), so they are
//! exact, not differenced. The feedforward mass flow of each muscle inverts the pressure
//! dynamics (seed 001 eq. 16, seed 003 eq. 23 with `p' = p_d'`):
//! `mdot = (p_d' - p'(mdot = 0)) / (dp'/dmdot)`, and the valve command inverts the valve
//! characteristic. A reference beyond the rig (stroke, pressure range, a muscle that would
//! have to push, a valve past full opening) is reported as [`Infeasible`], never clipped.

use crate::error::Error;
use crate::plant::drive::AntagonisticDrive;
use crate::plant::high_speed_axis::HighSpeedAxisParams;
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::model::ContinuousModel;
use crate::plant::pressure::{pressure_rate, pressure_rate_partials};
use nalgebra::SVector;
use num_dual::Dual64;
use pamkit_flatness::{FlatPoint, FlatSystem, Infeasible, Jet};

/// The second flat output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SecondFlatOutput {
    /// Mean muscle pressure, absolute Pa (underlying pressure control).
    MeanPressure,
    /// Mean muscle force, N (underlying force control, seed 003 section 5.2).
    MeanForce,
}

/// What the rig can do: coordinate range and absolute pressure range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveLimits {
    /// Lowest and highest coordinate, m.
    pub position_m: (f64, f64),
    /// Lowest and highest muscle pressure, absolute Pa.
    pub pressure_pa: (f64, f64),
}

/// Everything the inverse dynamics give at one point, per side `i`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveFeedforward {
    /// Desired pressures `p_id`, absolute Pa.
    pub pressures_pa: [f64; 2],
    /// Their time derivatives, Pa/s.
    pub pressure_rates_pa_per_s: [f64; 2],
    /// Muscle forces (static + hysteresis), N.
    pub forces_n: [f64; 2],
    /// Feedforward mass flows (seed 001 eq. 16), kg/s.
    pub mass_flows_kgps: [f64; 2],
    /// Valve spool openings in `[-1, 1]`.
    pub openings: [f64; 2],
    /// Valve commands, V.
    pub valve_v: [f64; 2],
}

/// The inverse dynamics of one drive (see the module docs).
#[derive(Clone, Debug)]
pub struct DriveInverse {
    drive: AntagonisticDrive,
    second: SecondFlatOutput,
    limits: DriveLimits,
    position_name: &'static str,
    /// Known disturbance force in `+q`, N (0: the nominal feedforward).
    pub disturbance_n: f64,
}

impl DriveInverse {
    /// The linear axis (seed 001) with position and mean pressure as flat outputs.
    pub fn linear_axis(params: &LinearAxisParams) -> Result<DriveInverse, Error> {
        Ok(DriveInverse {
            drive: params.build()?,
            second: SecondFlatOutput::MeanPressure,
            limits: DriveLimits {
                position_m: (0.0, params.max_contraction_m),
                pressure_pa: (params.pressure_min_pa, params.pressure_max_pa),
            },
            position_name: "x_m",
            disturbance_n: 0.0,
        })
    }

    /// The high-speed axis (seed 003); the stroke is where every muscle's contraction stays
    /// non-negative, `|z| <= k dl_0`, the pressures between exhaust and the 7 bar limit.
    pub fn high_speed_axis(
        params: &HighSpeedAxisParams,
        second: SecondFlatOutput,
    ) -> Result<DriveInverse, Error> {
        let stroke = f64::from(params.pulleys_per_tackle) * params.centre_contraction_m;
        Ok(DriveInverse {
            drive: params.build()?,
            second,
            limits: DriveLimits {
                position_m: (-stroke, stroke),
                pressure_pa: (params.valve.exhaust_pa, params.pressure_max_pa),
            },
            position_name: "z_m",
            disturbance_n: 0.0,
        })
    }

    /// The drive model (with its hysteresis memory as last committed).
    pub fn drive(&self) -> &AntagonisticDrive {
        &self.drive
    }

    /// The limits checked.
    pub fn limits(&self) -> DriveLimits {
        self.limits
    }

    /// The inverse dynamics at the flat outputs' jets `y = [q, second]`.
    pub fn evaluate(&self, y: &[Jet; 2]) -> Result<DriveFeedforward, Infeasible> {
        let d = &self.drive;
        let (pressures, dl, hyst) = self.pressures_dual(y)?;
        let mut out = DriveFeedforward {
            pressures_pa: [0.0; 2],
            pressure_rates_pa_per_s: [0.0; 2],
            forces_n: [0.0; 2],
            mass_flows_kgps: [0.0; 2],
            openings: [0.0; 2],
            valve_v: [0.0; 2],
        };
        let (p_lo, p_hi) = self.limits.pressure_pa;
        for i in 0..2 {
            let side = &d.sides[i];
            let p = pressures[i];
            check(PRESSURE_NAMES[i], p.re, p_lo, p_hi)?;
            let force = d.muscle.force(dl[i], p) + hyst[i];
            check_force(i, force.re)?;
            let (dl_i, dl_rate) = (dl[i].re, dl[i].eps);
            let free: f64 =
                pressure_rate(&d.gas, &d.muscle, side.muscles, dl_i, dl_rate, p.re, 0.0);
            let gain =
                pressure_rate_partials(&d.gas, &d.muscle, side.muscles, dl_i, dl_rate, p.re, 0.0)
                    .d_mdot;
            let mdot = (p.eps - free) / gain;
            let opening = d.valve.required_opening(mdot, p.re);
            if opening.abs() > 1.0 || opening.is_nan() {
                return Err(Infeasible {
                    quantity: OPENING_NAMES[i],
                    value: opening,
                    limit: 1.0f64.copysign(opening),
                });
            }
            out.pressures_pa[i] = p.re;
            out.pressure_rates_pa_per_s[i] = p.eps;
            out.forces_n[i] = force.re;
            out.mass_flows_kgps[i] = mdot;
            out.openings[i] = opening;
            out.valve_v[i] = d.valve.command_for_opening(opening);
        }
        Ok(out)
    }

    /// The desired pressures alone (absolute Pa) at the jets `y`, without their rates' valve
    /// check: for feedback laws that put a commanded acceleration into `y[0][2]` (whose jet
    /// then carries it as the velocity's derivative too, which only the rates would see).
    pub fn pressures(&self, y: &[Jet; 2]) -> Result<[f64; 2], Infeasible> {
        let (p, dl, hyst) = self.pressures_dual(y)?;
        let (lo, hi) = self.limits.pressure_pa;
        for i in 0..2 {
            check(PRESSURE_NAMES[i], p[i].re, lo, hi)?;
            check_force(i, self.drive.muscle.force(dl[i].re, p[i].re) + hyst[i].re)?;
        }
        Ok(p.map(|p| p.re))
    }

    /// The pressures (with their rates in the dual parts), contractions and hysteresis
    /// forces at the jets `y`.
    #[allow(clippy::type_complexity)]
    fn pressures_dual(
        &self,
        y: &[Jet; 2],
    ) -> Result<([Dual64; 2], [Dual64; 2], [Dual64; 2]), Infeasible> {
        let d = &self.drive;
        let jet = |j: &Jet, n: usize| Dual64::new(j[n], j[n + 1]);
        let (q, qd, qdd) = (jet(&y[0], 0), jet(&y[0], 1), jet(&y[0], 2));
        let (lo, hi) = self.limits.position_m;
        check(self.position_name, q.re, lo, hi)?;
        let required = qdd * d.inertia + d.friction.force(qd) - self.disturbance_n;
        let lever = d.sides.map(|s| s.muscles * s.contraction_gain);
        let dl = d.sides.map(|s| s.contraction(q));
        let hyst = [0, 1].map(|i| d.hysteresis_force(i, dl[i]));
        let pressures = match self.second {
            SecondFlatOutput::MeanPressure => {
                self.pressures_for_mean(required, jet(&y[1], 0), &dl, &hyst, &lever)?
            }
            SecondFlatOutput::MeanForce => {
                // a_1 F_1 + a_2 F_2 = R, F_1 + F_2 = 2 F_m (the sides pull in opposite
                // directions, so a_1 != a_2).
                let f_mean = jet(&y[1], 0);
                let f0 = (required - f_mean * (2.0 * lever[1])) / (lever[0] - lever[1]);
                let forces = [f0, f_mean * 2.0 - f0];
                let mut p = [Dual64::from(0.0); 2];
                for i in 0..2 {
                    check_force(i, forces[i].re)?;
                    p[i] = self.pressure_for_force(dl[i], forces[i] - hyst[i], i)?;
                }
                p
            }
        };
        Ok((pressures, dl, hyst))
    }

    /// Newton on `p_1` with `p_2 = 2 p_m - p_1`; the slope is the real part of `dR/dp_1`, which
    /// makes the dual parts converge with the real ones.
    fn pressures_for_mean(
        &self,
        required: Dual64,
        p_mean: Dual64,
        dl: &[Dual64; 2],
        hyst: &[Dual64; 2],
        lever: &[f64; 2],
    ) -> Result<[Dual64; 2], Infeasible> {
        let m = &self.drive.muscle;
        let mut p = [p_mean, p_mean];
        for _ in 0..MAX_NEWTON {
            p[1] = p_mean * 2.0 - p[0];
            let residual = (m.force(dl[0], p[0]) + hyst[0]) * lever[0]
                + (m.force(dl[1], p[1]) + hyst[1]) * lever[1]
                - required;
            let slope = lever[0] * m.force_partials(dl[0].re, p[0].re).d_p
                - lever[1] * m.force_partials(dl[1].re, p[1].re).d_p;
            if slope.abs() < f64::EPSILON || !slope.is_finite() {
                return Err(slack(&p));
            }
            let step = residual / slope;
            p[0] -= step;
            if step.re.abs() <= NEWTON_TOL_PA && step.eps.abs() <= NEWTON_TOL_PA {
                p[1] = p_mean * 2.0 - p[0];
                return Ok(p);
            }
        }
        Err(slack(&p))
    }

    /// The pressure at which the static force of side `i` is `static_force` (Newton).
    fn pressure_for_force(
        &self,
        dl: Dual64,
        static_force: Dual64,
        side: usize,
    ) -> Result<Dual64, Infeasible> {
        let m = &self.drive.muscle;
        let mut p = Dual64::from(0.5 * (self.limits.pressure_pa.0 + self.limits.pressure_pa.1));
        for _ in 0..MAX_NEWTON {
            let slope = m.force_partials(dl.re, p.re).d_p;
            if slope.abs() < f64::EPSILON || !slope.is_finite() {
                break;
            }
            let step = (m.force(dl, p) - static_force) / slope;
            p -= step;
            if step.re.abs() <= NEWTON_TOL_PA && step.eps.abs() <= NEWTON_TOL_PA {
                return Ok(p);
            }
        }
        Err(Infeasible {
            quantity: FORCE_NAMES[side],
            value: static_force.re,
            limit: 0.0,
        })
    }
}

/// Newton iterations allowed; the gauge-linear force needs two.
const MAX_NEWTON: usize = 30;
/// Newton stops below 1e-6 Pa (and 1e-6 Pa/s in the rate), far below any sensor resolution.
const NEWTON_TOL_PA: f64 = 1e-6;
const PRESSURE_NAMES: [&str; 2] = ["p_l_pa", "p_r_pa"];
const FORCE_NAMES: [&str; 2] = ["force_l_n", "force_r_n"];
const OPENING_NAMES: [&str; 2] = ["valve_opening_l", "valve_opening_r"];

fn check(quantity: &'static str, value: f64, lo: f64, hi: f64) -> Result<(), Infeasible> {
    if value < lo || value.is_nan() {
        Err(Infeasible {
            quantity,
            value,
            limit: lo,
        })
    } else if value > hi {
        Err(Infeasible {
            quantity,
            value,
            limit: hi,
        })
    } else {
        Ok(())
    }
}

/// Muscles only pull.
fn check_force(side: usize, force: f64) -> Result<(), Infeasible> {
    check(FORCE_NAMES[side], force, 0.0, f64::INFINITY)
}

/// A muscle gone slack: its force no longer depends on the pressure.
fn slack(p: &[Dual64; 2]) -> Infeasible {
    let side = usize::from(p[1].re < p[0].re);
    Infeasible {
        quantity: FORCE_NAMES[side],
        value: 0.0,
        limit: 0.0,
    }
}

impl FlatSystem<2, 4, 2> for DriveInverse {
    fn output_names(&self) -> [&'static str; 2] {
        let second = match self.second {
            SecondFlatOutput::MeanPressure => "p_mean_pa",
            SecondFlatOutput::MeanForce => "f_mean_n",
        };
        [self.position_name, second]
    }

    fn inverse(&self, y: &[Jet; 2]) -> Result<FlatPoint<4, 2>, Infeasible> {
        let ff = self.evaluate(y)?;
        Ok(FlatPoint {
            state: [y[0][0], y[0][1], ff.pressures_pa[0], ff.pressures_pa[1]],
            state_rate: [
                y[0][1],
                y[0][2],
                ff.pressure_rates_pa_per_s[0],
                ff.pressure_rates_pa_per_s[1],
            ],
            input: ff.valve_v,
        })
    }

    fn outputs(&self, state: &[f64; 4], _input: &[f64; 2]) -> [f64; 2] {
        let second = match self.second {
            SecondFlatOutput::MeanPressure => 0.5 * (state[2] + state[3]),
            SecondFlatOutput::MeanForce => {
                let x = SVector::from(*state);
                0.5 * (self.drive.side_force(0, &x) + self.drive.side_force(1, &x))
            }
        };
        [state[0], second]
    }

    fn commit(&mut self, point: &FlatPoint<4, 2>) {
        self.drive.commit(&SVector::from(point.state));
    }
}
