//! The Newton step of the NMPC against independent computations: the chain-rule Jacobian
//! against central finite differences of the prediction, the regularised step against
//! `-pinv(J) e` from an SVD, exactness on a linear model, and descent on a nonlinear one.

use nalgebra::{DMatrix, DVector, SVector};
use pamkit_nmpc::{
    AutoJacobian, ContinuousDynamics, DiscreteModel, Euler, GenericDynamics, Heun, LineSearch,
    Nmpc, NmpcSettings, Regularisation, Status, Target,
};
use pamkit_poly::Scalar;

/// A damped pendulum driven by a torque and a second, nonlinear input: `th'' = -g/l sin th -
/// c th' + u0 + 0.3 u1^2`.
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

/// Double integrator `x'' = u0 + 2 u1`: Euler-discretised it is linear.
#[derive(Clone, Debug)]
struct DoubleIntegrator;

impl ContinuousDynamics<2, 2> for DoubleIntegrator {
    fn f(&self, x: &SVector<f64, 2>, u: &SVector<f64, 2>) -> SVector<f64, 2> {
        SVector::from([x[1], u[0] + 2.0 * u[1]])
    }
    fn f_with_jacobians(
        &self,
        x: &SVector<f64, 2>,
        u: &SVector<f64, 2>,
    ) -> (
        SVector<f64, 2>,
        nalgebra::SMatrix<f64, 2, 2>,
        nalgebra::SMatrix<f64, 2, 2>,
    ) {
        (
            self.f(x, u),
            nalgebra::SMatrix::<f64, 2, 2>::new(0.0, 1.0, 0.0, 0.0),
            nalgebra::SMatrix::<f64, 2, 2>::new(0.0, 0.0, 1.0, 2.0),
        )
    }
}

fn settings(horizon: usize) -> NmpcSettings<2, 2> {
    let mut s = NmpcSettings::new([1.0, 0.5], [-1e3, -1e3], [1e3, 1e3]);
    s.horizon = horizon;
    s.line_search = LineSearch {
        enabled: false,
        ..LineSearch::default()
    };
    s.regularisation = Regularisation::Fixed {
        relative: 0.0,
        absolute: 1e-14,
    };
    s
}

fn target(end: [f64; 2]) -> Target<'static, 2, 2> {
    Target {
        end_state: SVector::from(end),
        intermediate_states: &[],
        outputs: &[],
        tail_input: SVector::zeros(),
    }
}

/// End state of the horizon for a flat sequence `u` (input-major: u_0, u_1, ...).
fn end_state<D: DiscreteModel<2, 2>>(
    model: &D,
    x0: &SVector<f64, 2>,
    u: &[f64],
) -> SVector<f64, 2> {
    let mut x = *x0;
    for k in 0..u.len() / 2 {
        x = model.next(&x, &SVector::from([u[2 * k], u[2 * k + 1]]));
    }
    x
}

/// The sequence the solver improved, reconstructed from the applied input and the shifted
/// sequence.
fn improved<D>(nmpc: &Nmpc<2, 2, D>, applied: SVector<f64, 2>) -> Vec<f64>
where
    D: DiscreteModel<2, 2>,
{
    let mut u = vec![applied[0], applied[1]];
    for v in &nmpc.sequence()[..nmpc.sequence().len() - 1] {
        u.extend_from_slice(&[v[0], v[1]]);
    }
    u
}

