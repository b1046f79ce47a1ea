//! Settings files reject unknown fields at every level, including inside the tagged
//! regularisation (a typo must not silently fall back to a default).

use pamkit_nmpc::NmpcSettings;

#[test]
fn unknown_fields_are_rejected_inside_tagged_enums() {
    let s = NmpcSettings::<2, 2>::new([1.0, 1.0], [0.0, 0.0], [1.0, 1.0]);
    let text = serde_json::to_string(&s).unwrap();
    assert_eq!(
        serde_json::from_str::<NmpcSettings<2, 2>>(&text).unwrap(),
        s
    );
    let typo = text.replacen("\"relative\"", "\"relativ\"", 1);
    assert_ne!(typo, text);
    let e = serde_json::from_str::<NmpcSettings<2, 2>>(&typo).unwrap_err();
    assert!(e.to_string().contains("unknown field `relativ`"), "{e}");
}
