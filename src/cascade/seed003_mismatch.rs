//! The `seed003-mismatch` plant: the high-speed axis as it differs from the controllers' model,
//! and its sensors. The controllers keep the nominal `high-speed-axis` model.
//!
//! Where each difference comes from:
//! - **ASPI hysteresis**: the real-data fits in `docs/festo-static-fits.md` are of force against
//!   *pressure* at fixed lengths (isometric tests), while the rig's ASPI takes the contraction as
//!   input (seed 003 eq. 6-10), so their weights do not transfer. What does transfer is what
//!   they show: the free-sign ASPI fit beats the symmetric PI fit (shift operators matter, the
//!   real loop is asymmetric) and the loop is about 20 N wide (the nominal model's width). The
//!   plant therefore gets a loop 1.9 times as wide, 37.5 N instead of 20 N (play weights 25 %
//!   larger, 625 instead of 500 N/m, and thresholds 1.5 times longer: 1.5-15 mm) and the asymmetry the model leaves out (shift weights 100 N/m
//!   each instead of 0);
//! - **friction**: viscous 30 N s/m and Coulomb 20 N against the model's 10 and 5 (a guide
//!   carriage with pretensioned rope pulleys; the model's values are estimates, so three to four
//!   times as much is a plausible error);
//! - **force characteristic**: +10 % on every muscle's static force (the issue's +-10 %; the
//!   sign that makes the muscles stronger than modelled, so the gain error is positive);
//! - **sensors** ([`seed003_sensors`]): 10 um encoder quantisation (seed 003 section 6), velocity noise
//!   3 mm/s RMS (one 10 um count per 1 ms sample is 10 mm/s; a uniform count error has
//!   `1/sqrt(12)` of that), pressure noise 1 kPa RMS (0.1 % of a 10 bar piezo-resistive sensor's
//!   span), force noise 2 N RMS (strain-gauge bridge, 0.1 % of 2 kN); seeded.

use crate::plant::friction::FrictionParams;
use crate::plant::high_speed_axis::HighSpeedAxisParams;
use crate::plant::hysteresis::AspiParams;
use crate::plant::sensors::Sensors;

/// Factor on the static muscle force of the plant (+10 %).
pub const FORCE_FACTOR: f64 = 1.1;
/// Encoder resolution, m (seed 003 section 6).
pub const ENCODER_M: f64 = 10e-6;
/// Seed of the sensor noise.
pub const NOISE_SEED: u64 = 3;

/// The perturbed plant (see the module docs).
pub fn mismatch_plant(nominal: &HighSpeedAxisParams) -> HighSpeedAxisParams {
    let mut p = nominal.clone();
    p.hysteresis = mismatch_hysteresis(&nominal.hysteresis);
    p.friction = mismatch_friction(&nominal.friction, FRICTION_FACTORS.0, FRICTION_FACTORS.1);
    p.muscle.force_n = p.muscle.force_n.scale(FORCE_FACTOR);
    p
}

/// The perturbed hysteresis: plays 25 % heavier and 1.5 times wider, shift weights 100 N/m
/// (see the module docs).
pub fn mismatch_hysteresis(nominal: &AspiParams) -> AspiParams {
    let mut h = nominal.clone();
    h.play_weights.iter_mut().for_each(|w| *w *= 1.25);
    h.play_thresholds.iter_mut().for_each(|r| *r *= 1.5);
    h.shift_weights.iter_mut().for_each(|v| *v = 100.0);
    h.linear_weight *= 1.25;
    h
}

/// The perturbed friction: the rig's viscous and Coulomb coefficients times the factors
/// (see the module docs).
pub fn mismatch_friction(
    nominal: &FrictionParams,
    viscous_factor: f64,
    coulomb_factor: f64,
) -> FrictionParams {
    FrictionParams {
        viscous: nominal.viscous * viscous_factor,
        coulomb: nominal.coulomb * coulomb_factor,
        ..*nominal
    }
}

/// Factors on the rig's viscous and Coulomb friction: 3 and 4 (10 -> 30 N s/m and 5 -> 20 N on
/// the default rig; see the module docs).
pub const FRICTION_FACTORS: (f64, f64) = (3.0, 4.0);

/// The sensors of the module docs: the 10 um encoder and the noise of `(z', p_l, p_r, F_l,
/// F_r)`, seeded with [`NOISE_SEED`].
pub fn seed003_sensors() -> Sensors {
    Sensors::new(NOISE_SEED, ENCODER_M, vec![3e-3, 1e3, 1e3, 2.0, 2.0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plant_is_stronger_and_rougher_than_the_model() {
        let nominal = HighSpeedAxisParams::default();
        let p = mismatch_plant(&nominal);
        let (a, b) = (nominal.build().unwrap(), p.build().unwrap());
        let (f0, f1): (f64, f64) = (a.muscle.force(0.1, 4e5), b.muscle.force(0.1, 4e5));
        assert!((f1 / f0 - FORCE_FACTOR).abs() < 1e-12);
        assert!(p.friction.coulomb > nominal.friction.coulomb);
    }
}
