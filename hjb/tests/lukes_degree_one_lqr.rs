//! Degree 1 is LQR: on seeded random stabilisable systems (with nonlinear terms, which
//! must not change the linear part), the synthesised `V₂ = 1/2 x'Px` satisfies the CARE
//! written out independently to 1e-10 relative, `u₁ = -K x` has `K = R⁻¹(B'P + N')`, and
//! `P` matches a second, independent method (the sign function alone, and Newton-Kleinman
//! from the stabilising gain zero on a shifted, open-loop stable copy).

mod common;

use common::{care_residual, controllability_rcond, linear_gain, quadratic_matrix, rel_err, Lcg};
use nalgebra::DMatrix;
use pamkit_hjb::{
    care_newton_kleinman, care_sign_function, residual_check, synthesise, PolySystem,
};
use pamkit_poly::Poly;

/// `F(x, u) = A x + B u + (random quadratic terms in x)`, in `n + m` variables.
fn dynamics(rng: &mut Lcg, a: &DMatrix<f64>, b: &DMatrix<f64>) -> Vec<Poly> {
    let (n, m) = (b.nrows(), b.ncols());
    let total = n + m;
    (0..n)
        .map(|i| {
            let mut terms = Vec::new();
            for j in 0..total {
                let mut e = vec![0u32; total];
                e[j] = 1;
                terms.push((e, if j < n { a[(i, j)] } else { b[(i, j - n)] }));
            }
            for j in 0..n {
                for k in j..n {
                    let mut e = vec![0u32; total];
                    e[j] += 1;
                    e[k] += 1;
                    terms.push((e, 0.5 * rng.next_f64()));
                }
            }
            Poly::from_terms(total, terms).unwrap()
        })
        .collect()
}

#[test]
fn degree_one_is_the_riccati_solution() {
    let mut rng = Lcg::new(5);
    let mut case = 0;
    while case < 20 {
        let n = rng.range(1, 5);
        let m = rng.range(1, 3);
        let a = rng.matrix(n, n);
        let b = rng.matrix(n, m);
        if controllability_rcond(&a, &b) < 0.1 {
            continue;
        }
        case += 1;
        let q = rng.spd(n);
        let r = rng.spd(m);
        let cross = rng.matrix(n, m) * 0.1;
        let f = dynamics(&mut rng, &a, &b);
        let sys = PolySystem::new(m, f, q.clone(), r.clone(), Some(cross.clone()), None).unwrap();
        let syn = synthesise(&sys, 1).unwrap();
        let p = quadratic_matrix(&syn.law.value, n);
        let k = linear_gain(&syn.law.feedback, n);
        assert!(
            care_residual(&a, &b, &q, &r, &cross, &p) < 1e-10,
            "case {case}"
        );
        let k_want = r.clone().try_inverse().unwrap() * (b.transpose() * &p + cross.transpose());
        assert!(rel_err(&k, &k_want) < 1e-10, "case {case}");
        assert!(syn.closed_loop_spectral_abscissa < 0.0);

        let sign = care_sign_function(&a, &b, &q, &r, Some(&cross)).unwrap();
        assert!(
            rel_err(&p, &sign.p) < 1e-8,
            "case {case}: sign function differs"
        );

        // Newton-Kleinman from K0 = 0 needs a Hurwitz A: shift both problems by s I, which
        // shifts the Hamiltonian but not the check (compare the shifted problem's two
        // methods: the synthesis and Newton-Kleinman).
        let shift = common::abscissa(&a).max(0.0) + 1.0;
        let a_s = &a - DMatrix::identity(n, n) * shift;
        let f_s = dynamics(&mut rng, &a_s, &b);
        let sys_s =
            PolySystem::new(m, f_s, q.clone(), r.clone(), Some(cross.clone()), None).unwrap();
        let p_s = quadratic_matrix(&synthesise(&sys_s, 1).unwrap().law.value, n);
        let nk =
            care_newton_kleinman(&a_s, &b, &q, &r, Some(&cross), &DMatrix::zeros(m, n)).unwrap();
        assert!(
            rel_err(&p_s, &nk.p) < 1e-10,
            "case {case}: Newton-Kleinman differs"
        );
    }
}

#[test]
fn higher_degrees_on_random_systems_have_residual_of_order_k_plus_2() {
    // n = 4, m = 2 with quadratic and cubic drift: checks the Schur sweep on whatever block
    // structure the random closed loops have, through the residual's decay order.
    let mut rng = Lcg::new(77);
    for degree in [2u32, 3, 4] {
        let (n, m) = (4, 2);
        let a = rng.matrix(n, n);
        let b = rng.matrix(n, m);
        let mut f = dynamics(&mut rng, &a, &b);
        let total = n + m;
        let cube = Poly::variable(total, 0).pow_truncated(3, 3);
        f[1] = &f[1] + &cube.scale(0.7);
        let sys = PolySystem::new(m, f, rng.spd(n), rng.spd(m), None, None).unwrap();
        let law = synthesise(&sys, degree).unwrap().law;
        let check = residual_check(&sys, &law, &[0.1, 0.05], 20, 3);
        assert!(
            check.observed_order > degree as f64 + 1.5,
            "degree {degree}: {check:?}"
        );
    }
}
