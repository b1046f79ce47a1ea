//! Issue 22 at the library edge: the bounds the CLI tests cannot reach cheaply, at the limit
//! and one past it (the error names the field, the value and the limit).

use pamkit::cascade::reference::Reference;
use pamkit::cascade::waypoint_file::read_waypoint_file;
use pamkit::limits::{HALF_WINDOW, MOVES, SAMPLES, SMOOTHNESS};
use pamkit::plant::simulate::SimOptions;
use pamkit_flatness::RestToRest;
use pamkit_identification::savgol::{SavGol, SavGolSettings};
use std::fmt::Write;

#[test]
fn samples_at_and_past_the_bound() {
    let options = |duration_s: f64| SimOptions {
        duration_s,
        sample_time_s: 1e-3,
        ..SimOptions::default()
    };
    assert!(options(SAMPLES.max as f64 * 1e-3).validate().is_ok());
    let e = options((SAMPLES.max + 1) as f64 * 1e-3)
        .validate()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`duration_s`") && e.contains("at most 1e8"),
        "{e}"
    );
}

/// A reference CSV of `moves` moves after the initial row.
fn moves_csv(dir: &std::path::Path, moves: u64) -> std::path::PathBuf {
    let mut text = String::from("t_s,duration_s,x_m,p_mean_bar\n0,0,0.1,4\n");
    for k in 1..=moves {
        let x = if k % 2 == 0 { 0.1 } else { 0.2 };
        writeln!(text, "{k},0.5,{x},4").unwrap();
    }
    let path = dir.join("moves.csv");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn reference_moves_at_and_past_the_bound() {
    let d = tempfile::tempdir().unwrap();
    let columns = ["x_m", "p_mean_bar"];
    let at = Reference::from_csv(&moves_csv(d.path(), MOVES.max), &columns).unwrap();
    assert_eq!(at.moves().moves().len() as u64, MOVES.max);
    let e = Reference::from_csv(&moves_csv(d.path(), MOVES.max + 1), &columns)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("moves.csv: rows") && e.contains("1000001 moves; at most 1000000"),
        "{e}"
    );
}

#[test]
fn waypoints_past_the_bound() {
    let d = tempfile::tempdir().unwrap();
    let mut text =
        String::from(r#"{"outputs": ["x_m", "p_mean_bar"], "initial": [0.1, 4.0], "waypoints": ["#);
    for k in 0..=MOVES.max {
        if k > 0 {
            text.push(',');
        }
        text.push_str(r#"{"targets": [0.2, 4.0], "duration_s": 1.0}"#);
    }
    text.push_str("]}");
    let path = d.path().join("w.json");
    std::fs::write(&path, text).unwrap();
    let e = read_waypoint_file(&path, &["x_m", "p_mean_bar"])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("w.json: waypoints") && e.contains("at most 1000000"),
        "{e}"
    );
}

#[test]
fn smoothness_and_half_window_at_and_past_the_bound() {
    assert!(RestToRest::new(SMOOTHNESS.max as u32).is_ok());
    assert!(RestToRest::new(SMOOTHNESS.max as u32 + 1).is_err());
    let filter = |half_window: u64| {
        SavGol::new(
            SavGolSettings {
                half_window: half_window as usize,
                degree: 3,
            },
            1,
        )
    };
    // At the bound: (2 m + 1)^2 = 1e6 coefficients, a first-derivative filter that is exact
    // on a line of slope 2.
    let at = filter(HALF_WINDOW.max).unwrap();
    let y: Vec<f64> = (0..1001).map(|k| 2.0 * k as f64 * 1e-3).collect();
    let dy = at.apply(&y, 1e-3).unwrap();
    assert!((dy[500] - 2.0).abs() < 1e-6, "{}", dy[500]);
    let e = filter(HALF_WINDOW.max + 1).unwrap_err().to_string();
    assert!(e.contains("half_window <= 500") && e.contains("501"), "{e}");
}

#[test]
fn pressure_loop_degrees_at_and_past_the_bound() {
    use pamkit::control::pressure_loop::{PressureLoop, PressureLoopSettings};
    use pamkit::limits::TAYLOR_DEGREE;
    use pamkit::plant::linear_axis::LinearAxisParams;
    let params = LinearAxisParams::default();
    let with = |taylor_degree: u64, degree: u32| {
        PressureLoop::new(
            &params,
            PressureLoopSettings {
                taylor_degree: taylor_degree as u32,
                degree,
                ..PressureLoopSettings::default()
            },
        )
    };
    assert!(with(TAYLOR_DEGREE.max, 3).is_ok());
    let e = with(TAYLOR_DEGREE.max + 1, 3).unwrap_err().to_string();
    assert!(
        e.contains("taylor_degree`") && e.contains("41 degree; at most 40"),
        "{e}"
    );
    // `degree + 1` overflowed (a panic in debug builds) before the bound was checked.
    let e = with(5, u32::MAX).unwrap_err().to_string();
    assert!(e.contains("degree`") && e.contains("at most 32"), "{e}");
}

#[test]
fn gain_schedule_points_at_and_past_the_bound() {
    use pamkit::control::gain_scheduled_lqr::GainScheduleSettings;
    use pamkit::limits::SCHEDULE_POINTS;
    let with = |points: u64| GainScheduleSettings {
        points: points as usize,
        ..GainScheduleSettings::default()
    };
    assert!(with(SCHEDULE_POINTS.max).validate().is_ok());
    let e = with(SCHEDULE_POINTS.max + 1)
        .validate()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("points`") && e.contains("100001 scheduling points"),
        "{e}"
    );
}
