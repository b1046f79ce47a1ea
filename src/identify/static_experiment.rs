//! The static identification experiment of the linear axis (seed 001 section 2: the force and
//! volume characteristics are "identified by measurement"): the carriage clamped at a set of
//! positions, both muscles' pressures stepped, and at each point each muscle's tension read by
//! a load cell in its anchorage and its volume measured.
//!
//! Each clamped position `x_s` gives the left muscle the contraction `dl = x_s` and the right
//! one `dl = dl_max - x_s` (`crate::plant::linear_axis`), so one sweep covers the contractions
//! of both muscles over the stroke. The pressure is read by the rig's sensors and the position
//! by its encoder, with the noise of [`crate::identify::instruments`]; what is written is what
//! the instruments read.
//!
//! Log columns, the ones `pamkit fit force` and `pamkit fit volume` read (pressure in **gauge**
//! bar, the polynomials' variable): `muscle` (0 left, 1 right), `x_m`, `dl_m`, `p_bar`,
//! `force_n`, `volume_m3`.

use crate::error::{require_positive, Error};
use crate::identify::instruments::{
    ENCODER_RESOLUTION_M, LOAD_CELL_NOISE_N, PRESSURE_NOISE_PA, VOLUME_NOISE_M3,
};
use crate::log::Log;
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::muscle::{Muscle, P_ATM_PA};
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_xorshift::XorShiftRng;
use serde::{Deserialize, Serialize};

/// The clamped positions and pressure steps of the static experiment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StaticExperiment {
    /// Clamped carriage positions: 12, evenly over the seed's stroke 0.02-0.29 m (seed 001
    /// section 6): each muscle's contraction then spans 0.02-0.29 m.
    pub positions: usize,
    /// First and last clamped position, m.
    pub stroke_m: (f64, f64),
    /// Pressure steps: 0 to 6 bar gauge in 0.5 bar steps (13 levels; the DMSP's rated 6 bar,
    /// `crate::plant::datasheet::DMSP_RATED_GAUGE_PA`).
    pub pressure_levels: usize,
    /// Highest gauge pressure, bar.
    pub max_gauge_bar: f64,
    /// Seed of the instruments' noise.
    pub seed: u64,
}

impl Default for StaticExperiment {
    fn default() -> Self {
        StaticExperiment {
            positions: 12,
            stroke_m: (0.02, 0.29),
            pressure_levels: 13,
            max_gauge_bar: 6.0,
            seed: 1,
        }
    }
}

/// The static log's column names.
pub const STATIC_COLUMNS: [&str; 6] = ["muscle", "x_m", "dl_m", "p_bar", "force_n", "volume_m3"];

impl StaticExperiment {
    /// Checks the settings against the rig (positions inside `[0, dl_max]`, pressures inside
    /// the rig's range) and the limits of a sweep a person would run.
    pub fn validate(&self, rig: &LinearAxisParams) -> Result<(), Error> {
        for (field, n) in [
            ("positions", self.positions),
            ("pressure_levels", self.pressure_levels),
        ] {
            crate::limits::check(&crate::limits::STATIC_STEPS, field, n)?;
            if n < 2 {
                return Err(Error::invalid(
                    field,
                    format!("must be at least 2, got {n}"),
                ));
            }
        }
        let (a, b) = self.stroke_m;
        if !(a.is_finite() && b.is_finite() && 0.0 <= a && a < b && b <= rig.max_contraction_m) {
            return Err(Error::invalid(
                "stroke_m",
                format!(
                    "need 0 <= first < last <= max_contraction_m = {} m, got ({a}, {b})",
                    rig.max_contraction_m
                ),
            ));
        }
        require_positive("max_gauge_bar", self.max_gauge_bar)?;
        let top = rig.pressure_max_pa - P_ATM_PA;
        if self.max_gauge_bar * 1e5 > top + 1e-6 {
            return Err(Error::invalid(
                "max_gauge_bar",
                format!(
                    "{} bar exceeds the rig's highest gauge pressure {} bar",
                    self.max_gauge_bar,
                    top * 1e-5
                ),
            ));
        }
        Ok(())
    }

