//! The built-in check of a synthesised law: the HJB residual at sample points.

use pamkit_poly::Poly;

use super::law::Law;
use super::system::PolySystem;

/// `H(x, ∇V(x), u(x)) = ∇V(x) · F(x, u(x)) + L(x, u(x))`, the residual of the HJB equation
/// (seed 001 eq. 11) of the truncated solution at `x`. For a law of degree `k` it is
/// `O(|x|^(k+2))`: every lower degree vanishes by construction.
///
/// `law` must have been synthesised for `system` (same `n` and `m`); `x.len()` must be `n`.
pub fn hjb_residual(system: &PolySystem, law: &Law, x: &[f64]) -> f64 {
    residual_with_cost(system, &system.running_cost(), law, x)
}

fn residual_with_cost(system: &PolySystem, cost: &Poly, law: &Law, x: &[f64]) -> f64 {
    let n = system.nstates();
    let mut xu: Vec<f64> = x.to_vec();
    xu.extend(law.feedback.iter().map(|p| p.eval(x)));
    let mut grad = vec![0.0; n];
    law.value.eval_with_gradient(x, &mut grad);
    let drift: f64 = grad
        .iter()
        .zip(system.dynamics())
        .map(|(g, f)| g * f.eval(&xu))
        .sum();
    drift + cost.eval(&xu)
}

/// The HJB residual on spheres of decreasing radius and the order it decays with.
#[derive(Clone, Debug)]
pub struct ResidualCheck {
    /// The radii sampled.
    pub radii: Vec<f64>,
    /// `max |H|` over the sample directions at each radius.
    pub max_abs_residual: Vec<f64>,
    /// The decay order between the last two radii, `log(H₁/H₂) / log(ρ₁/ρ₂)`; about `k + 2`
    /// for a correct law of degree `k` (higher where the next term happens to vanish).
    pub observed_order: f64,
}

/// Samples [`hjb_residual`] in `directions` pseudo-random unit directions (seeded by `seed`,
/// reproducible) at each radius in `radii` (at least two, decreasing).
pub fn residual_check(
    system: &PolySystem,
    law: &Law,
    radii: &[f64],
    directions: usize,
    seed: u64,
) -> ResidualCheck {
    let n = system.nstates();
    let cost = system.running_cost();
    let mut state = seed ^ 0x9e37_79b9_7f4a_7c15;
    let mut dirs = Vec::with_capacity(directions);
    for _ in 0..directions.max(1) {
        let d: Vec<f64> = (0..n).map(|_| uniform(&mut state)).collect();
        let norm = d.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-300);
        dirs.push(d.into_iter().map(|v| v / norm).collect::<Vec<_>>());
    }
    let max_abs_residual: Vec<f64> = radii
        .iter()
        .map(|&rho| {
            dirs.iter()
                .map(|d| {
                    let x: Vec<f64> = d.iter().map(|v| v * rho).collect();
                    residual_with_cost(system, &cost, law, &x).abs()
                })
                .fold(0.0, f64::max)
        })
        .collect();
    let k = radii.len();
    let observed_order = if k >= 2 {
        (max_abs_residual[k - 2] / max_abs_residual[k - 1]).ln()
            / (radii[k - 2] / radii[k - 1]).ln()
    } else {
        f64::NAN
    };
    ResidualCheck {
        radii: radii.to_vec(),
        max_abs_residual,
        observed_order,
    }
}

/// Splitmix64 mapped to `[-1, 1)`.
fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    2.0 * ((z >> 11) as f64 / (1u64 << 53) as f64) - 1.0
}
