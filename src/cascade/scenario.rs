//! Built-in scenarios: a rig, a reference of its flat outputs and a duration.
//!
//! - `seed001` (linear axis, seed 001 section 6, Fig. 4): position moves between 0.02 m and
//!   0.29 m at 4 bar mean pressure, the mean pressure raised to 5 bar, fast +-0.02 m moves,
//!   larger moves at 5 bar; 80 s ([`Schedule::seed001_experiment`]).
//!   `seed001-mismatch`: the same reference on a plant that differs from the controller's
//!   model (hysteresis, force characteristic, friction, valve dynamics, sensors:
//!   `crate::cascade::seed001_mismatch`).
//! - `seed003` (high-speed axis, seed 003 section 6, Fig. 4): synchronous time-optimal moves
//!   of the carriage between -0.3 m and 0.35 m at up to 1.3 m/s, mean pressure 4 bar; 18 s.
//!   `seed003-mismatch`: the same reference on a plant that differs from the controllers'
//!   model (hysteresis, friction, force characteristic, sensors: `crate::cascade::seed003_mismatch`).
//!
//! - `seed000` (single muscle, seed 000 section 6, Fig. 1-2): a sine of amplitude 1 at 0.1 Hz
//!   from `x(0) = (1, 0)` with the 0.1, 10 Hz disturbance of the rig, M = 10 lb, 20 s. The
//!   seed's length unit is not stated; one seed unit is taken as 20 mm around the rig's 40 mm
//!   operating contraction ([`SEED000_CENTRE_M`], [`SEED000_UNIT_M`]), so the sine spans the
//!   17-61 mm of contraction over which the rig's spring polynomial was fitted.
//! - `seed000-slow` (Fig. 3): the same sine four times slower, 0.025 Hz, over one period (40 s)
//!   (the seed does not give Fig. 3's frequency: an engineering choice).
//!
//! Seed 002 (Ikerlan arm, section V), all on the nonlinear arm (each controller on its own
//! valve circuit, `crate::plant::ikerlan_arm_circuit`), from rest at the reference's start at
//! 3 bar gauge in both muscles (P0, section IV.D):
//! - `seed002-ramp-10deg` (Fig. 6-8): a ramp of 10 degrees at 20 deg/s after 0.5 s from 0, the
//!   rig file's tip mass (nominal 3 kg), 4 s.
//! - `seed002-ramp-10deg-upper`, `-middle`, `-lower` (Fig. 6-8): 10 degree ramps at 20 deg/s
//!   from 15, -5 and -25 degrees (the seed's arm spans about 60 degrees and Fig. 6 ends at 25
//!   degrees; the other zones are placed symmetrically, an engineering choice), after a 1 s
//!   hold, the rig file's tip mass; 4 s.
//! - `seed002-ramp-40deg-0kg`, `-3kg`, `-6kg` (Fig. 9-10): a 40 degree ramp in 2 s (20 deg/s)
//!   after 0.5 s with 0, 3 or 6 kg at the tip, from -20 to +20 degrees (centred in the
//!   60 degree range; from 0 it would leave it), 6 s.
//!
//! The suffix `-linear` (`seed002-ramp-10deg-linear`, `seed002-ramp-40deg-0kg-linear`, ...) runs
//! the single-valve controllers on the seed's linear model of the load instead (G0, G3N, G6,
//! section III), from 0 degrees; the pressure loops have no linear model and do not run there.
//!
//! `--reference FILE` replaces a scenario's reference (the reference CSV of DESIGN.md, or a
//! waypoint list `.json`) and keeps its rig.

use crate::cascade::faults::FaultSchedule;
use crate::cascade::reference::{Reference, Sine};
use crate::cascade::setpoints::Schedule;
use crate::cascade::waypoint_file::read_waypoint_file;
use crate::error::Error;
use crate::plant::ikerlan_arm::{ArmModel, IkerlanArmParams};
use crate::plant::RigName;
use pamkit_flatness::{moves_from_waypoints, MotionBounds, MoveList, MoveShape, Waypoint};
use std::path::Path;

pub use crate::cascade::scenario_name::ScenarioName;

/// A rig, the reference of its flat outputs and how long to run.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// The scenario's name (or the reference file's, once replaced).
    pub name: String,
    /// The rig it runs on.
    pub rig: RigName,
    /// The flat-output reference.
    pub reference: Reference,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Faults injected into the run (`--fault`; none in the built-in scenarios).
    pub faults: FaultSchedule,
}

