//! Seed 000's tracking controllers on the single muscle, checked against the theorems they
//! come with: the backstepping Lyapunov function decreases outside its ultimate bound
//! (Theorem 1), the sliding surface is reached within Theorem 2's time, every Riccati
//! solution of the gain schedule solves its equation (eq. 25) and stabilises, and the
//! comparison of section 6 comes out as the seed describes it.

use nalgebra::DMatrix;
use pamkit::cascade::closed_loop::{run_closed_loop, ClosedLoopRun, Controller};
use pamkit::cascade::compare::{run_comparison, Metrics};
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::control::backstepping::{Backstepping, BacksteppingGains};
use pamkit::control::gain_scheduled_lqr::{GainScheduleSettings, GainScheduledLqr};
use pamkit::control::pma_bounds::PmaBounds;
use pamkit::control::sliding_mode::{SlidingMode, SlidingModeGains};
use pamkit::plant::carbonell::{CarbonellParams, CarbonellPma};
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::model::ContinuousModel;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::{RigName, RigParams};
use pamkit_flatness::{Jet, JET_LEN};

const DT: f64 = 1e-3;

fn options(duration_s: f64) -> SimOptions {
    SimOptions {
        duration_s,
        sample_time_s: DT,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: 1,
        },
    }
}

fn params() -> (RigParams, CarbonellParams) {
    let p = CarbonellParams::default();
    (RigParams::CarbonellPma(p.clone()), p)
}

fn run(c: &mut dyn Controller, name: ScenarioName, duration_s: f64) -> ClosedLoopRun {
    let (rig, _) = params();
    run_closed_loop(
        &rig,
        &Scenario::builtin(name),
        c,
        &options(duration_s),
        &mut |_, _| {},
    )
    .unwrap()
}

/// Per logged sample: time, reference jet, state `(x1, x2)`, input, disturbance.
fn samples(run: &ClosedLoopRun) -> Vec<(f64, Jet, [f64; 2], f64, f64)> {
    let reference = Scenario::builtin(ScenarioName::Seed000).reference;
    (0..run.log.rows())
        .map(|k| {
            let r = run.log.row(k);
            let mut y = [[0.0; JET_LEN]; 1];
            reference.sample_si(r[0], &mut y);
            (r[0], y[0], [r[1], r[2]], r[3], r[4])
        })
        .collect()
}

#[test]
fn backstepping_lyapunov_function_decreases_outside_the_ultimate_bound() {
    // Seed000's sine from 40 mm above it (twice the seed's offset), so that the run
    // spends a while outside the bound; sampled at 0.1 ms, as Theorem 1 is a continuous-time
    // result (at 1 ms the high-gain law diverges from this offset: its robust term's rate
    // gamma x2^2 / M exceeds 1 / t_s in the transient).
    let p = CarbonellParams {
        initial_contraction_m: 0.08,
        ..CarbonellParams::default()
    };
    let plant = CarbonellPma::new(p.clone()).unwrap();
    let scenario = Scenario {
        name: "far-start".into(),
        initial_state: None,
        ..Scenario::builtin(ScenarioName::Seed000)
    };
    for gains in [
        BacksteppingGains::default(),
        BacksteppingGains {
            k1: 40.0,
            k2: 800.0,
            gamma: 2e4,
        },
    ] {
        let mut c = Backstepping::new("b", gains, PmaBounds::of(&p)).unwrap();
        let (bound, c0) = (c.ultimate_bound(), c.remainder());
        let log = run_closed_loop(
            &RigParams::CarbonellPma(p.clone()),
            &scenario,
            &mut c,
            &SimOptions {
                sample_time_s: 1e-4,
                ..options(2.0)
            },
            &mut |_, _| {},
        )
        .unwrap();
        let (mut outside, mut last_v) = (0, f64::INFINITY);
        for (_, r, x, u, d) in samples(&log) {
            let v = c.lyapunov(&r, &x);
            // V' along the plant's own vector field (not the controller's bound): z1' = x2 -
            // x1d', z2' = x2' + k1 (x2 - x1d') - x1d''.
            let a = plant.rhs::<f64>(&x, &[u], d)[1];
            let (z1, z2) = (x[0] - r[0], x[1] + gains.k1 * (x[0] - r[0]) - r[1]);
            let v_dot = z1 * (x[1] - r[1]) + z2 * (a + gains.k1 * (x[1] - r[1]) - r[2]);
            // Appendix A's inequality holds at every sample ...
            let dissipation = gains.k1 * z1 * z1 + 0.25 * gains.k2 * z2 * z2;
            assert!(
                v_dot <= -dissipation + c0 + 1e-12,
                "{v_dot} > {c0} - {dissipation}"
            );
            // ... so V falls wherever it is above the ultimate bound.
            if v > bound {
                outside += 1;
                assert!(v_dot < 0.0, "V = {v} > {bound} but V' = {v_dot}");
            }
            last_v = v;
        }
        assert!(outside >= 5, "{outside} samples outside");
        assert!(last_v < bound, "V(2 s) = {last_v} >= {bound}");
    }
    // The bound shrinks with the gains (Theorem 1).
    let small = Backstepping::new("b", BacksteppingGains::default(), PmaBounds::of(&p)).unwrap();
    let large = Backstepping::new(
        "b",
        BacksteppingGains {
            k1: 40.0,
            k2: 800.0,
            gamma: 4e4,
        },
        PmaBounds::of(&p),
    )
    .unwrap();
    assert!(large.ultimate_bound() < 0.3 * small.ultimate_bound());
}

