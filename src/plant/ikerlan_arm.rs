//! The `ikerlan-arm` rig of seed 002: a 1-DoF arm moved in the horizontal plane by two
//! antagonistic Festo DMSP-20-200N muscles, each with its own MPYE-5 servo valve (the
//! configuration of the internal-pressure-loop controller, seed 002 section IV.D), or one of
//! the paper's identified linear models G0, G3N, G6 (section III, see
//! [`crate::plant::ikerlan_models`]).
//!
//! Nonlinear model: [`AntagonisticDrive`] on the arm angle `theta` with lever radius `r`:
//! `dl_1 = dl_0 + r theta`, `dl_2 = dl_0 - r theta`, `J theta'' = r (F_1 - F_2) - F_f + d`.
//!
//! Defaults and where they come from:
//! - arm mass 0.987 kg with its centre 205 mm from the axis horizontally and 17.6 mm
//!   vertically, tip masses 0-6 kg at 367 mm, nominal 3 kg: seed 002 sections II, III;
//! - inertia `J = m_arm (0.205^2 + 0.0176^2) + m_tip 0.367^2`, both as point masses (the arm's
//!   own rotational inertia about its centre is not given; this is a lower bound);
//! - muscles DMSP-20-200N (nominal length 0.2 m, seed 002 section II), force from the
//!   datasheet fit, volume from the braid geometry;
//! - lever radius 38 mm and `dl_0 = 20 mm` (10 % contraction): the seed's "displacement of
//!   around 60 degrees" (+-0.52 rad) then sweeps each muscle over 0-20 % contraction, the
//!   datasheet's working range; an engineering choice, the seed gives no lever geometry;
//! - valves Festo MPYE-5-1/8-HF (seed 002 section II), P0 = 3 bar gauge (section IV.D) as
//!   the initial pressure of both muscles;
//! - friction: viscous 0.1 N m s/rad, Coulomb 0.3 N m: engineering estimates of the
//!   "significant influence of friction" the seed reports (section III); to be identified.

use crate::error::{require_non_negative, require_positive, Error};
use crate::plant::datasheet::dmsp20_muscle;
use crate::plant::disturbance::DisturbanceParams;
use crate::plant::drive::{at_rest, require_valve_range, AntagonisticDrive, Side};
use crate::plant::friction::FrictionParams;
use crate::plant::ikerlan_models::IkerlanLinearModel;
use crate::plant::muscle::{Muscle, MuscleParams};
use crate::plant::pressure::GasParams;
use crate::plant::valve::{Valve, ValveParams};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// Which model of the arm to simulate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ArmModel {
    /// The nonlinear two-valve muscle model of this module.
    Nonlinear,
    /// Linear model with no tip mass (input servo-valve voltage, output angle).
    G0,
    /// Linear nominal model, 3 kg.
    G3n,
    /// Linear model, 6 kg.
    G6,
}

impl ArmModel {
    /// The linear model, if this is one.
    pub fn linear(self) -> Option<IkerlanLinearModel> {
        match self {
            ArmModel::Nonlinear => None,
            ArmModel::G0 => Some(IkerlanLinearModel::G0),
            ArmModel::G3n => Some(IkerlanLinearModel::G3N),
            ArmModel::G6 => Some(IkerlanLinearModel::G6),
        }
    }
}

