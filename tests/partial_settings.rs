//! Settings that name only what they change: for every settings type read from a user's file
//! or dict, a file naming one field gives that field and the documented default for every
//! other one (compared field by field, as JSON values, with the type's `Default` or the rig's
//! defaults), and an unknown field is an error naming it.

use pamkit::api::partial_settings::overlay;
use pamkit::cascade::cascade_settings::CascadeSettings;
use pamkit::control::linear_axis_nmpc::outer_loop_settings;
use pamkit::control::pressure_loop::PressureLoopSettings;
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit_nmpc::{ClarabelTuning, LineSearch, NmpcSettings, QpSettings};
use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::{json, Value};

/// `read` of `{field: value}` has `value` in `field` and `defaults`' value in every other
/// field; `value` differs from the default (else the check could not fail); an unknown field
/// is refused by name.
fn check<T: Serialize + std::fmt::Debug>(
    defaults: &T,
    field: &str,
    value: Value,
    read: &dyn Fn(Value) -> Result<T, String>,
) {
    let defaults = serde_json::to_value(defaults).unwrap();
    assert_ne!(
        defaults[field], value,
        "{field}: pick a value that is not the default"
    );
    let got = serde_json::to_value(read(json!({ field: value.clone() })).unwrap()).unwrap();
    let (want, got) = (defaults.as_object().unwrap(), got.as_object().unwrap());
    assert_eq!(
        want.keys().collect::<Vec<_>>(),
        got.keys().collect::<Vec<_>>()
    );
    for (k, v) in want {
        let expected = if k == field { &value } else { v };
        assert_eq!(&got[k], expected, "field {k}");
    }
    let e = read(json!({ "not_a_field": 1 })).unwrap_err();
    assert!(e.contains("unknown field `not_a_field`"), "{e}");
}

/// The type read directly (its `#[serde(default)]`), from the JSON text as a file holds it.
fn direct<T: DeserializeOwned>(v: Value) -> Result<T, String> {
    serde_json::from_str(&v.to_string()).map_err(|e| e.to_string())
}

fn check_default<T: Serialize + DeserializeOwned + Default + std::fmt::Debug>(
    field: &str,
    value: Value,
) {
    check(&T::default(), field, value, &direct::<T>);
}

#[test]
fn qp_settings_and_their_clarabel_tuning_may_be_partial() {
    check_default::<QpSettings>("step_weight", json!(0.5));
    check_default::<QpSettings>("backend", json!("riccati"));
    check_default::<ClarabelTuning>("max_iter", json!(77));
    // Nested: a partial `clarabel` inside a partial QP file.
    let q: QpSettings = direct(json!({"clarabel": {"lift": false}})).unwrap();
    let want = QpSettings {
        clarabel: ClarabelTuning {
            lift: false,
            ..ClarabelTuning::default()
        },
        ..QpSettings::default()
    };
    assert_eq!(q, want);
    let e = direct::<QpSettings>(json!({"clarabel": {"lfit": false}})).unwrap_err();
    assert!(e.contains("unknown field `lfit`"), "{e}");
}

#[test]
fn pressure_loop_and_cascade_settings_may_be_partial() {
    check_default::<PressureLoopSettings>("degree", json!(1));
    check_default::<PressureLoopSettings>("velocity_mps", json!([-0.2, 0.3]));
    check_default::<CascadeSettings>("horizon", json!(20));
    check_default::<CascadeSettings>("observer", json!(false));
    // `null` turns the estimator off; left out it is the default one.
    let c: CascadeSettings = direct(json!({"pressure_estimator_bandwidth_radps": null})).unwrap();
    assert_eq!(c.pressure_estimator_bandwidth_radps, None);
    assert!(CascadeSettings::default()
        .pressure_estimator_bandwidth_radps
        .is_some());
}

#[test]
fn nmpc_settings_are_laid_over_the_rig_defaults() {
    let defaults = outer_loop_settings(&LinearAxisParams::default(), 15);
    let read = |v: Value| overlay(&defaults, v).map_err(|e| e.to_string());
    check(&defaults, "horizon", json!(20), &read);
    check(&defaults, "iterations", json!(3), &read);
    check(&defaults, "state_weights", json!([1.0, 2.0]), &read);
    // The nested line search is partial too, with LineSearch's defaults.
    let s: NmpcSettings<2, 2> = read(json!({"line_search": {"enabled": false}})).unwrap();
    assert_eq!(
        s.line_search,
        LineSearch {
            enabled: false,
            ..LineSearch::default()
        }
    );
    check_default::<LineSearch>("max_backtracks", json!(2));
    // Validation still runs after the overlay.
    let s: NmpcSettings<2, 2> = read(json!({"horizon": 0})).unwrap();
    assert_eq!(s.validate().unwrap_err().field, "horizon");
    // Not an object: serde's own message.
    assert!(read(json!(3)).unwrap_err().contains("invalid type"));
}
