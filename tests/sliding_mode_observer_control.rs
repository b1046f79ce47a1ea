//! Seed 002's sliding-mode controller with observer (section IV.C, appendix): eq. 7 against the
//! printed gains, the closed-loop poles against their closed forms, and the ramps on the
//! arm's linear models (it works on the nominal G3N it was designed on, not on G0 and G6).

use nalgebra::{Complex, Matrix4, RowVector4, Vector3};
use pamkit::cascade::compare::Metrics;
use pamkit::cascade::scenario::ScenarioName;
use pamkit::control::sliding_mode_observer::SlidingModeObserverDesign;

mod common;

use common::arm_run::arm_run;
const PRINTED_L: [f64; 4] = [0.0, -23.5624, 93.5496, -672.7956];

fn sorted(mut v: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
    v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    v
}

/// The roots of `s^2 + b s + c` (complex or real), ascending real part.
fn quadratic_roots(b: f64, c: f64) -> Vec<Complex<f64>> {
    let disc = Complex::new(b * b - 4.0 * c, 0.0).sqrt();
    sorted(vec![(-b - disc) / 2.0, (-b + disc) / 2.0])
}

#[test]
fn eq7_with_phi_minus_20_gives_the_printed_gains_but_for_one_sign() {
    let (l, l_r, l_rdot) = SlidingModeObserverDesign::SEED.gains();
    let expected = [PRINTED_L[0], PRINTED_L[1], -PRINTED_L[2], PRINTED_L[3]];
    for (a, b) in l.iter().zip(expected) {
        assert!((a - b).abs() < 1e-4, "{l} vs {expected:?}");
    }
    // The printed S_r is rounded: -phi * 33.64 / 2350 = 0.28630, -phi * 0.0143 = 0.2860.
    assert!((l_r - 0.2863).abs() < 5e-4, "{l_r}");
    assert!((l_rdot - 0.0143).abs() < 1e-9, "{l_rdot}");
    // The printed phi = -0.2 matches neither L nor L_r.
    let printed_phi = SlidingModeObserverDesign {
        phi: -0.2,
        ..SlidingModeObserverDesign::SEED
    };
    let (l, l_r, _) = printed_phi.gains();
    assert!((l[1] - PRINTED_L[1]).abs() > 19.0 && (l_r - 0.2863).abs() > 0.28);
}

#[test]
fn state_feedback_places_the_surface_and_reaching_poles() {
    let d = SlidingModeObserverDesign::SEED;
    let (l, _, _) = d.gains();
    let a = d.a();
    // A~ = [0 -C; 0 A] on (x_r, x), B~ = (0, 1, 0, 0).
    let mut at = Matrix4::zeros();
    for j in 0..3 {
        at[(0, j + 1)] = -d.c[j];
        for i in 0..3 {
            at[(i + 1, j + 1)] = a[(i, j)];
        }
    }
    let bt = nalgebra::Vector4::new(0.0, 1.0, 0.0, 0.0);
    let poles = sorted(
        (at + bt * l)
            .complex_eigenvalues()
            .iter()
            .copied()
            .collect(),
    );
    // On the surface S x~ = 0 with S = (0, -1, -9.28, -33.64): xi'' + 9.28 xi' + 33.64 xi = 0;
    // off it s' = phi s; x_r is not fed back (S and L weigh it by 0): a pole at 0.
    let mut expected = quadratic_roots(9.28, 33.64);
    expected.push(Complex::new(d.phi, 0.0));
    expected.push(Complex::new(0.0, 0.0));
    let expected = sorted(expected);
    for (p, q) in poles.iter().zip(&expected) {
        assert!((p - q).norm() < 1e-6, "{poles:?} vs {expected:?}");
    }
    // With the printed third entry the surface poles move close to the axis.
    let printed = RowVector4::from_row_slice(&PRINTED_L);
    let worst = (at + bt * printed)
        .complex_eigenvalues()
        .iter()
        .filter(|p| p.im.abs() > 1.0)
        .map(|p| p.re)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(worst > -0.2 && worst < 0.0, "{worst}");
}

#[test]
fn the_printed_observer_gain_places_g3ns_zeros_and_not_eq11s_pole() {
    let d = SlidingModeObserverDesign::SEED;
    let c = nalgebra::RowVector3::from_row_slice(&d.c);
    let poles = sorted(
        (d.a() - Vector3::from_row_slice(&d.g) * c)
            .complex_eigenvalues()
            .iter()
            .copied()
            .collect(),
    );
    // G3N's zeros: 0.2134 s^2 + 30.938 s + 175.051 = 0 (seed 002 section III; the appendix's
    // C rounds them).
    let zeros = quadratic_roots(30.938 / 0.2134, 175.051 / 0.2134);
    assert!((poles[0] - zeros[0]).norm() < 0.1, "{poles:?} vs {zeros:?}");
    assert!(
        (poles[1] - zeros[1]).norm() < 0.02,
        "{poles:?} vs {zeros:?}"
    );
    // The output-error pole: eq. 11 with P = 0.025 asks A22s = -1/(2P) = -20; it is -0.10.
    assert!((poles[2].re + 0.10).abs() < 0.01, "{poles:?}");
}

fn run(scenario: ScenarioName) -> (Metrics, f64) {
    let r = arm_run("sliding-mode-observer", scenario);
    (r.metrics, r.span())
}

#[test]
fn it_tracks_on_the_nominal_model_and_not_on_the_empty_or_heavy_arm() {
    for scenario in [ScenarioName::Seed002Ramp10, ScenarioName::Seed002Ramp40Kg3] {
        let (m, span) = run(scenario);
        assert!(m.steady_state_abs < 0.01 * span, "{scenario:?}: {m:?}");
        assert!(m.overshoot_percent.unwrap() < 3.0, "{scenario:?}: {m:?}");
        assert!(
            m.settling_time_s.unwrap().unwrap() < 2.5,
            "{scenario:?}: {m:?}"
        );
    }
    // Without integral action the mismatch of G0 and G6 is not rejected.
    for scenario in [
        ScenarioName::Seed002Ramp40Kg0,
        ScenarioName::Seed002Ramp40Kg6,
    ] {
        let (m, span) = run(scenario);
        assert!(m.steady_state_abs > 0.3 * span, "{scenario:?}: {m:?}");
        assert_eq!(m.settling_time_s, Some(None), "{scenario:?}");
    }
}
