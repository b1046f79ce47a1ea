//! A validated polynomial optimal-control problem `x' = F(x, u)`, cost `L(x, u)`.

use nalgebra::DMatrix;
use pamkit_poly::Poly;

use crate::HjbError;

/// The problem of seed 001 eq. 6-8: dynamics `x' = F(x, u) = A x + B u + f(x, u)` with
/// polynomial `F`, `F(0, 0) = 0`, and running cost
/// `L(x, u) = 1/2 x'Q x + x'N u + 1/2 u'R u + l(x, u)` with `l` of degree `≥ 3`.
///
/// All polynomials are in the `n + m` variables `(x_0, …, x_{n-1}, u_0, …, u_{m-1})`.
#[derive(Clone, Debug)]
pub struct PolySystem {
    n: usize,
    m: usize,
    dynamics: Vec<Poly>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    cross: DMatrix<f64>,
    extra_cost: Poly,
}

impl PolySystem {
    /// Validates a problem. `dynamics` are the `n` components of `F` in `n + m` variables,
    /// `q` is `n×n`, `r` is `m×m`, `cross` (`N`, default zero) is `n×m`, `extra_cost` (`l`,
    /// default zero) is in `n + m` variables with no terms of degree below 3.
    ///
    /// `q` must be positive semi-definite (its symmetric part, checked here); symmetry of `q`
    /// and `r` and definiteness of `r` are checked by the Riccati stage.
    ///
    /// # Errors
    /// [`HjbError::Invalid`] naming `f`, `f[i]`, `q`, `r`, `cross` or `l`.
    pub fn new(
        m: usize,
        dynamics: Vec<Poly>,
        q: DMatrix<f64>,
        r: DMatrix<f64>,
        cross: Option<DMatrix<f64>>,
        extra_cost: Option<Poly>,
    ) -> Result<PolySystem, HjbError> {
        let n = dynamics.len();
        if n == 0 {
            return Err(HjbError::invalid("f", "needs at least one state"));
        }
        if m == 0 {
            return Err(HjbError::invalid("m", "needs at least one input"));
        }
        for (i, p) in dynamics.iter().enumerate() {
            check_poly(&format!("f[{i}]"), p, n + m)?;
            if p.constant_term() != 0.0 {
                return Err(HjbError::invalid(
                    format!("f[{i}]"),
                    format!(
                        "the origin must be an equilibrium, but f[{i}](0, 0) = {}",
                        p.constant_term()
                    ),
                ));
            }
        }
        check_matrix("q", &q, n, n)?;
        check_positive_semidefinite("q", &q)?;
        check_matrix("r", &r, m, m)?;
        let cross = cross.unwrap_or_else(|| DMatrix::zeros(n, m));
        check_matrix("cross", &cross, n, m)?;
        let extra_cost = extra_cost.unwrap_or_else(|| Poly::zero(n + m));
        check_poly("l", &extra_cost, n + m)?;
        if extra_cost.terms().any(|(e, _)| e.iter().sum::<u32>() < 3) {
            return Err(HjbError::invalid(
                "l",
                "must have no terms of degree below 3 (put quadratic terms in q, r, cross)",
            ));
        }
        Ok(PolySystem {
            n,
            m,
            dynamics,
            q,
            r,
            cross,
            extra_cost,
        })
    }

    /// The control-affine problem `x' = f(x) + g(x) u` (the DESIGN.md system contract) with
    /// `f` (`n` polynomials) and `g` (`n` rows of `m` polynomials) in the `n` state variables.
    ///
    /// # Errors
    /// As [`PolySystem::new`], plus [`HjbError::Invalid`] naming `g` or `g[i][j]` for a wrong
    /// shape or number of variables.
    pub fn control_affine(
        f: &[Poly],
        g: &[Vec<Poly>],
        q: DMatrix<f64>,
        r: DMatrix<f64>,
        cross: Option<DMatrix<f64>>,
        extra_cost: Option<Poly>,
    ) -> Result<PolySystem, HjbError> {
        let n = f.len();
        if g.len() != n {
            return Err(HjbError::invalid(
                "g",
                format!("has {} rows, f has {n} entries", g.len()),
            ));
        }
        let m = g.first().map_or(0, Vec::len);
        let total = n + m;
        let lift: Vec<Poly> = (0..n).map(|i| Poly::variable(total, i)).collect();
        let mut dynamics = Vec::with_capacity(n);
        for (i, (fi, gi)) in f.iter().zip(g).enumerate() {
            check_poly(&format!("f[{i}]"), fi, n)?;
            if gi.len() != m {
                return Err(HjbError::invalid(
                    format!("g[{i}]"),
                    format!("has {} entries, g[0] has {m}", gi.len()),
                ));
            }
            let mut row = fi.compose(&lift).map_err(poly_error(format!("f[{i}]")))?;
            for (j, gij) in gi.iter().enumerate() {
                check_poly(&format!("g[{i}][{j}]"), gij, n)?;
                let lifted = gij
                    .compose(&lift)
                    .map_err(poly_error(format!("g[{i}][{j}]")))?;
                row = &row + &(&lifted * &Poly::variable(total, n + j));
            }
            dynamics.push(row);
        }
        PolySystem::new(m, dynamics, q, r, cross, extra_cost)
    }