#[test]
fn chain_rule_jacobian_matches_finite_differences() {
    for heun in [false, true] {
        let dynamics = AutoJacobian(Pendulum);
        let h = 0.01;
        let horizon = 12;
        let x0 = SVector::from([0.3, -0.2]);
        let u0: Vec<f64> = (0..2 * horizon)
            .map(|i| 0.5 * (i as f64 * 0.7).sin())
            .collect();
        let weights = [1.0, 0.5];
        let check = |lin: pamkit_nmpc::Linearisation, model: &dyn Fn(&[f64]) -> SVector<f64, 2>| {
            for c in 0..lin.cols {
                let step = 1e-6;
                let (mut up, mut um) = (u0.clone(), u0.clone());
                up[c] += step;
                um[c] -= step;
                let fd = (model(&up) - model(&um)) / (2.0 * step);
                for r in 0..2 {
                    let analytic = lin.jacobian[r * lin.cols + c];
                    let expected = weights[r] * fd[r];
                    assert!(
                        (analytic - expected).abs() <= 1e-7 * (expected.abs() + 1e-3),
                        "heun = {heun}, row {r}, col {c}: {analytic} vs {expected}"
                    );
                }
            }
        };
        let seq: Vec<SVector<f64, 2>> = (0..horizon)
            .map(|k| SVector::from([u0[2 * k], u0[2 * k + 1]]))
            .collect();
        if heun {
            let model = Heun {
                dynamics,
                step_s: h,
            };
            let mut nmpc = Nmpc::new(model.clone(), settings(horizon), SVector::zeros()).unwrap();
            nmpc.warm_start(&FixedSequence(seq), 0.0, h);
            let lin = nmpc.linearisation(&x0, &target([0.0, 0.0])).unwrap();
            check(lin, &|u| end_state(&model, &x0, u));
        } else {
            let model = Euler {
                dynamics,
                step_s: h,
            };
            let mut nmpc = Nmpc::new(model.clone(), settings(horizon), SVector::zeros()).unwrap();
            nmpc.warm_start(&FixedSequence(seq), 0.0, h);
            let lin = nmpc.linearisation(&x0, &target([0.0, 0.0])).unwrap();
            check(lin, &|u| end_state(&model, &x0, u));
        }
    }
}

/// A fixed sequence as an initial guess.
struct FixedSequence(Vec<SVector<f64, 2>>);

impl pamkit_nmpc::InitialGuess<2> for FixedSequence {
    fn fill(&self, _t: f64, _dt: f64, out: &mut [SVector<f64, 2>]) {
        out.copy_from_slice(&self.0);
    }
}

#[test]
fn unregularised_step_is_minus_pinv_j_times_e() {
    let model = Euler {
        dynamics: AutoJacobian(Pendulum),
        step_s: 0.02,
    };
    let horizon = 10;
    let mut nmpc = Nmpc::new(model, settings(horizon), SVector::from([0.2, 0.4])).unwrap();
    let x0 = SVector::from([0.5, 0.0]);
    let t = target([0.1, 0.0]);
    let lin = nmpc.linearisation(&x0, &t).unwrap();
    let j = DMatrix::from_row_slice(lin.rows, lin.cols, &lin.jacobian);
    let e = DVector::from_column_slice(&lin.error);
    let pinv = j.clone().pseudo_inverse(1e-12).unwrap();
    let expected = -(&pinv * &e);
    let before: Vec<f64> = nmpc.sequence().iter().flat_map(|v| [v[0], v[1]]).collect();
    let (applied, info) = nmpc.solve(&x0, &t).unwrap();
    assert_eq!(info.status, Status::IterationLimit);
    assert_eq!(info.step_width, 1.0);
    let after = improved(&nmpc, applied);
    for c in 0..lin.cols {
        let du = after[c] - before[c];
        assert!(
            (du - expected[c]).abs() <= 1e-8 * expected.norm(),
            "col {c}: {du} vs {}",
            expected[c]
        );
    }
}

#[test]
fn one_step_solves_a_linear_model_with_the_minimum_norm_change() {
    let model = Euler {
        dynamics: DoubleIntegrator,
        step_s: 0.05,
    };
    let horizon = 8;
    let mut nmpc = Nmpc::new(model.clone(), settings(horizon), SVector::from([0.3, -0.1])).unwrap();
    let x0 = SVector::from([1.0, -0.5]);
    let t = target([0.2, 0.1]);
    let before: Vec<f64> = nmpc.sequence().iter().flat_map(|v| [v[0], v[1]]).collect();
    let (applied, info) = nmpc.solve(&x0, &t).unwrap();
    let after = improved(&nmpc, applied);
    // e = 0 after one step, checked by an independent rollout.
    let end = end_state(&model, &x0, &after);
    assert!((end - t.end_state).norm() < 1e-10, "end state {end}");
    assert!(info.final_error < 1e-9);
    // Minimum norm: the change is orthogonal to the null space of the (constant) J, i.e.
    // lies in the row space: du = J^T y for some y. Check by projecting.
    let mut probe = before.clone();
    let cols = probe.len();
    let mut jac = DMatrix::zeros(2, cols);
    for c in 0..cols {
        probe[c] += 1.0;
        let col = end_state(&model, &x0, &probe) - end_state(&model, &x0, &before);
        probe[c] -= 1.0;
        jac.set_column(c, &col);
    }
    let du = DVector::from_iterator(cols, after.iter().zip(&before).map(|(a, b)| a - b));
    let y = (&jac * jac.transpose()).try_inverse().unwrap() * (&jac * &du);
    let row_space_part = jac.transpose() * y;
    assert!(
        (du - row_space_part).norm() < 1e-9,
        "the change has a null-space component"
    );
}

