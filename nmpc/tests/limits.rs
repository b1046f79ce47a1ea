//! Issue 22: every size and count of the NMPC and QP settings is bounded before the workspace
//! is allocated; at the limit the settings validate, one past it the error names the field,
//! the value and the limit.

use pamkit_nmpc::limits::{
    Limit, ERROR_ROWS, HORIZON, ITERATIONS, MAX_BACKTRACKS, QP_ITERATIONS, QP_STATE_ROWS,
};
use pamkit_nmpc::{InputOutput, NmpcSettings, QpBackendKind, QpMode, QpSettings, StateBound};

fn settings() -> NmpcSettings<2, 2> {
    NmpcSettings::new([1.0, 1.0], [0.0, 0.0], [1.0, 1.0])
}

/// `Ok` at `limit.max`, an error naming `field`, the value and the limit at `max + 1`.
fn at_and_past<T>(
    limit: &Limit,
    field: &str,
    make: impl Fn(u64) -> T,
    check: impl Fn(&T) -> Result<(), pamkit_nmpc::SettingsError>,
) {
    let at = make(limit.max);
    assert_eq!(check(&at), Ok(()), "{field} at {}", limit.max);
    let past = make(limit.max + 1);
    let e = check(&past).expect_err(field);
    assert_eq!(e.field, field);
    let text = e.to_string();
    for part in [
        format!("{}", limit.max + 1),
        format!("at most {}", limit.max),
    ] {
        assert!(text.contains(&part), "`{text}` lacks `{part}`");
    }
}

/// `base` with `f` applied for each trial value.
fn with<T: Clone>(base: T, f: impl Fn(&mut T, u64)) -> impl Fn(u64) -> T {
    move |v| {
        let mut s = base.clone();
        f(&mut s, v);
        s
    }
}

fn nmpc(f: impl Fn(&mut NmpcSettings<2, 2>, u64)) -> impl Fn(u64) -> NmpcSettings<2, 2> {
    with(settings(), f)
}

#[test]
fn horizon_iterations_and_backtracks_are_bounded() {
    let v = |s: &NmpcSettings<2, 2>| s.validate();
    at_and_past(&HORIZON, "horizon", nmpc(|s, h| s.horizon = h as usize), v);
    at_and_past(
        &ITERATIONS,
        "iterations",
        nmpc(|s, i| s.iterations = i as u32),
        v,
    );
    at_and_past(
        &MAX_BACKTRACKS,
        "line_search.max_backtracks",
        nmpc(|s, b| s.line_search.max_backtracks = b as u32),
        v,
    );
}

#[test]
fn a_horizon_that_aborted_the_allocator_is_an_error() {
    let mut s = settings();
    s.horizon = 1_000_000_000;
    let e = s.validate().unwrap_err();
    assert_eq!(e.field, "horizon");
    assert!(e.reason.contains("1000000000 samples; at most 500"), "{e}");
}

#[test]
fn error_rows_are_bounded_by_the_product_of_the_lists() {
    // rows = N (1 + points) + outputs x steps + horizon x M: horizon 100 gives 202 rows
    // without outputs, so the outputs x steps product fills the rest to the limit.
    let base = 2 + 100 * 2;
    let make = |rows: u64| {
        let mut s = settings();
        s.horizon = 100;
        let extra = rows as usize - base;
        s.input_outputs = vec![
            InputOutput {
                coefficients: [0.5, 0.5],
                weight: 1.0
            };
            extra
        ];
        s.output_steps = vec![0];
        s
    };
    at_and_past(&ERROR_ROWS, ERROR_ROWS.field, make, |s| s.validate());
    // A product that would overflow 32 bits is still reported, not wrapped.
    let mut s = settings();
    s.output_steps = vec![0; 70_000];
    s.input_outputs = vec![
        InputOutput {
            coefficients: [1.0, 0.0],
            weight: 1.0
        };
        70_000
    ];
    let e = s.validate().unwrap_err();
    assert!(
        e.reason.contains("4900000032 error rows; at most 4096"),
        "{e}"
    );
}

fn qp(f: impl Fn(&mut QpSettings, u64)) -> impl Fn(u64) -> QpSettings {
    let base = QpSettings {
        backend: QpBackendKind::Clarabel,
        ..QpSettings::default()
    };
    with(base, f)
}

#[test]
fn qp_lists_and_iterations_are_bounded() {
    let v = |q: &QpSettings| q.validate(2, 2);
    let bound = StateBound {
        state: 0,
        lower: -1.0,
        upper: 1.0,
    };
    at_and_past(
        &QP_STATE_ROWS,
        "state_bounds",
        qp(|q, k| q.state_bounds = vec![bound; k as usize]),
        v,
    );
    at_and_past(
        &QP_STATE_ROWS,
        "terminal_equalities",
        qp(|q, k| q.terminal_equalities = vec![1; k as usize]),
        v,
    );
    at_and_past(
        &ITERATIONS,
        "mode.iterations",
        qp(|q, k| {
            q.mode = QpMode::Sqp {
                iterations: k as u32,
                tolerance: 0.0,
            }
        }),
        v,
    );
    at_and_past(
        &QP_ITERATIONS,
        "box_max_iterations",
        qp(|q, k| q.box_max_iterations = k as u32),
        v,
    );
    at_and_past(
        &QP_ITERATIONS,
        "clarabel.max_iter",
        qp(|q, k| q.clarabel.max_iter = k as u32),
        v,
    );
}
