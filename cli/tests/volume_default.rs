//! The default `linear-axis` muscle volume has seed 001 eq. 2's pressure term, and
//! `pamkit fit volume` recovers the default's coefficients from samples of it (with seeded
//! noise at 0.02 % of the volume), each within three standard errors.

mod common;

use pamkit::plant::datasheet::{
    braid_compliance_per_pa, BRAID_STRAIN_AT_RATED, DMSP_MAX_CONTRACTION, DMSP_RATED_GAUGE_PA,
};
use pamkit::plant::linear_axis::{LinearAxisParams, LINEAR_AXIS_MUSCLE_LENGTH_M};
use rand::{RngExt, SeedableRng};
use rand_xorshift::XorShiftRng;

#[test]
fn pamkit_fit_volume_recovers_the_default_pressure_dependent_volume() {
    let params = LinearAxisParams::default();
    let volume = &params.muscle.volume_m3;
    // The default's b_1, recomputed from the braid argument at the middle of the stroke.
    let b1 = braid_compliance_per_pa(
        DMSP_MAX_CONTRACTION,
        0.5 * params.max_contraction_m / LINEAR_AXIS_MUSCLE_LENGTH_M,
        BRAID_STRAIN_AT_RATED,
        DMSP_RATED_GAUGE_PA,
    );
    assert!((b1 - 7.65e-8).abs() < 0.05e-8, "{b1}");
    // The coefficients the fit must find: a_j from the dl-only terms, b_1 = (dl^j p)/(dl^j).
    let mut a = [0.0; 4];
    for (e, c) in volume.terms() {
        if e[1] == 0 {
            a[e[0] as usize] = c;
        }
    }
    for (e, c) in volume.terms() {
        if e[1] == 1 {
            let ratio = c / a[e[0] as usize];
            assert!(
                (ratio - b1).abs() < 1e-12 * b1,
                "term {e:?}: {ratio} vs {b1}"
            );
        }
    }
    let mut rng = XorShiftRng::seed_from_u64(11);
    let mut text = String::from("dl_m,p_bar,volume_m3\n");
    let v_rest: f64 = volume.eval(&[0.0, 0.0]);
    for i in 0..32 {
        for k in 0..13 {
            let dl = 0.01 * i as f64;
            let p_gauge = 50_000.0 * k as f64;
            let v: f64 = volume.eval(&[dl, p_gauge]);
            let noise = 2e-4 * v_rest * (rng.random::<f64>() - 0.5) * 12f64.sqrt();
            text.push_str(&format!("{dl},{},{}\n", (p_gauge + 1e5) * 1e-5, v + noise));
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let o = common::fit_text(dir.path(), "volume", "volume.csv", &text);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("r.json")).unwrap()).unwrap();
    let truth = [a[0], a[1], a[2], a[3], b1];
    for (j, t) in truth.iter().enumerate() {
        let got = report["coefficients"][j].as_f64().unwrap();
        let se = report["std_errors"][j].as_f64().unwrap();
        assert!(
            (got - t).abs() <= 3.0 * se && se < 0.05 * t.abs(),
            "{}: {got} vs {t} (se {se})",
            report["coefficient_names"][j]
        );
    }
}
