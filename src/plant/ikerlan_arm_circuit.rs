//! The pneumatic circuits of the `ikerlan-arm` rig (seed 002 section II, Fig. 2) and the joint
//! friction that varies over the range of motion (section III).
//!
//! # Circuits
//!
//! "A Festo MPYE-5-1/8HF pneumatic servo-valve is used for actuation as standard. It is capable
//! of operating the two pneumatic muscles" (section II): the 5/3 valve's port A feeds muscle 1
//! and port B muscle 2, and one spool serves both, so while A connects to the supply B connects
//! to the exhaust and vice versa. With the spool opening `s = du / u_fs` of the command
//! deviation `du` from the neutral voltage `u_0`,
//!
//! ```text
//!   mdot_1 = mdot(+s, p_1),  mdot_2 = mdot(-s, p_2)   <=>   u_1 = u_0 + du,  u_2 = u_0 - du
//! ```
//!
//! so the single-valve arm is the two-valve drive with its commands tied ([`SingleValveArm`],
//! input `du` in V, +-5 V full scale). Each port of the MPYE-5 has the flow of one MPYE-5 of the
//! two-valve circuit (same valve type, seed 002 section IV.D). The two-valve circuit of the
//! pressure loops is [`TwoValveArm`]. Each controller declares the circuit it drives
//! ([`ValveCircuit`], `Controller::valve_circuit`: one valve unless it says two, as the
//! pressure loops do); [`ArmValves`] (rig-file field `valves`) chooses: by default each
//! controller runs on the circuit it declares, as in the seed (the pressure loops on two
//! valves, PI, enhanced PID, H-infinity and the sliding mode on one).
//!
//! # Friction over the range
//!
//! The seed's linear models "do not reflect the significant influence of friction, which is
//! very different throughout the robotic arm's range of displacement" (section III), and every
//! single-valve controller's response worsens from the upper to the lower zone (section V,
//! Fig. 6-8: in the lower zone the PI oscillates, the enhanced PID and H-infinity slow down and
//! the sliding mode overshoots more). No friction measurement is given. The profile
//! ([`FrictionProfile`]) scales the joint friction `F_f(v)` of the rig (viscous + Coulomb,
//! `crate::plant::friction`) by a factor `k(theta)`, piecewise linear in the angle between
//! knots and constant beyond them:
//!
//! ```text
//!   J theta'' = r (F_1 - F_2) - k(theta) F_f(theta') + d
//! ```
//!
//! Default knots `k(-30 deg) = 3`, `k(0) = 1`, `k(+30 deg) = 0.5`: friction rises monotonically
//! towards the lower stop, six-fold over the range. Argument: a McKibben muscle's own friction
//! (braid on bladder, fibre on fibre) grows with its contraction and with its pressure (Tondu
//! and Lopez, IEEE Control Systems 2000), and the arm's lower stop carries the load cell
//! (section II) whose mounting adds contact friction near it; which end is worse is not stated,
//! so the direction is taken from the seed's own ordering of the zones (worst in the lower
//! zone, Fig. 8). The ratio (6 over the range, 3 : 1 : 0.5 at the zones' ends) is an
//! engineering choice large enough to make the zones differ as the seed says they do ("very
//! different"); with the rig's centre values (viscous 0.1 N m s/rad, Coulomb 0.3 N m) the
//! Coulomb torque is 0.15 N m in the upper zone and up to 0.9 N m in the lower. It is a rig-file
//! field (`friction_profile`) so that an identified profile replaces it.

use crate::error::Error;
use crate::plant::drive::AntagonisticDrive;
use crate::plant::model::ContinuousModel;
use nalgebra::{SMatrix, SVector};
use pamkit_poly::Scalar;
use serde::{Deserialize, Serialize};

/// The valve circuit a controller drives on a rig that offers a choice (the Ikerlan arm),
/// declared by the controller (`Controller::valve_circuit`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ValveCircuit {
    /// One 5/3 valve for both muscles, input the command deviation `du` from neutral
    /// ([`SingleValveArm`], seed 002 section II, the standard set-up).
    #[default]
    Single,
    /// One valve per muscle, inputs `(u_1, u_2)` ([`TwoValveArm`], section IV.D).
    Two,
}