/// Centre of the seed 000 sine: the rig's default operating contraction (40 mm), m.
pub const SEED000_CENTRE_M: f64 = 0.04;
/// One length unit of seed 000 (its sine amplitude and initial offset), m: 20 mm keeps the
/// sine inside the 17-61 mm of Serres' equilibrium data that the spring was fitted to.
pub const SEED000_UNIT_M: f64 = 0.02;
/// Seed 000's sine frequency, Hz (section 6).
pub const SEED000_FREQUENCY_HZ: f64 = 0.1;
/// The slower sine of Fig. 3, Hz: four times slower (the seed gives no number).
pub const SEED000_SLOW_FREQUENCY_HZ: f64 = 0.025;

/// Rest after the last move of a reference read from a file, s: long enough for the
/// closed loops' transients to settle and show in the tracking figures.
pub const SETTLE_AFTER_REFERENCE_S: f64 = 2.0;

/// Bounds of the seed 003 carriage moves: 1.3 m/s is the seed's top speed (section 6);
/// 8 m/s^2 and 150 m/s^3 are engineering choices that keep the four muscles' forces and the
/// valves' flows inside the default rig's reach (checked by the feedforward's feasibility test).
pub const SEED003_BOUNDS: MotionBounds = MotionBounds {
    velocity: 1.3,
    acceleration: 8.0,
    jerk: 150.0,
};

/// Mean-pressure bounds for synchronised moves on the drives: 2 bar/s, 20 bar/s^2,
/// 400 bar/s^3 (slow against the valves, so the position sets the pace).
pub const MEAN_PRESSURE_BOUNDS: MotionBounds = MotionBounds {
    velocity: 2e5,
    acceleration: 2e6,
    jerk: 4e7,
};

impl Scenario {
    /// The built-in scenario.
    pub fn builtin(name: ScenarioName) -> Scenario {
        match name {
            ScenarioName::Seed000 => seed000(name, SEED000_FREQUENCY_HZ, 20.0),
            ScenarioName::Seed000Slow => seed000(name, SEED000_SLOW_FREQUENCY_HZ, 40.0),
            ScenarioName::Seed002Ramp10 | ScenarioName::Seed002Ramp10Linear => {
                seed002_ramp(name, 0.0, 10.0, 0.5, 4.0)
            }
            ScenarioName::Seed002Ramp10Upper => seed002_ramp(name, 15.0, 10.0, 1.0, 4.0),
            ScenarioName::Seed002Ramp10Middle => seed002_ramp(name, -5.0, 10.0, 1.0, 4.0),
            ScenarioName::Seed002Ramp10Lower => seed002_ramp(name, -25.0, 10.0, 1.0, 4.0),
            ScenarioName::Seed002Ramp40Kg0
            | ScenarioName::Seed002Ramp40Kg3
            | ScenarioName::Seed002Ramp40Kg6 => seed002_ramp(name, -20.0, 40.0, 0.5, 6.0),
            ScenarioName::Seed002Ramp40Kg0Linear
            | ScenarioName::Seed002Ramp40Kg3Linear
            | ScenarioName::Seed002Ramp40Kg6Linear => seed002_ramp(name, 0.0, 40.0, 0.5, 6.0),
            ScenarioName::Seed001 | ScenarioName::Seed001Mismatch => {
                let schedule = Schedule::seed001_experiment();
                Scenario {
                    name: name.as_str().into(),
                    rig: RigName::LinearAxis,
                    reference: Reference::new(
                        vec!["x_m".into(), "p_mean_bar".into()],
                        schedule.move_list().clone(),
                    )
                    .expect("two outputs"),
                    duration_s: 80.0,
                    faults: FaultSchedule::default(),
                }
            }
            ScenarioName::Seed003 | ScenarioName::Seed003Mismatch => Scenario {
                name: name.as_str().into(),
                rig: RigName::HighSpeedAxis,
                reference: seed003_reference(),
                duration_s: 18.0,
                faults: FaultSchedule::default(),
            },
        }
    }

    /// The built-in scenario this one is or was made from (a scenario whose reference was
    /// replaced by `--reference` is named `builtin+file` and keeps the built-in's plant).
    pub fn builtin_name(&self) -> Option<ScenarioName> {
        let base = self
            .name
            .split_once('+')
            .map_or(self.name.as_str(), |(b, _)| b);
        base.parse().ok()
    }

    /// Whether the scenario runs on a plant that differs from the controllers' model
    /// (`seed001-mismatch`, `seed003-mismatch`, also with a replaced reference).
    pub fn is_mismatch(&self) -> bool {
        matches!(
            self.builtin_name(),
            Some(ScenarioName::Seed001Mismatch | ScenarioName::Seed003Mismatch)
        )
    }

