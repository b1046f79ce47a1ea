//! The phase split behind "moving" and "at rest" (`pamkit::cascade::motion_metrics`) against
//! an independent computation: the moving windows taken from the seed 001 schedule's move
//! table (start and duration of each position move), not from the reference's derivatives,
//! and an error signal built to have a different value in every window, so that each figure
//! names the one window it must come from.

use pamkit::cascade::motion_metrics::{motion_metrics, SETTLE_S};
use pamkit::cascade::setpoints::Schedule;
use pamkit::log::Log;

#[test]
fn moving_and_steady_state_figures_come_from_the_windows_of_the_move_table() {
    let schedule = Schedule::seed001_experiment();
    let reference = schedule.to_reference();
    // Position moves: (start, end) of every move that changes the position (the mean
    // pressure's own move at 18 s does not count: the position rests).
    let list = schedule.move_list();
    let mut windows = Vec::new();
    let mut x_prev = list.initial()[0];
    for m in list.moves() {
        if m.targets[0] != x_prev {
            windows.push((m.t_s, m.t_s + m.duration_s));
        }
        x_prev = m.targets[0];
    }
    assert_eq!(windows.len(), 13);
    let dt = 1e-3;
    let guard = 2e-3;
    let mut log = Log::new(vec!["t_s".into(), "e_x_m".into(), "d_hat_n".into()]);
    let (mut want_moving, mut want_steady, mut sum_sq, mut n) = (0.0f64, 0.0f64, 0.0, 0.0);
    for k in 0..80_000 {
        let t = k as f64 * dt;
        let inside = windows
            .iter()
            .position(|&(a, b)| t > a + guard && t < b - guard);
        let near_edge = windows
            .iter()
            .any(|&(a, b)| (t - a).abs() <= guard || (t - b).abs() <= guard);
        let last_end = windows
            .iter()
            .filter(|w| w.1 <= t)
            .map(|w| w.1)
            .fold(f64::NEG_INFINITY, f64::max);
        // The edges of the windows and of the settling time are left at zero error: which
        // side a sample within 2 ms of them counts on is a matter of sampling, not of the
        // split.
        let near_settled = (t - last_end - SETTLE_S).abs() <= guard;
        let quiet = inside.is_none() && !near_edge && !near_settled;
        let settled = quiet && t - last_end > SETTLE_S;
        let settling = quiet && !settled && last_end > 0.0;
        let e = match (inside, settled, settling) {
            // Move i: 1 mm plus i um; the largest is the last move's.
            (Some(i), _, _) => 1e-3 + 1e-6 * i as f64,
            // At rest after settling: 0.2 mm plus a ramp in time, largest just before 70 s.
            (None, true, _) => 2e-4 + 1e-9 * t,
            // Within SETTLE_S of a move's end: larger than every other sample, counted in
            // neither phase.
            (None, false, true) => 5e-3,
            _ => 0.0,
        };
        if inside.is_some() {
            want_moving = want_moving.max(e);
        }
        if settled {
            want_steady = want_steady.max(e);
        }
        sum_sq += e * e;
        n += 1.0;
        log.push_row(&[
            t,
            -e,
            if k == 79_999 {
                3.5
            } else {
                (t * 0.1).sin() * 40.0
            },
        ]);
    }
    let m = motion_metrics(&log, &reference, "e_x_m", "d_hat_n");
    assert_eq!(m.max_error_moving_m, want_moving);
    assert_eq!(m.max_error_moving_m, 1e-3 + 12e-6);
    assert_eq!(m.steady_state_error_m, want_steady);
    assert!((m.rms_error_m - (sum_sq / n).sqrt()).abs() < 1e-15);
    assert_eq!(m.final_estimate_n, 3.5);
    assert!((m.peak_estimate_n - 40.0).abs() < 1e-3);
}
