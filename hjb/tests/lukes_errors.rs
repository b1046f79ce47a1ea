//! Bad problems, files and laws give errors that name the problem.

use nalgebra::dmatrix;
use pamkit_hjb::{synthesise, HjbError, Law, PolySystem, RiccatiError, SystemFile};
use pamkit_poly::Poly;

const GOOD: &str = r#"{"n": 2, "m": 1,
  "f": [{"nvars": 2, "terms": [{"exp": [0, 1], "coef": 1.0}]},
        {"nvars": 2, "terms": [{"exp": [2, 0], "coef": 1.0}]}],
  "g": [[{"nvars": 2, "terms": []}], [{"nvars": 2, "terms": [{"exp": [0, 0], "coef": 1.0}]}]],
  "q": [[1.0, 0.0], [0.0, 1.0]], "r": [[1.0]]}"#;

fn system_error(text: &str) -> String {
    match SystemFile::from_json(text).and_then(SystemFile::into_system) {
        Ok(sys) => match synthesise(&sys, 3) {
            Ok(_) => panic!("accepted: {text}"),
            Err(e) => e.to_string(),
        },
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_good_file_synthesises() {
    let sys = SystemFile::from_json(GOOD).unwrap().into_system().unwrap();
    assert_eq!((sys.nstates(), sys.ninputs()), (2, 1));
    assert!(synthesise(&sys, 3).is_ok());
}

#[test]
fn mismatched_dimensions_name_the_field() {
    let e = system_error(&GOOD.replace(r#""n": 2"#, r#""n": 3"#));
    assert!(e.contains("`f`") && e.contains("n is 3"), "{e}");
    let e = system_error(&GOOD.replace(r#""r": [[1.0]]"#, r#""r": [[1.0, 0.0]]"#));
    assert!(e.contains("`r[0]`"), "{e}");
    let e = system_error(&GOOD.replace(r#"[[1.0, 0.0], [0.0, 1.0]]"#, r#"[[1.0, 0.0]]"#));
    assert!(e.contains("`q`") && e.contains("1 rows"), "{e}");
    let e = system_error(&GOOD.replace(
        r#"[{"nvars": 2, "terms": []}]"#,
        r#"[{"nvars": 3, "terms": []}]"#,
    ));
    assert!(e.contains("`g[0][0]`") && e.contains("nvars = 3"), "{e}");
    let e = system_error(&GOOD.replace(r#""m": 1"#, r#""m": 2"#));
    assert!(e.contains("`g[0]`"), "{e}");
}

#[test]
fn non_positive_definite_r_is_rejected() {
    let e = system_error(&GOOD.replace(r#""r": [[1.0]]"#, r#""r": [[-1.0]]"#));
    assert!(e.contains("matrix r is not positive definite"), "{e}");
}

#[test]
fn unstabilisable_linearisation_is_rejected() {
    // x1' = x1 + u, x2' = x2 + x1²: the unstable mode x2 is reached only through x1²,
    // so the linearisation (A = I, B = e1) is not stabilisable.
    let text = r#"{"n": 2, "m": 1,
      "f": [{"nvars": 2, "terms": [{"exp": [1, 0], "coef": 1.0}]},
            {"nvars": 2, "terms": [{"exp": [0, 1], "coef": 1.0}, {"exp": [2, 0], "coef": 1.0}]}],
      "g": [[{"nvars": 2, "terms": [{"exp": [0, 0], "coef": 1.0}]}], [{"nvars": 2, "terms": []}]],
      "q": [[1.0, 0.0], [0.0, 1.0]], "r": [[1.0]]}"#;
    let sys = SystemFile::from_json(text).unwrap().into_system().unwrap();
    match synthesise(&sys, 2) {
        Err(HjbError::Riccati(RiccatiError::NotStabilisable)) => {}
        other => panic!("expected NotStabilisable, got {other:?}"),
    }
}

#[test]
fn origin_must_be_an_equilibrium_and_unknown_fields_are_rejected() {
    let e = system_error(&GOOD.replace(
        r#""exp": [2, 0], "coef": 1.0"#,
        r#""exp": [0, 0], "coef": 1.0"#,
    ));
    assert!(e.contains("`f[1]`") && e.contains("equilibrium"), "{e}");
    let e = system_error(&GOOD.replace(r#""m": 1"#, r#""m": 1, "horizon": 3"#));
    assert!(e.contains("unknown field `horizon`"), "{e}");
    let e = system_error(&GOOD.replace(
        r#""r": [[1.0]]"#,
        r#""r": [[1.0]], "l": {"nvars": 3, "terms": [{"exp": [1, 1, 0], "coef": 1.0}]}"#,
    ));
    assert!(e.contains("`l`") && e.contains("degree below 3"), "{e}");
}

#[test]
fn degree_zero_and_bad_laws_are_rejected() {
    let x = Poly::variable(2, 0);
    let u = Poly::variable(2, 1);
    let sys = PolySystem::new(1, vec![&x + &u], dmatrix![1.0], dmatrix![1.0], None, None).unwrap();
    assert!(synthesise(&sys, 0)
        .unwrap_err()
        .to_string()
        .contains("`degree`"));
    let law = synthesise(&sys, 2).unwrap().law;
    let text = law.to_json().unwrap();
    assert_eq!(Law::from_json(&text).unwrap(), law);
    let e = Law::from_json(&text.replace("\"degree\": 2", "\"degree\": 0")).unwrap_err();
    assert!(e.to_string().contains("`degree`"), "{e}");
    let e = Law::from_json(r#"{"degree": 1, "feedback": [{"nvars": 2, "terms": []}], "value": {"nvars": 1, "terms": []}}"#)
        .unwrap_err();
    assert!(e.to_string().contains("`feedback[0]`"), "{e}");
    let mut out = [0.0; 1];
    assert!(law
        .control(&[1.0, 2.0], &mut out)
        .unwrap_err()
        .to_string()
        .contains("`x`"));
}

#[test]
fn indefinite_q_is_rejected_naming_q_and_its_eigenvalue() {
    // diag(1, -1): the cost is unbounded below along x2; eigenvalue -1.
    let e = system_error(&GOOD.replace("[0.0, 1.0]]", "[0.0, -1.0]]"));
    assert!(
        e.contains("`q`") && e.contains("positive semi-definite") && e.contains("-1e0"),
        "{e}"
    );
    // Semi-definite is fine: only x1 weighted.
    let sys = SystemFile::from_json(&GOOD.replace("[0.0, 1.0]]", "[0.0, 0.0]]"))
        .unwrap()
        .into_system();
    assert!(sys.is_ok());
}

#[test]
fn an_absurd_degree_is_an_error_not_an_overflow() {
    let sys = SystemFile::from_json(GOOD).unwrap().into_system().unwrap();
    // Far past the degree bound (pamkit_hjb::limits::DEGREE); C(2 + 100001, 2) = 5.0e9
    // value-function monomials would follow.
    let e = synthesise(&sys, 100_000).unwrap_err().to_string();
    assert!(
        e.contains("`degree`") && e.contains("100000 degree; at most 32"),
        "{e}"
    );
}
