//! Piecewise references: a list of moves of several outputs, each a rest-to-rest transition
//! from the previous values, then a hold (the reference CSV of DESIGN.md is one row per move).

use crate::jerk_limited::{JerkLimitedMove, MotionBounds};
use crate::{FlatnessError, RestToRest};

/// Derivatives carried per output: value and the first four time derivatives.
pub const JET_LEN: usize = 5;

/// One output's value and time derivatives `[y, y', y'', y''', y'''']`.
pub type Jet = [f64; JET_LEN];

/// How each move goes from its start values to its targets.
#[derive(Clone, Debug, PartialEq)]
pub enum MoveShape {
    /// The `C^k` polynomial transition, stretched over the move's duration.
    Polynomial(RestToRest),
    /// Per output, the time-optimal move within these bounds, slowed to the move's duration
    /// (so every output of a move starts and ends together, and the bounds hold).
    JerkLimited(Vec<MotionBounds>),
}

/// One move: at `t_s` the outputs leave their values and reach `targets` after `duration_s`.
#[derive(Clone, Debug, PartialEq)]
pub struct Move {
    /// Start, s.
    pub t_s: f64,
    /// Transition time, s (0 = a jump).
    pub duration_s: f64,
    /// Values at the end of the move, one per output.
    pub targets: Vec<f64>,
}

/// A validated list of moves (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct MoveList {
    initial: Vec<f64>,
    moves: Vec<Move>,
    shape: MoveShape,
    /// For `JerkLimited`: per move, per output, the stretched profile.
    profiles: Vec<Vec<JerkLimitedMove>>,
}

