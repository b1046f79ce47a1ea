//! 2-D problems with exactly polynomial solutions, built by the converse HJB method: choose
//! the value function `V` (degree 4), the dynamics `x' = f(x) + g(x) u` and the weights
//! `R`, `N`; then `u* = -R⁻¹ (g'∇V + N'x)` and the state cost that makes `V` optimal is
//!
//! ```text
//!   1/2 x'Q x + l(x) = 1/2 w'R⁻¹w - ∇V·f,     w = g(x)'∇V(x) + N'x,
//! ```
//!
//! whose quadratic part fixes `Q = (PB + N)R⁻¹(B'P + N') - A'P - PA` (the CARE holds by
//! construction) and whose higher part is `l`. Synthesising to degree 7, the value function
//! must equal `V` (zero beyond degree 4) and the feedback `u*` (zero beyond its degree),
//! coefficient by coefficient to 1e-9.

mod common;

use common::coefficient_error;
use nalgebra::{dmatrix, DMatrix};
use pamkit_hjb::{synthesise, PolySystem};
use pamkit_poly::Poly;

fn v(k: usize) -> Poly {
    Poly::variable(2, k)
}

fn poly(terms: &[([u32; 2], f64)]) -> Poly {
    Poly::from_terms(2, terms.iter().map(|(e, c)| (e.to_vec(), *c))).unwrap()
}

fn converse(f: [Poly; 2], g: [Poly; 2], value: Poly, r: f64, cross: [f64; 2]) {
    let grad = value.gradient();
    let w = &(&(&g[0] * &grad[0]) + &(&g[1] * &grad[1]))
        + &(&v(0).scale(cross[0]) + &v(1).scale(cross[1]));
    let drift = &(&grad[0] * &f[0]) + &(&grad[1] * &f[1]);
    let state_cost = &(&w * &w).scale(0.5 / r) - &drift;
    // Its quadratic part is 1/2 x'Qx; higher terms are l.
    let q2 = state_cost.homogeneous_part(2);
    let q = DMatrix::from_fn(2, 2, |i, j| {
        let mut e = vec![0u32; 2];
        e[i] += 1;
        e[j] += 1;
        if i == j {
            2.0 * q2.coefficient(&e)
        } else {
            q2.coefficient(&e)
        }
    });
    let eig = q.clone().symmetric_eigenvalues();
    assert!(eig.min() > 0.0, "construction must give Q > 0: {q}");
    assert!(state_cost.truncate(1).is_empty());
    let l = &state_cost - &q2;
    // l(x) in the variables (x, u).
    let lift = [Poly::variable(3, 0), Poly::variable(3, 1)];
    let l3 = l.compose(&lift).unwrap();
    let n = DMatrix::from_row_slice(2, 1, &cross);
    let sys = PolySystem::control_affine(
        &f,
        &[vec![g[0].clone()], vec![g[1].clone()]],
        q,
        dmatrix![r],
        Some(n),
        Some(l3),
    )
    .unwrap();
    let degree = 7;
    let law = synthesise(&sys, degree).unwrap().law;
    let u_star = w.scale(-1.0 / r);
    assert!(
        coefficient_error(&law.value, &value) < 1e-9,
        "V = {}",
        law.value
    );
    assert!(
        coefficient_error(&law.feedback[0], &u_star) < 1e-9,
        "u = {} vs {}",
        law.feedback[0],
        u_star
    );
}

#[test]
fn quartic_value_constant_input_gain() {
    let f = [
        &(&v(1) - &v(0)) + &(&v(0) * &v(1)).scale(0.5),
        &(&v(0).scale(0.3) - &v(1).scale(2.0)) - &(&v(0) * &(&v(0) * &v(0))),
    ];
    let g = [Poly::zero(2), Poly::constant(2, 1.0)];
    let value = poly(&[
        ([2, 0], 1.0),
        ([1, 1], 0.2),
        ([0, 2], 0.8),
        ([3, 0], 0.1),
        ([1, 2], -0.3),
        ([4, 0], 0.25),
        ([2, 2], 0.1),
        ([0, 4], 0.05),
    ]);
    converse(f, g, value, 1.0, [0.0, 0.0]);
}

#[test]
fn quartic_value_state_dependent_gain_and_cross_term() {
    // Oscillatory drift (complex closed-loop eigenvalues: 2x2 Schur blocks).
    let f = [
        &v(1).scale(2.0) + &(&v(1) * &v(1)).scale(-0.4),
        &(&v(0).scale(-3.0) - &v(1).scale(0.5)) + &(&v(0) * &v(1)).scale(0.7),
    ];
    let g = [
        v(1).scale(0.3),
        &Poly::constant(2, 1.5) + &(&v(0).scale(0.5) - &(&v(1) * &v(1)).scale(0.2)),
    ];
    let value = poly(&[
        ([2, 0], 1.5),
        ([1, 1], 0.1),
        ([0, 2], 0.6),
        ([2, 1], 0.2),
        ([0, 3], -0.1),
        ([3, 1], 0.05),
        ([0, 4], 0.1),
    ]);
    converse(f, g, value, 0.5, [0.1, -0.05]);
}
