//! The `high-speed-axis` rig of seed 003: a carriage driven through two pulley tackles by four
//! Festo DMSP-20-1083N muscles, two per side, with asymmetric shifted Prandtl-Ishlinskii
//! hysteresis in the muscle force.
//!
//! Kinematics (seed 003 eq. 1, 5): each tackle with `k = 3` pulleys turns a muscle contraction
//! into `k` times the carriage travel, `dl_l = dl_0 - z/k`, `dl_r = dl_0 + z/k`, so with
//! `N_M = 2` muscles per side `m z'' = (N_M/k) (F_r - F_l) - F_f(z') + d`. Both muscles of a
//! side share one valve and one pressure (chamber volume `N_M V`, eq. 11-12). Muscle force is
//! the static polynomial plus the ASPI force (eq. 3, 6-10), whose input here is the muscle's
//! own contraction (an affine function of the seed's input `z_c`, so the same model family).
//!
//! Reduced mass (eq. 2, by kinetic energy): `m = m_c + 2 m_MP / k^2 + 2 k J / r^2`, with the
//! connection plates moving at the muscle end's speed `z'/k` and every pulley rim taken at the
//! rope's speed `z'` (an upper bound on the pulleys' share).
//!
//! Defaults and where they come from:
//! - `k = 3`, `N_M = 2`, muscle DMSP-20-1083N (nominal length 1.083 m): seed 003 sections 2, 6;
//! - muscle force from the DMSP-20 datasheet fit, volume from the braid geometry
//!   (`crate::plant::datasheet`), pressure limit 7 bar (seed 003 section 4), `n = 1.26`;
//! - `dl_0 = 0.135 m` (12.5 % contraction): the middle of the 0-25 % working range, so the
//!   carriage stroke is `+-k dl_0 = +-0.41 m`, the seed's "workspace of approximately 1 m"
//!   less end margins;
//! - masses: carriage 5 kg, connection plates 0.3 kg, pulleys 60 mm diameter aluminium discs
//!   20 mm thick (J = 6.9e-5 kg m^2): engineering estimates, the seed gives none;
//! - hysteresis: 4 play and 3 shift operators (seed 003 section 3). Play thresholds
//!   1, 3, 6, 10 mm with weights 500 N/m each and `g(z) = -2000 z` (the plays' total slope, so
//!   the hysteresis adds no stiffness): a loop width `2 sum w_j r_j = 20 N`, the size of the
//!   force gap between pressurising and venting in the real DMSP-20 bench data
//!   (`../shared/data/festo-dmsp20-static`, README). Shift operators with factors 0.5, 0.7, 0.9
//!   have zero weight: the asymmetry is not identified for this rig until `pamkit fit aspi`
//!   provides it;
//! - friction: viscous 10 N s/m, Coulomb 5 N (engineering estimate, as the linear axis).

use crate::error::{require_non_negative, require_positive, Error};
use crate::plant::datasheet::dmsp20_muscle;
use crate::plant::disturbance::DisturbanceParams;
use crate::plant::drive::{at_rest, require_valve_range, AntagonisticDrive, Side};
use crate::plant::friction::FrictionParams;
use crate::plant::hysteresis::{Aspi, AspiParams};
use crate::plant::muscle::{Muscle, MuscleParams};
use crate::plant::pressure::GasParams;
use crate::plant::valve::{Valve, ValveParams};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// Parameters of the high-speed axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HighSpeedAxisParams {
    /// Carriage mass `m_c`, kg.
    pub carriage_mass_kg: f64,
    /// Mass of one connection plate `m_MP`, kg.
    pub plate_mass_kg: f64,
    /// Moment of inertia of one pulley, kg m^2.
    pub pulley_inertia_kgm2: f64,
    /// Pulley radius, m.
    pub pulley_radius_m: f64,
    /// Pulleys per tackle `k` (also the travel ratio).
    pub pulleys_per_tackle: u32,
    /// Muscles per side `N_M`.
    pub muscles_per_side: u32,
    /// Contraction of every muscle at `z = 0`, m.
    pub centre_contraction_m: f64,
    /// Muscle characteristics (all four muscles).
    pub muscle: MuscleParams,
    /// ASPI hysteresis of each muscle side (input: contraction, m; output N).
    pub hysteresis: AspiParams,
    /// Air constants.
    pub gas: GasParams,
    /// Valve (one per side).
    pub valve: ValveParams,
    /// Carriage friction (N, m/s).
    pub friction: FrictionParams,
    /// Highest admissible muscle pressure, absolute Pa.
    pub pressure_max_pa: f64,
    /// Disturbance force on the carriage, N.
    pub disturbance: DisturbanceParams,
    /// Initial carriage position, m.
    pub initial_position_m: f64,
    /// Initial pressure of all muscles, absolute Pa.
    pub initial_pressure_pa: f64,
}

