//! The JSON contract: exact layout, exact round trips and validation messages.

mod common;

use common::{config, poly};
use pamkit_poly::{Poly, PolyError};
use proptest::prelude::*;

fn parse_err(text: &str) -> String {
    match serde_json::from_str::<Poly>(text) {
        Ok(p) => panic!("accepted {text}: {p}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn serialized_layout_is_the_contract() {
    let p = Poly::from_terms(2, vec![(vec![2, 1], 2.0), (vec![0, 0], -3.5)]).unwrap();
    let text = serde_json::to_string(&p).unwrap();
    assert_eq!(
        text,
        r#"{"nvars":2,"terms":[{"exp":[0,0],"coef":-3.5},{"exp":[2,1],"coef":2.0}]}"#
    );
    assert_eq!(p.to_json().unwrap(), text);
    assert_eq!(
        serde_json::to_string(&Poly::zero(3)).unwrap(),
        r#"{"nvars":3,"terms":[]}"#
    );
}

#[test]
fn input_order_and_repeats_are_normalised() {
    let text = r#"{"terms": [{"coef": 1, "exp": [1, 0]}, {"exp": [0, 0], "coef": 2.5},
                             {"exp": [1, 0], "coef": 0.5}, {"exp": [0, 1], "coef": 0}],
                   "nvars": 2}"#;
    let p: Poly = serde_json::from_str(text).unwrap();
    assert_eq!(
        p.to_json().unwrap(),
        r#"{"nvars":2,"terms":[{"exp":[0,0],"coef":2.5},{"exp":[1,0],"coef":1.5}]}"#
    );
}

#[test]
fn awkward_coefficients_round_trip_exactly() {
    let coefs = [
        1.0 / 3.0,
        -0.1,
        5e-324,
        f64::MIN_POSITIVE,
        f64::MAX,
        -f64::MAX,
        std::f64::consts::PI * 1e200,
        0.1 + 0.2,
        123_456_789.123_456_79,
    ];
    let p = Poly::from_terms(
        1,
        coefs.iter().enumerate().map(|(k, &c)| (vec![k as u32], c)),
    )
    .unwrap();
    let text = serde_json::to_string_pretty(&p).unwrap();
    let back: Poly = serde_json::from_str(&text).unwrap();
    assert_eq!(back, p);
    for (k, &c) in coefs.iter().enumerate() {
        assert_eq!(back.coefficient(&[k as u32]).to_bits(), c.to_bits());
    }
}

#[test]
fn arity_mismatch_names_the_term() {
    let e = parse_err(
        r#"{"nvars": 2, "terms": [{"exp": [1, 0], "coef": 1.0}, {"exp": [0, 1], "coef": 2.0},
            {"exp": [1, 1], "coef": 3.0}, {"exp": [1, 0, 0], "coef": 1.0}]}"#,
    );
    assert!(e.contains("term 3: exp has 3 entries, nvars is 2"), "{e}");
    let e = Poly::from_json(r#"{"nvars": 1, "terms": [{"exp": [], "coef": 1.0}]}"#).unwrap_err();
    assert!(
        matches!(&e, PolyError::Json(m) if m.contains("term 0: exp has 0 entries, nvars is 1")),
        "{e}"
    );
}

#[test]
fn unknown_and_missing_fields_name_the_term_or_field() {
    let e = parse_err(
        r#"{"nvars": 1, "terms": [{"exp": [1], "coef": 1.0}, {"exp": [0], "coef": 1.0, "c": 2}]}"#,
    );
    assert!(
        e.contains("term 1") && e.contains("unknown field `c`"),
        "{e}"
    );
    let e = parse_err(r#"{"nvars": 1, "terms": [{"exp": [1], "coef": 1}, {}, {"exp": [2]}]}"#);
    assert!(e.contains("term 1") && e.contains("missing field"), "{e}");
    let e = parse_err(r#"{"nvars": 1, "terms": [{"exp": [1], "coef": 1}, {"exp": [2]}]}"#);
    assert!(
        e.contains("term 1") && e.contains("missing field `coef`"),
        "{e}"
    );
    let e = parse_err(r#"{"nvars": 1, "terms": [], "degree": 3}"#);
    assert!(e.contains("unknown field `degree`"), "{e}");
    let e = parse_err(r#"{"terms": []}"#);
    assert!(e.contains("missing field `nvars`"), "{e}");
    let e = parse_err(r#"{"nvars": 1}"#);
    assert!(e.contains("missing field `terms`"), "{e}");
}

#[test]
fn bad_values_name_the_term() {
    // serde_json rejects NaN/Infinity literals and out-of-range numbers while parsing.
    let e = parse_err(
        r#"{"nvars": 1, "terms": [{"exp": [0], "coef": 1}, {"exp": [1], "coef": 1e999}]}"#,
    );
    assert!(e.contains("term 1"), "{e}");
    let e = parse_err(r#"{"nvars": 1, "terms": [{"exp": [-1], "coef": 1}]}"#);
    assert!(e.contains("term 0"), "{e}");
    let e = parse_err(r#"{"nvars": 1, "terms": [{"exp": [1], "coef": "1.0"}]}"#);
    assert!(e.contains("term 0") && e.contains("invalid type"), "{e}");
    let e = parse_err(r#"{"nvars": 2, "terms": [{"exp": [4294967295, 1], "coef": 1}]}"#);
    assert!(e.contains("term 0: total degree exceeds u32::MAX"), "{e}");
    let e = parse_err(r#"{"nvars": 1, "terms": {"exp": [1], "coef": 1}}"#);
    assert!(e.contains("array of terms"), "{e}");
}

#[test]
fn non_finite_coefficients_are_not_written() {
    let p = Poly::constant(2, 1e308).scale(10.0);
    let e = p.to_json().unwrap_err();
    assert!(
        matches!(&e, PolyError::Json(m) if m.contains("term 0: coef inf is not finite")),
        "{e}"
    );
}

proptest! {
    #![proptest_config(config(128))]

    /// Serialize then deserialize gives back the identical polynomial (bitwise).
    #[test]
    fn round_trip_is_exact(p in poly(3, 6, 20), scale in -300i32..300) {
        let p = p.scale(10f64.powi(scale) / 3.0);
        let back = Poly::from_json(&p.to_json().unwrap()).unwrap();
        prop_assert_eq!(&back, &p);
        let pretty = serde_json::to_string_pretty(&p).unwrap();
        prop_assert_eq!(serde_json::from_str::<Poly>(&pretty).unwrap(), p);
    }
}

/// Regression (fuzz target `hjb_system`): a huge `nvars` was allocated for before the terms
/// were checked against it, aborting the process.
#[test]
fn a_huge_nvars_is_an_arity_error_not_an_allocation() {
    let text = r#"{"nvars": 999000000002, "terms": [{"exp": [0, 1], "coef": 1.0}]}"#;
    let e = serde_json::from_str::<Poly>(text).unwrap_err().to_string();
    assert!(
        e.contains("exp has 2 entries, nvars is 999000000002"),
        "{e}"
    );
}
