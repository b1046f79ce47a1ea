//! The `linear-axis` rig of seed 001: a carriage on guideways between two antagonistic
//! pneumatic muscles, each with its own proportional valve.
//!
//! Kinematics (seed 001 section 2): the left muscle's contraction is `dl_l = x_s`, the right's
//! `dl_r = dl_max - x_s`; with [`AntagonisticDrive`] this is side gains `+1`, `-1`, so
//! `m_s x_s'' = F_l - F_r - F_f(x_s') + d` (eq. 5 with friction split out of the disturbance).
//! Pressures follow eq. 3, the valves `crate::plant::valve`.
//!
//! Defaults and where they come from:
//! - carriage mass 30 kg: seed 001 section 2.2;
//! - muscle: Festo DMSP-20, force fitted to the datasheet (`data/`), volume from the braid
//!   geometry with the braid's compliance under pressure, seed 001 eq. 2 with `b_1 = 7.6e-8
//!   1/Pa` (`crate::plant::datasheet::dmsp20_muscle_compliant`: 4.6 % more volume at 6 bar). Nominal length 1.5 m and `dl_max = 0.31 m` are an
//!   engineering choice, the seed names neither: the seed's stroke 0.02-0.29 m is then the
//!   symmetric range `[0.02, dl_max - 0.02]`, and at its ends the muscles work at 1.3 % and
//!   19.3 % contraction, inside the datasheet's 0-25 % range, where a 4 bar mean pressure can
//!   still balance the forces (the seed's first experiment);
//! - pressure limits 1-7 bar absolute: seed 001 section 2.1 (7 bar maximum, exhaust 1 bar);
//! - polytropic exponent 1.26: seed 001 section 2.1;
//! - friction: viscous 20 N s/m, Coulomb 5 N, an engineering estimate for roller-bearing
//!   guideways with "small nonlinear friction" (seed 001 section 1) under a 30 kg carriage
//!   (rolling coefficient about 0.005 times 300 N plus wiper seals); to be identified on a rig;
//! - initial state: centre of the stroke at 4 bar in both muscles, valves closed: an
//!   equilibrium by symmetry.

use crate::error::{require_positive, Error};
use crate::plant::datasheet::dmsp20_muscle_compliant;
use crate::plant::disturbance::DisturbanceParams;
use crate::plant::drive::{at_rest, require_valve_range, AntagonisticDrive, Side};
use crate::plant::friction::FrictionParams;
use crate::plant::muscle::{Muscle, MuscleParams};
use crate::plant::pressure::GasParams;
use crate::plant::valve::{Valve, ValveParams};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// Parameters of the linear axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearAxisParams {
    /// Carriage mass `m_s`, kg.
    pub carriage_mass_kg: f64,
    /// `dl_max`: contraction of the right muscle at `x_s = 0`, m.
    pub max_contraction_m: f64,
    /// Muscle characteristics (both muscles).
    pub muscle: MuscleParams,
    /// Air constants.
    pub gas: GasParams,
    /// Valve (both valves).
    pub valve: ValveParams,
    /// Carriage friction (N, m/s).
    pub friction: FrictionParams,
    /// Lowest admissible muscle pressure, absolute Pa.
    pub pressure_min_pa: f64,
    /// Highest admissible muscle pressure, absolute Pa.
    pub pressure_max_pa: f64,
    /// Disturbance force on the carriage, N.
    pub disturbance: DisturbanceParams,
    /// Initial carriage position, m.
    pub initial_position_m: f64,
    /// Initial pressure of both muscles, absolute Pa.
    pub initial_pressure_pa: f64,
}

/// Nominal muscle length of the default linear axis, m (see the module docs).
pub const LINEAR_AXIS_MUSCLE_LENGTH_M: f64 = 1.5;

impl Default for LinearAxisParams {
    fn default() -> Self {
        LinearAxisParams {
            carriage_mass_kg: 30.0,
            max_contraction_m: 0.31,
            // The braid's compliance taken at the middle of the stroke, x_s = dl_max / 2.
            muscle: dmsp20_muscle_compliant(
                LINEAR_AXIS_MUSCLE_LENGTH_M,
                0.5 * 0.31 / LINEAR_AXIS_MUSCLE_LENGTH_M,
            )
            .expect("the embedded datasheet fits"),
            gas: GasParams::default(),
            valve: ValveParams::default(),
            friction: FrictionParams {
                viscous: 20.0,
                coulomb: 5.0,
                smoothing_velocity: 0.005,
            },
            pressure_min_pa: 1.0e5,
            pressure_max_pa: 7.0e5,
            disturbance: DisturbanceParams::default(),
            initial_position_m: 0.155,
            initial_pressure_pa: 4.0e5,
        }
    }
}

impl LinearAxisParams {
    /// Validates every field and builds the drive.
    pub fn build(&self) -> Result<AntagonisticDrive, Error> {
        self.validate()?;
        let muscle = Muscle::new(self.muscle.clone()).map_err(|e| e.within("muscle"))?;
        let valve = Valve::new(self.valve).map_err(|e| e.within("valve"))?;
        AntagonisticDrive::new(
            muscle,
            self.gas,
            valve,
            self.friction,
            self.carriage_mass_kg,
            [
                Side {
                    contraction_offset_m: 0.0,
                    contraction_gain: 1.0,
                    muscles: 1.0,
                },
                Side {
                    contraction_offset_m: self.max_contraction_m,
                    contraction_gain: -1.0,
                    muscles: 1.0,
                },
            ],
        )
    }

    fn validate(&self) -> Result<(), Error> {
        require_positive("carriage_mass_kg", self.carriage_mass_kg)?;
        require_positive("max_contraction_m", self.max_contraction_m)?;
        require_positive("pressure_min_pa", self.pressure_min_pa)?;
        require_positive("initial_pressure_pa", self.initial_pressure_pa)?;
        if self.pressure_max_pa.is_nan() || self.pressure_max_pa <= self.pressure_min_pa {
            return Err(Error::invalid(
                "pressure_max_pa",
                format!("must exceed pressure_min_pa ({} Pa)", self.pressure_min_pa),
            ));
        }
        require_valve_range("initial_pressure_pa", self.initial_pressure_pa, &self.valve)?;
        if !(0.0..=self.max_contraction_m).contains(&self.initial_position_m) {
            return Err(Error::invalid(
                "initial_position_m",
                format!(
                    "must lie in [0, max_contraction_m = {}]",
                    self.max_contraction_m
                ),
            ));
        }
        self.disturbance
            .validate()
            .map_err(|e| e.within("disturbance"))
    }

    /// The initial state `(x_s, v_s, p_l, p_r)`.
    pub fn initial_state(&self) -> SVector<f64, 4> {
        at_rest(self.initial_position_m, self.initial_pressure_pa)
    }
}