impl Default for HighSpeedAxisParams {
    fn default() -> Self {
        let (r, thickness, density) = (0.03, 0.02, 2700.0);
        let pulley_mass = density * std::f64::consts::PI * r * r * thickness;
        HighSpeedAxisParams {
            carriage_mass_kg: 5.0,
            plate_mass_kg: 0.3,
            pulley_inertia_kgm2: 0.5 * pulley_mass * r * r,
            pulley_radius_m: r,
            pulleys_per_tackle: 3,
            muscles_per_side: 2,
            centre_contraction_m: 0.135,
            muscle: dmsp20_muscle(1.083).expect("the embedded datasheet fits"),
            hysteresis: AspiParams {
                play_thresholds: vec![0.001, 0.003, 0.006, 0.010],
                play_weights: vec![500.0; 4],
                shift_factors: vec![0.5, 0.7, 0.9],
                shift_weights: vec![0.0; 3],
                linear_weight: -2000.0,
            },
            gas: GasParams::default(),
            valve: ValveParams::default(),
            friction: FrictionParams {
                viscous: 10.0,
                coulomb: 5.0,
                smoothing_velocity: 0.005,
            },
            pressure_max_pa: 7.0e5,
            disturbance: DisturbanceParams::default(),
            initial_position_m: 0.0,
            initial_pressure_pa: 4.0e5,
        }
    }
}

impl HighSpeedAxisParams {
    /// Reduced mass of eq. 2, kg.
    pub fn reduced_mass_kg(&self) -> f64 {
        let k = f64::from(self.pulleys_per_tackle);
        self.carriage_mass_kg
            + 2.0 * self.plate_mass_kg / (k * k)
            + 2.0 * k * self.pulley_inertia_kgm2 / (self.pulley_radius_m * self.pulley_radius_m)
    }

    /// Validates every field and builds the drive with its hysteresis.
    pub fn build(&self) -> Result<AntagonisticDrive, Error> {
        require_positive("carriage_mass_kg", self.carriage_mass_kg)?;
        require_non_negative("plate_mass_kg", self.plate_mass_kg)?;
        require_non_negative("pulley_inertia_kgm2", self.pulley_inertia_kgm2)?;
        require_positive("pulley_radius_m", self.pulley_radius_m)?;
        require_positive("pressure_max_pa", self.pressure_max_pa)?;
        require_positive("initial_pressure_pa", self.initial_pressure_pa)?;
        require_valve_range("pressure_max_pa", self.pressure_max_pa, &self.valve)?;
        require_valve_range("initial_pressure_pa", self.initial_pressure_pa, &self.valve)?;
        if self.pulleys_per_tackle == 0 {
            return Err(Error::invalid("pulleys_per_tackle", "must be at least 1"));
        }
        if self.muscles_per_side == 0 {
            return Err(Error::invalid("muscles_per_side", "must be at least 1"));
        }
        require_non_negative("centre_contraction_m", self.centre_contraction_m)?;
        let k = f64::from(self.pulleys_per_tackle);
        let stroke = k * self.centre_contraction_m;
        if self.initial_position_m.abs() > stroke || !self.initial_position_m.is_finite() {
            return Err(Error::invalid(
                "initial_position_m",
                format!("must lie in [-{stroke}, {stroke}] m (k * centre_contraction_m)"),
            ));
        }
        self.disturbance
            .validate()
            .map_err(|e| e.within("disturbance"))?;
        let muscle = Muscle::new(self.muscle.clone()).map_err(|e| e.within("muscle"))?;
        let valve = Valve::new(self.valve).map_err(|e| e.within("valve"))?;
        let aspi = Aspi::new(self.hysteresis.clone()).map_err(|e| e.within("hysteresis"))?;
        let n = f64::from(self.muscles_per_side);
        let drive = AntagonisticDrive::new(
            muscle,
            self.gas,
            valve,
            self.friction,
            self.reduced_mass_kg(),
            [
                Side {
                    contraction_offset_m: self.centre_contraction_m,
                    contraction_gain: -1.0 / k,
                    muscles: n,
                },
                Side {
                    contraction_offset_m: self.centre_contraction_m,
                    contraction_gain: 1.0 / k,
                    muscles: n,
                },
            ],
        )?;
        Ok(drive.with_hysteresis(aspi, self.initial_position_m))
    }

    /// The initial state `(z, z', p_l, p_r)`.
    pub fn initial_state(&self) -> SVector<f64, 4> {
        at_rest(self.initial_position_m, self.initial_pressure_pa)
    }
}