#[test]
fn one_newton_step_reduces_the_error_on_a_nonlinear_model() {
    let model = Heun {
        dynamics: AutoJacobian(Pendulum),
        step_s: 0.02,
    };
    let mut s = settings(20);
    s.line_search = LineSearch::default();
    s.regularisation = Regularisation::default();
    let mut nmpc = Nmpc::new(model, s, SVector::zeros()).unwrap();
    let (_, info) = nmpc
        .solve(&SVector::from([1.2, 0.5]), &target([-0.4, 0.0]))
        .unwrap();
    assert!(
        info.initial_error > 0.5,
        "non-trivial start: {}",
        info.initial_error
    );
    assert!(info.final_error < 0.5 * info.initial_error, "{info:?}");
}

#[test]
fn non_finite_state_or_target_falls_back_to_the_shifted_sequence() {
    let model = Euler {
        dynamics: DoubleIntegrator,
        step_s: 0.05,
    };
    let mut nmpc = Nmpc::new(model, settings(5), SVector::from([0.7, 0.1])).unwrap();
    let (u, info) = nmpc
        .solve(&SVector::from([f64::NAN, 0.0]), &target([0.0, 0.0]))
        .unwrap();
    assert_eq!(info.status, Status::NonFinite);
    assert_eq!(u, SVector::from([0.7, 0.1]));
    let (_, info) = nmpc
        .solve(&SVector::from([0.0, 0.0]), &target([f64::INFINITY, 0.0]))
        .unwrap();
    assert_eq!(info.status, Status::NonFinite);
    assert_eq!(nmpc.fallbacks(), 2);
}

#[test]
fn shift_moves_the_sequence_and_inserts_the_tail_input() {
    let model = Euler {
        dynamics: DoubleIntegrator,
        step_s: 0.05,
    };
    let mut s = settings(4);
    s.iterations = 1;
    let mut nmpc = Nmpc::new(model, s, SVector::zeros()).unwrap();
    let seq: Vec<SVector<f64, 2>> = (0..4)
        .map(|k| SVector::from([k as f64, -(k as f64)]))
        .collect();
    nmpc.warm_start(&FixedSequence(seq.clone()), 0.0, 0.05);
    // A NaN state leaves the sequence untouched but still shifts it.
    let mut t = target([0.0, 0.0]);
    t.tail_input = SVector::from([9.0, 8.0]);
    let (applied, _) = nmpc.solve(&SVector::from([f64::NAN, 0.0]), &t).unwrap();
    assert_eq!(applied, seq[0]);
    assert_eq!(
        nmpc.sequence(),
        &[seq[1], seq[2], seq[3], SVector::from([9.0, 8.0])]
    );
}

#[test]
fn invalid_settings_name_the_field() {
    let model = Euler {
        dynamics: DoubleIntegrator,
        step_s: 0.05,
    };
    let mut s = settings(5);
    s.intermediate_points = vec![7];
    let e = Nmpc::new(model.clone(), s, SVector::zeros()).unwrap_err();
    assert!(e.to_string().contains("intermediate_points[0]"), "{e}");
    let mut s = settings(5);
    s.input_lower = [0.0, 2.0];
    s.input_upper = [1.0, 1.0];
    let e = Nmpc::new(model, s, SVector::zeros()).unwrap_err();
    assert!(e.to_string().contains("input_lower[1]"), "{e}");
}

