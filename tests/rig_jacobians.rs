//! The analytic Jacobians of every rig against forward-mode automatic differentiation
//! (num-dual, relative 1e-8) and central finite differences (relative 1e-5), at states spread
//! over each rig's operating range, including moving states and open valves.

use nalgebra::SVector;
use pamkit::plant::carbonell::{CarbonellParams, CarbonellPma};
use pamkit::plant::high_speed_axis::HighSpeedAxisParams;
use pamkit::plant::ikerlan_arm::IkerlanArmParams;
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit::plant::model::{
    dual_jacobians, finite_difference_jacobians, max_relative_mismatch, ContinuousModel,
};

fn check<const N: usize, const M: usize, R: ContinuousModel<N, M>>(
    name: &str,
    model: &R,
    x: SVector<f64, N>,
    u: SVector<f64, M>,
    d: f64,
) {
    let (a, b) = model.jacobians(&x, &u, d);
    let (ad, bd) = dual_jacobians(model, &x, &u, d);
    let (af, bf) = finite_difference_jacobians(model, &x, &u, d, 1e-6);
    // Floors: entries below these are compared absolutely (they are rounding-level in the
    // units of each row).
    let scale_a = ad.abs().max() * 1e-12;
    let scale_b = bd.abs().max() * 1e-12;
    let ra = max_relative_mismatch(&a, &ad, scale_a);
    let rb = max_relative_mismatch(&b, &bd, scale_b);
    assert!(
        ra < 1e-8,
        "{name} A vs num-dual: {ra:e} at x = {x:?}\n{a}\n{ad}"
    );
    assert!(
        rb < 1e-8,
        "{name} B vs num-dual: {rb:e} at x = {x:?}\n{b}\n{bd}"
    );
    let fa = max_relative_mismatch(&a, &af, ad.abs().max() * 1e-7);
    let fb = max_relative_mismatch(&b, &bf, bd.abs().max() * 1e-7);
    assert!(
        fa < 1e-5,
        "{name} A vs finite differences: {fa:e} at x = {x:?}\n{a}\n{af}"
    );
    assert!(
        fb < 1e-5,
        "{name} B vs finite differences: {fb:e} at x = {x:?}\n{b}\n{bf}"
    );
}

#[test]
fn linear_axis_jacobians() {
    let drive = LinearAxisParams::default().build().unwrap();
    for &(x, v, pl, pr, ul, ur) in &[
        (0.155, 0.0, 4.0e5, 4.0e5, 5.4, 4.6),
        (0.05, 0.3, 2.2e5, 6.1e5, 7.5, 2.0),
        (0.27, -0.4, 5.9e5, 1.6e5, 3.3, 8.1),
        (0.12, 0.05, 3.1e5, 4.4e5, 5.9, 5.1),
    ] {
        check(
            "linear-axis",
            &drive,
            SVector::from([x, v, pl, pr]),
            SVector::from([ul, ur]),
            3.0,
        );
    }
}

#[test]
fn high_speed_axis_jacobians_with_hysteresis_memory() {
    let mut drive = HighSpeedAxisParams::default().build().unwrap();
    // Move the operators away from rest so that some plays hold and some follow.
    for z in [0.0, 0.05, 0.12, 0.09] {
        drive.commit(&SVector::from([z, 0.0, 4.0e5, 4.0e5]));
    }
    for &(z, v, pl, pr, ul, ur) in &[
        (0.095, 0.8, 3.8e5, 4.6e5, 5.6, 4.2),
        (0.2, -1.5, 5.5e5, 2.5e5, 2.2, 7.9),
        (-0.3, 0.4, 2.0e5, 6.0e5, 6.5, 5.5),
    ] {
        check(
            "high-speed-axis",
            &drive,
            SVector::from([z, v, pl, pr]),
            SVector::from([ul, ur]),
            -2.0,
        );
    }
}

#[test]
fn ikerlan_arm_jacobians() {
    for tip in [0.0, 3.0, 6.0] {
        let params = IkerlanArmParams {
            tip_mass_kg: tip,
            ..IkerlanArmParams::default()
        };
        let drive = params.build().unwrap();
        for &(th, w, p1, p2, u1, u2) in &[
            (0.0, 0.0, 4.0e5, 4.0e5, 5.3, 4.7),
            (0.3, 1.2, 5.0e5, 3.0e5, 7.0, 3.0),
            (-0.4, -0.7, 2.5e5, 5.8e5, 4.1, 6.6),
        ] {
            check(
                "ikerlan-arm",
                &drive,
                SVector::from([th, w, p1, p2]),
                SVector::from([u1, u2]),
                0.1,
            );
        }
    }
}

#[test]
fn carbonell_jacobians_in_both_modes_and_the_blend() {
    let model = CarbonellPma::new(CarbonellParams::default()).unwrap();
    for &(x1, x2) in &[
        (0.04, 0.0),
        (0.02, 0.05),
        (0.06, -0.03),
        (0.03, 4e-4),
        (0.05, -8e-4),
    ] {
        check(
            "carbonell-pma",
            &model,
            SVector::from([x1, x2]),
            SVector::from([800.0]),
            0.1,
        );
    }
}
