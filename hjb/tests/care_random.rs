//! Random stabilisable systems: both methods agree, small residual, Hurwitz closed loop.

mod common;

use common::{abscissa, care_residual, controllability_rcond, rel_err, Lcg};
use nalgebra::DMatrix;
use pamkit_hjb::{care, care_newton_kleinman, care_sign_function};

#[test]
fn twenty_random_systems() {
    let mut rng = Lcg::new(20261213);
    let mut open_loop_unstable = 0;
    let mut case = 0;
    while case < 20 {
        let n = rng.range(2, 6);
        let m = rng.range(1, 3);
        // Entries in [-1, 1): typically some unstable eigenvalues. Random B is controllable
        // with probability one; nearly uncontrollable draws (huge, ill-conditioned P) are
        // rejected by a library-independent test on the controllability matrix.
        let a = rng.matrix(n, n);
        let b = rng.matrix(n, m);
        let c = rng.matrix(1, n);
        let q = c.transpose() * &c + DMatrix::identity(n, n) * 0.1;
        let r = rng.spd(m);
        if controllability_rcond(&a, &b) < 0.1 {
            continue;
        }
        case += 1;
        if abscissa(&a) > 0.0 {
            open_loop_unstable += 1;
        }
        let zero = DMatrix::zeros(n, m);

        let sf = care_sign_function(&a, &b, &q, &r, None).unwrap();
        // A stabilising but suboptimal start: the optimal gain for the shifted plant A + I.
        let shifted = &a + DMatrix::identity(n, n);
        let k0 = care_sign_function(&shifted, &b, &q, &r, None).unwrap().k;
        assert!(
            abscissa(&(&a - &b * &k0)) < -0.5,
            "case {case}: k0 not stabilising"
        );
        let nk = care_newton_kleinman(&a, &b, &q, &r, None, &k0).unwrap();
        let full = care(&a, &b, &q, &r, None).unwrap();

        assert!(
            rel_err(&sf.p, &nk.p) <= 1e-9,
            "case {case} n={n} m={m}: {}",
            rel_err(&sf.p, &nk.p)
        );
        assert!(rel_err(&full.p, &nk.p) <= 1e-9, "case {case}");
        assert!(rel_err(&sf.k, &nk.k) <= 1e-9, "case {case}");
        for (name, sol) in [("sign", &sf), ("nk", &nk), ("care", &full)] {
            let res = care_residual(&a, &b, &q, &r, &zero, &sol.p);
            assert!(
                res < 1e-10,
                "case {case} {name}: independent residual {res}"
            );
            assert!(
                sol.residual < 1e-10,
                "case {case} {name}: reported residual {}",
                sol.residual
            );
            let alpha = abscissa(&(&a - &b * &sol.k));
            assert!(alpha < 0.0, "case {case} {name}: closed loop not Hurwitz");
            assert!(
                (alpha - sol.closed_loop_spectral_abscissa).abs() <= 1e-9 * alpha.abs().max(1.0)
            );
            assert!(rel_err(&sol.p, &sol.p.transpose()) == 0.0, "P symmetric");
        }
    }
    assert!(
        open_loop_unstable >= 5,
        "too few unstable plants: {open_loop_unstable}"
    );
}
