//! The stage-wise back ends (`riccati`, `clarabel-sparse`) against the condensed dense
//! solution: on seeded random NMPC problems (proptest: horizon, weights, intermediate
//! points, input outputs, rate weights, tight bounds, start sequence, state, target) the step
//! of every back end equals the dense active set's to 1e-8, and the box KKT conditions
//! recomputed here from the condensed QP (the chain-rule Jacobian path, a second assembly)
//! hold at the Riccati step; general rows (terminal equalities, state bounds, rate limits)
//! through the sparse and the condensed Clarabel agree; contradictory constraints give
//! `Infeasible` and the fallback.

// Index loops mirror the maths (x_i, H_ij) here.
#![allow(clippy::needless_range_loop)]

use nalgebra::SVector;
use pamkit_nmpc::{
    AutoJacobian, ClarabelTuning, CondensedQp, Euler, FixedDims, GenericDynamics, InputOutput,
    NmpcSettings, QpBackendKind, QpMode, QpNmpc, QpSettings, QpSolver, QpStatus, RiccatiQp,
    SparseClarabelQp, StageQp, StateBound, Status, Target,
};
use pamkit_poly::Scalar;
use proptest::prelude::*;

mod common;
use common::seeded_runner;

/// A pendulum with a quadratic input channel (as in qp_nmpc.rs).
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

fn model() -> Euler<AutoJacobian<Pendulum>> {
    Euler {
        dynamics: AutoJacobian(Pendulum),
        step_s: 0.05,
    }
}

fn tight() -> ClarabelTuning {
    ClarabelTuning {
        max_iter: 200,
        tolerance: 1e-12,
        equilibrate: true,
        iterative_refinement: true,
        lift: true,
    }
}

/// Largest violation of the box KKT conditions of the condensed QP at `x`:
/// `||x - clamp(x - (H x + g))||_inf` and the bound violation.
fn box_kkt(qp: &CondensedQp, x: &[f64]) -> f64 {
    let n = qp.n;
    let mut worst: f64 = 0.0;
    for i in 0..n {
        let grad = qp.gradient[i] + (0..n).map(|j| qp.hessian[i * n + j] * x[j]).sum::<f64>();
        let projected = (x[i] - grad).clamp(qp.lower[i], qp.upper[i]);
        worst = worst
            .max((x[i] - projected).abs())
            .max(qp.lower[i] - x[i])
            .max(x[i] - qp.upper[i]);
    }
    worst
}

/// One random problem: settings, QP settings (back end to be set), start sequence, state,
/// target end state, target output.
struct Case {
    settings: NmpcSettings<2, 2>,
    qp: QpSettings,
    start: Vec<SVector<f64, 2>>,
    x0: SVector<f64, 2>,
    end: SVector<f64, 2>,
    intermediate: Vec<SVector<f64, 2>>,
    output: [f64; 1],
}

fn case(horizon: usize, v: &[f64], flags: u8) -> Case {
    let bound = 0.2 + v[0].abs();
    let mut s = NmpcSettings::new(
        [0.5 + v[1].abs(), 0.1 + v[2].abs()],
        [-bound, -0.5 * bound],
        [bound, 1.5 * bound],
    );
    s.horizon = horizon;
    if flags & 1 != 0 && horizon > 2 {
        s.intermediate_points = vec![horizon / 2];
    }
    if flags & 2 != 0 {
        s.input_outputs = vec![InputOutput {
            coefficients: [0.5, 0.5 * v[3]],
            weight: 1.0 + v[4].abs(),
        }];
        s.output_steps = vec![0, horizon - 1];
    }
    s.input_scale = [1.0 + 0.5 * v[5].abs(), 0.5 + v[6].abs()];
    let qp = QpSettings {
        step_weight: 1e-3 * (1.0 + 100.0 * v[7].abs()),
        rate_weights: if flags & 4 != 0 {
            vec![0.3 + v[8].abs(), 0.1]
        } else {
            Vec::new()
        },
        ..QpSettings::default()
    };
    let start = (0..horizon)
        .map(|i| {
            SVector::from([
                v[(9 + i) % v.len()] * bound,
                v[(10 + 2 * i) % v.len()] * bound,
            ])
        })
        .collect();
    Case {
        settings: s,
        qp,
        start,
        x0: SVector::from([v[11], v[12]]),
        end: SVector::from([2.0 * v[13], v[14]]),
        intermediate: vec![SVector::from([v[15], 0.0])],
        output: [v[16]],
    }
}

