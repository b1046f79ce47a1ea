//! The cross weight N against solving the transformed problem by hand.

mod common;

use common::{care_residual, controllability_rcond, rel_err, Lcg};
use nalgebra::DMatrix;
use pamkit_hjb::{care, care_newton_kleinman, care_sign_function};

#[test]
fn cross_term_matches_transformed_problem() {
    let mut rng = Lcg::new(7);
    let mut case = 0;
    while case < 8 {
        let n = 2 + case % 3;
        let m = 1 + case % 2;
        let a = rng.matrix(n, n);
        let b = rng.matrix(n, m);
        // Reject nearly uncontrollable draws (huge, ill-conditioned P).
        if controllability_rcond(&a, &b) < 0.1 {
            continue;
        }
        case += 1;
        let r = rng.spd(m);
        let nx = rng.matrix(n, m) * 0.3;
        let rinv = r.clone().try_inverse().unwrap();
        // Q large enough that Q - N R⁻¹ N' stays positive definite.
        let q = rng.spd(n) + &nx * &rinv * nx.transpose();

        // The transformation done by hand.
        let a_t = &a - &b * &rinv * nx.transpose();
        let q_t = &q - &nx * &rinv * nx.transpose();
        let q_t = (&q_t + q_t.transpose()) * 0.5;
        let hand = care(&a_t, &b, &q_t, &r, None).unwrap();
        let k_expected = &hand.k + &rinv * nx.transpose();

        let with_n = care(&a, &b, &q, &r, Some(&nx)).unwrap();
        assert!(
            rel_err(&with_n.p, &hand.p) <= 1e-10,
            "case {case}: {}",
            rel_err(&with_n.p, &hand.p)
        );
        assert!(rel_err(&with_n.k, &k_expected) <= 1e-10, "case {case}");
        let res = care_residual(&a, &b, &q, &r, &nx, &with_n.p);
        assert!(res < 1e-10 && with_n.residual < 1e-10, "case {case}: {res}");

        let sf = care_sign_function(&a, &b, &q, &r, Some(&nx)).unwrap();
        assert!(rel_err(&sf.p, &hand.p) <= 1e-9, "case {case}");
        // Newton-Kleinman from a stabilising original-form gain.
        let k0 = &k_expected + DMatrix::from_element(m, n, 0.01);
        let nk = care_newton_kleinman(&a, &b, &q, &r, Some(&nx), &k0).unwrap();
        assert!(rel_err(&nk.p, &hand.p) <= 1e-10, "case {case}");
        assert!(rel_err(&nk.k, &k_expected) <= 1e-10, "case {case}");
    }
}
