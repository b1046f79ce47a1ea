//! Linear-axis schedules from `(t_s, duration_s, x_m, p_mean_bar)` rows, for the outer-loop
//! tests.

use pamkit::cascade::setpoints::{Move, Schedule};

/// The schedule of `moves`; the first row sets the initial values.
pub fn schedule(moves: &[(f64, f64, f64, f64)]) -> Schedule {
    Schedule::new(
        moves
            .iter()
            .map(|&(t_s, duration_s, x_m, p_bar)| Move {
                t_s,
                duration_s,
                x_m,
                p_mean_pa: p_bar * 1e5,
            })
            .collect(),
    )
    .unwrap()
}
