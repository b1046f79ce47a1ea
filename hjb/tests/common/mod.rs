//! Shared test helpers: a tiny seeded LCG and random matrices.
#![allow(dead_code)]

use nalgebra::DMatrix;

/// 64-bit linear congruential generator (Knuth's MMIX constants).
pub struct Lcg(u64);

impl Lcg {
    pub fn new(seed: u64) -> Self {
        Lcg(seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407))
    }

    /// Uniform in `[-1, 1)` from the top 53 bits.
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = (self.0 >> 11) as f64 / (1u64 << 53) as f64;
        2.0 * u - 1.0
    }

    /// Uniform integer in `lo..=hi`.
    pub fn range(&mut self, lo: usize, hi: usize) -> usize {
        let u = 0.5 * (self.next_f64() + 1.0);
        (lo + (u * (hi - lo + 1) as f64) as usize).min(hi)
    }

    pub fn matrix(&mut self, rows: usize, cols: usize) -> DMatrix<f64> {
        DMatrix::from_fn(rows, cols, |_, _| self.next_f64())
    }

    /// Symmetric positive definite `L L' + I`.
    pub fn spd(&mut self, n: usize) -> DMatrix<f64> {
        let l = self.matrix(n, n);
        &l * l.transpose() + DMatrix::identity(n, n)
    }
}

/// `‖X - Y‖_F / max(1, ‖Y‖_F)`.
pub fn rel_err(x: &DMatrix<f64>, y: &DMatrix<f64>) -> f64 {
    (x - y).norm() / y.norm().max(1.0)
}

/// CARE residual written out independently of the crate.
pub fn care_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> f64 {
    let rinv = r.clone().try_inverse().unwrap();
    let pbn = p * b + n;
    let res = a.transpose() * p + p * a - &pbn * rinv * pbn.transpose() + q;
    res.norm() / q.norm().max(1.0)
}

/// `max Re λ(m)`.
pub fn abscissa(m: &DMatrix<f64>) -> f64 {
    m.clone()
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Reciprocal condition number `σ_min/σ_max` of the controllability matrix `[B, AB, …]`.
pub fn controllability_rcond(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    let (n, m) = (b.nrows(), b.ncols());
    let mut ctrb = DMatrix::<f64>::zeros(n, n * m);
    let mut blk = b.clone();
    for k in 0..n {
        ctrb.view_mut((0, k * m), (n, m)).copy_from(&blk);
        blk = a * blk;
    }
    let sv = ctrb.singular_values();
    sv.min() / sv.max()
}

pub mod series;

/// `P` with `V₂ = 1/2 x'P x` read off a value polynomial's quadratic coefficients.
pub fn quadratic_matrix(value: &pamkit_poly::Poly, n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(n, n, |i, j| {
        let mut e = vec![0u32; n];
        e[i] += 1;
        e[j] += 1;
        let c = value.coefficient(&e);
        if i == j {
            2.0 * c
        } else {
            c
        }
    })
}

/// `K` with `u₁ = -K x` read off the feedback's linear coefficients.
pub fn linear_gain(feedback: &[pamkit_poly::Poly], n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(feedback.len(), n, |j, i| {
        let mut e = vec![0u32; n];
        e[i] = 1;
        -feedback[j].coefficient(&e)
    })
}

/// `max |p_a - q_a| / max(1, |q_a|)` over the union of both polynomials' terms.
pub fn coefficient_error(p: &pamkit_poly::Poly, q: &pamkit_poly::Poly) -> f64 {
    p.terms()
        .chain(q.terms())
        .map(|(e, _)| {
            let (a, b) = (p.coefficient(e), q.coefficient(e));
            (a - b).abs() / b.abs().max(1.0)
        })
        .fold(0.0, f64::max)
}