impl MoveList {
    /// Validates: finite values, one target per output, non-negative durations, moves in time
    /// order without overlap, durations the bounds allow.
    pub fn new(
        initial: Vec<f64>,
        moves: Vec<Move>,
        shape: MoveShape,
    ) -> Result<MoveList, FlatnessError> {
        let outputs = initial.len();
        if outputs == 0 {
            return Err(FlatnessError::Move {
                index: 0,
                reason: "needs at least one output".into(),
            });
        }
        if initial.iter().any(|v| !v.is_finite()) {
            return Err(FlatnessError::Move {
                index: 0,
                reason: "initial values must be finite".into(),
            });
        }
        if let MoveShape::JerkLimited(bounds) = &shape {
            if bounds.len() != outputs {
                return Err(FlatnessError::Dimension {
                    what: "bounds",
                    expected: outputs,
                    got: bounds.len(),
                });
            }
        }
        let mut profiles = Vec::new();
        let mut from = initial.clone();
        let mut end_of_previous = f64::NEG_INFINITY;
        for (i, m) in moves.iter().enumerate() {
            let bad = |reason: String| FlatnessError::Move {
                index: i + 1,
                reason,
            };
            if m.targets.len() != outputs {
                return Err(bad(format!(
                    "{} targets for {outputs} outputs",
                    m.targets.len()
                )));
            }
            if !m.t_s.is_finite() || !m.duration_s.is_finite() {
                return Err(bad("t_s and duration_s must be finite".into()));
            }
            if let Some(j) = m.targets.iter().position(|v| !v.is_finite()) {
                return Err(bad(format!("target of output {j} must be finite")));
            }
            if m.duration_s < 0.0 {
                return Err(bad(format!("duration_s = {} must be >= 0", m.duration_s)));
            }
            if m.t_s < end_of_previous {
                return Err(bad(format!(
                    "starts at {} s, before the previous move ends at {end_of_previous} s",
                    m.t_s
                )));
            }
            end_of_previous = m.t_s + m.duration_s;
            if let MoveShape::JerkLimited(bounds) = &shape {
                let per_output = (0..outputs)
                    .map(|j| {
                        JerkLimitedMove::new(m.targets[j] - from[j], bounds[j])
                            .and_then(|p| p.stretched_to(m.duration_s))
                            .map_err(|e| bad(format!("output {j}: {e}")))
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                profiles.push(per_output);
            }
            from.clone_from(&m.targets);
        }
        Ok(MoveList {
            initial,
            moves,
            shape,
            profiles,
        })
    }

    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.initial.len()
    }

    /// The initial values.
    pub fn initial(&self) -> &[f64] {
        &self.initial
    }

    /// The moves after the initial values.
    pub fn moves(&self) -> &[Move] {
        &self.moves
    }

    /// The shape of every move.
    pub fn shape(&self) -> &MoveShape {
        &self.shape
    }

    /// When the last move ends, s (0 without moves).
    pub fn end_s(&self) -> f64 {
        self.moves
            .last()
            .map_or(0.0, |m| m.t_s + m.duration_s)
            .max(0.0)
    }

    /// Writes every output's jet at `t_s` into `out` (one per output; extra entries are left
    /// alone). Allocates nothing.
    pub fn sample(&self, t_s: f64, out: &mut [Jet]) {
        let started = self.moves.partition_point(|m| m.t_s <= t_s);
        for (j, jet) in out.iter_mut().enumerate().take(self.outputs()) {
            *jet = [0.0; JET_LEN];
            if started == 0 {
                jet[0] = self.initial[j];
                continue;
            }
            let k = started - 1;
            let m = &self.moves[k];
            let from = if k == 0 {
                self.initial[j]
            } else {
                self.moves[k - 1].targets[j]
            };
            let to = m.targets[j];
            if t_s >= m.t_s + m.duration_s {
                jet[0] = to;
                continue;
            }
            match &self.shape {
                MoveShape::Polynomial(shape) => {
                    shape.sample(t_s, m.t_s, m.duration_s, from, to, jet);
                }
                MoveShape::JerkLimited(_) => {
                    self.profiles[k][j].sample(t_s - m.t_s, jet);
                    jet[0] += from;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_moves(shape: MoveShape) -> Result<MoveList, FlatnessError> {
        MoveList::new(
            vec![0.0, 4.0],
            vec![
                Move {
                    t_s: 1.0,
                    duration_s: 1.0,
                    targets: vec![0.3, 4.0],
                },
                Move {
                    t_s: 3.0,
                    duration_s: 0.5,
                    targets: vec![0.1, 5.0],
                },
            ],
            shape,
        )
    }

    #[test]
    fn holds_before_between_and_after_the_moves() {
        let list = two_moves(MoveShape::Polynomial(RestToRest::new(3).unwrap())).unwrap();
        let mut out = [[9.0; JET_LEN]; 2];
        list.sample(0.5, &mut out);
        assert_eq!(out, [[0.0, 0.0, 0.0, 0.0, 0.0], [4.0, 0.0, 0.0, 0.0, 0.0]]);
        list.sample(2.5, &mut out);
        assert_eq!(out[0], [0.3, 0.0, 0.0, 0.0, 0.0]);
        list.sample(10.0, &mut out);
        assert_eq!((out[0][0], out[1][0]), (0.1, 5.0));
        list.sample(3.25, &mut out);
        assert!((out[0][0] - 0.2).abs() < 1e-12, "half-way by symmetry");
        assert_eq!(list.end_s(), 3.5);
    }

    #[test]
    fn invalid_lists_name_the_move() {
        let overlap = MoveList::new(
            vec![0.0],
            vec![
                Move {
                    t_s: 1.0,
                    duration_s: 2.0,
                    targets: vec![1.0],
                },
                Move {
                    t_s: 2.0,
                    duration_s: 1.0,
                    targets: vec![0.0],
                },
            ],
            MoveShape::Polynomial(RestToRest::new(2).unwrap()),
        );
        assert!(overlap.unwrap_err().to_string().starts_with("moves[2]"));
        let bounds = MotionBounds {
            velocity: 0.1,
            acceleration: 1.0,
            jerk: 10.0,
        };
        let too_fast = two_moves(MoveShape::JerkLimited(vec![bounds; 2])).unwrap_err();
        assert!(
            too_fast.to_string().contains("moves[1]: output 0"),
            "{too_fast}"
        );
    }
}
