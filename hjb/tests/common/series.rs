//! Truncated univariate power series as coefficient vectors, written independently of the
//! polynomial crate: products, square roots and quotients by the Cauchy recurrences.
#![allow(dead_code)]

/// `a · b` to `a.len()` coefficients.
pub fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let k = a.len();
    (0..k)
        .map(|i| {
            (0..=i)
                .map(|j| a[j] * b.get(i - j).copied().unwrap_or(0.0))
                .sum()
        })
        .collect()
}

/// `sqrt(p)` for `p[0] > 0`: `s_0 = √p_0`, `s_i = (p_i - Σ_{0<j<i} s_j s_{i-j}) / (2 s_0)`.
pub fn sqrt(p: &[f64]) -> Vec<f64> {
    let k = p.len();
    let mut s = vec![0.0; k];
    s[0] = p[0].sqrt();
    for i in 1..k {
        let acc: f64 = (1..i).map(|j| s[j] * s[i - j]).sum();
        s[i] = (p[i] - acc) / (2.0 * s[0]);
    }
    s
}

/// `a / b` for `b[0] ≠ 0`.
pub fn div(a: &[f64], b: &[f64]) -> Vec<f64> {
    let k = a.len();
    let mut q = vec![0.0; k];
    for i in 0..k {
        let acc: f64 = (1..=i)
            .map(|j| b.get(j).copied().unwrap_or(0.0) * q[i - j])
            .sum();
        q[i] = (a[i] - acc) / b[0];
    }
    q
}

/// Pads (or cuts) polynomial coefficients to `k` entries.
pub fn padded(c: &[f64], k: usize) -> Vec<f64> {
    (0..k).map(|i| c.get(i).copied().unwrap_or(0.0)).collect()
}
