//! The time-optimal rest-to-rest move under velocity, acceleration and jerk bounds (the
//! "synchronous time-optimal trajectories" of seeds 001 and 003; see the crate docs).

use crate::FlatnessError;

/// Bounds of one output: `|y'| <= velocity`, `|y''| <= acceleration`, `|y'''| <= jerk`, in the
/// output's units per second, second squared and second cubed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionBounds {
    /// Largest speed.
    pub velocity: f64,
    /// Largest acceleration.
    pub acceleration: f64,
    /// Largest jerk.
    pub jerk: f64,
}

impl MotionBounds {
    /// Checks that every bound is positive and finite.
    pub fn validate(&self) -> Result<(), FlatnessError> {
        for (name, v) in [
            ("velocity", self.velocity),
            ("acceleration", self.acceleration),
            ("jerk", self.jerk),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(FlatnessError::Bound { name, value: v });
            }
        }
        Ok(())
    }
}

/// One of the seven constant-jerk phases.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Phase {
    start_s: f64,
    jerk: f64,
    position: f64,
    velocity: f64,
    acceleration: f64,
}

/// A rest-to-rest move of `distance` from 0, time-optimal for its bounds, optionally slowed
/// down uniformly to a longer duration.
#[derive(Clone, Debug, PartialEq)]
pub struct JerkLimitedMove {
    distance: f64,
    /// Phases of the time-optimal move of `|distance|` (unscaled time).
    phases: [Phase; 7],
    optimal_duration_s: f64,
    /// `duration / optimal_duration >= 1`.
    stretch: f64,
}

impl JerkLimitedMove {
    /// The time-optimal move over `distance` (either sign) within `bounds`.
    pub fn new(distance: f64, bounds: MotionBounds) -> Result<JerkLimitedMove, FlatnessError> {
        bounds.validate()?;
        if !distance.is_finite() {
            return Err(FlatnessError::NotFinite("distance"));
        }
        let d = distance.abs();
        let MotionBounds {
            velocity: v,
            acceleration: a,
            jerk: j,
        } = bounds;
        // Acceleration phase `t_a` (with its two jerk ramps `t_j`) and cruise `t_v`.
        let (mut tj, mut ta) = if v * j >= a * a {
            (a / j, a / j + v / a)
        } else {
            ((v / j).sqrt(), 2.0 * (v / j).sqrt())
        };
        let mut tv = d / v - ta;
        if tv < 0.0 {
            // The top speed is not reached.
            tv = 0.0;
            if d >= 2.0 * a.powi(3) / (j * j) {
                tj = a / j;
                ta = 0.5 * tj + ((0.5 * tj).powi(2) + d / a).sqrt();
            } else {
                tj = (d / (2.0 * j)).cbrt();
                ta = 2.0 * tj;
            }
        }
        if d == 0.0 {
            (tj, ta, tv) = (0.0, 0.0, 0.0);
        }
        let tc = ta - 2.0 * tj;
        let durations = [tj, tc, tj, tv, tj, tc, tj];
        let jerks = [j, 0.0, -j, 0.0, -j, 0.0, j];
        let mut phases = [Phase {
            start_s: 0.0,
            jerk: 0.0,
            position: 0.0,
            velocity: 0.0,
            acceleration: 0.0,
        }; 7];
        let mut state = [0.0; 4];
        let mut start = 0.0;
        for k in 0..7 {
            phases[k] = Phase {
                start_s: start,
                jerk: jerks[k],
                position: state[0],
                velocity: state[1],
                acceleration: state[2],
            };
            evaluate(&phases[k], durations[k], &mut state);
            start += durations[k];
        }
        Ok(JerkLimitedMove {
            distance,
            phases,
            optimal_duration_s: start,
            stretch: 1.0,
        })
    }

    /// The shortest duration the bounds allow, s.
    pub fn optimal_duration_s(&self) -> f64 {
        self.optimal_duration_s
    }

    /// The duration of this move, s.
    pub fn duration_s(&self) -> f64 {
        self.optimal_duration_s * self.stretch
    }

    /// The same move slowed down uniformly to last `duration_s` (time scaling by
    /// `lambda = duration / optimal`, which divides the n-th derivative by `lambda^n`, so the
    /// bounds still hold). Shorter than optimal is an error.
    pub fn stretched_to(&self, duration_s: f64) -> Result<JerkLimitedMove, FlatnessError> {
        let tolerance = 1e-12 * self.optimal_duration_s.max(1.0);
        if !duration_s.is_finite() || duration_s < self.optimal_duration_s - tolerance {
            return Err(FlatnessError::TooShort {
                duration_s,
                shortest_s: self.optimal_duration_s,
            });
        }
        let mut stretched = self.clone();
        stretched.stretch = if self.optimal_duration_s > 0.0 {
            (duration_s / self.optimal_duration_s).max(1.0)
        } else {
            1.0
        };
        Ok(stretched)
    }