type Nmpc2 = QpNmpc<2, 2, Euler<AutoJacobian<Pendulum>>>;

/// Solves one sample of `c` with `backend` in `mode`; returns the scaled step, the QP status,
/// the controller and the reported final error.
fn step(c: &Case, backend: QpBackendKind, mode: QpMode) -> (Vec<f64>, QpStatus, Nmpc2, f64) {
    step_blocks(c, backend, mode, QpSettings::default().condensing_block)
}

/// [`step`] with the partial condensing's block length `block` (clarabel-sparse).
fn step_blocks(
    c: &Case,
    backend: QpBackendKind,
    mode: QpMode,
    block: usize,
) -> (Vec<f64>, QpStatus, Nmpc2, f64) {
    let q = QpSettings {
        backend,
        mode,
        clarabel: tight(),
        condensing_block: block,
        ..c.qp.clone()
    };
    let mut nmpc = QpNmpc::new(model(), c.settings.clone(), q, c.start[0]).unwrap();
    assert!(nmpc.set_sequence(&c.start, SVector::from([0.05, -0.05])));
    let n_inter = c.settings.intermediate_points.len();
    let n_out = c.settings.input_outputs.len();
    let target = Target {
        end_state: c.end,
        intermediate_states: &c.intermediate[..n_inter],
        outputs: &c.output[..n_out],
        tail_input: SVector::zeros(),
    };
    let (_, info) = nmpc.solve(&c.x0, &target).unwrap();
    (
        nmpc.last_step().to_vec(),
        nmpc.last_qp().status,
        nmpc,
        info.final_error,
    )
}

