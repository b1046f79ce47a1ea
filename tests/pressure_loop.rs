//! The inner pressure-loop problem of the linear axis (seed 001 eq. 13-15) against the rig's
//! pressure dynamics, its LQ part against the scalar Riccati closed form, and the table
//! against direct synthesis.

use pamkit::control::pressure_loop::{
    PressureLoop, PressureLoopSettings, PressureLoopTable, BAR_PA,
};
use pamkit::plant::datasheet::dmsp20_muscle;
use pamkit::plant::linear_axis::{LinearAxisParams, LINEAR_AXIS_MUSCLE_LENGTH_M};
use pamkit::plant::pressure::pressure_rate;
use pamkit_hjb::{residual_check, synthesise};
use pamkit_poly::Poly;

/// The default rig with the ideal braid's volume (no pressure term).
fn rigid_braid() -> LinearAxisParams {
    LinearAxisParams {
        muscle: dmsp20_muscle(LINEAR_AXIS_MUSCLE_LENGTH_M).unwrap(),
        ..LinearAxisParams::default()
    }
}

/// The ideal braid's volume made pressure-dependent, `V(dl) (1 + β p_gauge)`, β = 2 % per bar
/// (a test input, larger than the default's 0.76 %): seed 001 eq. 2 has a volume affine in
/// pressure, which makes eq. 13 rational in `p`.
fn setup() -> (LinearAxisParams, PressureLoop) {
    let mut params = rigid_braid();
    let swell = &Poly::constant(2, 1.0) + &Poly::variable(2, 1).scale(0.02 / BAR_PA);
    params.muscle.volume_m3 = &params.muscle.volume_m3 * &swell;
    let pl = PressureLoop::new(&params, PressureLoopSettings::default()).unwrap();
    (params, pl)
}

#[test]
fn an_ideal_braid_has_a_linear_pressure_loop() {
    // The ideal braided volume does not depend on pressure: eq. 13 is affine in p and u, so
    // the series stops at degree 1 (terms of degree 2 and 3 vanish to rounding).
    let pl = PressureLoop::new(&rigid_braid(), PressureLoopSettings::default()).unwrap();
    let law = synthesise(&pl.problem(0.1, 0.1).unwrap(), 3).unwrap().law;
    let c1 = law.feedback[0].coefficient(&[1]).abs();
    for j in [2u32, 3] {
        assert!(law.feedback[0].coefficient(&[j]).abs() < 1e-12 * c1);
    }
}

#[test]
fn default_rig_law_bends_as_the_scalar_hjb_closed_form_says() {
    // The default volume has seed 001 eq. 2's pressure term, so the law has a degree-2 term.
    // For xi' = f(xi) + g(xi) nu, J = 1/2 int (q xi^2 + nu^2), the HJB equation has the closed
    // form nu = -(f + xi sqrt((f / xi)^2 + q g^2)) / g; its second derivative at 0 by central
    // differences is twice the Lukes series' degree-2 coefficient (an independent algorithm).
    let pl = PressureLoop::new(
        &LinearAxisParams::default(),
        PressureLoopSettings::default(),
    )
    .unwrap();
    for (x_s, v_s) in [(0.1, 0.1), (0.2, -0.3), (0.155, 0.0)] {
        let sys = pl.problem(x_s, v_s).unwrap();
        let law = synthesise(&sys, 3).unwrap().law;
        let q = sys.q()[(0, 0)];
        let rate = &sys.dynamics()[0];
        let nu = |xi: f64| {
            let f = rate.eval(&[xi, 0.0]);
            let g = rate.eval(&[xi, 1.0]) - f;
            -(f + xi * ((f / xi).powi(2) + q * g * g).sqrt()) / g
        };
        let h = 1e-2;
        // nu(0) = 0: the origin is an equilibrium of the scaled problem.
        let second = (nu(h) + nu(-h)) / (h * h);
        let c1 = law.feedback[0].coefficient(&[1]);
        let c2 = law.feedback[0].coefficient(&[2]);
        assert!(
            (0.5 * second - c2).abs() < 1e-3 * c2.abs() + 1e-9 * c1.abs(),
            "({x_s}, {v_s}): closed form {} vs series {c2}",
            0.5 * second
        );
        // Away from rest the drift bends the law, by little: |c2| at most 1e-4 |c1|.
        assert!(c2.abs() < 1e-4 * c1.abs(), "{c2} vs {c1}");
        if v_s != 0.0 {
            assert!(c2.abs() > 1e-9 * c1.abs(), "no degree-2 term: {c2}");
        }
    }
}

