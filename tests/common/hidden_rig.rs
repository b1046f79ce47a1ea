//! The hidden linear axis of the identification tests (`tests/identify_rig.rs`,
//! `cli/tests/cli_identify.rs`): every parameter the whole-rig fit identifies moved 10-30 %
//! from the embedded default, in the directions of issue 29's list.

use pamkit::plant::linear_axis::LinearAxisParams;

/// The factors on the default: mass, viscous, Coulomb, valve nominal flow, critical ratio,
/// polytropic exponent, force scale, volume scale.
pub const HIDDEN_FACTORS: [f64; 8] = [1.2, 1.3, 1.2, 0.8, 1.2, 1.1, 1.12, 0.85];

/// `base` with its identified parameters scaled by `f` (order of [`HIDDEN_FACTORS`]).
pub fn scaled_rig(base: &LinearAxisParams, f: [f64; 8]) -> LinearAxisParams {
    let mut p = base.clone();
    p.carriage_mass_kg *= f[0];
    p.friction.viscous *= f[1];
    p.friction.coulomb *= f[2];
    p.valve.nominal_flow_l_per_min *= f[3];
    p.valve.critical_pressure_ratio *= f[4];
    p.gas.polytropic_exponent *= f[5];
    p.muscle.force_n = p.muscle.force_n.scale(f[6]);
    p.muscle.volume_m3 = p.muscle.volume_m3.scale(f[7]);
    p
}

/// The hidden rig.
pub fn hidden_rig() -> LinearAxisParams {
    scaled_rig(&LinearAxisParams::default(), HIDDEN_FACTORS)
}