#[test]
fn stage_wise_steps_equal_the_condensed_dense_step_on_random_problems() {
    let mut runner = seeded_runner(150, 19);
    let strategy = (
        1usize..=24,
        prop::collection::vec(-1.0f64..1.0, 40),
        any::<u8>(),
    );
    let active_total = std::cell::Cell::new(0usize);
    runner
        .run(&strategy, |(horizon, v, flags)| {
            let c = case(horizon, &v, flags);
            let (dense, status, box_nmpc, error_dense) = step(&c, QpBackendKind::Box, QpMode::Rti);
            prop_assert_eq!(status, QpStatus::Solved);
            let condensed = box_nmpc.last_problem();
            let scale = 1.0 + dense.iter().fold(0.0f64, |m, d| m.max(d.abs()));
            active_total.set(active_total.get() + box_nmpc.last_qp().active_bounds);
            // clarabel-sparse with every state (1), blocks of 4 stages and only the costed
            // states (0: the end point, the intermediate point).
            let runs = [
                (QpBackendKind::Riccati, 0),
                (QpBackendKind::ClarabelSparse, 1),
                (QpBackendKind::ClarabelSparse, 4),
                (QpBackendKind::ClarabelSparse, 0),
            ];
            for (backend, block) in runs {
                let (x, status, nmpc, error) = step_blocks(&c, backend, QpMode::Rti, block);
                prop_assert!(status.is_usable(), "{:?} {}: {:?}", backend, block, status);
                prop_assert!(nmpc.last_stage_problem().is_some());
                let diff = x
                    .iter()
                    .zip(&dense)
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                let kkt = box_kkt(condensed, &x);
                let (f, f_dense) = (condensed.objective(&x), condensed.objective(&dense));
                if backend == QpBackendKind::Riccati {
                    // An active-set solution: exact to rounding.
                    prop_assert!(
                        diff <= 1e-8 * scale,
                        "Riccati: |du - du_dense| = {:e}",
                        diff
                    );
                    prop_assert!(kkt <= 1e-9 * scale, "Riccati: KKT residual {:e}", kkt);
                } else {
                    // An interior point approaches a bound only as sqrt(mu) (about 1e-6 at
                    // the tolerance 1e-12, see qp_backends.rs); its objective to 1e-9.
                    prop_assert!(
                        diff <= 1e-6 * scale,
                        "sparse, block {}: |du - du_dense| = {:e}",
                        block,
                        diff
                    );
                    prop_assert!(
                        kkt <= 1e-5 * scale,
                        "sparse, block {}: KKT residual {:e}",
                        block,
                        kkt
                    );
                }
                prop_assert!(
                    (f - f_dense).abs() <= 1e-9 * (1.0 + f_dense.abs()),
                    "{:?}: objective {} vs {}",
                    backend,
                    f,
                    f_dense
                );
                // The bounds the NMPC keeps are the condensed ones; the linearised error
                // ||e + J du|| from the stage-wise rollout is the chain-rule one.
                prop_assert_eq!(&nmpc.last_problem().lower, &condensed.lower);
                let error_tol = if backend == QpBackendKind::Riccati {
                    1e-9
                } else {
                    1e-5
                };
                prop_assert!(
                    (error - error_dense).abs() <= error_tol * (1.0 + error_dense),
                    "{:?}: final error {} vs {}",
                    backend,
                    error,
                    error_dense
                );
            }
            // SQP (Armijo on the merit along the step, whose slope the stage-wise path
            // computes without the Jacobian): the same sequence after three QPs.
            let sqp = QpMode::Sqp {
                iterations: 3,
                tolerance: 0.0,
            };
            let (_, _, box_sqp, _) = step(&c, QpBackendKind::Box, sqp);
            let (_, _, riccati_sqp, _) = step(&c, QpBackendKind::Riccati, sqp);
            for (a, b) in box_sqp.sequence().iter().zip(riccati_sqp.sequence()) {
                prop_assert!(
                    (a - b).norm() <= 1e-7 * (1.0 + a.norm()),
                    "SQP: {} vs {}",
                    a,
                    b
                );
            }
            Ok(())
        })
        .unwrap();
    let active = active_total.get();
    assert!(active > 100, "only {active} active bounds over the cases");
}

