//! Issue 22: the degree, the monomials it implies and a table's grid points are bounded
//! before a basis or a table is allocated; at the limit they pass, one past it the error
//! names the field, the value and the limit.

use nalgebra::dmatrix;
use pamkit_hjb::limits::{DEGREE, GRID_CELLS};
use pamkit_hjb::{synthesise, GridAxis, HjbError, Law, PolySystem, ScheduledTable};
use pamkit_poly::Poly;

/// `x' = -x + x² + u`, `J = 1/2 ∫ (x² + u²) dt`.
fn scalar(_s0: f64, _s1: f64) -> Result<PolySystem, HjbError> {
    let x = Poly::variable(2, 0);
    let u = Poly::variable(2, 1);
    let f = &(&(&x * &x) - &x) + &u;
    PolySystem::new(1, vec![f], dmatrix![1.0], dmatrix![1.0], None, None)
}

fn axes(points: [usize; 2]) -> [GridAxis; 2] {
    points.map(|points| GridAxis {
        name: "s".into(),
        min: 0.0,
        max: 1.0,
        points,
    })
}

fn assert_names(e: HjbError, field: &str, value: u64, max: u64) {
    let text = e.to_string();
    for part in [
        format!("`{field}`"),
        format!("{value} "),
        format!("at most {max}"),
    ] {
        assert!(text.contains(&part), "`{text}` lacks `{part}`");
    }
}

#[test]
fn synthesis_and_law_degree_at_and_past_the_limit() {
    let sys = scalar(0.0, 0.0).unwrap();
    let law = synthesise(&sys, DEGREE.max as u32).unwrap().law;
    assert_eq!(law.degree, 32);
    assert_names(
        synthesise(&sys, DEGREE.max as u32 + 1).unwrap_err(),
        "degree",
        33,
        32,
    );
    // The same law read back with its degree one past the limit.
    let mut json: serde_json::Value = serde_json::from_str(&law.to_json().unwrap()).unwrap();
    assert!(Law::from_json(&json.to_string()).is_ok());
    json["degree"] = serde_json::json!(DEGREE.max + 1);
    assert_names(
        Law::from_json(&json.to_string()).unwrap_err(),
        "degree",
        33,
        32,
    );
}

#[test]
fn table_grid_points_at_and_past_the_limit_before_any_synthesis() {
    let never = |_: f64, _: f64| -> Result<PolySystem, HjbError> {
        panic!("no point may be synthesised past the limit")
    };
    let e = ScheduledTable::synthesise(axes([1000, 1001]), 3, never, &|| {}).unwrap_err();
    assert_names(e, "axes.points", 1_001_000, GRID_CELLS.max);
    // A table file: at the limit the grid passes and the coefficients' count is the next
    // complaint; one past it the grid is.
    let small = ScheduledTable::synthesise(axes([2, 2]), 3, scalar, &|| {}).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&small.to_json().unwrap()).unwrap();
    json["axes"][0]["points"] = serde_json::json!(1000);
    json["axes"][1]["points"] = serde_json::json!(1000);
    let e = ScheduledTable::from_json(&json.to_string())
        .unwrap_err()
        .to_string();
    assert!(e.contains("feedback_coefficients"), "{e}");
    json["axes"][1]["points"] = serde_json::json!(1001);
    let e = ScheduledTable::from_json(&json.to_string()).unwrap_err();
    assert_names(e, "axes.points", 1_001_000, GRID_CELLS.max);
}

#[test]
fn a_table_file_with_absurd_sizes_is_an_error_not_an_abort() {
    let small = ScheduledTable::synthesise(axes([2, 2]), 3, scalar, &|| {}).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&small.to_json().unwrap()).unwrap();
    json["nstates"] = serde_json::json!(1_000_000_000u64);
    json["degree"] = serde_json::json!(30);
    let e = ScheduledTable::from_json(&json.to_string())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("value-function monomials; at most 100000"),
        "{e}"
    );
    json["nstates"] = serde_json::json!(1);
    json["degree"] = serde_json::json!(3);
    json["ninputs"] = serde_json::json!(u64::MAX);
    let e = ScheduledTable::from_json(&json.to_string())
        .unwrap_err()
        .to_string();
    assert!(e.contains("feedback_coefficients"), "{e}");
}