#[test]
fn intermediate_point_rows_match_finite_differences() {
    let model = Euler {
        dynamics: AutoJacobian(Pendulum),
        step_s: 0.02,
    };
    let horizon = 9;
    let mut s = settings(horizon);
    s.intermediate_points = vec![3, 6];
    let mut nmpc = Nmpc::new(model.clone(), s, SVector::from([0.3, -0.2])).unwrap();
    let x0 = SVector::from([0.4, 0.1]);
    let mids = [SVector::from([0.2, 0.0]), SVector::from([0.1, 0.0])];
    let t = Target {
        end_state: SVector::from([0.0, 0.0]),
        intermediate_states: &mids,
        outputs: &[],
        tail_input: SVector::zeros(),
    };
    let lin = nmpc.linearisation(&x0, &t).unwrap();
    assert_eq!(lin.rows, 6);
    let base: Vec<f64> = nmpc.sequence().iter().flat_map(|v| [v[0], v[1]]).collect();
    let state_at = |u: &[f64], p: usize| end_state(&model, &x0, &u[..2 * p]);
    for (k, &p) in [3usize, 6].iter().enumerate() {
        // Error rows: w (x_p - x_d).
        let e = state_at(&base, p) - mids[k];
        assert!((lin.error[2 + 2 * k] - e[0]).abs() < 1e-14);
        assert!((lin.error[3 + 2 * k] - 0.5 * e[1]).abs() < 1e-14);
        for c in 0..lin.cols {
            let (mut up, mut um) = (base.clone(), base.clone());
            up[c] += 1e-6;
            um[c] -= 1e-6;
            let fd = (state_at(&up, p) - state_at(&um, p)) / 2e-6;
            for r in 0..2 {
                let ours = lin.jacobian[(2 + 2 * k + r) * lin.cols + c];
                let expected = [1.0, 0.5][r] * fd[r];
                assert!(
                    (ours - expected).abs() <= 1e-7 * (expected.abs() + 1e-3),
                    "point {p} row {r} col {c}"
                );
                if c >= 2 * p {
                    assert_eq!(ours, 0.0, "inputs after the point cannot move it");
                }
            }
        }
    }
}

#[test]
fn adaptive_regularisation_shrinks_after_full_steps_and_iterations_converge() {
    let model = Heun {
        dynamics: AutoJacobian(Pendulum),
        step_s: 0.02,
    };
    let mut s = settings(15);
    s.iterations = 8;
    s.line_search = LineSearch::default();
    s.regularisation = Regularisation::Adaptive {
        initial: 1e-2,
        min: 1e-10,
        max: 1.0,
        decrease: 0.1,
        increase: 10.0,
    };
    let mut nmpc = Nmpc::new(model, s, SVector::zeros()).unwrap();
    let x0 = SVector::from([0.8, 0.0]);
    let (_, first) = nmpc.solve(&x0, &target([0.2, 0.0])).unwrap();
    let (_, second) = nmpc.solve(&x0, &target([0.2, 0.0])).unwrap();
    assert!(first.final_error < 1e-6 * first.initial_error, "{first:?}");
    assert!(
        second.regularisation < first.regularisation,
        "{first:?} {second:?}"
    );
}

/// The pendulum, slowed down: every evaluation sleeps 50 us, so one iteration (two
/// predictions over 15 steps) outlasts a 1 ms limit.
#[derive(Clone, Debug)]
struct SlowPendulum;

impl GenericDynamics<2, 2> for SlowPendulum {
    fn f_generic<T: Scalar>(&self, x: &[T; 2], u: &[T; 2]) -> [T; 2] {
        std::thread::sleep(std::time::Duration::from_micros(50));
        Pendulum.f_generic(x, u)
    }
}

#[test]
fn time_limit_stops_the_iterations_with_the_best_iterate() {
    let model = Euler {
        dynamics: AutoJacobian(SlowPendulum),
        step_s: 0.02,
    };
    let mut s = settings(15);
    s.iterations = 1000;
    s.line_search = LineSearch::default();
    s.time_limit_s = Some(1e-3);
    let mut nmpc = Nmpc::new(model, s, SVector::zeros()).unwrap();
    let (u, info) = nmpc
        .solve(&SVector::from([0.8, 0.0]), &target([0.2, 0.0]))
        .unwrap();
    assert_eq!(info.status, Status::TimeLimit, "{info:?}");
    assert_eq!(
        info.iterations, 1,
        "the limit is checked between iterations"
    );
    assert!(info.final_error < info.initial_error);
    assert!(u.iter().all(|v| v.is_finite()));
}