/// A random stage QP and its condensed form, built here from the definition (states
/// eliminated by the forward recursion `S_{p+1} = A_p S_p + B_p E_p`).
fn random_stage_qp(h: usize, v: &[f64], rate: bool) -> (StageQp, CondensedQp) {
    let (nx, nu) = (3, 2);
    let mut sq = StageQp::zeros(h, nx, nu, rate, &[], &[], false);
    let at = |k: usize| v[k % v.len()];
    for (k, a) in sq.a.iter_mut().enumerate() {
        *a = 0.5 * at(k)
            + if k % (nx * nx) % (nx + 1) == 0 {
                0.7
            } else {
                0.0
            };
    }
    for (k, b) in sq.b.iter_mut().enumerate() {
        *b = at(3 * k + 1);
    }
    for p in 0..=h {
        // Q_p = G G^T (positive semidefinite, rank 1 on some stages), a cost on the end
        // point and on a random half of the other stages.
        sq.costed[p] = p == h || at(7 * p + 3) > 0.0;
        let on = if sq.costed[p] { 1.0 } else { 0.0 };
        for r in 0..nx {
            for c in 0..nx {
                sq.q_hess[p * nx * nx + r * nx + c] = at(p + r) * at(p + c) * (p % 2) as f64 * on;
            }
            sq.q_grad[p * nx + r] = at(5 * p + r) * on;
        }
    }
    for i in 0..h {
        for j in 0..nu {
            for l in 0..nu {
                let g = at(i + j + 7) * at(i + l + 7);
                sq.r_hess[i * nu * nu + j * nu + l] = g + if j == l { 0.05 } else { 0.0 };
            }
            sq.r_grad[i * nu + j] = at(11 * i + j);
            if rate {
                sq.rate_residual[i * nu + j] = at(13 * i + j + 2);
            }
            sq.lower[i * nu + j] = -0.3 - at(i + j).abs();
            sq.upper[i * nu + j] = 0.2 + at(i + 2 * j + 1).abs();
        }
    }
    if rate {
        sq.rate.copy_from_slice(&[0.4, 0.2]);
    }
    let n = h * nu;
    let mut qp = CondensedQp::zeros(n, 0, 0);
    let mut sens = vec![0.0; nx * n]; // S_p, row-major nx x n
    for p in 0..=h {
        // Cost of dx_p = S_p du: 1/2 du^T S^T Q S du + q^T S du.
        for a in 0..n {
            for b in 0..n {
                let mut v2 = 0.0;
                for r in 0..nx {
                    for c in 0..nx {
                        v2 +=
                            sens[r * n + a] * sq.q_hess[p * nx * nx + r * nx + c] * sens[c * n + b];
                    }
                }
                qp.hessian[a * n + b] += v2;
            }
            qp.gradient[a] += (0..nx)
                .map(|r| sq.q_grad[p * nx + r] * sens[r * n + a])
                .sum::<f64>();
        }
        if p == h {
            break;
        }
        let mut next = vec![0.0; nx * n];
        for r in 0..nx {
            for col in 0..n {
                next[r * n + col] = (0..nx)
                    .map(|k| sq.a[p * nx * nx + r * nx + k] * sens[k * n + col])
                    .sum();
            }
            for j in 0..nu {
                next[r * n + p * nu + j] = sq.b[p * nx * nu + r * nu + j];
            }
        }
        sens = next;
    }
    for i in 0..h {
        for j in 0..nu {
            let a = i * nu + j;
            for l in 0..nu {
                qp.hessian[a * n + i * nu + l] += sq.r_hess[i * nu * nu + j * nu + l];
            }
            qp.gradient[a] += sq.r_grad[a];
            qp.lower[a] = sq.lower[a];
            qp.upper[a] = sq.upper[a];
            if !rate {
                continue;
            }
            // 1/2 (rho + c (du_i - du_{i-1}))^2.
            let (c, rho) = (sq.rate[j], sq.rate_residual[a]);
            qp.hessian[a * n + a] += c * c;
            qp.gradient[a] += c * rho;
            if i > 0 {
                let b = a - nu;
                qp.hessian[b * n + b] += c * c;
                qp.hessian[a * n + b] -= c * c;
                qp.hessian[b * n + a] -= c * c;
                qp.gradient[b] -= c * rho;
            }
        }
    }
    (sq, qp)
}

#[test]
fn riccati_and_sparse_clarabel_solve_random_stage_qps_condensed_here() {
    let mut runner = seeded_runner(100, 91);
    let strategy = (
        1usize..=30,
        prop::collection::vec(-1.0f64..1.0, 64),
        0usize..=5,
    );
    runner
        .run(&strategy, |(h, v, block)| {
            let (sq, qp) = random_stage_qp(h, &v, true);
            let scale = 1.0 + qp.gradient.iter().fold(0.0f64, |m, g| m.max(g.abs()));
            let mut x = vec![0.0; h * 2];
            let mut riccati = RiccatiQp::new(&sq, 500);
            let out = riccati.solve(&sq, &mut x, f64::INFINITY);
            prop_assert_eq!(out.status, QpStatus::Solved);
            prop_assert!(
                box_kkt(&qp, &x) <= 1e-9 * scale,
                "KKT {:e}",
                box_kkt(&qp, &x)
            );
            // The same QP again from the warm working set: the same point, one solve.
            let mut again = x.clone();
            let warm = riccati.solve(&sq, &mut again, f64::INFINITY);
            prop_assert!(warm.iterations <= 1, "{:?}", warm);
            let d = x
                .iter()
                .zip(&again)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            prop_assert!(d <= 1e-12 * scale);
            let mut z = vec![0.0; h * 2];
            let mut sparse = SparseClarabelQp::new(&sq, tight(), block).unwrap();
            let out = sparse.solve(&sq, &mut z, f64::INFINITY);
            prop_assert!(out.status.is_usable(), "{:?}", out);
            let d = x
                .iter()
                .zip(&z)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            prop_assert!(
                d <= 1e-6 * scale,
                "sparse Clarabel (block {}) vs Riccati {:e}",
                block,
                d
            );
            let (f, f_z) = (qp.objective(&x), qp.objective(&z));
            prop_assert!(
                (f - f_z).abs() <= 1e-9 * (1.0 + f.abs()),
                "objective {} vs {}",
                f,
                f_z
            );
            Ok(())
        })
        .unwrap();
}

