//! The polynomial-system JSON contract of `pamkit synth hjb --system FILE` (DESIGN.md).

use nalgebra::DMatrix;
use pamkit_poly::Poly;
use serde::Deserialize;

use super::system::PolySystem;
use crate::HjbError;

/// The file form of a control-affine problem:
///
/// ```json
/// {"n": N, "m": M, "f": [poly x N], "g": [[poly x M] x N], "q": [[N x N]], "r": [[M x M]]}
/// ```
///
/// meaning `x' = f(x) + g(x) u`, cost `J = 1/2 ∫ (x'Qx + u'Ru) dt` (polynomials in the `N`
/// state variables, matrices as lists of rows). Two optional fields extend the contract
/// additively: `"cross": [[N x M]]`, the weight `N` of a cost term `x'N u` (that is
/// `1/2 · 2x'Nu` inside the integral), and `"l": poly` in the `N + M` variables
/// `(x, u)`, the higher-order cost `l(x, u)` (degree `≥ 3`). Unknown fields are rejected.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemFile {
    /// Number of states.
    pub n: usize,
    /// Number of inputs.
    pub m: usize,
    /// Drift `f(x)`, `n` polynomials.
    pub f: Vec<Poly>,
    /// Input matrix `g(x)`, `n` rows of `m` polynomials.
    pub g: Vec<Vec<Poly>>,
    /// State weight `Q`, `n` rows of `n`.
    pub q: Vec<Vec<f64>>,
    /// Input weight `R`, `m` rows of `m`.
    pub r: Vec<Vec<f64>>,
    /// Optional cross weight `N`, `n` rows of `m`.
    #[serde(default)]
    pub cross: Option<Vec<Vec<f64>>>,
    /// Optional higher-order cost `l(x, u)` in `n + m` variables.
    #[serde(default)]
    pub l: Option<Poly>,
}

impl SystemFile {
    /// Parses JSON text (errors name the field, line and column).
    pub fn from_json(text: &str) -> Result<SystemFile, HjbError> {
        serde_json::from_str(text).map_err(|e| HjbError::json(&e))
    }

    /// Checks every field against `n` and `m` and builds the problem.
    ///
    /// # Errors
    /// [`HjbError::Invalid`] naming the field (`f`, `g[1]`, `q`, `r[0]`, `cross`, `l`, ...).
    pub fn into_system(self) -> Result<PolySystem, HjbError> {
        let (n, m) = (self.n, self.m);
        if self.f.len() != n {
            return Err(HjbError::invalid(
                "f",
                format!("has {} entries, n is {n}", self.f.len()),
            ));
        }
        if self.g.len() != n {
            return Err(HjbError::invalid(
                "g",
                format!("has {} rows, n is {n}", self.g.len()),
            ));
        }
        for (i, row) in self.g.iter().enumerate() {
            if row.len() != m {
                return Err(HjbError::invalid(
                    format!("g[{i}]"),
                    format!("has {} entries, m is {m}", row.len()),
                ));
            }
        }
        let q = matrix("q", &self.q, n, n)?;
        let r = matrix("r", &self.r, m, m)?;
        let cross = match &self.cross {
            Some(c) => Some(matrix("cross", c, n, m)?),
            None => None,
        };
        PolySystem::control_affine(&self.f, &self.g, q, r, cross, self.l)
    }
}

fn matrix(field: &str, rows: &[Vec<f64>], nr: usize, nc: usize) -> Result<DMatrix<f64>, HjbError> {
    if rows.len() != nr {
        return Err(HjbError::invalid(
            field,
            format!("has {} rows, expected {nr}", rows.len()),
        ));
    }
    for (i, row) in rows.iter().enumerate() {
        if row.len() != nc {
            return Err(HjbError::invalid(
                format!("{field}[{i}]"),
                format!("has {} entries, expected {nc}", row.len()),
            ));
        }
    }
    Ok(DMatrix::from_fn(nr, nc, |i, j| rows[i][j]))
}
