//! The partial condensing of the `clarabel-sparse` back end on a QP with a closed-form
//! solution, and its shape checks: a state cost on a stage whose state the layout eliminated,
//! or an off-diagonal `R_i` where the pattern stores the diagonal only, is refused
//! (`NumericalError`), not ignored. (Equality with the condensed solution on random problems
//! and every block length is in `stage_backends.rs`.)

use pamkit_nmpc::{ClarabelTuning, QpSolver, QpStatus, SparseClarabelQp, StageQp};

#[test]
fn a_cost_on_an_eliminated_stage_or_an_uncoupled_r_is_refused() {
    let mut sq = StageQp::zeros(6, 2, 2, false, &[], &[], false);
    sq.costed.iter_mut().for_each(|c| *c = false);
    sq.costed[6] = true;
    sq.coupled.iter_mut().for_each(|c| *c = false);
    for i in 0..6 {
        sq.r_hess[i * 4] = 1.0;
        sq.r_hess[i * 4 + 3] = 1.0;
        sq.a[i * 4] = 1.0;
        sq.a[i * 4 + 3] = 1.0;
        sq.b[i * 4] = 1.0;
        sq.lower[2 * i..2 * i + 2].copy_from_slice(&[-1.0, -1.0]);
        sq.upper[2 * i..2 * i + 2].copy_from_slice(&[1.0, 1.0]);
    }
    sq.q_hess[6 * 4] = 1.0;
    sq.q_grad[6 * 2] = 0.5;
    let mut x = vec![0.0; 12];
    let mut sparse = SparseClarabelQp::new(&sq, ClarabelTuning::default(), 0).unwrap();
    assert!(sparse.solve(&sq, &mut x, f64::INFINITY).status.is_usable());
    // min 1/2 |du|^2 + 1/2 (dx_6[0])^2 + 0.5 dx_6[0], dx_6[0] = sum du_i[0]: du_i[0] = -0.5/7.
    for i in 0..6 {
        assert!((x[2 * i] + 0.5 / 7.0).abs() < 1e-6, "{x:?}");
        assert!(x[2 * i + 1].abs() < 1e-6, "{x:?}");
    }
    // An off-diagonal R_2 where the pattern holds the diagonal only: refused.
    sq.r_hess[2 * 4 + 1] = 0.1;
    let out = sparse.solve(&sq, &mut x, f64::INFINITY);
    assert_eq!(out.status, QpStatus::NumericalError, "{out:?}");
    sq.r_hess[2 * 4 + 1] = 0.0;
    // A cost on stage 3, whose state the layout eliminated: refused, not ignored.
    sq.q_grad[3 * 2] = 1.0;
    let out = sparse.solve(&sq, &mut x, f64::INFINITY);
    assert_eq!(out.status, QpStatus::NumericalError, "{out:?}");
}
