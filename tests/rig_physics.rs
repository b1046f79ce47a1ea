//! Physical facts every rig must honour, checked against closed forms and the source tables:
//! static equilibria, the polytropic invariant with closed valves, hysteresis loop width,
//! the documented masses and inertias, and the reachability claim behind the linear axis'
//! default muscle length.

use nalgebra::SVector;
use pamkit::plant::carbonell::{serres_table, CarbonellParams, CarbonellPma};
use pamkit::plant::high_speed_axis::HighSpeedAxisParams;
use pamkit::plant::ikerlan_arm::IkerlanArmParams;
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit::plant::model::ContinuousModel;
use pamkit::plant::simulate::{simulate, Integrator, SimOptions};
use pamkit_poly::Poly;

fn serres(quantity: &str, p_kpa: f64) -> f64 {
    let t = serres_table();
    let r = t
        .iter()
        .find(|r| r.quantity == quantity && r.p_min_kpa <= p_kpa && p_kpa <= r.p_max_kpa)
        .unwrap();
    r.intercept + r.slope * p_kpa
}

#[test]
fn carbonell_rests_where_u_equals_k_of_x_times_x() {
    let model = CarbonellPma::new(CarbonellParams::default()).unwrap();
    for x1 in [0.02, 0.04, 0.06] {
        let u = model.holding_input(x1);
        let f = model.derivative(&SVector::from([x1, 0.0]), &SVector::from([u]), 0.0);
        assert_eq!(f[0], 0.0);
        assert!(f[1].abs() < 1e-9, "acceleration {} at rest", f[1]);
    }
    // Against the source: along Serres' equilibrium K(P) x = F_ce(P), the fitted K(x) must
    // reproduce F_ce within the quadratic fit's error (3.5 %, largest at the kink of Serres'
    // two-piece K(P) at 314 kPa; elsewhere below 2 %).
    for p in [160.0, 250.0, 314.0, 420.0, 540.0] {
        let k = serres("spring_k", p);
        let f_ce = serres("contractile_force_fce", p);
        let x = f_ce / k * 1e-3;
        let u = model.holding_input(x);
        assert!(
            (u - f_ce).abs() < 0.035 * f_ce,
            "P = {p} kPa: K(x) x = {u} N vs F_ce = {f_ce} N"
        );
    }
}

#[test]
fn linear_axis_with_equal_pressures_at_the_centre_has_no_net_force() {
    let params = LinearAxisParams::default();
    let drive = params.build().unwrap();
    let centre = params.max_contraction_m / 2.0;
    for p in [1.5e5, 4.0e5, 6.5e5] {
        let x = SVector::from([centre, 0.0, p, p]);
        let f = drive.derivative(&x, &SVector::from([5.0, 5.0]), 0.0);
        assert_eq!(f[1], 0.0, "net acceleration at the centre with {p} Pa");
        assert_eq!(f[2], 0.0);
        assert_eq!(f[3], 0.0);
        // Off centre the stretched muscle (smaller contraction) pulls harder.
        if p > 2.0e5 {
            let off = SVector::from([centre + 0.03, 0.0, p, p]);
            let off = drive.derivative(&off, &SVector::from([5.0, 5.0]), 0.0);
            assert!(off[1] < 0.0, "{p}: {}", off[1]);
        }
    }
}

#[test]
fn linear_axis_can_hold_the_seed_stroke_ends_at_4_bar_mean_pressure() {
    // The documented reason for the default muscle length: at x = 0.02 m and 0.29 m a mean
    // pressure of 4 bar (absolute) must be able to balance the two muscle forces.
    let params = LinearAxisParams::default();
    let drive = params.build().unwrap();
    for x in [0.02, 0.29] {
        let net = |pl: f64| {
            let s = SVector::from([x, 0.0, pl, 8.0e5 - pl]);
            drive.side_force(0, &s) - drive.side_force(1, &s)
        };
        let (lo, hi) = (1.0e5, 7.0e5);
        assert!(
            net(lo) * net(hi) < 0.0,
            "x = {x}: no balancing pressure split"
        );
    }
}