#[test]
fn a_non_finite_tail_input_never_enters_the_sequence() {
    // Regression (review): a NaN tail was shifted in and applied M samples later.
    let model = Euler {
        dynamics: DoubleIntegrator,
        step_s: 0.05,
    };
    let horizon = 4;
    let mut nmpc = Nmpc::new(model, settings(horizon), SVector::from([0.2, 0.1])).unwrap();
    let mut bad = target([0.0, 0.0]);
    bad.tail_input = SVector::from([f64::NAN, 0.0]);
    let (_, info) = nmpc.solve(&SVector::from([0.1, 0.0]), &bad).unwrap();
    assert_eq!(info.status, Status::NonFinite);
    assert!(nmpc
        .sequence()
        .iter()
        .all(|u| u.iter().all(|v| v.is_finite())));
    for _ in 0..2 * horizon {
        let (u, info) = nmpc
            .solve(&SVector::from([0.1, 0.0]), &target([0.0, 0.0]))
            .unwrap();
        assert!(u.iter().all(|v| v.is_finite()), "{info:?}");
    }
}

#[test]
fn a_target_that_does_not_match_the_settings_is_an_error_not_a_panic() {
    // Regression (review): indexing target.outputs past its end panicked.
    let model = Euler {
        dynamics: DoubleIntegrator,
        step_s: 0.05,
    };
    let mut s = settings(5);
    s.input_outputs = vec![pamkit_nmpc::InputOutput {
        coefficients: [0.5, 0.5],
        weight: 1.0,
    }];
    s.intermediate_points = vec![2];
    let mut nmpc = Nmpc::new(model, s, SVector::zeros()).unwrap();
    let before = nmpc.sequence().to_vec();
    let e = nmpc
        .solve(&SVector::zeros(), &target([0.0, 0.0]))
        .unwrap_err();
    assert_eq!(e.field, "intermediate_states");
    let mids = [SVector::zeros()];
    let t = Target {
        intermediate_states: &mids,
        ..target([0.0, 0.0])
    };
    let e = nmpc.solve(&SVector::zeros(), &t).unwrap_err();
    assert!(
        e.to_string()
            .contains("target.outputs has 0 entries, the settings need 1"),
        "{e}"
    );
    assert_eq!(nmpc.sequence(), &before[..]);
    // The peer interface refuses wrong lengths too.
    let full = Target {
        outputs: &[0.0],
        ..t
    };
    assert!(nmpc
        .merit(&SVector::zeros(), &full, &[0.0; 3], None)
        .is_none());
    assert!(nmpc
        .merit(&SVector::zeros(), &full, &[0.0; 10], Some(&mut [0.0; 9]))
        .is_none());
    assert!(nmpc
        .merit(&SVector::zeros(), &full, &[0.0; 10], Some(&mut [0.0; 10]))
        .is_some());
}

#[test]
fn non_finite_guesses_and_resets_are_refused() {
    let model = Euler {
        dynamics: DoubleIntegrator,
        step_s: 0.05,
    };
    let mut nmpc = Nmpc::new(model, settings(3), SVector::from([0.2, 0.1])).unwrap();
    let before = nmpc.sequence().to_vec();
    let bad = FixedSequence(vec![
        SVector::zeros(),
        SVector::from([f64::NAN, 0.0]),
        SVector::zeros(),
    ]);
    assert!(!nmpc.warm_start(&bad, 0.0, 0.05));
    assert!(!nmpc.reset(SVector::from([f64::INFINITY, 0.0])));
    assert_eq!(nmpc.sequence(), &before[..]);
    let (u, _) = nmpc.solve(&SVector::zeros(), &target([0.0, 0.0])).unwrap();
    assert!(u.iter().all(|v| v.is_finite()));
}