    /// Number of states `n`.
    pub fn nstates(&self) -> usize {
        self.n
    }

    /// Number of inputs `m`.
    pub fn ninputs(&self) -> usize {
        self.m
    }

    /// The components of `F(x, u)`, in `n + m` variables.
    pub fn dynamics(&self) -> &[Poly] {
        &self.dynamics
    }

    /// The state weight `Q`.
    pub fn q(&self) -> &DMatrix<f64> {
        &self.q
    }

    /// The input weight `R`.
    pub fn r(&self) -> &DMatrix<f64> {
        &self.r
    }

    /// The cross weight `N`.
    pub fn cross(&self) -> &DMatrix<f64> {
        &self.cross
    }

    /// `(A, B)`: the Jacobians of `F` at the origin.
    pub fn linearisation(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let total = self.n + self.m;
        let mut exp = vec![0u32; total];
        let mut jac = DMatrix::zeros(self.n, total);
        for k in 0..total {
            exp[k] = 1;
            for (i, p) in self.dynamics.iter().enumerate() {
                jac[(i, k)] = p.coefficient(&exp);
            }
            exp[k] = 0;
        }
        (
            jac.columns(0, self.n).into_owned(),
            jac.columns(self.n, self.m).into_owned(),
        )
    }

    /// The running cost `L(x, u)` as one polynomial in `n + m` variables.
    pub fn running_cost(&self) -> Poly {
        let total = self.n + self.m;
        let v = |k: usize| Poly::variable(total, k);
        let mut cost = self.extra_cost.clone();
        for i in 0..self.n {
            for j in 0..self.n {
                cost = &cost + &(&v(i) * &v(j)).scale(0.5 * self.q[(i, j)]);
            }
            for j in 0..self.m {
                cost = &cost + &(&v(i) * &v(self.n + j)).scale(self.cross[(i, j)]);
            }
        }
        for i in 0..self.m {
            for j in 0..self.m {
                cost = &cost + &(&v(self.n + i) * &v(self.n + j)).scale(0.5 * self.r[(i, j)]);
            }
        }
        cost
    }
}

fn poly_error(field: String) -> impl FnOnce(pamkit_poly::PolyError) -> HjbError {
    move |e| HjbError::invalid(field, e.to_string())
}

fn check_poly(field: &str, p: &Poly, nvars: usize) -> Result<(), HjbError> {
    if p.nvars() != nvars {
        return Err(HjbError::invalid(
            field,
            format!("has nvars = {}, expected {nvars}", p.nvars()),
        ));
    }
    if let Some((e, c)) = p.terms().find(|(_, c)| !c.is_finite()) {
        return Err(HjbError::invalid(
            field,
            format!("coefficient of {e:?} is {c}"),
        ));
    }
    Ok(())
}

/// The symmetric part of `m` has no eigenvalue below `-1e-12` times its largest magnitude
/// (rounding), so that the cost `x' m x` is bounded below.
fn check_positive_semidefinite(field: &str, m: &DMatrix<f64>) -> Result<(), HjbError> {
    let sym = (m + m.transpose()) * 0.5;
    let eig = sym.symmetric_eigenvalues();
    let scale = eig.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let min = eig.iter().copied().fold(f64::INFINITY, f64::min);
    if min < -1e-12 * scale {
        return Err(HjbError::invalid(
            field,
            format!("must be positive semi-definite, has eigenvalue {min:e}"),
        ));
    }
    Ok(())
}

fn check_matrix(field: &str, m: &DMatrix<f64>, rows: usize, cols: usize) -> Result<(), HjbError> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(HjbError::invalid(
            field,
            format!("is {}x{}, expected {rows}x{cols}", m.nrows(), m.ncols()),
        ));
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(HjbError::invalid(field, "has non-finite entries"));
    }
    Ok(())
}