/// Runs the linear axis with closed valves from an off-centre start and returns the largest
/// relative drift of `p V^n` in each muscle.
fn polytropic_drift(params: &LinearAxisParams) -> f64 {
    let mut drive = params.build().unwrap();
    let n = params.gas.polytropic_exponent;
    let x0 = SVector::from([0.10, 0.0, 3.0e5, 5.0e5]);
    let invariant = |d: &pamkit::plant::drive::AntagonisticDrive, x: &SVector<f64, 4>, i: usize| {
        let dl = d.sides[i].contraction(x[0]);
        x[2 + i] * d.muscle.volume(dl, x[2 + i]).powf(n)
    };
    let reference = [invariant(&drive, &x0, 0), invariant(&drive, &x0, 1)];
    let mut drift: f64 = 0.0;
    let mut moved: f64 = 0.0;
    let options = SimOptions {
        duration_s: 2.0,
        sample_time_s: 1e-3,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: 4,
        },
    };
    simulate(
        &mut drive,
        x0,
        &options,
        |_, u| *u = [5.0, 5.0],
        |_| 0.0,
        |_, _, d, x, _| {
            moved = moved.max((x[0] - 0.10).abs());
            for (i, r) in reference.iter().enumerate() {
                drift = drift.max((invariant(d, x, i) / r - 1.0).abs());
            }
        },
    )
    .unwrap();
    assert!(moved > 0.02, "the carriage must actually move ({moved} m)");
    drift
}

#[test]
fn closed_valves_keep_p_v_to_the_n_constant() {
    let params = LinearAxisParams::default();
    let drift = polytropic_drift(&params);
    assert!(drift < 1e-8, "drift {drift:e}");
    // Also with a pressure-dependent volume (2 % per bar of rubber expansion), where the
    // dV/dp term of eq. 3 matters.
    let mut compliant = params.clone();
    let expansion = Poly::from_terms(2, vec![(vec![0, 0], 1.0), (vec![0, 1], 2e-7)]).unwrap();
    compliant.muscle.volume_m3 = compliant.muscle.volume_m3.mul(&expansion);
    let drift = polytropic_drift(&compliant);
    assert!(drift < 1e-8, "drift with compliant volume {drift:e}");
}

#[test]
fn rk4_error_falls_sixteenfold_when_the_step_halves() {
    let params = LinearAxisParams::default();
    let run = |integrator: Integrator| {
        let mut drive = params.build().unwrap();
        let options = SimOptions {
            duration_s: 0.2,
            sample_time_s: 1e-3,
            integrator,
        };
        let mut last = SVector::zeros();
        simulate(
            &mut drive,
            SVector::from([0.12, 0.0, 4.0e5, 4.0e5]),
            &options,
            |_, u| *u = [5.2, 4.8],
            |_| 0.0,
            |_, _, _, x, _| last = *x,
        )
        .unwrap();
        last
    };
    let reference = run(Integrator::Adaptive(
        pamkit::plant::integrate::AdaptiveSettings {
            rtol: 1e-13,
            atol: 1e-13,
            ..Default::default()
        },
    ));
    let err = |substeps| {
        let x = run(Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps,
        });
        // Position error relative to the reference.
        (x[0] - reference[0]).abs()
    };
    let (e1, e2) = (err(2), err(4));
    let ratio = e1 / e2;
    assert!(
        (14.0..18.0).contains(&ratio),
        "RK4 error ratio {ratio} ({e1:e} / {e2:e})"
    );
}

