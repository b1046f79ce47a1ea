//! The dynamic identification experiment of the linear axis: the free carriage excited through
//! a simple stabilising loop, logged with the rig's sensors.
//!
//! The loop (the same on a real rig; `--plan` writes its references):
//!
//! ```text
//!   dp      = dp_ref(t) + k_g (x_lo - x)_+ - k_g (x - x_hi)_+      (stroke guard)
//!   p_l,ref = p_m(t) + dp / 2,   p_r,ref = p_m(t) - dp / 2           (clamped to 1.5-6.5 bar)
//!   u_i     = clamp(u_0 + k_p (p_i,ref - p_i) + d_i(t), 0, 10 V)
//! ```
//!
//! on the measured position and pressures: two proportional pressure loops (their gain
//! `k_p = 4 V/bar` gives a loop time constant of about 20 ms on the default rig, where a fully
//! open valve fills a muscle at about 50 bar/s), the open-loop stiffness of the antagonistic
//! muscles positioning the carriage, and a guard that only acts near the ends of the stroke.
//! The references and dithers are [`crate::identify::excitation`]'s (their content argued
//! there). No velocity is logged: the seed 001 rig's encoder gives counts, and the fit
//! differentiates them itself.
//!
//! Log columns (those of a `pamkit sim` log of the linear axis): `t_s`, `x_m`, `p_l_bar`,
//! `p_r_bar` (absolute), `u_l_v`, `u_r_v`. Plan columns: `t_s`, `p_mean_ref_bar`,
//! `dp_ref_bar`, `dither_l_v`, `dither_r_v`.

use crate::error::{require_positive, Error};
use crate::identify::excitation::{Excitation, ExcitationShape};
use crate::identify::instruments::{ENCODER_RESOLUTION_M, PRESSURE_NOISE_PA};
use crate::log::Log;
use crate::plant::integrate::FixedMethod;
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::sensors::Sensors;
use crate::plant::simulate::{advance_sample, sample_count, Integrator, SimOptions};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// The dynamic experiment's settings (module docs), with their defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DynamicExperiment {
    /// Duration, s: 120 (the issue's bound for one experiment; about 200 differential steps).
    pub duration_s: f64,
    /// Sample time, s: 1 ms (seed 001's inner loop rate).
    pub sample_time_s: f64,
    /// Seed of the excitation and of the sensor noise.
    pub seed: u64,
    /// Range of the mean pressure levels, absolute bar: 3-5 (around seed 001's 4 bar mean,
    /// leaving each muscle room for the differential and the dither within 1-7 bar).
    pub mean_pressure_bar: (f64, f64),
    /// Hold of a mean level, s: 2-5.
    pub mean_hold_s: (f64, f64),
    /// Largest differential pressure, bar: 1 (6 cm of static travel from the centre at a 3 bar
    /// mean on the default rig, whose muscles give about 2900 N/m of stiffness there; the
    /// ringing after a step roughly doubles it, which the stroke guard catches at the ends).
    pub differential_bar: f64,
    /// Hold of a differential level, s: 0.2-1.0.
    pub differential_hold_s: (f64, f64),
    /// Valve dither amplitude, V: 0.4 (8 % of the valve's full scale).
    pub dither_v: f64,
    /// Mean dwell of the dither, s: 20 ms.
    pub dither_dwell_s: f64,
    /// Pressure loop gain, V/bar: 4 (module docs).
    pub pressure_gain_v_per_bar: f64,
    /// Stroke guard, m: 0.05-0.26 (3 cm inside the seed's stroke 0.02-0.29 m).
    pub guard_m: (f64, f64),
    /// Guard gain, bar/m: 100 (1 bar more differential pressure 1 cm past the guard).
    pub guard_gain_bar_per_m: f64,
}

impl Default for DynamicExperiment {
    fn default() -> Self {
        DynamicExperiment {
            duration_s: 120.0,
            sample_time_s: 1e-3,
            seed: 1,
            mean_pressure_bar: (3.0, 5.0),
            mean_hold_s: (2.0, 5.0),
            differential_bar: 1.0,
            differential_hold_s: (0.2, 1.0),
            dither_v: 0.4,
            dither_dwell_s: 0.02,
            pressure_gain_v_per_bar: 4.0,
            guard_m: (0.05, 0.26),
            guard_gain_bar_per_m: 100.0,
        }
    }
}

/// Lowest and highest pressure reference, absolute Pa: 1.5 and 6.5 bar, half a bar inside the
/// exhaust and the supply, where the valve can still move the pressure both ways.
const REFERENCE_RANGE_PA: (f64, f64) = (1.5e5, 6.5e5);

/// The dynamic log's column names.
pub const DYNAMIC_COLUMNS: [&str; 6] = ["t_s", "x_m", "p_l_bar", "p_r_bar", "u_l_v", "u_r_v"];

/// The plan's column names.
pub const PLAN_COLUMNS: [&str; 5] = [
    "t_s",
    "p_mean_ref_bar",
    "dp_ref_bar",
    "dither_l_v",
    "dither_r_v",
];

