//! Set-point schedules: a list of moves, each a rest-to-rest transition of the position and
//! the mean pressure, smooth up to the acceleration (the `C^2` quintic of
//! [`pamkit_flatness::RestToRest`], whose first and second derivatives vanish at both ends).
//! The feedforward machinery (flat outputs, inverse dynamics) belongs to the flatness issue;
//! this is the reference the outer-loop runs need.

use crate::error::Error;
use pamkit_flatness::RestToRest;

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
    moves: Vec<Move>,
    shape: RestToRest,
}

impl Schedule {
    /// Validates: at least one move, finite values, increasing non-overlapping times.
    pub fn new(moves: Vec<Move>) -> Result<Schedule, Error> {
        if moves.is_empty() {
            return Err(Error::invalid("moves", "need at least the initial move"));
        }
        for (i, m) in moves.iter().enumerate() {
            let field = |f: &str| format!("moves[{i}].{f}");
            for (f, v) in [
                ("t_s", m.t_s),
                ("duration_s", m.duration_s),
                ("x_m", m.x_m),
                ("p_mean_pa", m.p_mean_pa),
            ] {
                if !v.is_finite() {
                    return Err(Error::invalid(field(f), "must be finite"));
                }
            }
            if m.duration_s < 0.0 {
                return Err(Error::invalid(field("duration_s"), "must be >= 0"));
            }
            if i > 0 && m.t_s < moves[i - 1].t_s + moves[i - 1].duration_s {
                return Err(Error::invalid(
                    field("t_s"),
                    "starts before the previous move ends",
                ));
            }
        }
        Ok(Schedule {
            moves,
            shape: RestToRest::new(2).expect("C^2 is supported"),
        })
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

    /// Reference at time `t_s`.
    pub fn at(&self, t_s: f64) -> ReferencePoint {
        let first = self.moves[0];
        let (mut x0, mut p0) = (first.x_m, first.p_mean_pa);
        for m in &self.moves[1..] {
            if t_s < m.t_s {
                break;
            }
            let tau = if m.duration_s > 0.0 {
                (t_s - m.t_s) / m.duration_s
            } else {
                1.0
            };
            if tau >= 1.0 {
                x0 = m.x_m;
                p0 = m.p_mean_pa;
                continue;
            }
            let (mut x, mut p) = ([0.0; 3], [0.0; 1]);
            self.shape
                .sample(t_s, m.t_s, m.duration_s, x0, m.x_m, &mut x);
            self.shape
                .sample(t_s, m.t_s, m.duration_s, p0, m.p_mean_pa, &mut p);
            return ReferencePoint {
                x_m: x[0],
                v_mps: x[1],
                a_mps2: x[2],
                p_mean_pa: p[0],
            };
        }
        ReferencePoint {
            x_m: x0,
            v_mps: 0.0,
            a_mps2: 0.0,
            p_mean_pa: p0,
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
        assert!(e.to_string().contains("moves[2].t_s"), "{e}");
    }
}
