//! The `seed001-mismatch` plant: the linear axis as a real rig differs from the controller's
//! nominal polynomial model, and its sensors. The cascade keeps the nominal `linear-axis`
//! model it was built from.
//!
//! Where each difference comes from:
//! - **hysteresis in the muscle force**: the ASPI of the `seed003-mismatch` plant
//!   (`crate::cascade::seed003_mismatch::mismatch_hysteresis`): 4 plays and 3 shifts on the
//!   contraction: the high-speed axis's 20 N loop (the force gap between pressurising and
//!   venting in the real DMSP-20 bench data, `data/festo-dmsp20-static`) widened to
//!   `2 sum w_j r_j` = 37.5 N, with the asymmetry of the shift operators. The real data's own ASPI fits are of force against
//!   *pressure* at fixed lengths and find no play weights above zero with w >= 0
//!   (`docs/festo-static-fits.md`), so they cannot set a contraction-driven loop;
//! - **force characteristic** +10 % on both muscles (the issue's +-10 %, the sign that makes
//!   the muscles stronger than modelled: a positive gain error);
//! - **friction**: the rig's viscous part times 1.5 and Coulomb part times 4 (on the default
//!   rig 30 N s/m and 20 N against the model's 20 and 5; the model's values are estimates,
//!   `crate::plant::linear_axis`; four times the Coulomb part is a plausible error for
//!   guideway seals);
//! - **valves**: spool lag 1.6 ms and a 0.1 V dead zone ([`SpoolParams::default`]);
//! - **sensors** ([`seed001_sensors`]): 10 um encoder quantisation (the issue; seed 003's
//!   encoder), velocity noise 3 mm/s RMS (a 10 um count per 1 ms sample is 10 mm/s, and a
//!   uniform count error has `1/sqrt(12)` of that), pressure noise 1 kPa RMS (0.1 % of a
//!   10 bar piezo-resistive sensor's span); seeded.

use crate::cascade::seed003_mismatch::{mismatch_friction, mismatch_hysteresis, FORCE_FACTOR};
use crate::error::Error;
use crate::plant::high_speed_axis::HighSpeedAxisParams;
use crate::plant::hysteresis::Aspi;
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::sensors::Sensors;
use crate::plant::spool::{DriveWithSpools, SpoolParams};

/// Factors on the rig's viscous and Coulomb friction: 1.5 and 4 (20 -> 30 N s/m and
/// 5 -> 20 N on the default rig; see the module docs).
pub const FRICTION_FACTORS: (f64, f64) = (1.5, 4.0);

/// Encoder resolution, m.
pub const ENCODER_M: f64 = 10e-6;
/// Seed of the sensor noise.
pub const NOISE_SEED: u64 = 1;

/// The rig parameters of the perturbed plant (friction and force; see the module docs).
pub fn mismatch_params(nominal: &LinearAxisParams) -> LinearAxisParams {
    let mut p = nominal.clone();
    p.friction = mismatch_friction(&nominal.friction, FRICTION_FACTORS.0, FRICTION_FACTORS.1);
    p.muscle.force_n = p.muscle.force_n.scale(FORCE_FACTOR);
    p
}

/// The perturbed plant with its hysteresis memory at rest at `x0_m` and spools at neutral.
pub fn mismatch_plant(nominal: &LinearAxisParams, x0_m: f64) -> Result<DriveWithSpools, Error> {
    let hysteresis = mismatch_hysteresis(&HighSpeedAxisParams::default().hysteresis);
    let aspi = Aspi::new(hysteresis).map_err(|e| e.within("hysteresis"))?;
    let drive = mismatch_params(nominal)
        .build()?
        .with_hysteresis(aspi, x0_m);
    DriveWithSpools::new(drive, SpoolParams::default())
}

/// The sensors of the module docs: the encoder and the noise of `(x_s', p_l, p_r)`.
pub fn seed001_sensors() -> Sensors {
    Sensors::new(NOISE_SEED, ENCODER_M, vec![3e-3, 1e3, 1e3])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::model::ContinuousModel;
    use nalgebra::SVector;

    #[test]
    fn plant_is_stronger_rougher_and_hysteretic() {
        let nominal = LinearAxisParams::default();
        let model = nominal.build().unwrap();
        let mut plant = mismatch_plant(&nominal, 0.155).unwrap();
        let x = SVector::from([0.155, 0.0, 4e5, 4e5]);
        let f0: f64 = model.muscle.force(0.155, 4e5);
        let f1: f64 = plant.drive.muscle.force(0.155, 4e5);
        assert!((f1 / f0 - FORCE_FACTOR).abs() < 1e-12);
        let (fm, fp) = (&model.friction, &plant.drive.friction);
        assert_eq!(fp.viscous, FRICTION_FACTORS.0 * fm.viscous);
        assert_eq!(fp.coulomb, FRICTION_FACTORS.1 * fm.coulomb);
        // Moving the carriage out and back leaves a hysteresis force behind.
        let h0 = plant.drive.side_force(0, &x) - f1;
        for q in [0.17, 0.19, 0.17, 0.155] {
            let s = plant.state(&SVector::from([q, 0.0, 4e5, 4e5]));
            plant.commit(&s);
        }
        let h1 = plant.drive.side_force(0, &x) - f1;
        assert!((h1 - h0).abs() > 1.0, "{h0} {h1}");
    }
}
