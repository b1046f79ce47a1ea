//! The cascades of seed 003 on the high-speed axis: the outer adaptive backstepping loop
//! (`crate::control::adaptive_backstepping`, eq. 16-19) over either
//!
//! - underlying **pressure** control (section 5.1): the commanded acceleration `u_1` and the
//!   mean-pressure reference give the desired pressures by the inverse dynamics (eq. 15, with
//!   the ASPI hysteresis force of the controller's model, `crate::control::drive_inverse`); their
//!   rates follow from the same inverse on dual numbers evaluated on the desired values and
//!   the disturbance estimate (eq. 20-22, as the seed does); the pressure law
//!   `u_Mi = p_id' + alpha (p_id - p_i)` (eq. 24, `V_2 = (p_id - p_i)^2/2` decreasing, eq. 25)
//!   is inverted through the pressure dynamics (eq. 23) at the measured pressure and the inverse
//!   valve characteristic;
//! - underlying **force** control (section 5.2): the forces follow from `u_1` and a mean-force
//!   reference (eq. 28, 31), the force law `u_i = F_id' + beta (F_id - F_i)` (eq. 34) acts on the
//!   measured forces (which include the hysteresis), and the pressure needed by the pressure
//!   dynamics and valve inversion is computed from the measured force (eq. 36), the static
//!   characteristic solved for `p` at `F_i - F_hys,i`.
//!
//! The pressures the laws use are the model-based estimate of
//! [`crate::control::pressure_estimator`] (the measured ones corrected through the pressure
//! equation; not in the seed), so that the pressure sensors' noise does not reach the valves
//! through the 200 1/s pressure law; [`Seed003Cascade::on_measured_pressures`] uses the
//! measurements as the seed does.
//!
//! Measurement: `(z, z', p_l, p_r)` and, for force control, the measured forces `(F_l, F_r)` as
//! entries 4 and 5 (without them the forces are the model's at the measured pressures). A third
//! input slot, when the caller provides one, receives the disturbance estimate `F_U^` (N) for
//! the log (Fig. 5, lower part).

use crate::control::adaptive_backstepping::{
    OuterGains, OuterLoop, CUBIC_ERROR_M, INNER_POLE, OUTER_POLE,
};
use crate::control::controller::{Controller, StepStatus};
use crate::control::drive_inverse::{DriveInverse, SecondFlatOutput};
use crate::control::pressure_estimator::{PressureEstimator, DEFAULT_ESTIMATOR_BANDWIDTH_RADPS};
use crate::error::{require_non_negative, require_positive, Error};
use crate::plant::drive::AntagonisticDrive;
use crate::plant::high_speed_axis::HighSpeedAxisParams;
use crate::plant::pressure::{pressure_rate, pressure_rate_partials};
use num_dual::Dual64;
use pamkit_flatness::{FlatPoint, FlatSystem, Jet};

/// Halvings of the commanded acceleration's departure from the reference's tried before
/// falling back to the pure feedforward (0.5^5 = 3 %: below that the feedback is negligible).
pub const SATURATION_TRIES: i32 = 6;

/// The variable of the underlying loops.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InnerLoop {
    /// Muscle pressures (section 5.1).
    Pressure,
    /// Muscle forces (section 5.2).
    Force,
}

/// One seed 003 cascade (see the module docs).
#[derive(Clone, Debug)]
pub struct Seed003Cascade {
    name: &'static str,
    inner: InnerLoop,
    outer: OuterLoop,
    inverse: DriveInverse,
    model: HighSpeedAxisParams,
    second: SecondFlatOutput,
    inner_pole: f64,
    mean_force: (f64, f64),
    last_u: [f64; 2],
    pressures: Option<PressureEstimator>,
}

/// The ASPI model removed: all weights zero, so the inverse dynamics see no hysteresis
/// (`backstepping`, variant c of Fig. 5).
pub fn without_hysteresis(params: &HighSpeedAxisParams) -> HighSpeedAxisParams {
    let mut p = params.clone();
    let h = &mut p.hysteresis;
    h.play_weights.iter_mut().for_each(|w| *w = 0.0);
    h.shift_weights.iter_mut().for_each(|w| *w = 0.0);
    h.linear_weight = 0.0;
    p
}

