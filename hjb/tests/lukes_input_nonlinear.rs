//! A scalar problem with dynamics nonlinear in the input, `x' = a x + u + c u²`,
//! `J = 1/2 ∫ (q x² + r u²) dt`. Eliminating `V'` between `H = 0` and `H_u = 0`
//! (`V' = -r u / (1 + 2 c u)`) leaves the quadratic `(r/2) u² + (r a x - q c x²) u - q x²/2 = 0`,
//! whose stabilising root is
//!
//! ```text
//!   u(x) = -x [ (r a - q c x) + sqrt((r a - q c x)² + r q) ] / r.
//! ```
//!
//! Its Taylor series (and that of `V'`) by independent power-series recurrences must match
//! the synthesised law coefficient by coefficient to 1e-9 up to degree 8.

mod common;

use common::series;
use nalgebra::dmatrix;
use pamkit_hjb::{residual_check, synthesise, PolySystem};
use pamkit_poly::Poly;

#[test]
fn quadratic_input_term_matches_the_closed_form() {
    let (a, c, q, r) = (0.5, 0.3, 2.0, 1.5);
    let degree = 8u32;
    let k = degree as usize + 1;
    // s(x) = r a - q c x; u/x = -(s + sqrt(s² + r q)) / r.
    let s = series::padded(&[r * a, -q * c], k);
    let disc: Vec<f64> = series::mul(&s, &s)
        .iter()
        .enumerate()
        .map(|(i, v)| v + if i == 0 { r * q } else { 0.0 })
        .collect();
    let root = series::sqrt(&disc);
    let u_over_x: Vec<f64> = s.iter().zip(&root).map(|(a, b)| -(a + b) / r).collect();
    // u as a series in x (shift by one), then V' = -r u / (1 + 2 c u).
    let u_series: Vec<f64> = (0..k)
        .map(|i| if i == 0 { 0.0 } else { u_over_x[i - 1] })
        .collect();
    let denom: Vec<f64> = u_series
        .iter()
        .enumerate()
        .map(|(i, v)| 2.0 * c * v + if i == 0 { 1.0 } else { 0.0 })
        .collect();
    let vp = series::div(&u_series.iter().map(|v| -r * v).collect::<Vec<_>>(), &denom);

    let x = Poly::variable(2, 0);
    let u = Poly::variable(2, 1);
    let f = &(&x.scale(a) + &u) + &(&u * &u).scale(c);
    let sys = PolySystem::new(1, vec![f], dmatrix![q], dmatrix![r], None, None).unwrap();
    let law = synthesise(&sys, degree).unwrap().law;
    for j in 1..=degree as usize {
        let got = law.feedback[0].coefficient(&[j as u32]);
        let want = u_series[j];
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "u_{j}: {got} vs {want}"
        );
        let got = law.value.coefficient(&[j as u32 + 1]);
        let want = vp[j] / (j as f64 + 1.0);
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "V_{}: {got} vs {want}",
            j + 1
        );
    }
    let check = residual_check(&sys, &law, &[0.2, 0.1], 1, 3);
    assert!(check.observed_order > degree as f64 + 1.5, "{check:?}");
}