#[test]
fn sliding_surface_is_reached_within_the_theorem_2_time_and_kept() {
    let (_, p) = params();
    for gains in [
        SlidingModeGains::SIGN,
        SlidingModeGains {
            b: 3.0,
            ..SlidingModeGains::SIGN
        },
    ] {
        let mut c = SlidingMode::new("s", gains, PmaBounds::of(&p)).unwrap();
        let log = run(&mut c, ScenarioName::Seed000, 1.5);
        let s = samples(&log);
        let z2_0 = c.surface(&s[0].1, &s[0].2);
        let t_r = c.reaching_time_bound(z2_0);
        assert!(t_r > 0.05 && t_r < 1.0, "t_r = {t_r}");
        // Sampled, the surface is reached up to the per-sample jump of the switched input,
        // at most 2 rho t_s / M.
        let band = |x: &[f64; 2]| 2.0 * c.switching_gain(x) * DT / p.mass_kg;
        let reached = s
            .iter()
            .position(|(_, r, x, _, _)| c.surface(r, x).abs() <= band(x))
            .expect("the surface is reached");
        let t_reached = s[reached].0;
        assert!(t_reached <= t_r + DT, "reached at {t_reached} > {t_r}");
        // Before, |z2| falls at least at rate b (V2' <= -b |z2|, eq. B.2), up to one sample.
        for (t, r, x, _, _) in &s[..reached] {
            let bound = z2_0.abs() - gains.b * (t - DT).max(0.0);
            assert!(c.surface(r, x).abs() <= bound + 1e-12, "t = {t}");
        }
        for (t, r, x, _, _) in &s[reached..] {
            assert!(c.surface(r, x).abs() <= band(x), "left the surface at {t}");
        }
    }
}

#[test]
fn every_riccati_solution_of_the_schedule_solves_eq_25_and_stabilises() {
    let (_, p) = params();
    let settings = GainScheduleSettings::default();
    let lqr = GainScheduledLqr::new(&settings, &PmaBounds::of(&p)).unwrap();
    let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
        settings.position_scale_m.powi(-2),
        settings.velocity_scale_mps.powi(-2),
        settings.integral_scale_ms.powi(-2),
    ]));
    let r_inv = settings.input_scale_n.powi(2);
    assert_eq!(lqr.points().len(), settings.points);
    for point in lqr.points() {
        let (a, b, pm) = (&point.a, &point.b, &point.care.p);
        let residual = a.transpose() * pm + pm * a - pm * b * b.transpose() * pm * r_inv + &q;
        let relative = residual.norm() / q.norm();
        assert!(relative < 1e-10, "x1d0 = {}: {relative}", point.x1d0_m);
        let k = b.transpose() * pm * r_inv;
        assert!((&k - &point.care.k).norm() <= 1e-9 * k.norm());
        let closed = a - b * &k;
        let eig = closed.complex_eigenvalues();
        assert!(eig.iter().all(|l| l.re < 0.0), "{eig}");
        // The schedule passes through its points.
        let (u0, gains) = lqr.scheduled(point.x1d0_m);
        assert!((u0 - point.u0_n).abs() <= 1e-9 * u0.abs());
        assert!((gains[0] - k[(0, 0)]).abs() <= 1e-9 * k[(0, 0)].abs());
    }
    // The linearisation is the plant's Jacobian at rest, averaged over the two modes.
    let plant = CarbonellPma::new(p.clone()).unwrap();
    let point = &lqr.points()[4];
    let x = nalgebra::SVector::<f64, 2>::from([point.x1d0_m, 0.0]);
    let (ja, _) = plant.jacobians(&x, &nalgebra::SVector::from([point.u0_n]), 0.0);
    assert!((ja[(1, 0)] - point.a[(1, 0)]).abs() < 1e-9 * ja[(1, 0)].abs());
}

fn row<'a>(rows: &'a [pamkit::cascade::compare::Row], name: &str) -> &'a Metrics {
    &rows.iter().find(|r| r.controller == name).unwrap().metrics
}

#[test]
fn the_seed_000_comparison_comes_out_as_section_6_describes() {
    let (rig, _) = params();
    let fast = Scenario::builtin(ScenarioName::Seed000);
    let slow = Scenario::builtin(ScenarioName::Seed000Slow);
    assert_eq!(fast.rig, RigName::CarbonellPma);
    let (fast, _) = run_comparison(&rig, &fast, &options(20.0)).unwrap();
    let (slow, _) = run_comparison(&rig, &slow, &options(40.0)).unwrap();
    let smc = row(&fast.rows, "sliding-mode");
    // Sliding mode tracks best ...
    for r in &fast.rows {
        assert!(
            smc.tracking_rms <= r.metrics.tracking_rms,
            "{}",
            r.controller
        );
    }
    // ... but chatters: an order of magnitude more input variation than any smooth law.
    for name in ["backstepping", "sliding-mode-sat", "gain-scheduling"] {
        let m = row(&fast.rows, name);
        assert!(smc.control_total_variation > 10.0 * m.control_total_variation);
    }
    // Backstepping leaves a persistent error that shrinks with the gains.
    let (b, bh) = (
        row(&fast.rows, "backstepping"),
        row(&fast.rows, "backstepping-high-gain"),
    );
    assert!(b.steady_state_abs > 0.2 * b.tracking_max_abs);
    assert!(bh.tracking_max_abs < 0.5 * b.tracking_max_abs);
    // Gain scheduling gains more than any other law from the slower reference.
    let gain = |name: &str| row(&fast.rows, name).tracking_rms / row(&slow.rows, name).tracking_rms;
    for name in ["backstepping", "sliding-mode-sat"] {
        assert!(gain("gain-scheduling") > 1.5 * gain(name), "{name}");
    }
}