/// The free design values of a seed 003 cascade; the defaults are the module constants the
/// cascades are built with untuned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seed003Design {
    /// Outer error poles `c_1 = c_3`, 1/s ([`OUTER_POLE`]).
    pub outer_pole_per_s: f64,
    /// Error at which the outer law's cubic terms equal its linear ones, m ([`CUBIC_ERROR_M`]).
    pub cubic_error_m: f64,
    /// Natural frequency of the disturbance estimate over `c_3` (`gamma = (m ratio c_3)^2`,
    /// [`OuterGains::designed`]): 1, damping 0.5.
    pub adaptation_ratio: f64,
    /// Pole of the underlying pressure or force loops, 1/s ([`INNER_POLE`]).
    pub inner_pole_per_s: f64,
    /// Bandwidth of the model-based pressure estimate, rad/s
    /// ([`DEFAULT_ESTIMATOR_BANDWIDTH_RADPS`]).
    pub estimator_bandwidth_radps: f64,
}

impl Default for Seed003Design {
    fn default() -> Self {
        Seed003Design {
            outer_pole_per_s: OUTER_POLE,
            cubic_error_m: CUBIC_ERROR_M,
            adaptation_ratio: 1.0,
            inner_pole_per_s: INNER_POLE,
            estimator_bandwidth_radps: DEFAULT_ESTIMATOR_BANDWIDTH_RADPS,
        }
    }
}

impl Seed003Cascade {
    /// The cascade `name` on the model `params`: `adaptive` selects the estimate of eq. 17,
    /// `aspi` the hysteresis compensation, `inner` the underlying loops; the default design.
    pub fn new(
        name: &'static str,
        params: &HighSpeedAxisParams,
        inner: InnerLoop,
        adaptive: bool,
        aspi: bool,
        sample_time_s: f64,
    ) -> Result<Seed003Cascade, Error> {
        let design = Seed003Design::default();
        Seed003Cascade::designed(
            name,
            params,
            (inner, adaptive, aspi),
            sample_time_s,
            &design,
        )
    }

    /// As [`Seed003Cascade::new`] with the design values `design`; `(inner, adaptive, aspi)`
    /// as there.
    pub fn designed(
        name: &'static str,
        params: &HighSpeedAxisParams,
        (inner, adaptive, aspi): (InnerLoop, bool, bool),
        sample_time_s: f64,
        design: &Seed003Design,
    ) -> Result<Seed003Cascade, Error> {
        require_positive("outer_pole_per_s", design.outer_pole_per_s)?;
        require_positive("cubic_error_m", design.cubic_error_m)?;
        require_non_negative("adaptation_ratio", design.adaptation_ratio)?;
        require_positive("inner_pole_per_s", design.inner_pole_per_s)?;
        require_positive(
            "estimator_bandwidth_radps",
            design.estimator_bandwidth_radps,
        )?;
        let model = if aspi {
            params.clone()
        } else {
            without_hysteresis(params)
        };
        let mass = params.reduced_mass_kg();
        let ratio = if adaptive {
            design.adaptation_ratio
        } else {
            0.0
        };
        let gains =
            OuterGains::designed(mass, design.outer_pole_per_s, design.cubic_error_m, ratio);
        // Both cascades evaluate the inverse with the mean pressure as second flat output: the
        // force cascade for its mean-force reference (see `mean_force_reference`).
        let second = SecondFlatOutput::MeanPressure;
        let inverse = DriveInverse::high_speed_axis(&model, second)?;
        let drive = inverse.drive();
        // Until the first reference sample: the static mean force at the centre at 4 bar.
        let mean_force = (
            drive.muscle.force(drive.sides[0].contraction(0.0), 4e5),
            0.0,
        );
        let neutral = drive.valve.command_for_opening(0.0);
        // The pressure equation has no hysteresis term: the estimator's model is the drive's.
        let pressures = PressureEstimator::for_drive(
            drive.clone(),
            params.initial_pressure_pa,
            design.estimator_bandwidth_radps,
            sample_time_s,
        )?;
        Ok(Seed003Cascade {
            name,
            inner,
            outer: OuterLoop::new(gains, mass, sample_time_s)?,
            inverse,
            model,
            second,
            inner_pole: design.inner_pole_per_s,
            mean_force,
            last_u: [neutral; 2],
            pressures: Some(pressures),
        })
    }

    /// The cascade on the measured pressures, as the seed (no pressure estimate).
    pub fn on_measured_pressures(mut self) -> Seed003Cascade {
        self.pressures = None;
        self
    }

    /// The outer loop (its gains and estimate).
    pub fn outer(&self) -> &OuterLoop {
        &self.outer
    }

    /// The last mean-force reference of the force cascade and its rate, N and N/s.
    pub fn mean_force(&self) -> (f64, f64) {
        self.mean_force
    }

