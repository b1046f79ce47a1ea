//! The reference of an exported configuration: the flat outputs' move list as data (columns
//! with units, initial values and moves in SI units, the transition shape, an optional sine),
//! rebuilt on load by the same constructors the scenarios use, so that a loaded reference
//! samples to the same numbers as the scenario's.

use crate::cascade::reference::{Reference, Sine};
use crate::error::Error;
use pamkit_flatness::{MotionBounds, Move, MoveList, MoveShape, RestToRest};
use serde::{Deserialize, Serialize};

/// One move: at `t_s` the outputs leave their values and reach `targets` (SI) after
/// `duration_s`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MoveFile {
    /// Start, s.
    pub t_s: f64,
    /// Transition time, s.
    pub duration_s: f64,
    /// Values at the end of the move, SI units, one per output.
    pub targets: Vec<f64>,
}

/// Velocity, acceleration and jerk bounds of one output's jerk-limited moves (SI per s^k).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundsFile {
    /// Velocity bound.
    pub velocity: f64,
    /// Acceleration bound.
    pub acceleration: f64,
    /// Jerk bound.
    pub jerk: f64,
}

/// How each move goes from its start values to its targets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum ShapeFile {
    /// The `C^smoothness` polynomial rest-to-rest transition.
    Polynomial {
        /// Continuity order of the transition.
        smoothness: u32,
    },
    /// Per output, the time-optimal move within these bounds, slowed to the move's duration.
    JerkLimited {
        /// One per output.
        bounds: Vec<BoundsFile>,
    },
}

/// A sine `amplitude sin(2 pi frequency_hz t)` added to the first output.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineFile {
    /// Amplitude, SI units of the first output.
    pub amplitude: f64,
    /// Frequency, Hz.
    pub frequency_hz: f64,
}

/// A flat-output reference as data (see the module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceFile {
    /// Column names with units, one per flat output (e.g. `x_m`, `p_mean_bar`).
    pub columns: Vec<String>,
    /// Initial values, SI units.
    pub initial: Vec<f64>,
    /// The moves, in time order.
    pub moves: Vec<MoveFile>,
    /// The transition shape.
    pub shape: ShapeFile,
    /// The sine on the first output, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sine: Option<SineFile>,
}

impl ReferenceFile {
    /// The data of `reference`.
    pub fn of(reference: &Reference) -> ReferenceFile {
        let list = reference.moves();
        let shape = match list.shape() {
            MoveShape::Polynomial(r) => ShapeFile::Polynomial {
                smoothness: r.smoothness(),
            },
            MoveShape::JerkLimited(bounds) => ShapeFile::JerkLimited {
                bounds: bounds
                    .iter()
                    .map(|b| BoundsFile {
                        velocity: b.velocity,
                        acceleration: b.acceleration,
                        jerk: b.jerk,
                    })
                    .collect(),
            },
        };
        ReferenceFile {
            columns: reference.columns().to_vec(),
            initial: list.initial().to_vec(),
            moves: list
                .moves()
                .iter()
                .map(|m| MoveFile {
                    t_s: m.t_s,
                    duration_s: m.duration_s,
                    targets: m.targets.clone(),
                })
                .collect(),
            shape,
            sine: reference.sine().map(|s| SineFile {
                amplitude: s.amplitude,
                frequency_hz: s.frequency_hz,
            }),
        }
    }

    /// Validates and rebuilds the reference; errors name the field under `reference`.
    pub fn to_reference(&self) -> Result<Reference, Error> {
        crate::limits::check(&crate::limits::MOVES, "reference.moves", self.moves.len())?;
        let invalid = |field: &str, e: &dyn std::fmt::Display| {
            Error::invalid(format!("reference.{field}"), e.to_string())
        };
        let shape = match &self.shape {
            ShapeFile::Polynomial { smoothness } => MoveShape::Polynomial(
                RestToRest::new(*smoothness).map_err(|e| invalid("shape.smoothness", &e))?,
            ),
            ShapeFile::JerkLimited { bounds } => {
                if bounds.len() != self.initial.len() {
                    return Err(invalid(
                        "shape.bounds",
                        &format!(
                            "has {} entries for {} outputs",
                            bounds.len(),
                            self.initial.len()
                        ),
                    ));
                }
                MoveShape::JerkLimited(
                    bounds
                        .iter()
                        .map(|b| MotionBounds {
                            velocity: b.velocity,
                            acceleration: b.acceleration,
                            jerk: b.jerk,
                        })
                        .collect(),
                )
            }
        };
        let moves = self
            .moves
            .iter()
            .map(|m| Move {
                t_s: m.t_s,
                duration_s: m.duration_s,
                targets: m.targets.clone(),
            })
            .collect();
        let list =
            MoveList::new(self.initial.clone(), moves, shape).map_err(|e| invalid("moves", &e))?;
        let reference =
            Reference::new(self.columns.clone(), list).map_err(|e| e.within("reference"))?;
        Ok(match self.sine {
            Some(s) if !(s.amplitude.is_finite() && s.frequency_hz.is_finite()) => {
                return Err(invalid(
                    "sine",
                    &"amplitude and frequency_hz must be finite",
                ))
            }
            Some(s) => reference.with_sine(Sine {
                amplitude: s.amplitude,
                frequency_hz: s.frequency_hz,
            }),
            None => reference,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cascade::scenario::{Scenario, ScenarioName};
    use pamkit_flatness::JET_LEN;

    #[test]
    fn the_seed001_reference_survives_a_round_trip_through_json_bit_for_bit() {
        let original = Scenario::builtin(ScenarioName::Seed001).reference;
        let text = serde_json::to_string(&ReferenceFile::of(&original)).unwrap();
        let back: ReferenceFile = serde_json::from_str(&text).unwrap();
        let loaded = back.to_reference().unwrap();
        let (mut a, mut b) = ([[0.0; JET_LEN]; 2], [[0.0; JET_LEN]; 2]);
        for k in 0..=8000 {
            let t = k as f64 * 0.01 + 1e-4;
            original.sample_si(t, &mut a);
            loaded.sample_si(t, &mut b);
            assert_eq!(a, b, "at t = {t}");
        }
    }

    #[test]
    fn a_move_out_of_order_is_an_error_naming_the_moves() {
        let mut file = ReferenceFile::of(&Scenario::builtin(ScenarioName::Seed001).reference);
        file.moves.swap(1, 2);
        let e = file.to_reference().unwrap_err().to_string();
        assert!(e.contains("reference.moves"), "{e}");
    }
}
