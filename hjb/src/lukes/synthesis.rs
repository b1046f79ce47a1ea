//! Lukes' recursion: the value function degree by degree and the feedback with it.

use nalgebra::DMatrix;
use pamkit_poly::Poly;

use super::homogeneous::KroneckerSumSolver;
use super::law::Law;
use super::system::PolySystem;
use crate::{care, CareSolution, HjbError};

/// The outcome of [`synthesise`]: the law and the diagnostics of its linear part.
#[derive(Clone, Debug)]
pub struct Synthesis {
    /// Value function to degree `k + 1` and feedback to degree `k`.
    pub law: Law,
    /// The Riccati solution of the linearisation (`V₂ = 1/2 x'P x`, `u₁ = -K x`).
    pub riccati: CareSolution,
    /// `max Re λ(A - B K)` of the linear closed loop (negative: locally stabilising).
    pub closed_loop_spectral_abscissa: f64,
}

/// Synthesises the optimal feedback of `system` to degree `degree` (`k ≥ 1`) by Lukes'
/// method (see the crate docs for the equations and the cost convention).
///
/// # Errors
/// [`HjbError::Invalid`] for `degree = 0`; [`HjbError::Riccati`] when the linear-quadratic
/// part has no stabilising solution (unstabilisable `(A, B)`, non-positive-definite `R`,
/// asymmetric weights); [`HjbError::Singular`] if a degree's equation cannot be solved.
pub fn synthesise(system: &PolySystem, degree: u32) -> Result<Synthesis, HjbError> {
    if degree == 0 {
        return Err(HjbError::invalid("degree", "must be at least 1"));
    }
    // The degree and the monomials it implies (crate::limits), before any basis is built.
    crate::limits::check_degree("degree", system.nstates(), degree)?;
    let (n, m) = (system.nstates(), system.ninputs());
    let (a, b) = system.linearisation();
    let riccati = care(&a, &b, system.q(), system.r(), Some(system.cross()))?;
    let a_cl = &a - &b * &riccati.k;
    let solver = KroneckerSumSolver::new(&a_cl);
    let r_chol = system
        .r()
        .clone()
        .cholesky()
        .ok_or(HjbError::Riccati(crate::RiccatiError::RNotPositiveDefinite))?;

    let mut value = quadratic_form(&riccati.p, 0.5);
    let mut feedback: Vec<Poly> = (0..m).map(|j| linear_form(&riccati.k, j, -1.0)).collect();

    let cost = system.running_cost();
    let dyn_du: Vec<Vec<Poly>> = system
        .dynamics()
        .iter()
        .map(|f| (0..m).map(|j| f.derivative(n + j)).collect())
        .collect();
    let cost_du: Vec<Poly> = (0..m).map(|j| cost.derivative(n + j)).collect();

    for d in 2..=degree {
        // Known: V to degree d and u to degree d - 1, solving the HJB equation to degree d.
        let subs = state_and_input(n, &feedback);
        let grad = value.gradient();
        let mut h = cost.compose_truncated(&subs, d + 1).map_err(internal)?;
        for (gi, fi) in grad.iter().zip(system.dynamics()) {
            let fc = fi.compose_truncated(&subs, d).map_err(internal)?;
            h = &h + &product_part(gi, &fc, d + 1);
        }
        let w = solver.solve(&(-h.homogeneous_part(d + 1)), d + 1)?;
        value = &value + &w;
        // Stationarity H_u = 0 at degree d gives u^(d) (u^(d) itself enters only through R).
        let grad = value.gradient();
        let mut hu = Vec::with_capacity(m);
        for j in 0..m {
            let mut s = cost_du[j].compose_truncated(&subs, d).map_err(internal)?;
            for (gi, row) in grad.iter().zip(&dyn_du) {
                let fu = row[j].compose_truncated(&subs, d - 1).map_err(internal)?;
                s = &s + &product_part(gi, &fu, d);
            }
            hu.push(s.homogeneous_part(d));
        }
        let ud = solve_r(&r_chol, &hu);
        for (fj, uj) in feedback.iter_mut().zip(ud) {
            *fj = &*fj - &uj;
        }
    }
    Ok(Synthesis {
        law: Law::new(degree, feedback, value)?,
        closed_loop_spectral_abscissa: riccati.closed_loop_spectral_abscissa,
        riccati,
    })
}

/// `[a b]_degree`, the homogeneous part of degree `degree` of `a b`, from the products of
/// homogeneous parts only (the lower degrees of the Hamiltonian are known to vanish, so
/// forming them would be wasted work).
fn product_part(a: &Poly, b: &Poly, degree: u32) -> Poly {
    let mut out = Poly::zero(a.nvars());
    for j in 0..=degree {
        let aj = a.homogeneous_part(j);
        if aj.is_empty() {
            continue;
        }
        let bj = b.homogeneous_part(degree - j);
        if !bj.is_empty() {
            out = &out + &(&aj * &bj);
        }
    }
    out
}

/// `R⁻¹ h` for a vector of polynomials `h` (coefficientwise).
fn solve_r(r_chol: &nalgebra::Cholesky<f64, nalgebra::Dyn>, h: &[Poly]) -> Vec<Poly> {
    let m = h.len();
    let nvars = h[0].nvars();
    let rinv = r_chol.inverse();
    (0..m)
        .map(|i| (0..m).fold(Poly::zero(nvars), |acc, j| &acc + &h[j].scale(rinv[(i, j)])))
        .collect()
}

/// `[x_0, …, x_{n-1}, u_0(x), …]`: the substitution `(x, u) := (x, u(x))`.
fn state_and_input(n: usize, feedback: &[Poly]) -> Vec<Poly> {
    (0..n)
        .map(|i| Poly::variable(n, i))
        .chain(feedback.iter().cloned())
        .collect()
}

/// `c x'M x` as a polynomial in `n = M.nrows()` variables.
pub(crate) fn quadratic_form(mat: &DMatrix<f64>, c: f64) -> Poly {
    let n = mat.nrows();
    let terms = (0..n).flat_map(|i| {
        (0..n).map(move |j| {
            let mut e = vec![0u32; n];
            e[i] += 1;
            e[j] += 1;
            (e, c * mat[(i, j)])
        })
    });
    Poly::from_terms(n, terms).expect("exponents of n variables")
}

/// `c k x` for the row `k` of `mat`.
fn linear_form(mat: &DMatrix<f64>, k: usize, c: f64) -> Poly {
    let n = mat.ncols();
    let terms = (0..n).map(|i| {
        let mut e = vec![0u32; n];
        e[i] = 1;
        (e, c * mat[(k, i)])
    });
    Poly::from_terms(n, terms).expect("exponents of n variables")
}

fn internal(e: pamkit_poly::PolyError) -> HjbError {
    HjbError::invalid("system", e.to_string())
}