    /// Valve command that makes side `i`'s pressure change at `rate` (Pa/s) at pressure `p`
    /// (eq. 23 inverted, then the inverse valve characteristic, saturated).
    fn valve_for_rate(drive: &AntagonisticDrive, i: usize, x: &[f64], p: f64, rate: f64) -> f64 {
        let side = &drive.sides[i];
        let dl = side.contraction(x[0]);
        let dl_rate = side.contraction_gain * x[1];
        let free: f64 = pressure_rate(&drive.gas, &drive.muscle, side.muscles, dl, dl_rate, p, 0.0);
        let gain =
            pressure_rate_partials(&drive.gas, &drive.muscle, side.muscles, dl, dl_rate, p, 0.0)
                .d_mdot;
        drive.valve.command_for((rate - free) / gain, p)
    }

    fn pressure_inner(&mut self, reference: &[Jet], x: &[f64], u1: f64, u: &mut [f64]) -> bool {
        let r = &reference[0];
        // Eq. 22: the desired pressures' rates from the desired values and the estimate
        // (`F_U = -d`, so the inverse's known disturbance is `-F_U^`). Evaluating them at the
        // measured state with `u_1` as the acceleration would count the estimate as a
        // carriage acceleration and bias the pressures by `p_d'/alpha`.
        self.inverse.disturbance_n = -self.outer.estimate_n();
        let along_reference = self.inverse.evaluate(&[*r, reference[1]]);
        self.inverse.disturbance_n = 0.0;
        // Beyond the valves' reach (or where this model has no equilibrium along the
        // reference) the feedforward rates are dropped and the pressure law is pure feedback.
        let (rates, ok) = match along_reference {
            Ok(ff) => (ff.pressure_rates_pa_per_s, true),
            Err(_) => ([0.0; 2], false),
        };
        // Eq. 15 at the measured state with the commanded acceleration. Beyond the rig (a
        // pressure out of range, a muscle gone slack) the commanded acceleration is pulled
        // halfway back to the reference's, up to SATURATION_TRIES times; failing that, the
        // previous input is held.
        let mut found = None;
        for k in 0..SATURATION_TRIES {
            let a = r[2] + (u1 - r[2]) * 0.5f64.powi(k);
            if let Ok(p) = self
                .inverse
                .pressures(&[[x[0], x[1], a, r[3], r[4]], reference[1]])
            {
                found = Some(p);
                break;
            }
        }
        let Some(pressures) = found else {
            return false;
        };
        let drive = self.inverse.drive();
        for i in 0..2 {
            let p = x[2 + i];
            let rate = rates[i] + self.inner_pole * (pressures[i] - p);
            u[i] = Self::valve_for_rate(drive, i, x, p, rate);
        }
        ok
    }

    /// The mean-force reference and its rate: the nominal model's mean muscle force along the
    /// reference (position and mean pressure, pressures by the inverse dynamics), so that the
    /// force cascade asks for the same pressures as the pressure cascade on the nominal plant
    /// (a constant mean force would need more than 7 bar in the right muscles at +0.35 m).
    /// Beyond the rig, the last value is held.
    fn mean_force_reference(&mut self, reference: &[Jet]) -> (f64, f64) {
        let r = &reference[0];
        if let Ok(ff) = self.inverse.evaluate(&[*r, reference[1]]) {
            let drive = self.inverse.drive();
            let mut mean = Dual64::from(0.0);
            for i in 0..2 {
                let side = &drive.sides[i];
                let dl = Dual64::new(side.contraction(r[0]), side.contraction_gain * r[1]);
                let p = Dual64::new(ff.pressures_pa[i], ff.pressure_rates_pa_per_s[i]);
                mean += (drive.muscle.force(dl, p) + drive.hysteresis_force(i, dl)) * 0.5;
            }
            self.mean_force = (mean.re, mean.eps);
        }
        self.mean_force
    }

