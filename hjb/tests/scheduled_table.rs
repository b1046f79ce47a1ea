//! Scheduled tables: nodes reproduce a direct synthesis, lookups between nodes are the
//! bilinear blend of the four node laws' outputs (the feedback is linear in the
//! coefficients), JSON round trips are exact, bad tables name the field.

use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::dmatrix;
use pamkit_hjb::{synthesise, GridAxis, HjbError, PolySystem, ScheduledTable};
use pamkit_poly::Poly;

/// `x' = s0 x + (1 + s1) x² + (2 + s1 x) u`, `J = 1/2 ∫ (x² + u²/4) dt`.
fn problem(s0: f64, s1: f64) -> Result<PolySystem, HjbError> {
    let x = Poly::variable(2, 0);
    let u = Poly::variable(2, 1);
    let gain = &Poly::constant(2, 2.0) + &x.scale(s1);
    let f = &(&x.scale(s0) + &(&x * &x).scale(1.0 + s1)) + &(&gain * &u);
    PolySystem::new(1, vec![f], dmatrix![1.0], dmatrix![0.25], None, None)
}

fn axes() -> [GridAxis; 2] {
    [
        GridAxis {
            name: "s0".into(),
            min: -1.0,
            max: 1.0,
            points: 5,
        },
        GridAxis {
            name: "s1".into(),
            min: 0.0,
            max: 0.5,
            points: 3,
        },
    ]
}

fn table() -> ScheduledTable {
    ScheduledTable::synthesise(axes(), 3, problem, &|| {}).unwrap()
}

#[test]
fn nodes_match_direct_synthesis_and_progress_counts_every_point() {
    let count = AtomicUsize::new(0);
    let t = ScheduledTable::synthesise(axes(), 3, problem, &|| {
        count.fetch_add(1, Ordering::Relaxed);
    })
    .unwrap();
    assert_eq!(count.load(Ordering::Relaxed), 15);
    let law = synthesise(&problem(0.5, 0.25).unwrap(), 3).unwrap().law;
    let x = [0.3];
    let mut u = [0.0];
    t.control(0.5, 0.25, &x, &mut u);
    assert!((u[0] - law.feedback[0].eval(&x)).abs() < 1e-13);
    assert!((t.value(0.5, 0.25, &x) - law.value.eval(&x)).abs() < 1e-13);
    assert_eq!(t.law_at(3, 1), law);
}

#[test]
fn between_nodes_is_the_bilinear_blend_and_outside_is_clamped() {
    let t = table();
    let (s0, s1) = (0.1, 0.4); // cell [0, 0.5] x [0.25, 0.5]
    let (tw, ww) = (0.2, 0.6);
    let x = [-0.7];
    let at = |i: usize, j: usize| {
        synthesise(&problem(t.axes[0].value(i), t.axes[1].value(j)).unwrap(), 3)
            .unwrap()
            .law
            .feedback[0]
            .eval(&x)
    };
    let want = (1.0 - tw) * (1.0 - ww) * at(2, 1)
        + (1.0 - tw) * ww * at(2, 2)
        + tw * (1.0 - ww) * at(3, 1)
        + tw * ww * at(3, 2);
    let mut u = [0.0];
    t.control(s0, s1, &x, &mut u);
    assert!((u[0] - want).abs() < 1e-12, "{} vs {want}", u[0]);
    let mut clamped = [0.0];
    t.control(5.0, -3.0, &x, &mut clamped);
    t.control(1.0, 0.0, &x, &mut u);
    assert_eq!(clamped, u);
}

#[test]
fn json_round_trip_and_bad_tables() {
    let t = table();
    let text = t.to_json().unwrap();
    assert_eq!(ScheduledTable::from_json(&text).unwrap(), t);
    let mut bad = t.clone();
    bad.feedback_coefficients.pop();
    let e = ScheduledTable::from_json(&bad.to_json().unwrap()).unwrap_err();
    assert!(e.to_string().contains("`feedback_coefficients`"), "{e}");
    let e =
        ScheduledTable::from_json(&text.replacen("\"points\": 5", "\"points\": 1", 1)).unwrap_err();
    assert!(e.to_string().contains("`axes[0].points`"), "{e}");
}

#[test]
fn a_failing_point_is_named() {
    let e = ScheduledTable::synthesise(
        axes(),
        3,
        |s0, s1| {
            if s0 > 0.9 && s1 > 0.4 {
                Err(HjbError::invalid("f", "test failure"))
            } else {
                problem(s0, s1)
            }
        },
        &|| {},
    )
    .unwrap_err();
    assert!(e.to_string().contains("grid point (4, 2)"), "{e}");
}
