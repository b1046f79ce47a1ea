//! The constrained Gauss-Newton NMPC against independent computations: with no active bound
//! its RTI step is the regularised Newton step of the Newton-Raphson NMPC (a second
//! implementation: `(J J^T + mu I)` instead of `(J^T J + mu I)`); the SQP fixed point is a
//! stationary point of the merit by central finite differences of a prediction written here;
//! hard bounds hold exactly; contradictory constraints give `Infeasible`, the fallback input
//! and a reset, and the loop keeps running.

use nalgebra::SVector;
use pamkit_nmpc::{
    AutoJacobian, DiscreteModel, Euler, GenericDynamics, LineSearch, Nmpc, NmpcSettings,
    QpBackendKind, QpMode, QpNmpc, QpSettings, QpStatus, Regularisation, StateBound, Status,
    Target,
};
use pamkit_poly::Scalar;

/// `th'' = -g/l sin th - c th' + u0 + 0.3 u1^2` (as in newton_step.rs).
#[derive(Clone, Debug)]
struct Pendulum;

impl GenericDynamics<2, 2> for Pendulum {
    fn f_generic<T: Scalar>(&self, x: &[T; 2], u: &[T; 2]) -> [T; 2] {
        [
            x[1],
            -(x[0].sin() * 9.81) - x[1] * 0.4 + u[0] + u[1] * u[1] * 0.3,
        ]
    }
}

type Model = Euler<AutoJacobian<Pendulum>>;

fn model() -> Model {
    Euler {
        dynamics: AutoJacobian(Pendulum),
        step_s: 0.05,
    }
}

fn settings(bound: f64) -> NmpcSettings<2, 2> {
    let mut s = NmpcSettings::new([1.0, 0.5], [-bound, -bound], [bound, bound]);
    s.horizon = 10;
    s
}

fn target(end: [f64; 2]) -> Target<'static, 2, 2> {
    Target {
        end_state: SVector::from(end),
        intermediate_states: &[],
        outputs: &[],
        tail_input: SVector::from([0.1, 0.2]),
    }
}

const X0: [f64; 2] = [0.3, -0.2];

#[test]
fn rti_step_without_active_bounds_is_the_regularised_newton_step() {
    let mu = 1e-3;
    let start = SVector::from([0.2, 0.4]);
    let mut newton_settings = settings(1e3);
    newton_settings.regularisation = Regularisation::Fixed {
        relative: 0.0,
        absolute: mu,
    };
    newton_settings.line_search = LineSearch {
        enabled: false,
        ..LineSearch::default()
    };
    let mut newton = Nmpc::new(model(), newton_settings, start).unwrap();
    let qp_settings = QpSettings {
        step_weight: mu,
        ..QpSettings::default()
    };
    for backend in [QpBackendKind::Box, QpBackendKind::Clarabel] {
        let q = QpSettings {
            backend,
            ..qp_settings.clone()
        };
        let mut qp = QpNmpc::new(model(), settings(1e3), q, start).unwrap();
        let x = SVector::from(X0);
        let (u_qp, info) = qp.solve(&x, &target([0.0, 0.0])).unwrap();
        assert_eq!(info.status, Status::IterationLimit, "{info:?}");
        assert_eq!(qp.last_qp().active_bounds, 0);
        let mut fresh = newton.clone();
        let (u_newton, _) = fresh.solve(&x, &target([0.0, 0.0])).unwrap();
        let tol = if backend == QpBackendKind::Box {
            1e-9
        } else {
            1e-5
        };
        assert!(
            (u_qp - u_newton).norm() < tol,
            "{backend:?}: {u_qp} vs {u_newton}"
        );
        for (a, b) in qp.sequence().iter().zip(fresh.sequence()) {
            assert!((a - b).norm() < tol, "{backend:?}: {a} vs {b}");
        }
    }
    newton.reset(start);
}

/// `1/2 ||W (x_H - x_d)||^2 + 1/2 sum ||w_r (u_i - u_{i-1})||^2` by a prediction written here.
fn merit(u: &[f64], previous: [f64; 2], weights: [f64; 2], rate: f64) -> f64 {
    let m = model();
    let mut x = SVector::from(X0);
    let mut before = previous;
    let mut sum = 0.0;
    for k in 0..u.len() / 2 {
        let uk = [u[2 * k], u[2 * k + 1]];
        x = m.next(&x, &SVector::from(uk));
        sum += (rate * (uk[0] - before[0])).powi(2) + (rate * (uk[1] - before[1])).powi(2);
        before = uk;
    }
    0.5 * (sum + (weights[0] * x[0]).powi(2) + (weights[1] * x[1]).powi(2))
}

#[test]
fn sqp_without_active_bounds_reaches_the_unconstrained_gauss_newton_optimum() {
    let start = SVector::from([0.2, 0.4]);
    let rate = 0.3;
    let q = QpSettings {
        mode: QpMode::Sqp {
            iterations: 200,
            tolerance: 1e-6,
        },
        rate_weights: vec![rate, rate],
        ..QpSettings::default()
    };
    let mut qp = QpNmpc::new(model(), settings(1e3), q, start).unwrap();
    let before: Vec<SVector<f64, 2>> = qp.sequence().to_vec();
    let x = SVector::from(X0);
    let (applied, info) = qp.solve(&x, &target([0.0, 0.0])).unwrap();
    assert_eq!(info.status, Status::Converged, "{info:?}");
    assert!(info.final_error < info.initial_error);
    // The solved sequence: the applied input and the shifted rest.
    let mut u = vec![applied[0], applied[1]];
    for v in &qp.sequence()[..9] {
        u.extend_from_slice(&[v[0], v[1]]);
    }
    assert!(before.iter().all(|b| *b == start));
    let h = 1e-6;
    for c in 0..u.len() {
        let (mut up, mut um) = (u.clone(), u.clone());
        up[c] += h;
        um[c] -= h;
        let g = (merit(&up, [0.2, 0.4], [1.0, 0.5], rate)
            - merit(&um, [0.2, 0.4], [1.0, 0.5], rate))
            / (2.0 * h);
        assert!(g.abs() < 1e-7, "d merit / d u[{c}] = {g:e}");
    }
}