/// The compile-time kernel of the sweep (`FixedDims`, nalgebra matrices) against the run-time
/// one on random stage QPs without rate weights: the same point to rounding, both optimal by
/// the condensed KKT conditions, with bounds active.
#[test]
fn fixed_and_run_time_riccati_kernels_agree_on_random_stage_qps() {
    let mut runner = seeded_runner(100, 17);
    let strategy = (1usize..=30, prop::collection::vec(-1.0f64..1.0, 64));
    let active = std::cell::Cell::new(0);
    runner
        .run(&strategy, |(h, v)| {
            let (sq, qp) = random_stage_qp(h, &v, false);
            let scale = 1.0 + qp.gradient.iter().fold(0.0f64, |m, g| m.max(g.abs()));
            let mut fixed = RiccatiQp::<FixedDims<3, 2>>::fixed(&sq, 500).expect("no rate weights");
            let (mut x, mut y) = (vec![0.0; h * 2], vec![0.0; h * 2]);
            let out = fixed.solve(&sq, &mut x, f64::INFINITY);
            let out_any = RiccatiQp::new(&sq, 500).solve(&sq, &mut y, f64::INFINITY);
            prop_assert_eq!(out.status, QpStatus::Solved);
            prop_assert_eq!(out_any.status, QpStatus::Solved);
            let kkt = box_kkt(&qp, &x);
            prop_assert!(kkt <= 1e-9 * scale, "KKT {:e}", kkt);
            let d = x
                .iter()
                .zip(&y)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            prop_assert!(d <= 1e-10 * scale, "fixed vs run-time kernel {:e}", d);
            active.set(active.get() + fixed.active_bounds());
            Ok(())
        })
        .unwrap();
    let active = active.get();
    assert!(active > 50, "only {active} active bounds over the cases");
}

#[test]
fn general_rows_through_sparse_and_condensed_clarabel_agree() {
    let mut s = NmpcSettings::new([1.0, 0.5], [-3.0, -3.0], [3.0, 3.0]);
    s.horizon = 12;
    let bound = StateBound {
        state: 1,
        lower: -0.35,
        upper: 0.35,
    };
    let target = Target {
        end_state: SVector::from([0.12, 0.0]),
        intermediate_states: &[],
        outputs: &[],
        tail_input: SVector::zeros(),
    };
    // With and without state bounds (which keep every state whatever the block length).
    for state_bounds in [vec![bound], Vec::new()] {
        let q = QpSettings {
            rate_weights: vec![0.2, 0.2],
            rate_limit: vec![0.3, 0.3],
            state_bounds,
            terminal_equalities: vec![0],
            clarabel: tight(),
            ..QpSettings::default()
        };
        let mut steps = Vec::new();
        let runs = [
            (QpBackendKind::Clarabel, 0),
            (QpBackendKind::ClarabelSparse, 1),
            (QpBackendKind::ClarabelSparse, 5),
            (QpBackendKind::ClarabelSparse, 0),
        ];
        for (backend, block) in runs {
            let qs = QpSettings {
                backend,
                condensing_block: block,
                ..q.clone()
            };
            let mut nmpc = QpNmpc::new(model(), s.clone(), qs, SVector::from([0.1, 0.0])).unwrap();
            let (_, info) = nmpc.solve(&SVector::from([0.05, 0.1]), &target).unwrap();
            assert!(!info.status.is_fallback(), "{backend:?} {block}: {info:?}");
            steps.push(nmpc.last_step().to_vec());
        }
        for (k, sparse) in steps.iter().enumerate().skip(1) {
            let d = steps[0]
                .iter()
                .zip(sparse)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(d < 1e-6, "sparse run {k} vs condensed Clarabel: {d:e}");
            // The rate limit holds the first step (u_{-1} = 0.1, limit 0.3: du_0 = 0.3).
            assert!((sparse[0] - 0.3).abs() < 1e-6, "{sparse:?}");
        }
    }
}