    /// `out[n]` = n-th derivative at `t_s` after the start (0 = position, from 0 to
    /// `distance`), held at rest outside the move. Allocates nothing.
    pub fn sample(&self, t_s: f64, out: &mut [f64]) {
        out.iter_mut().for_each(|o| *o = 0.0);
        let tau = t_s / self.stretch;
        let mut state = [0.0; 4];
        if tau <= 0.0 {
            return;
        } else if tau >= self.optimal_duration_s {
            state[0] = self.distance.abs();
        } else {
            let k = self
                .phases
                .iter()
                .rposition(|p| p.start_s <= tau)
                .unwrap_or(0);
            evaluate(&self.phases[k], tau - self.phases[k].start_s, &mut state);
        }
        let sign = self.distance.signum();
        let mut scale = sign;
        for (n, o) in out.iter_mut().enumerate().take(4) {
            *o = state[n] * scale;
            scale /= self.stretch;
        }
        if tau >= self.optimal_duration_s {
            out[0] = self.distance;
        }
    }
}

/// Position, velocity, acceleration and jerk `dt` into `phase`.
fn evaluate(phase: &Phase, dt: f64, out: &mut [f64; 4]) {
    let j = phase.jerk;
    out[3] = j;
    out[2] = phase.acceleration + j * dt;
    out[1] = phase.velocity + (phase.acceleration + 0.5 * j * dt) * dt;
    out[0] =
        phase.position + (phase.velocity + (0.5 * phase.acceleration + j * dt / 6.0) * dt) * dt;
}

/// Time-optimal moves of several outputs that start and end together: each output's
/// time-optimal move, slowed uniformly to the slowest one's duration.
pub fn synchronised(
    distances: &[f64],
    bounds: &[MotionBounds],
) -> Result<Vec<JerkLimitedMove>, FlatnessError> {
    if distances.len() != bounds.len() {
        return Err(FlatnessError::Dimension {
            what: "bounds",
            expected: distances.len(),
            got: bounds.len(),
        });
    }
    let moves = distances
        .iter()
        .zip(bounds)
        .map(|(d, b)| JerkLimitedMove::new(*d, *b))
        .collect::<Result<Vec<_>, _>>()?;
    let duration = moves
        .iter()
        .map(JerkLimitedMove::optimal_duration_s)
        .fold(0.0, f64::max);
    moves.iter().map(|m| m.stretched_to(duration)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const B: MotionBounds = MotionBounds {
        velocity: 1.3,
        acceleration: 10.0,
        jerk: 200.0,
    };

    #[test]
    fn long_move_reaches_every_bound_and_has_the_closed_form_duration() {
        // v j >= a^2 and the cruise exists: T = d/v + v/a + a/j.
        let m = JerkLimitedMove::new(0.65, B).unwrap();
        assert_relative_eq!(
            m.optimal_duration_s(),
            0.65 / 1.3 + 1.3 / 10.0 + 10.0 / 200.0,
            epsilon = 1e-12
        );
        let mut out = [0.0; 4];
        m.sample(0.5 * m.duration_s(), &mut out);
        assert_relative_eq!(out[0], 0.325, epsilon = 1e-12);
        assert_relative_eq!(out[1], 1.3, epsilon = 1e-12);
    }

    #[test]
    fn short_moves_use_the_closed_forms_of_the_other_cases() {
        // Neither a nor v reached: d = 2 j tj^3, T = 4 tj.
        let d = 1e-4;
        let m = JerkLimitedMove::new(-d, B).unwrap();
        let tj = (d / (2.0 * 200.0)).cbrt();
        assert_relative_eq!(m.optimal_duration_s(), 4.0 * tj, epsilon = 1e-12);
        let mut out = [0.0; 4];
        m.sample(m.duration_s(), &mut out);
        assert_eq!(out[0], -d);
        // a reached, v not: T = 2 t_a with t_a = tj/2 + sqrt(tj^2/4 + d/a).
        let d = 0.05;
        let m = JerkLimitedMove::new(d, B).unwrap();
        let tj: f64 = 10.0 / 200.0;
        let ta = 0.5 * tj + ((0.5 * tj).powi(2) + d / 10.0).sqrt();
        assert_relative_eq!(m.optimal_duration_s(), 2.0 * ta, epsilon = 1e-12);
    }

    #[test]
    fn zero_distance_is_an_empty_move() {
        let m = JerkLimitedMove::new(0.0, B).unwrap();
        assert_eq!(m.optimal_duration_s(), 0.0);
        let mut out = [1.0; 4];
        m.sample(0.3, &mut out);
        assert_eq!(out, [0.0; 4]);
    }

    #[test]
    fn bad_bounds_and_too_short_durations_are_errors() {
        let bad = MotionBounds { jerk: -1.0, ..B };
        assert!(JerkLimitedMove::new(1.0, bad)
            .unwrap_err()
            .to_string()
            .contains("jerk"));
        let m = JerkLimitedMove::new(0.5, B).unwrap();
        assert!(m.stretched_to(0.5 * m.optimal_duration_s()).is_err());
    }
}