    /// The state a closed-loop run starts from when the scenario prescribes one (seed 000:
    /// `x(0) = (1, 0)` in seed units, i.e. one unit above the sine's centre, at rest); `None`:
    /// the reference's initial state.
    pub fn initial_state(&self) -> Option<Vec<f64>> {
        match self.name.parse::<ScenarioName>() {
            Ok(ScenarioName::Seed000 | ScenarioName::Seed000Slow) => {
                Some(vec![SEED000_CENTRE_M + SEED000_UNIT_M, 0.0])
            }
            Ok(n) if n.on_nonlinear_arm() => {
                let mut y = [[0.0; pamkit_flatness::JET_LEN]; 1];
                self.reference.sample_si(0.0, &mut y);
                // At rest at P0 = 3 bar gauge (seed 002 section IV.D) in both muscles.
                Some(vec![y[0][0], 0.0, 4e5, 4e5])
            }
            _ => None,
        }
    }

    /// The arm model a seed 002 scenario runs on: the nonlinear arm, or with `-linear` the
    /// linear model of its tip mass (G0, G3N or G6).
    pub fn arm_model(&self) -> Option<ArmModel> {
        match self.builtin_name() {
            Some(ScenarioName::Seed002Ramp40Kg0Linear) => Some(ArmModel::G0),
            Some(ScenarioName::Seed002Ramp10Linear | ScenarioName::Seed002Ramp40Kg3Linear) => {
                Some(ArmModel::G3n)
            }
            Some(ScenarioName::Seed002Ramp40Kg6Linear) => Some(ArmModel::G6),
            Some(n) if n.on_nonlinear_arm() => Some(ArmModel::Nonlinear),
            _ => None,
        }
    }

    /// The nonlinear arm's parameters for this scenario: the 40 degree ramps set their tip
    /// mass (0, 3 or 6 kg, seed 002 Fig. 9-10), every other scenario keeps `p`'s.
    pub fn arm_params(&self, p: &IkerlanArmParams) -> IkerlanArmParams {
        let tip_mass_kg = match self.builtin_name() {
            Some(ScenarioName::Seed002Ramp40Kg0) => 0.0,
            Some(ScenarioName::Seed002Ramp40Kg3) => 3.0,
            Some(ScenarioName::Seed002Ramp40Kg6) => 6.0,
            _ => p.tip_mass_kg,
        };
        IkerlanArmParams {
            tip_mass_kg,
            ..p.clone()
        }
    }

    /// The columns a reference file for `rig` must have (one set of alternatives per rig).
    pub fn reference_columns(rig: RigName) -> &'static [&'static [&'static str]] {
        match rig {
            RigName::LinearAxis => &[&["x_m", "p_mean_bar"]],
            RigName::HighSpeedAxis => &[&["x_m", "p_mean_bar"], &["x_m", "f_mean_n"]],
            RigName::CarbonellPma => &[&["x"]],
            RigName::IkerlanArm => &[&["theta_rad"]],
        }
    }

    /// The scenario with its reference replaced by the file at `path`; it runs until the last
    /// move has ended plus [`SETTLE_AFTER_REFERENCE_S`].
    pub fn with_reference_file(self, path: &Path) -> Result<Scenario, Error> {
        let mut s = Scenario::from_reference_file(self.rig, path)?;
        s.name = format!("{}+{}", self.name, s.name);
        Ok(s)
    }

    /// A scenario on `rig` made of the reference file at `path` alone, named after the file.
    pub fn from_reference_file(rig: RigName, path: &Path) -> Result<Scenario, Error> {
        let reference = read_reference_for(rig, path)?;
        Ok(Scenario {
            name: path.display().to_string(),
            duration_s: reference.end_s() + SETTLE_AFTER_REFERENCE_S,
            reference,
            rig,
            faults: FaultSchedule::default(),
        })
    }
}

/// Reads a reference file for `rig`, accepting any of its column sets: a waypoint list if the
/// name ends in `.json` (`crate::cascade::waypoint_file`), else the move-list CSV.
pub fn read_reference_for(rig: RigName, path: &Path) -> Result<Reference, Error> {
    let json = path.extension().is_some_and(|e| e == "json");
    let mut first_error = None;
    for columns in Scenario::reference_columns(rig) {
        let read = if json {
            read_waypoint_file(path, columns)
        } else {
            Reference::from_csv(path, columns)
        };
        match read {
            Ok(r) => return Ok(r),
            Err(e) => {
                first_error.get_or_insert(e);
            }
        }
    }
    Err(first_error.expect("every rig has a column set"))
}