    fn force_inner(&mut self, reference: &[Jet], x: &[f64], u1: f64, u: &mut [f64]) -> bool {
        let (f_m, f_m_rate) = self.mean_force_reference(reference);
        let drive = self.inverse.drive();
        let r = &reference[0];
        let lever = drive.sides.map(|s| s.muscles * s.contraction_gain);
        // R = m u_1 + F_f(z'), its rate from the desired values (eq. 29-31):
        // m z_d''' + F_f'(z_d') z_d''.
        let required = drive.inertia * u1 + drive.friction.force(x[1]);
        let required_rate = drive.inertia * r[3] + drive.friction.slope(r[1]) * r[2];
        let f_l = (required - 2.0 * f_m * lever[1]) / (lever[0] - lever[1]);
        let f_l_rate = (required_rate - 2.0 * f_m_rate * lever[1]) / (lever[0] - lever[1]);
        let desired = [
            (f_l, f_l_rate),
            (2.0 * f_m - f_l, 2.0 * f_m_rate - f_l_rate),
        ];
        let mut ok = true;
        for i in 0..2 {
            let side = &drive.sides[i];
            let dl = Dual64::new(side.contraction(x[0]), side.contraction_gain * x[1]);
            let hyst = drive.hysteresis_force(i, dl);
            let (mut f_d, mut f_d_rate) = desired[i];
            if f_d < 0.0 {
                // Muscles only pull.
                (f_d, f_d_rate, ok) = (0.0, 0.0, false);
            }
            let measured = x
                .get(4 + i)
                .copied()
                .unwrap_or_else(|| drive.muscle.force(dl.re, x[2 + i]) + hyst.re);
            // Eq. 36: the pressure from the measured force less the modelled hysteresis
            // (gauge-linear static force: Newton converges in two steps from the measured p).
            let mut p = x[2 + i];
            for _ in 0..3 {
                let fp = drive.muscle.force_partials(dl.re, p);
                if fp.d_p.abs() < f64::EPSILON || !fp.d_p.is_finite() {
                    break;
                }
                p -= (fp.value - (measured - hyst.re)) / fp.d_p;
            }
            let fp = drive.muscle.force_partials(dl.re, p);
            let force_rate = f_d_rate + self.inner_pole * (f_d - measured);
            // Eq. 32-33: F' = F_p p' + F_dl dl' + F_hys', solved for p'.
            let rate = (force_rate - fp.d_dl * dl.eps - hyst.eps) / fp.d_p;
            u[i] = Self::valve_for_rate(drive, i, x, p, rate);
        }
        ok
    }
}

impl Controller for Seed003Cascade {
    fn name(&self) -> &str {
        self.name
    }

    fn reset(&mut self, _t_s: f64, measurement: &[f64]) {
        self.outer.reset();
        if let (Some(e), [_, _, p_l, p_r, ..]) = (&mut self.pressures, measurement) {
            e.reset([*p_l, *p_r]);
        }
        if let Some(&z) = measurement.first().filter(|z| z.is_finite()) {
            // Memory at rest at the initial position, as the plant's.
            let mut model = self.model.clone();
            model.initial_position_m = z;
            if let Ok(inverse) = DriveInverse::high_speed_axis(&model, self.second) {
                self.inverse = inverse;
            }
        }
    }

    fn step(
        &mut self,
        _t_s: f64,
        reference: &[Jet],
        measurement: &[f64],
        u: &mut [f64],
    ) -> StepStatus {
        let x = measurement;
        if x.len() < 4 || reference.len() < 2 || x[..4].iter().any(|v| !v.is_finite()) {
            u[..2].copy_from_slice(&self.last_u);
            return StepStatus::Failed;
        }
        u[..2].copy_from_slice(&self.last_u);
        // The measurement with the estimated pressures in place of the measured ones.
        let mut state = [0.0; 6];
        let n = x.len().min(6);
        state[..n].copy_from_slice(&x[..n]);
        if let Some(e) = &mut self.pressures {
            let p = e.correct([x[2], x[3]]);
            state[2..4].copy_from_slice(&p);
        }
        let x = &state[..n];
        let s = self.outer.step(&reference[0], x[0], x[1]);
        let ok = match self.inner {
            InnerLoop::Pressure => self.pressure_inner(reference, x, s.u1, u),
            InnerLoop::Force => self.force_inner(reference, x, s.u1, u),
        };
        if let Some(e) = &mut self.pressures {
            e.predict(x[0], x[1], [u[0], u[1]]);
        }
        self.commit(x[0]);
        if let Some(slot) = u.get_mut(2) {
            *slot = self.outer.estimate_n();
        }
        self.last_u.copy_from_slice(&u[..2]);
        if ok {
            StepStatus::Ok
        } else {
            StepStatus::Failed
        }
    }
}

impl Seed003Cascade {
    /// Advances the model's hysteresis memory to position `z` (end of the sample).
    fn commit(&mut self, z: f64) {
        let point = FlatPoint {
            state: [z, 0.0, 0.0, 0.0],
            state_rate: [0.0; 4],
            input: [0.0; 2],
        };
        FlatSystem::<2, 4, 2>::commit(&mut self.inverse, &point);
    }
}