    /// Runs the sweep on the rig `rig` (the true plant): the log of module docs.
    pub fn run(&self, rig: &LinearAxisParams) -> Result<Log, Error> {
        self.validate(rig)?;
        let muscle = Muscle::new(rig.muscle.clone()).map_err(|e| e.within("muscle"))?;
        let mut rng = XorShiftRng::seed_from_u64(self.seed);
        let mut noise = |sigma: f64| -> f64 {
            let z: f64 = rng.sample(StandardNormal);
            sigma * z
        };
        let mut log = Log::new(STATIC_COLUMNS.iter().map(|s| s.to_string()).collect());
        let (a, b) = self.stroke_m;
        for i in 0..self.positions {
            let x = a + (b - a) * i as f64 / (self.positions - 1) as f64;
            let x_read = (x / ENCODER_RESOLUTION_M).round() * ENCODER_RESOLUTION_M;
            for j in 0..self.pressure_levels {
                let p_gauge =
                    self.max_gauge_bar * 1e5 * j as f64 / (self.pressure_levels - 1) as f64;
                for side in 0..2 {
                    let dl = if side == 0 {
                        x
                    } else {
                        rig.max_contraction_m - x
                    };
                    let dl_read = if side == 0 {
                        x_read
                    } else {
                        rig.max_contraction_m - x_read
                    };
                    let p_abs = p_gauge + P_ATM_PA;
                    let force = muscle.force(dl, p_abs) + noise(LOAD_CELL_NOISE_N);
                    let volume: f64 = muscle.volume(dl, p_abs) + noise(VOLUME_NOISE_M3);
                    let p_read = p_gauge + noise(PRESSURE_NOISE_PA);
                    log.push_row(&[side as f64, x_read, dl_read, p_read * 1e-5, force, volume]);
                }
            }
        }
        Ok(log)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sweep_reads_each_muscle_at_every_point_with_the_instruments_noise() {
        let rig = LinearAxisParams::default();
        let log = StaticExperiment::default().run(&rig).unwrap();
        assert_eq!(log.rows(), 12 * 13 * 2);
        let muscle = Muscle::new(rig.muscle.clone()).unwrap();
        let (dl, p, f, v) = (
            log.column("dl_m").unwrap(),
            log.column("p_bar").unwrap(),
            log.column("force_n").unwrap(),
            log.column("volume_m3").unwrap(),
        );
        // Left and right contractions add up to dl_max at every clamped position.
        for k in (0..log.rows()).step_by(2) {
            assert!((dl[k] + dl[k + 1] - rig.max_contraction_m).abs() < 1e-12);
        }
        // Residuals against the true characteristics at the nominal points: the noise's
        // spread (the pressure read is the nominal one plus 1 kPa of noise).
        let (mut sf, mut sv, mut n) = (0.0, 0.0, 0.0);
        for k in 0..log.rows() {
            let p_nominal = (p[k] * 2.0).round() * 0.5e5 + P_ATM_PA;
            let force: f64 = muscle.force(dl[k], p_nominal);
            if force > 50.0 {
                sf += (f[k] - force).powi(2);
                let volume: f64 = muscle.volume(dl[k], p_nominal);
                sv += (v[k] - volume).powi(2);
                n += 1.0;
            }
        }
        let (rf, rv) = ((sf / n).sqrt(), (sv / n).sqrt());
        assert!((1.5..2.6).contains(&rf), "force noise {rf} N");
        assert!((0.8e-6..1.25e-6).contains(&rv), "volume noise {rv} m^3");
    }

    #[test]
    fn a_sweep_outside_the_rig_or_absurdly_large_is_refused_naming_the_field() {
        let rig = LinearAxisParams::default();
        for (bad, field) in [
            (
                StaticExperiment {
                    positions: 1,
                    ..Default::default()
                },
                "positions",
            ),
            (
                StaticExperiment {
                    pressure_levels: 5000,
                    ..Default::default()
                },
                "pressure_levels",
            ),
            (
                StaticExperiment {
                    stroke_m: (0.0, 0.5),
                    ..Default::default()
                },
                "stroke_m",
            ),
            (
                StaticExperiment {
                    max_gauge_bar: 9.0,
                    ..Default::default()
                },
                "max_gauge_bar",
            ),
        ] {
            let e = bad.run(&rig).unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }
}