/// Parameters of the Ikerlan arm.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IkerlanArmParams {
    /// Which model `pamkit sim` runs.
    pub model: ArmModel,
    /// Arm mass, kg.
    pub arm_mass_kg: f64,
    /// Horizontal distance of the arm's centre of mass from the axis, m.
    pub arm_com_horizontal_m: f64,
    /// Vertical offset of the arm's centre of mass, m.
    pub arm_com_vertical_m: f64,
    /// Tip mass, kg (the seed uses 0, 3 and 6).
    pub tip_mass_kg: f64,
    /// Distance of the tip mass from the axis, m.
    pub tip_distance_m: f64,
    /// Lever radius of the muscle attachment, m.
    pub lever_radius_m: f64,
    /// Contraction of both muscles at `theta = 0`, m.
    pub centre_contraction_m: f64,
    /// Muscle characteristics (both muscles).
    pub muscle: MuscleParams,
    /// Air constants.
    pub gas: GasParams,
    /// Valve (one per muscle).
    pub valve: ValveParams,
    /// Joint friction (N m, rad/s).
    pub friction: FrictionParams,
    /// Disturbance torque, N m.
    pub disturbance: DisturbanceParams,
    /// Initial angle, rad.
    pub initial_angle_rad: f64,
    /// Initial pressure of both muscles, absolute Pa.
    pub initial_pressure_pa: f64,
}

impl Default for IkerlanArmParams {
    fn default() -> Self {
        IkerlanArmParams {
            model: ArmModel::Nonlinear,
            arm_mass_kg: 0.987,
            arm_com_horizontal_m: 0.205,
            arm_com_vertical_m: 0.0176,
            tip_mass_kg: 3.0,
            tip_distance_m: 0.367,
            lever_radius_m: 0.038,
            centre_contraction_m: 0.02,
            muscle: dmsp20_muscle(0.2).expect("the embedded datasheet fits"),
            gas: GasParams::default(),
            valve: ValveParams::default(),
            friction: FrictionParams {
                viscous: 0.1,
                coulomb: 0.3,
                smoothing_velocity: 0.01,
            },
            disturbance: DisturbanceParams::default(),
            initial_angle_rad: 0.0,
            initial_pressure_pa: 4.0e5,
        }
    }
}

impl IkerlanArmParams {
    /// Moment of inertia about the joint, kg m^2 (see the module docs).
    pub fn inertia_kgm2(&self) -> f64 {
        self.arm_mass_kg * (self.arm_com_horizontal_m.powi(2) + self.arm_com_vertical_m.powi(2))
            + self.tip_mass_kg * self.tip_distance_m.powi(2)
    }

    /// Validates the mechanical fields shared by both model kinds.
    pub fn validate(&self) -> Result<(), Error> {
        require_positive("arm_mass_kg", self.arm_mass_kg)?;
        require_non_negative("arm_com_horizontal_m", self.arm_com_horizontal_m)?;
        require_non_negative("arm_com_vertical_m", self.arm_com_vertical_m.abs())?;
        require_non_negative("tip_mass_kg", self.tip_mass_kg)?;
        require_non_negative("tip_distance_m", self.tip_distance_m)?;
        require_positive("lever_radius_m", self.lever_radius_m)?;
        require_non_negative("centre_contraction_m", self.centre_contraction_m)?;
        require_positive("initial_pressure_pa", self.initial_pressure_pa)?;
        require_valve_range("initial_pressure_pa", self.initial_pressure_pa, &self.valve)?;
        if !self.initial_angle_rad.is_finite() {
            return Err(Error::invalid("initial_angle_rad", "must be finite"));
        }
        self.disturbance
            .validate()
            .map_err(|e| e.within("disturbance"))
    }

    /// Builds the nonlinear drive.
    pub fn build(&self) -> Result<AntagonisticDrive, Error> {
        self.validate()?;
        let muscle = Muscle::new(self.muscle.clone()).map_err(|e| e.within("muscle"))?;
        let valve = Valve::new(self.valve).map_err(|e| e.within("valve"))?;
        let side = |gain| Side {
            contraction_offset_m: self.centre_contraction_m,
            contraction_gain: gain,
            muscles: 1.0,
        };
        AntagonisticDrive::new(
            muscle,
            self.gas,
            valve,
            self.friction,
            self.inertia_kgm2(),
            [side(self.lever_radius_m), side(-self.lever_radius_m)],
        )
    }

    /// The initial state `(theta, theta', p_1, p_2)`.
    pub fn initial_state(&self) -> SVector<f64, 4> {
        at_rest(self.initial_angle_rad, self.initial_pressure_pa)
    }
}