/// Which valve circuit the nonlinear arm runs on (rig-file field `valves`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ArmValves {
    /// As in the seed: each controller on the circuit it declares (the pressure loops on two
    /// valves, every other controller of seed 002 on one).
    #[default]
    PerController,
    /// One MPYE-5 for both muscles (seed 002 section II, the standard set-up); a controller
    /// that declares two valves cannot run.
    Single,
    /// One valve per muscle (section IV.D); a controller that declares one valve cannot run.
    Two,
}

impl ArmValves {
    /// The circuit the controller `name`, which declares `declared`, runs on in this setting;
    /// an error when the rig file fixes the circuit to the other one.
    pub fn circuit_for(self, name: &str, declared: ValveCircuit) -> Result<ValveCircuit, Error> {
        match (self, declared) {
            (ArmValves::PerController, c) => Ok(c),
            (ArmValves::Single, ValveCircuit::Two) => Err(Error::invalid(
                "valves",
                format!("{name} needs one valve per muscle; the rig file sets \"single\""),
            )),
            (ArmValves::Two, ValveCircuit::Single) => Err(Error::invalid(
                "valves",
                format!("{name} drives one 5/3 valve; the rig file sets \"two\""),
            )),
            (ArmValves::Single, ValveCircuit::Single) | (ArmValves::Two, ValveCircuit::Two) => {
                Ok(declared)
            }
        }
    }
}

/// Piecewise-linear friction factor `k(theta)` over the range (module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionProfile {
    /// Knot angles, degrees, strictly increasing.
    pub angles_deg: Vec<f64>,
    /// Friction factor at each knot (>= 0).
    pub factors: Vec<f64>,
}

impl Default for FrictionProfile {
    /// `k(-30 deg) = 3`, `k(0) = 1`, `k(30 deg) = 0.5` (module docs).
    fn default() -> Self {
        FrictionProfile {
            angles_deg: vec![-30.0, 0.0, 30.0],
            factors: vec![3.0, 1.0, 0.5],
        }
    }
}

impl FrictionProfile {
    /// A constant factor 1 (the friction of `crate::plant::friction` alone).
    pub fn uniform() -> FrictionProfile {
        FrictionProfile {
            angles_deg: vec![0.0],
            factors: vec![1.0],
        }
    }

    /// Validates: at least one knot, as many factors as angles, finite, increasing angles,
    /// non-negative factors.
    pub fn validate(&self) -> Result<(), Error> {
        let (a, k) = (&self.angles_deg, &self.factors);
        if a.is_empty() || a.len() != k.len() {
            return Err(Error::invalid(
                "friction_profile",
                format!(
                    "needs as many factors as angles, at least one (got {} angles, {} factors)",
                    a.len(),
                    k.len()
                ),
            ));
        }
        if let Some(i) = (0..a.len()).find(|&i| !a[i].is_finite() || (i > 0 && a[i] <= a[i - 1])) {
            return Err(Error::invalid(
                "friction_profile.angles_deg",
                format!(
                    "must be finite and strictly increasing (entry {i} = {})",
                    a[i]
                ),
            ));
        }
        if let Some(i) = k.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
            return Err(Error::invalid(
                "friction_profile.factors",
                format!("must be finite and >= 0 (entry {i} = {})", k[i]),
            ));
        }
        Ok(())
    }

    /// `(k, dk/dtheta)` of the segment holding `theta_rad` as `k = k0 + slope theta`.
    fn segment(&self, theta_rad: f64) -> (f64, f64) {
        let (a, k) = (&self.angles_deg, &self.factors);
        let deg = theta_rad.to_degrees();
        let last = a.len() - 1;
        if deg <= a[0] {
            return (k[0], 0.0);
        }
        if deg >= a[last] {
            return (k[last], 0.0);
        }
        let i = a.partition_point(|x| *x <= deg) - 1;
        let slope_per_rad = (k[i + 1] - k[i]) / (a[i + 1] - a[i]).to_radians();
        (k[i] - slope_per_rad * a[i].to_radians(), slope_per_rad)
    }

    /// `k(theta)`, generic for automatic differentiation.
    #[inline]
    pub fn factor<T: Scalar>(&self, theta_rad: T) -> T {
        let (k0, slope) = self.segment(theta_rad.re());
        theta_rad * slope + k0
    }

    /// `dk/dtheta`, 1/rad.
    pub fn slope(&self, theta_rad: f64) -> f64 {
        self.segment(theta_rad).1
    }
}