#[test]
fn high_speed_axis_hysteresis_loop_is_twenty_newtons_wide() {
    // 2 sum w_j r_j = 2 * 500 * (1 + 3 + 6 + 10) mm = 20 N, the documented default.
    let params = HighSpeedAxisParams::default();
    let mut drive = params.build().unwrap();
    let state = |z: f64| SVector::from([z, 0.0, 4.0e5, 4.0e5]);
    let sweep = |drive: &mut pamkit::plant::drive::AntagonisticDrive, from: f64, to: f64| {
        for k in 0..=100 {
            drive.commit(&state(from + (to - from) * k as f64 / 100.0));
        }
    };
    sweep(&mut drive, 0.0, -0.15);
    sweep(&mut drive, -0.15, 0.0);
    let rising = drive.side_force(1, &state(0.0));
    sweep(&mut drive, 0.0, 0.15);
    sweep(&mut drive, 0.15, 0.0);
    let falling = drive.side_force(1, &state(0.0));
    assert!(
        ((falling - rising).abs() - 20.0).abs() < 1e-9,
        "{rising} vs {falling}"
    );
}

#[test]
fn documented_masses_and_inertias() {
    let hs = HighSpeedAxisParams::default();
    let pulley_mass = 2700.0 * std::f64::consts::PI * 0.03f64.powi(2) * 0.02;
    let by_hand = 5.0 + 2.0 * 0.3 / 9.0 + 2.0 * 3.0 * 0.5 * pulley_mass;
    assert!((hs.reduced_mass_kg() - by_hand).abs() < 1e-12);
    let arm = IkerlanArmParams::default();
    let by_hand = 0.987 * (0.205f64.powi(2) + 0.0176f64.powi(2)) + 3.0 * 0.367f64.powi(2);
    assert!((arm.inertia_kgm2() - by_hand).abs() < 1e-12);
    assert_eq!(LinearAxisParams::default().carriage_mass_kg, 30.0);
    assert!((CarbonellParams::default().mass_kg - 4.5359237).abs() < 1e-12);
}

#[test]
fn default_integrator_steps_track_the_adaptive_reference_at_full_valve_opening() {
    // The harshest open-loop case: a full-scale antagonistic step (one valve wide open to
    // supply, the other to exhaust). With the rig's default RK4 steps the pressures must stay
    // within 1 mbar of a tight adaptive Dormand-Prince reference (measured: 1.6e-5 bar for the
    // Ikerlan arm with its 3 steps; a single step per sample misses by 2.9e-3 bar).
    use pamkit::plant::integrate::AdaptiveSettings;
    use pamkit::plant::signal::{InputSource, OpenLoopInput, Waveform};
    use pamkit::plant::{RigName, RigParams};
    for rig in [
        RigName::LinearAxis,
        RigName::HighSpeedAxis,
        RigName::IkerlanArm,
    ] {
        let params = RigParams::default_for(rig);
        let run = |integrator| {
            let mut sim = params.simulator().unwrap();
            let options = SimOptions {
                duration_s: 1.0,
                sample_time_s: 1e-3,
                integrator,
            };
            let excitation = sim.excitation();
            let input = OpenLoopInput {
                nominal: excitation.nominal,
                pattern: excitation.pattern,
                source: InputSource::Generated {
                    waveform: Waveform::Step { at_s: 0.1 },
                    amplitude: 5.0,
                },
            };
            sim.run(&mut |t, u| input.at(t, u), &options, &mut |_, _| {})
                .unwrap()
                .completed()
                .unwrap()
        };
        let substeps = params.simulator().unwrap().default_substeps(1e-3);
        let coarse = run(Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps,
        });
        let reference = run(Integrator::Adaptive(AdaptiveSettings {
            rtol: 1e-10,
            atol: 1e-6,
            ..AdaptiveSettings::default()
        }));
        for column in coarse
            .columns()
            .iter()
            .filter(|c| c.starts_with("p_") && c.ends_with("_bar") && !c.contains("mean"))
        {
            let (a, b) = (
                coarse.column(column).unwrap(),
                reference.column(column).unwrap(),
            );
            let worst = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            let swing = b.iter().fold(f64::MIN, |m, &v| m.max(v))
                - b.iter().fold(f64::MAX, |m, &v| m.min(v));
            assert!(
                worst < 1e-3,
                "{rig:?} {column}: {worst} bar from the reference ({substeps} steps)"
            );
            assert!(
                swing > 1.0,
                "{rig:?} {column}: the step must move the pressure"
            );
        }
    }
}