fn seed000(name: ScenarioName, frequency_hz: f64, duration_s: f64) -> Scenario {
    let hold = MoveList::new(
        vec![SEED000_CENTRE_M],
        Vec::new(),
        MoveShape::Polynomial(pamkit_flatness::RestToRest::new(1).expect("C^1 is supported")),
    )
    .expect("a constant is a valid move list");
    let sine = Sine {
        amplitude: SEED000_UNIT_M,
        frequency_hz,
    };
    Scenario {
        name: name.as_str().into(),
        rig: RigName::CarbonellPma,
        reference: Reference::new(vec!["x".into()], hold)
            .expect("one output")
            .with_sine(sine),
        duration_s,
        faults: FaultSchedule::default(),
    }
}

/// Seed 002's ramp speed, 20 deg/s (section V); the corners are rounded by accelerations of
/// 2000 deg/s^2 and jerks of 1e6 deg/s^3, 10 ms corners, so the reference has the derivatives
/// the feedforward terms need.
fn seed002_bounds() -> MotionBounds {
    MotionBounds {
        velocity: 20f64.to_radians(),
        acceleration: 2000f64.to_radians(),
        jerk: 1e6f64.to_radians(),
    }
}

fn seed002_ramp(
    name: ScenarioName,
    from_deg: f64,
    amplitude_deg: f64,
    start_s: f64,
    duration_s: f64,
) -> Scenario {
    let bounds = [seed002_bounds()];
    let waypoint = Waypoint {
        targets: vec![(from_deg + amplitude_deg).to_radians()],
        duration_s: None,
        hold_s: duration_s,
    };
    let from = from_deg.to_radians();
    let moves = moves_from_waypoints(&[from], start_s, &[waypoint], Some(&bounds))
        .expect("the built-in ramp is valid");
    let list = MoveList::new(vec![from], moves, MoveShape::JerkLimited(bounds.to_vec()))
        .expect("the built-in ramp is valid");
    Scenario {
        name: name.as_str().into(),
        rig: RigName::IkerlanArm,
        reference: Reference::new(vec!["theta_rad".into()], list).expect("one output"),
        duration_s,
        faults: FaultSchedule::default(),
    }
}

fn seed003_reference() -> Reference {
    // (position m, hold s) after a 1 s rest at the centre, all at 4 bar mean pressure.
    let visits = [
        (0.35, 1.5),
        (-0.3, 1.5),
        (0.1, 1.0),
        (-0.1, 1.0),
        (0.35, 1.5),
        (-0.3, 1.5),
        (0.0, 1.0),
    ];
    let waypoints: Vec<Waypoint> = visits
        .iter()
        .map(|&(z, hold_s)| Waypoint {
            targets: vec![z, 4e5],
            duration_s: None,
            hold_s,
        })
        .collect();
    let bounds = [SEED003_BOUNDS, MEAN_PRESSURE_BOUNDS];
    let moves = moves_from_waypoints(&[0.0, 4e5], 1.0, &waypoints, Some(&bounds))
        .expect("the built-in waypoints are valid");
    let list = MoveList::new(
        vec![0.0, 4e5],
        moves,
        MoveShape::JerkLimited(bounds.to_vec()),
    )
    .expect("the built-in moves are valid");
    Reference::new(vec!["x_m".into(), "p_mean_bar".into()], list).expect("two outputs")
}

#[cfg(test)]
mod tests {
    use super::*;
    use pamkit_flatness::JET_LEN;

    #[test]
    fn seed003_spans_the_seeds_range_at_its_top_speed_and_fits_its_duration() {
        let s = Scenario::builtin(ScenarioName::Seed003);
        let (mut lo, mut hi, mut vmax) = (0.0f64, 0.0f64, 0.0f64);
        let mut y = [[0.0; JET_LEN]; 2];
        for k in 0..=18_000 {
            s.reference.sample_si(k as f64 * 1e-3, &mut y);
            lo = lo.min(y[0][0]);
            hi = hi.max(y[0][0]);
            vmax = vmax.max(y[0][1].abs());
        }
        assert_eq!((lo, hi), (-0.3, 0.35));
        assert!(vmax > 1.29 && vmax <= 1.3 * (1.0 + 1e-12), "{vmax}");
        assert!(s.reference.end_s() < s.duration_s);
        assert!("seed004".parse::<ScenarioName>().is_err());
    }
}