/// The arm's drive with its friction scaled over the range: the part of `k(theta) F_f(v)` the
/// drive does not already apply, `(k - 1) F_f(v)`, enters as a disturbance torque.
#[derive(Clone, Debug)]
pub struct ProfiledDrive {
    /// The two-valve drive (friction `F_f` at `k = 1`).
    pub drive: AntagonisticDrive,
    /// `k(theta)`.
    pub profile: FrictionProfile,
}

impl ProfiledDrive {
    fn torque<T: Scalar>(&self, x: &[T; 4], d: T) -> T {
        let extra = self.profile.factor(x[0]) - 1.0;
        d - extra * self.drive.friction.force(x[1])
    }

    fn rhs2<T: Scalar>(&self, x: &[T; 4], u: &[T; 2], d: T) -> [T; 4] {
        self.drive.rhs(x, u, self.torque(x, d))
    }

    fn jacobians2(
        &self,
        x: &SVector<f64, 4>,
        u: &SVector<f64, 2>,
        d: f64,
    ) -> (SMatrix<f64, 4, 4>, SMatrix<f64, 4, 2>) {
        let (mut a, b) = self
            .drive
            .jacobians(x, u, self.torque(&[x[0], x[1], x[2], x[3]], d));
        let f = &self.drive.friction;
        let j = self.drive.inertia;
        a[(1, 0)] -= self.profile.slope(x[0]) * f.force(x[1]) / j;
        a[(1, 1)] -= (self.profile.factor(x[0]) - 1.0) * f.slope(x[1]) / j;
        (a, b)
    }
}

/// The nonlinear arm on two valves, inputs `(u_1, u_2)` in V (section IV.D).
#[derive(Clone, Debug)]
pub struct TwoValveArm(pub ProfiledDrive);

impl ContinuousModel<4, 2> for TwoValveArm {
    fn rhs<T: Scalar>(&self, x: &[T; 4], u: &[T; 2], d: T) -> [T; 4] {
        self.0.rhs2(x, u, d)
    }
    fn jacobians(
        &self,
        x: &SVector<f64, 4>,
        u: &SVector<f64, 2>,
        d: f64,
    ) -> (SMatrix<f64, 4, 4>, SMatrix<f64, 4, 2>) {
        self.0.jacobians2(x, u, d)
    }
    fn commit(&mut self, x: &SVector<f64, 4>) {
        self.0.drive.commit(x);
    }
}

/// The nonlinear arm on one 5/3 valve, input the command deviation `du` from neutral in V
/// (module docs: `u_1 = u_0 + du`, `u_2 = u_0 - du`).
#[derive(Clone, Debug)]
pub struct SingleValveArm(pub ProfiledDrive);

impl SingleValveArm {
    /// The two port commands of `du`.
    #[inline]
    pub fn ports<T: Scalar>(&self, du_v: T) -> [T; 2] {
        let u0 = self.0.drive.valve.params().neutral_v;
        [du_v + u0, -du_v + u0]
    }
}

impl ContinuousModel<4, 1> for SingleValveArm {
    fn rhs<T: Scalar>(&self, x: &[T; 4], u: &[T; 1], d: T) -> [T; 4] {
        self.0.rhs2(x, &self.ports(u[0]), d)
    }
    fn jacobians(
        &self,
        x: &SVector<f64, 4>,
        u: &SVector<f64, 1>,
        d: f64,
    ) -> (SMatrix<f64, 4, 4>, SMatrix<f64, 4, 1>) {
        let (a, b2) = self.0.jacobians2(x, &SVector::from(self.ports(u[0])), d);
        (a, SMatrix::from_fn(|i, _| b2[(i, 0)] - b2[(i, 1)]))
    }
    fn commit(&mut self, x: &SVector<f64, 4>) {
        self.0.drive.commit(x);
    }
}
