//! Waypoint lists: targets with hold times, turned into a move list. A waypoint's transition
//! lasts its own `duration_s`, or, where it gives none, the synchronised time-optimal duration
//! of its outputs under the list's bounds.

use crate::jerk_limited::{synchronised, MotionBounds};
use crate::move_list::Move;
use crate::FlatnessError;

/// One waypoint: go to `targets`, then stay for `hold_s`.
#[derive(Clone, Debug, PartialEq)]
pub struct Waypoint {
    /// Values to reach, one per output.
    pub targets: Vec<f64>,
    /// Transition time, s; `None` = the shortest the bounds allow.
    pub duration_s: Option<f64>,
    /// Rest at the targets after arriving, s.
    pub hold_s: f64,
}

/// The moves that visit `waypoints` in order, starting from `initial` at `start_s` (after
/// holding `initial` for `initial_hold_s`).
pub fn moves_from_waypoints(
    initial: &[f64],
    initial_hold_s: f64,
    waypoints: &[Waypoint],
    bounds: Option<&[MotionBounds]>,
) -> Result<Vec<Move>, FlatnessError> {
    if !(initial_hold_s.is_finite() && initial_hold_s >= 0.0) {
        return Err(FlatnessError::NotFinite("initial hold_s (>= 0)"));
    }
    let mut t = initial_hold_s;
    let mut from = initial.to_vec();
    let mut moves = Vec::with_capacity(waypoints.len());
    for (i, w) in waypoints.iter().enumerate() {
        let bad = |reason: String| FlatnessError::Move {
            index: i + 1,
            reason,
        };
        if w.targets.len() != initial.len() {
            return Err(bad(format!(
                "{} targets for {} outputs",
                w.targets.len(),
                initial.len()
            )));
        }
        if !(w.hold_s.is_finite() && w.hold_s >= 0.0) {
            return Err(bad(format!("hold_s = {} must be >= 0", w.hold_s)));
        }
        let duration_s = match (w.duration_s, bounds) {
            (Some(d), _) => d,
            (None, Some(b)) => {
                let distances: Vec<f64> = w.targets.iter().zip(&from).map(|(a, b)| a - b).collect();
                synchronised(&distances, b)
                    .map_err(|e| bad(e.to_string()))?
                    .first()
                    .map_or(0.0, |m| m.duration_s())
            }
            (None, None) => {
                return Err(bad("no duration_s and no bounds to compute one".into()));
            }
        };
        moves.push(Move {
            t_s: t,
            duration_s,
            targets: w.targets.clone(),
        });
        t += duration_s + w.hold_s;
        from.clone_from(&w.targets);
    }
    Ok(moves)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_accumulate_durations_and_holds() {
        let bounds = [
            MotionBounds {
                velocity: 1.0,
                acceleration: 10.0,
                jerk: 100.0,
            },
            MotionBounds {
                velocity: 10.0,
                acceleration: 100.0,
                jerk: 1000.0,
            },
        ];
        let waypoints = [
            Waypoint {
                targets: vec![0.5, 4.0],
                duration_s: None,
                hold_s: 1.0,
            },
            Waypoint {
                targets: vec![0.5, 5.0],
                duration_s: Some(2.0),
                hold_s: 0.0,
            },
        ];
        let moves = moves_from_waypoints(&[0.0, 4.0], 0.5, &waypoints, Some(&bounds)).unwrap();
        // 0.5 m at 1 m/s, 10 m/s^2, 100 m/s^3: T = d/v + v/a + a/j = 0.7 s.
        assert_eq!(moves[0].t_s, 0.5);
        assert!((moves[0].duration_s - 0.7).abs() < 1e-12);
        assert!((moves[1].t_s - 2.2).abs() < 1e-12);
        assert_eq!(moves[1].duration_s, 2.0);
        let missing = moves_from_waypoints(&[0.0, 4.0], 0.0, &waypoints, None).unwrap_err();
        assert!(missing.to_string().starts_with("moves[1]"), "{missing}");
    }
}