/// A finished dynamic experiment.
#[derive(Clone, Debug)]
pub struct DynamicRun {
    /// The sensed log (module docs).
    pub log: Log,
    /// The references and dithers.
    pub plan: Log,
    /// Lowest and highest true carriage position, m.
    pub position_range_m: (f64, f64),
    /// Lowest and highest true muscle pressure, absolute Pa.
    pub pressure_range_pa: (f64, f64),
    /// Share of samples with a valve command at 0 or 10 V.
    pub saturated_fraction: f64,
}

fn require_range(field: &str, (a, b): (f64, f64)) -> Result<(), Error> {
    if a.is_finite() && b.is_finite() && a <= b {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("need finite lo <= hi, got ({a}, {b})"),
        ))
    }
}

impl DynamicExperiment {
    /// Checks the settings.
    pub fn validate(&self, rig: &LinearAxisParams) -> Result<(), Error> {
        require_positive("duration_s", self.duration_s)?;
        require_positive("sample_time_s", self.sample_time_s)?;
        sample_count(self.duration_s, self.sample_time_s)?;
        for (f, r) in [
            ("mean_pressure_bar", self.mean_pressure_bar),
            ("mean_hold_s", self.mean_hold_s),
            ("differential_hold_s", self.differential_hold_s),
            ("guard_m", self.guard_m),
        ] {
            require_range(f, r)?;
        }
        let (g_lo, g_hi) = self.guard_m;
        if !(0.0 <= g_lo && g_hi <= rig.max_contraction_m) {
            return Err(Error::invalid(
                "guard_m",
                format!(
                    "({g_lo}, {g_hi}) m must lie inside the stroke [0, max_contraction_m = {}] m",
                    rig.max_contraction_m
                ),
            ));
        }
        let (lo, hi) = self.mean_pressure_bar;
        if lo * 1e5 < rig.pressure_min_pa || hi * 1e5 > rig.pressure_max_pa {
            return Err(Error::invalid(
                "mean_pressure_bar",
                format!(
                    "({lo}, {hi}) bar leaves the rig's {}-{} bar",
                    rig.pressure_min_pa * 1e-5,
                    rig.pressure_max_pa * 1e-5
                ),
            ));
        }
        require_positive("mean_hold_s.0", self.mean_hold_s.0)?;
        require_positive("differential_hold_s.0", self.differential_hold_s.0)?;
        crate::error::require_non_negative("differential_bar", self.differential_bar)?;
        crate::error::require_non_negative("dither_v", self.dither_v)?;
        require_positive("dither_dwell_s", self.dither_dwell_s)?;
        require_positive("pressure_gain_v_per_bar", self.pressure_gain_v_per_bar)?;
        crate::error::require_non_negative("guard_gain_bar_per_m", self.guard_gain_bar_per_m)
    }

    /// The excitation of these settings.
    pub fn excitation(&self, rig: &LinearAxisParams) -> Result<Excitation, Error> {
        self.validate(rig)?;
        let samples = sample_count(self.duration_s, self.sample_time_s)? as usize;
        let (lo, hi) = self.mean_pressure_bar;
        let first = rig.initial_pressure_pa.clamp(lo * 1e5, hi * 1e5);
        Ok(Excitation::generate(
            &ExcitationShape {
                samples,
                dt: self.sample_time_s,
                mean_pa: (lo * 1e5, hi * 1e5, first),
                mean_hold_s: self.mean_hold_s,
                differential_pa: self.differential_bar * 1e5,
                differential_hold_s: self.differential_hold_s,
                dither: (self.dither_v, self.dither_dwell_s),
            },
            self.seed,
        ))
    }

