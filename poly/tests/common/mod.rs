//! Shared helpers for the integration tests: random polynomials and an independent
//! reference evaluator.
#![allow(dead_code)]

use pamkit_poly::{monomial_basis, Poly};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// Fixed-seed proptest configuration (deterministic runs, nothing persisted).
pub fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(0x5eed_9a3c),
        failure_persistence: None,
        ..Config::default()
    }
}

/// Raw terms `(exp, coef)` with total degree <= `max_degree`, up to `max_terms` of them
/// (exponents may repeat).
pub fn terms(
    nvars: usize,
    max_degree: u32,
    max_terms: usize,
) -> impl Strategy<Value = Vec<(Vec<u32>, f64)>> {
    let basis = monomial_basis(nvars, 0, max_degree);
    let n = basis.len();
    prop::collection::vec((0..n, -2.0..2.0f64), 0..=max_terms).prop_map(move |picks| {
        picks
            .into_iter()
            .map(|(k, c)| (basis[k].clone(), c))
            .collect()
    })
}

/// A random polynomial of degree <= `max_degree`.
pub fn poly(nvars: usize, max_degree: u32, max_terms: usize) -> impl Strategy<Value = Poly> {
    terms(nvars, max_degree, max_terms).prop_map(move |t| Poly::from_terms(nvars, t).unwrap())
}

/// A random point with coordinates in [-r, r].
pub fn point(nvars: usize, r: f64) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-r..r, nvars)
}

/// Reference evaluation straight from the definition, with `powi`, independent of the
/// crate's storage and evaluation code.
pub fn naive_eval(terms: &[(Vec<u32>, f64)], x: &[f64]) -> f64 {
    terms
        .iter()
        .map(|(e, c)| {
            c * e
                .iter()
                .zip(x)
                .map(|(&k, &xi)| xi.powi(k as i32))
                .product::<f64>()
        })
        .sum()
}

/// `Σ |c| |x|^a`: a scale for rounding-error tolerances of evaluations at `x`.
pub fn abs_eval(p: &Poly, x: &[f64]) -> f64 {
    let ax: Vec<f64> = x.iter().map(|v| v.abs()).collect();
    p.terms()
        .map(|(e, c)| {
            c.abs()
                * e.iter()
                    .zip(&ax)
                    .map(|(&k, &xi)| xi.powi(k as i32))
                    .product::<f64>()
        })
        .sum()
}

/// Owned copy of a polynomial's terms.
pub fn term_list(p: &Poly) -> Vec<(Vec<u32>, f64)> {
    p.terms().map(|(e, c)| (e.to_vec(), c)).collect()
}

/// Asserts `|a - b| <= tol`, with a message.
#[track_caller]
pub fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b} (tol {tol})");
}

/// Largest coefficient difference between two polynomials (over the union of their terms).
pub fn max_coef_diff(p: &Poly, q: &Poly) -> f64 {
    p.sub(q).terms().map(|(_, c)| c.abs()).fold(0.0, f64::max)
}