#[test]
fn hard_bounds_hold_exactly_where_the_unconstrained_step_would_leave_them() {
    for backend in [QpBackendKind::Box, QpBackendKind::Clarabel] {
        let q = QpSettings {
            backend,
            ..QpSettings::default()
        };
        let mut qp = QpNmpc::new(model(), settings(1.0), q, SVector::zeros()).unwrap();
        let x = SVector::from(X0);
        for _ in 0..20 {
            let (u, info) = qp.solve(&x, &target([1.5, 0.0])).unwrap();
            assert!(!info.status.is_fallback(), "{info:?}");
            assert!(u.iter().all(|v| v.abs() <= 1.0 + 1e-12), "{u}");
        }
        assert!(
            qp.last_qp().active_bounds > 0,
            "{backend:?}: no bound active"
        );
    }
}

#[test]
fn contradictory_constraints_are_infeasible_then_fallback_then_reset() {
    // Terminal equality on an end state far out of reach of the +-1 input box.
    let q = QpSettings {
        backend: QpBackendKind::Clarabel,
        terminal_equalities: vec![0],
        failures_before_reset: 3,
        ..QpSettings::default()
    };
    let start = SVector::from([0.5, -0.5]);
    let mut qp = QpNmpc::new(model(), settings(1.0), q, start).unwrap();
    let x = SVector::from(X0);
    let unreachable = target([40.0, 0.0]);
    for k in 0..7 {
        let expected = qp.sequence()[0];
        let (u, info) = qp.solve(&x, &unreachable).unwrap();
        assert_eq!(info.status, Status::Infeasible, "sample {k}: {info:?}");
        assert!(info.status.is_fallback());
        let report = *qp.last_qp();
        assert_eq!(report.status, QpStatus::PrimalInfeasible);
        assert!(report.certificate_residual < 1e-6, "{report:?}");
        if report.reset {
            // The third failure in a row resets to the (clamped) tail input.
            assert_eq!(k % 3, 2);
            assert_eq!(u, SVector::from([0.1, 0.2]));
        } else {
            assert_eq!(
                u, expected,
                "sample {k}: the fallback is the shifted sequence"
            );
        }
    }
    assert_eq!((qp.fallbacks(), qp.resets()), (7, 2));
    // A reachable target afterwards (where holding the tail input leads): the loop goes on.
    let mut end = x;
    for _ in 0..10 {
        end = model().next(&end, &SVector::from([0.1, 0.2]));
    }
    let (_, info) = qp.solve(&x, &target([end[0], end[1]])).unwrap();
    assert_eq!(info.status, Status::IterationLimit, "{info:?}");
}

#[test]
fn state_bounds_are_met_by_the_linearised_step_and_box_refuses_them() {
    let bounds = vec![StateBound {
        state: 1,
        lower: -0.6,
        upper: 0.6,
    }];
    let q = QpSettings {
        backend: QpBackendKind::Box,
        state_bounds: bounds.clone(),
        ..QpSettings::default()
    };
    let e = QpNmpc::new(model(), settings(5.0), q, SVector::zeros()).unwrap_err();
    assert_eq!(e.field, "backend");
    let q = QpSettings {
        backend: QpBackendKind::Clarabel,
        mode: QpMode::Sqp {
            iterations: 20,
            tolerance: 1e-9,
        },
        state_bounds: bounds,
        ..QpSettings::default()
    };
    let mut qp = QpNmpc::new(model(), settings(5.0), q, SVector::zeros()).unwrap();
    let x = SVector::from([0.0, 0.0]);
    let (_, info) = qp.solve(&x, &target([1.0, 0.0])).unwrap();
    assert!(!info.status.is_fallback(), "{info:?}");
    // After SQP iterations the nonlinear prediction respects the velocity bound (to the
    // linearisation error of the last step).
    let v_max = qp
        .predicted_states()
        .iter()
        .fold(0.0f64, |m, s| m.max(s[1].abs()));
    assert!(v_max <= 0.6 + 1e-6, "velocity {v_max}");
}

#[test]
fn clarabel_time_limit_comes_from_the_budget_and_reports_time_limit() {
    let q = QpSettings {
        backend: QpBackendKind::Clarabel,
        ..QpSettings::default()
    };
    let mut s = settings(1.0);
    // A budget that is over before Clarabel starts: its time limit is what remains (none).
    s.time_limit_s = Some(1e-12);
    let mut qp = QpNmpc::new(model(), s, q, SVector::zeros()).unwrap();
    let (u, info) = qp.solve(&SVector::from(X0), &target([1.5, 0.0])).unwrap();
    assert_eq!(qp.last_qp().status, QpStatus::MaxTime);
    assert_eq!(info.status, Status::TimeLimit);
    // The capped iterate is applied inside the bounds.
    assert!(u.iter().all(|v| v.abs() <= 1.0), "{u}");
}