#[test]
fn taylor_model_matches_the_rig_pressure_dynamics_to_sixth_order() {
    let (params, pl) = setup();
    let drive = params.build().unwrap();
    let (x_s, v_s) = (0.1, 0.1);
    let sys = pl.problem(x_s, v_s).unwrap();
    let f = &sys.dynamics()[0];
    let p0 = 4.0 * BAR_PA;
    let rt = drive.gas.rt();
    let exact = |xi: f64, nu: f64, hold_w: f64| {
        let mdot = (hold_w + nu * pl.input_scale_w()) / rt;
        pressure_rate(
            &drive.gas,
            &drive.muscle,
            1.0,
            x_s,
            v_s,
            p0 + xi * BAR_PA,
            mdot,
        ) / BAR_PA
    };
    // The holding input u0 makes p0 an equilibrium of the rig model: find it from the rig.
    let a: f64 = pressure_rate(&drive.gas, &drive.muscle, 1.0, x_s, v_s, p0, 0.0);
    let b: f64 = pressure_rate(&drive.gas, &drive.muscle, 1.0, x_s, v_s, p0, 1.0 / rt) - a;
    let hold = -a / b;
    assert!(exact(0.0, 0.0, hold).abs() < 1e-9);
    // Truncation to total degree 5: the drift (ν = 0) is exact to O(ξ^6), the input gain
    // (the coefficient of ν, degree 1 in ν) to O(ξ^5).
    let drift_err = |xi: f64| (f.eval(&[xi, 0.0]) - exact(xi, 0.0, hold)).abs();
    let (e1, e2) = (drift_err(0.4), drift_err(0.2));
    assert!(e1 > 0.0 && (e1 / e2).log2() > 5.5, "{e1} {e2}");
    let gain_err = |xi: f64| {
        let model = f.eval(&[xi, 1.0]) - f.eval(&[xi, 0.0]);
        (model - (exact(xi, 1.0, hold) - exact(xi, 0.0, hold))).abs()
    };
    let (e1, e2) = (gain_err(0.4), gain_err(0.2));
    assert!(e1 > 0.0 && (e1 / e2).log2() > 4.5, "{e1} {e2}");
}

#[test]
fn linear_part_is_the_scalar_riccati_closed_form() {
    let (_, pl) = setup();
    let sys = pl.problem(0.2, -0.3).unwrap();
    let (a, b) = sys.linearisation();
    let (a, b, q) = (a[(0, 0)], b[(0, 0)], sys.q()[(0, 0)]);
    // ξ' = a ξ + b ν, J = 1/2 ∫ q ξ² + ν²: P = (a + sqrt(a² + b² q)) / b², K = b P.
    let p = (a + (a * a + b * b * q).sqrt()) / (b * b);
    let law = synthesise(&sys, 3).unwrap().law;
    assert!((law.value.coefficient(&[2]) - 0.5 * p).abs() < 1e-10 * p);
    assert!((law.feedback[0].coefficient(&[1]) + b * p).abs() < 1e-10 * b * p);
    let check = residual_check(&sys, &law, &[0.2, 0.1], 2, 1);
    assert!(check.observed_order > 4.5, "{check:?}");
}

#[test]
fn table_nodes_reproduce_direct_synthesis_and_json_round_trips() {
    let (_, pl) = setup();
    let t = pl.synthesise_table([5, 3], &|| {}).unwrap();
    let x_s = t.table.axes[0].value(2);
    let v = t.table.axes[1].value(2);
    let law = synthesise(&pl.problem(x_s, v).unwrap(), 3).unwrap().law;
    let p = 4.7 * BAR_PA;
    let want = law.feedback[0].eval(&[0.7]) * pl.input_scale_w();
    assert!((t.feedback_w(x_s, v, p) - want).abs() < 1e-9 * want.abs());
    assert!(want < 0.0, "pressure above p0 must be vented: {want}");
    let back = PressureLoopTable::from_json(&t.table.to_json().unwrap()).unwrap();
    assert_eq!(back.table, t.table);
    assert_eq!(back.meta, t.meta);
}

#[test]
fn bad_settings_name_the_field() {
    let params = LinearAxisParams::default();
    let s = PressureLoopSettings {
        taylor_degree: 2,
        ..Default::default()
    };
    let e = PressureLoop::new(&params, s).unwrap_err().to_string();
    assert!(e.contains("taylor_degree"), "{e}");
    let s = PressureLoopSettings {
        velocity_mps: [0.1, -0.1],
        ..Default::default()
    };
    let e = PressureLoop::new(&params, s).unwrap_err().to_string();
    assert!(e.contains("velocity_mps"), "{e}");
}
