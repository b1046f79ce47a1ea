//! The linear axis's set-point schedule: position and mean pressure moves (a two-output
//! [`MoveList`] of `C^3` transitions, so the acceleration the outer loop needs is smooth and
//! the feedforward's pressure rates are continuous), with the seed 001 experiment built in.

use crate::cascade::reference::Reference;
use crate::error::Error;
use pamkit_flatness::{Move as FlatMove, MoveList, MoveShape, RestToRest, JET_LEN};

/// Smoothness of the schedule's transitions (see the module docs).
pub const SCHEDULE_SMOOTHNESS: u32 = 3;

/// One move: from the previous values to `(x_m, p_mean_pa)`, starting at `t_s`, lasting
/// `duration_s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Move {
    /// Start time, s.
    pub t_s: f64,
    /// Transition time, s (0 = jump).
    pub duration_s: f64,
    /// Target position, m.
    pub x_m: f64,
    /// Target mean pressure, absolute Pa.
    pub p_mean_pa: f64,
}

/// Reference values at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferencePoint {
    /// Position, m.
    pub x_m: f64,
    /// Velocity, m/s.
    pub v_mps: f64,
    /// Acceleration, m/s^2.
    pub a_mps2: f64,
    /// Mean pressure, absolute Pa.
    pub p_mean_pa: f64,
}

/// A validated schedule: the first move sets the initial values.
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    list: MoveList,
}

impl Schedule {
    /// Validates: at least one move, finite values, increasing non-overlapping times.
    pub fn new(moves: Vec<Move>) -> Result<Schedule, Error> {
        let Some(first) = moves.first() else {
            return Err(Error::invalid("moves", "need at least the initial move"));
        };
        let initial = vec![first.x_m, first.p_mean_pa];
        let rest = moves[1..]
            .iter()
            .map(|m| FlatMove {
                t_s: m.t_s,
                duration_s: m.duration_s,
                targets: vec![m.x_m, m.p_mean_pa],
            })
            .collect();
        let shape =
            MoveShape::Polynomial(RestToRest::new(SCHEDULE_SMOOTHNESS).expect("C^3 is supported"));
        Schedule::from_move_list(
            MoveList::new(initial, rest, shape)
                .map_err(|e| Error::invalid("moves", e.to_string()))?,
        )
    }

    /// A schedule from a move list of (position m, mean pressure Pa).
    pub fn from_move_list(list: MoveList) -> Result<Schedule, Error> {
        if list.outputs() != 2 {
            return Err(Error::invalid(
                "reference",
                format!("needs 2 outputs (x_m, p_mean), has {}", list.outputs()),
            ));
        }
        Ok(Schedule { list })
    }

    /// The move list (position m, mean pressure Pa).
    pub fn move_list(&self) -> &MoveList {
        &self.list
    }

    /// The shape of the seed 001 experiment (section 6, Fig. 4) over 80 s: position moves
    /// between 0.02 m and 0.29 m at 4 bar mean pressure (absolute), the mean pressure raised
    /// to 5 bar, fast +-0.02 m moves, then larger moves at 5 bar. The seed gives the profile
    /// only as a figure; times and durations here are chosen to match its look (1-1.5 s
    /// transitions, a few seconds of rest).
    pub fn seed001_experiment() -> Schedule {
        let bar = 1e5;
        let mv = |t_s, duration_s, x_m, p: f64| Move {
            t_s,
            duration_s,
            x_m,
            p_mean_pa: p * bar,
        };
        Schedule::new(vec![
            mv(0.0, 0.0, 0.155, 4.0),
            mv(2.0, 1.5, 0.29, 4.0),
            mv(7.0, 2.0, 0.02, 4.0),
            mv(13.0, 1.5, 0.155, 4.0),
            mv(18.0, 1.5, 0.155, 5.0),
            mv(22.0, 0.5, 0.175, 5.0),
            mv(25.0, 0.5, 0.135, 5.0),
            mv(28.0, 0.5, 0.175, 5.0),
            mv(31.0, 0.5, 0.155, 5.0),
            mv(36.0, 1.5, 0.27, 5.0),
            mv(42.0, 2.0, 0.04, 5.0),
            mv(49.0, 1.5, 0.2, 5.0),
            mv(55.0, 1.5, 0.08, 5.0),
            mv(62.0, 1.5, 0.25, 5.0),
            mv(70.0, 2.0, 0.155, 5.0),
        ])
        .expect("the built-in schedule is valid")
    }

    /// The schedule as a flat-output reference with the SI columns `x_m`, `p_mean_pa` (its
    /// [`Reference::sample_si`] is [`Schedule::at`]'s sampling).
    pub fn to_reference(&self) -> Reference {
        Reference::new(vec!["x_m".into(), "p_mean_pa".into()], self.list.clone())
            .expect("a schedule has two outputs")
    }

    /// Reference at time `t_s`.
    pub fn at(&self, t_s: f64) -> ReferencePoint {
        let mut y = [[0.0; JET_LEN]; 2];
        self.list.sample(t_s, &mut y);
        ReferencePoint {
            x_m: y[0][0],
            v_mps: y[0][1],
            a_mps2: y[0][2],
            p_mean_pa: y[1][0],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_match_finite_differences_and_rest_at_the_ends() {
        let s = Schedule::seed001_experiment();
        for &t in &[2.3, 2.75, 3.4, 7.9, 22.2] {
            let h = 1e-5;
            let (a, b, c) = (s.at(t - h), s.at(t), s.at(t + h));
            assert!(((c.x_m - a.x_m) / (2.0 * h) - b.v_mps).abs() < 1e-6);
            assert!(((c.v_mps - a.v_mps) / (2.0 * h) - b.a_mps2).abs() < 1e-4);
        }
        let before = s.at(1.99);
        let after = s.at(3.5);
        assert_eq!((before.x_m, before.v_mps, before.a_mps2), (0.155, 0.0, 0.0));
        assert_eq!((after.x_m, after.v_mps), (0.29, 0.0));
        assert!((s.at(19.5).p_mean_pa - 5e5).abs() < 1e-9);
    }

    #[test]
    fn overlapping_moves_are_rejected() {
        let m = |t_s, duration_s| Move {
            t_s,
            duration_s,
            x_m: 0.1,
            p_mean_pa: 4e5,
        };
        let e = Schedule::new(vec![m(0.0, 0.0), m(1.0, 2.0), m(2.0, 1.0)]).unwrap_err();
        assert!(e.to_string().contains("moves[2]"), "{e}");
    }
}