#[test]
fn contradictory_constraints_are_infeasible_then_fallback_in_the_stage_wise_back_ends() {
    // Riccati: a stage QP with lower > upper (the NMPC's clamped sequence cannot produce one,
    // so the solver sees it directly).
    let mut sq = StageQp::zeros(4, 2, 2, false, &[], &[], false);
    for i in 0..4 {
        sq.r_hess[i * 4] = 1.0;
        sq.r_hess[i * 4 + 3] = 1.0;
        sq.upper[2 * i] = 1.0;
        sq.upper[2 * i + 1] = 1.0;
    }
    (sq.lower[5], sq.upper[5]) = (0.5, 0.25);
    let mut x = vec![0.0; 8];
    let out = RiccatiQp::new(&sq, 10).solve(&sq, &mut x, f64::INFINITY);
    assert_eq!(out.status, QpStatus::PrimalInfeasible);
    assert_eq!(out.certificate_residual, 0.0);
    let out = SparseClarabelQp::new(&sq, ClarabelTuning::default(), 0)
        .unwrap()
        .solve(&sq, &mut x, f64::INFINITY);
    assert_eq!(out.status, QpStatus::PrimalInfeasible, "{out:?}");
    assert!(out.certificate_residual < 1e-6, "{out:?}");
    // The NMPC with sparse Clarabel: a terminal equality out of reach of the +-1 box.
    let mut s = NmpcSettings::new([1.0, 0.5], [-1.0, -1.0], [1.0, 1.0]);
    s.horizon = 10;
    let q = QpSettings {
        backend: QpBackendKind::ClarabelSparse,
        terminal_equalities: vec![0],
        failures_before_reset: 3,
        ..QpSettings::default()
    };
    let mut nmpc = QpNmpc::new(model(), s, q, SVector::from([0.5, -0.5])).unwrap();
    let unreachable = Target {
        end_state: SVector::from([40.0, 0.0]),
        intermediate_states: &[],
        outputs: &[],
        tail_input: SVector::from([0.1, 0.2]),
    };
    let x = SVector::from([0.3, -0.2]);
    for k in 0..4 {
        let expected = nmpc.sequence()[0];
        let (u, info) = nmpc.solve(&x, &unreachable).unwrap();
        assert_eq!(info.status, Status::Infeasible, "sample {k}: {info:?}");
        assert_eq!(nmpc.last_qp().status, QpStatus::PrimalInfeasible);
        if !nmpc.last_qp().reset {
            assert_eq!(
                u, expected,
                "sample {k}: the fallback is the shifted sequence"
            );
        }
    }
    assert_eq!((nmpc.fallbacks(), nmpc.resets()), (4, 1));
    // Riccati refuses general rows at setup, naming the field.
    let q = QpSettings {
        backend: QpBackendKind::Riccati,
        terminal_equalities: vec![0],
        ..QpSettings::default()
    };
    let e = QpNmpc::new(
        model(),
        NmpcSettings::new([1.0, 0.5], [-1.0; 2], [1.0; 2]),
        q,
        SVector::zeros(),
    )
    .unwrap_err();
    assert_eq!(e.field, "backend");
}