    /// Runs the experiment on `rig` (the true plant), from its initial state, calling
    /// `progress(done, total)` now and then. The carriage leaving `[0, dl_max]` is an error
    /// naming the time (lower `differential_bar` or narrow `guard_m`).
    pub fn run(
        &self,
        rig: &LinearAxisParams,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<DynamicRun, Error> {
        let excitation = self.excitation(rig)?;
        let mut drive = rig.build()?;
        let n = excitation.mean_pa.len();
        let dt = self.sample_time_s;
        let options = SimOptions {
            duration_s: self.duration_s,
            sample_time_s: dt,
            integrator: Integrator::Fixed {
                method: FixedMethod::Rk4,
                // The fastest pressure mode is about 390 1/s on the default rig (SimRig's
                // default_substeps): |lambda h| <= 1 at 1 ms with one step.
                substeps: ((drive.fastest_pressure_rate() * dt).ceil() as u32).max(1),
            },
        };
        let mut sensors = Sensors::new(
            self.seed,
            ENCODER_RESOLUTION_M,
            vec![PRESSURE_NOISE_PA, PRESSURE_NOISE_PA],
        );
        let mut log = Log::new(DYNAMIC_COLUMNS.iter().map(|s| s.to_string()).collect());
        let mut plan = Log::new(PLAN_COLUMNS.iter().map(|s| s.to_string()).collect());
        log.reserve_rows(n);
        plan.reserve_rows(n);
        let mut x: SVector<f64, 4> = rig.initial_state();
        let (neutral, full) = (rig.valve.neutral_v, rig.valve.full_scale_v);
        let (u_lo, u_hi) = (neutral - full, neutral + full);
        let kp = self.pressure_gain_v_per_bar * 1e-5;
        let kg = self.guard_gain_bar_per_m * 1e5;
        let (g_lo, g_hi) = self.guard_m;
        let mut x_range = (x[0], x[0]);
        let mut p_range = (x[2].min(x[3]), x[2].max(x[3]));
        let mut saturated = 0usize;
        for k in 0..n {
            let t = k as f64 * dt;
            if crate::interrupt::requested() {
                return Err(Error::Interrupted { t_s: t });
            }
            let mut m = [x[0], x[2], x[3]];
            sensors.corrupt(&mut m);
            let dp = excitation.differential_pa[k] + kg * (g_lo - m[0]).max(0.0)
                - kg * (m[0] - g_hi).max(0.0);
            let p_m = excitation.mean_pa[k];
            let refs = [p_m + 0.5 * dp, p_m - 0.5 * dp]
                .map(|p| p.clamp(REFERENCE_RANGE_PA.0, REFERENCE_RANGE_PA.1));
            let mut u = [0.0; 2];
            for i in 0..2 {
                let raw = neutral + kp * (refs[i] - m[1 + i]) + excitation.dither_v[i][k];
                u[i] = raw.clamp(u_lo, u_hi);
                if raw <= u_lo || raw >= u_hi {
                    saturated += 1;
                }
            }
            log.push_row(&[t, m[0], m[1] * 1e-5, m[2] * 1e-5, u[0], u[1]]);
            plan.push_row(&[
                t,
                p_m * 1e-5,
                excitation.differential_pa[k] * 1e-5,
                excitation.dither_v[0][k],
                excitation.dither_v[1][k],
            ]);
            if k + 1 == n {
                break;
            }
            let disturbance = |tau: f64| rig.disturbance.at(tau);
            x = advance_sample(&mut drive, &x, &SVector::from(u), t, &options, &disturbance)?;
            if !(0.0..=rig.max_contraction_m).contains(&x[0]) {
                return Err(Error::invalid(
                    "differential_bar",
                    format!(
                        "the carriage left its stroke [0, {} m] at t = {:.3} s (x = {:.4} m): \
                         lower differential_bar or narrow guard_m",
                        rig.max_contraction_m,
                        t + dt,
                        x[0]
                    ),
                ));
            }
            x_range = (x_range.0.min(x[0]), x_range.1.max(x[0]));
            p_range = (p_range.0.min(x[2].min(x[3])), p_range.1.max(x[2].max(x[3])));
            if k % 1000 == 0 {
                progress(k as u64, n as u64);
            }
        }
        progress(n as u64, n as u64);
        Ok(DynamicRun {
            log,
            plan,
            position_range_m: x_range,
            pressure_range_pa: p_range,
            saturated_fraction: saturated as f64 / (2 * n) as f64,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_experiment_stays_in_the_stroke_and_the_pressure_range_and_repeats() {
        let rig = LinearAxisParams::default();
        let experiment = DynamicExperiment {
            duration_s: 30.0,
            ..DynamicExperiment::default()
        };
        let run = experiment.run(&rig, &mut |_, _| {}).unwrap();
        let (lo, hi) = run.position_range_m;
        assert!(0.02 < lo && hi < 0.29, "{lo} {hi}");
        let (plo, phi) = run.pressure_range_pa;
        assert!(rig.pressure_min_pa < plo && phi < rig.pressure_max_pa);
        assert_eq!(run.log.rows(), 30_000);
        assert_eq!(run.log.columns(), DYNAMIC_COLUMNS);
        assert_eq!(run.plan.columns(), PLAN_COLUMNS);
        // The carriage moves: a peak speed of several dm/s from 20-sample differences.
        let x = run.log.column("x_m").unwrap();
        let peak = x
            .windows(21)
            .map(|w| ((w[20] - w[0]) / 0.02).abs())
            .fold(0.0, f64::max);
        assert!(peak > 0.2, "{peak}");
        // The position is the encoder's: whole counts of 10 um.
        assert!(x
            .iter()
            .all(|v| ((v / 1e-5) - (v / 1e-5).round()).abs() < 1e-6));
        let again = experiment.run(&rig, &mut |_, _| {}).unwrap();
        assert_eq!(again.log.column("p_l_bar"), run.log.column("p_l_bar"));
    }

    #[test]
    fn a_differential_too_large_for_the_stroke_is_an_error_naming_it() {
        let rig = LinearAxisParams::default();
        let experiment = DynamicExperiment {
            duration_s: 30.0,
            differential_bar: 4.0,
            guard_gain_bar_per_m: 0.0,
            ..DynamicExperiment::default()
        };
        let e = experiment
            .run(&rig, &mut |_, _| {})
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("differential_bar") && e.contains("left its stroke"),
            "{e}"
        );
    }
}
