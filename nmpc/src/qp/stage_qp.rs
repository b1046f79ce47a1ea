//! The Gauss-Newton QP of one linearisation in its multiple-shooting (sparse) form: the state
//! and input steps of every stage are variables, the linearised dynamics are equalities.
//!
//! ```text
//!   min  sum_{p=1}^{H} 1/2 dx_p^T Q_p dx_p + q_p^T dx_p
//!      + sum_{i=0}^{H-1} 1/2 du_i^T R_i du_i + r_i^T du_i + 1/2 ||rho_i + C (du_i - du_{i-1})||^2
//!   s.t. dx_0 = 0,  dx_{i+1} = A_i dx_i + B_i du_i                     (i = 0..H-1)
//!        lower_i <= du_i <= upper_i                                    (input bounds)
//!        dx_H[s] = gap_s                                               (terminal equalities)
//!        state_lower_{p,k} <= dx_p[s_k] <= state_upper_{p,k}           (state bounds)
//!        rate_lower_i <= S (du_i - du_{i-1}) <= rate_upper_i           (rate limits)
//! ```
//!
//! with `du_{-1} = 0` (the input applied last is data, not a variable: it is inside `rho_0`
//! and the rate bounds). Eliminating the states by `dx_p = sum_{i<p} A_{p-1}..A_{i+1} B_i du_i`
//! gives back the condensed QP of [`crate::qp::CondensedQp`] exactly (the linearisation
//! point is a simulated trajectory, so the dynamics have no defects). Its size is linear in
//! the horizon `H`: `H (n + m)` variables, blocks of `n x n`, `n x m`, `m x m`.
//!
//! Storage: every block row-major, stage after stage; `B_i` includes the input scale.

/// The stage-wise QP of a horizon of `horizon` stages, `nx` states, `nu` inputs; the values
/// change every sample, the shape never.
#[derive(Clone, Debug, PartialEq)]
pub struct StageQp {
    /// Stages `H`.
    pub horizon: usize,
    /// States per stage `n`.
    pub nx: usize,
    /// Inputs per stage `m`.
    pub nu: usize,
    /// `A_i`, `H` blocks `n x n`.
    pub a: Vec<f64>,
    /// `B_i`, `H` blocks `n x m`.
    pub b: Vec<f64>,
    /// `Q_p`, `H + 1` blocks `n x n` (block 0 unused: `dx_0 = 0`), symmetric.
    pub q_hess: Vec<f64>,
    /// `q_p`, `H + 1` vectors of `n`.
    pub q_grad: Vec<f64>,
    /// `R_i`, `H` blocks `m x m`, symmetric.
    pub r_hess: Vec<f64>,
    /// `r_i`, `H` vectors of `m`.
    pub r_grad: Vec<f64>,
    /// Whether stage `p` (`0..=H`) may have a state cost `Q_p`, `q_p` (part of the shape:
    /// the others must stay zero, so a back end may eliminate their states). All by
    /// [`StageQp::zeros`].
    pub costed: Vec<bool>,
    /// Whether `R_i` (`i = 0..H`) may have entries off its diagonal (part of the shape like
    /// `costed`: the others must stay diagonal, so a sparse back end stores only the
    /// diagonal). All by [`StageQp::zeros`].
    pub coupled: Vec<bool>,
    /// The diagonal of `C` (one per input), empty for no rate weights.
    pub rate: Vec<f64>,
    /// `rho_i`, `H` vectors of `m` (used when `rate` is not empty).
    pub rate_residual: Vec<f64>,
    /// Input-step lower bounds, `H m`.
    pub lower: Vec<f64>,
    /// Input-step upper bounds, `H m`.
    pub upper: Vec<f64>,
    /// States held by terminal equalities.
    pub terminal_states: Vec<usize>,
    /// Their required `dx_H` values.
    pub terminal_gap: Vec<f64>,
    /// States with bounds along the horizon (`k` indexes this list).
    pub bound_states: Vec<usize>,
    /// Lower bounds of `dx_p[s_k]`, row `(p - 1) K + k` for `p = 1..=H`.
    pub state_lower: Vec<f64>,
    /// Upper bounds of `dx_p[s_k]`, same layout.
    pub state_upper: Vec<f64>,
    /// The diagonal of `S` in the rate rows (one per input), empty for no rate limits.
    pub rate_scale: Vec<f64>,
    /// Lower bounds of the rate rows, `H m`.
    pub rate_lower: Vec<f64>,
    /// Upper bounds of the rate rows, `H m`.
    pub rate_upper: Vec<f64>,
}

impl StageQp {
    /// A zero QP: `horizon` stages of `nx` states and `nu` inputs, rate weights if
    /// `rate_weights`, terminal equalities on `terminal_states`, bounds on `bound_states`,
    /// rate limits if `rate_limits`.
    pub fn zeros(
        horizon: usize,
        nx: usize,
        nu: usize,
        rate_weights: bool,
        terminal_states: &[usize],
        bound_states: &[usize],
        rate_limits: bool,
    ) -> StageQp {
        let h = horizon;
        let (hu, nb) = (h * nu, h * bound_states.len());
        let if_rate = |on: bool, len: usize| vec![0.0; if on { len } else { 0 }];
        StageQp {
            horizon: h,
            nx,
            nu,
            a: vec![0.0; h * nx * nx],
            b: vec![0.0; h * nx * nu],
            q_hess: vec![0.0; (h + 1) * nx * nx],
            q_grad: vec![0.0; (h + 1) * nx],
            r_hess: vec![0.0; h * nu * nu],
            r_grad: vec![0.0; hu],
            costed: vec![true; h + 1],
            coupled: vec![true; h],
            rate: if_rate(rate_weights, nu),
            rate_residual: if_rate(rate_weights, hu),
            lower: vec![0.0; hu],
            upper: vec![0.0; hu],
            terminal_states: terminal_states.to_vec(),
            terminal_gap: vec![0.0; terminal_states.len()],
            bound_states: bound_states.to_vec(),
            state_lower: vec![0.0; nb],
            state_upper: vec![0.0; nb],
            rate_scale: if_rate(rate_limits, nu),
            rate_lower: if_rate(rate_limits, hu),
            rate_upper: if_rate(rate_limits, hu),
        }
    }

    /// Whether the QP has rows beyond the input bounds.
    pub fn has_general_rows(&self) -> bool {
        !self.terminal_states.is_empty()
            || !self.bound_states.is_empty()
            || !self.rate_scale.is_empty()
    }

    /// `A_i`.
    pub fn a_block(&self, i: usize) -> &[f64] {
        let n2 = self.nx * self.nx;
        &self.a[i * n2..(i + 1) * n2]
    }

    /// `B_i`.
    pub fn b_block(&self, i: usize) -> &[f64] {
        let nm = self.nx * self.nu;
        &self.b[i * nm..(i + 1) * nm]
    }

    /// Whether every number is finite.
    pub fn is_finite(&self) -> bool {
        [
            &self.a,
            &self.b,
            &self.q_hess,
            &self.q_grad,
            &self.r_hess,
            &self.r_grad,
            &self.rate,
            &self.rate_residual,
            &self.lower,
            &self.upper,
            &self.terminal_gap,
            &self.state_lower,
            &self.state_upper,
            &self.rate_scale,
            &self.rate_lower,
            &self.rate_upper,
        ]
        .iter()
        .all(|v| all_finite(v))
    }
}

/// Entry `i` of a shape flag ([`StageQp::costed`], [`StageQp::coupled`]); a flag the vector
/// does not hold is `true`, the general case (a shorter vector never lets a back end drop
/// data).
pub(crate) fn flag(flags: &[bool], i: usize) -> bool {
    flags.get(i).copied().unwrap_or(true)
}

/// Whether every entry is finite: an infinity or a NaN has every exponent bit set. The test
/// ORs over the whole slice without a branch, so that it vectorises (it runs on every
/// sample's QP data).
fn all_finite(v: &[f64]) -> bool {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    !v.iter()
        .fold(false, |bad, x| bad | (x.to_bits() & EXPONENT == EXPONENT))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn is_finite_finds_every_non_finite_value_and_accepts_extreme_finite_ones() {
        let mut qp = StageQp::zeros(3, 2, 2, true, &[1], &[0], true);
        assert!(qp.is_finite());
        for v in [f64::MAX, -f64::MAX, f64::MIN_POSITIVE / 4.0, -0.0] {
            qp.b[5] = v;
            assert!(qp.is_finite(), "{v:e}");
        }
        for v in [f64::NAN, -f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut bad = qp.clone();
            bad.b[5] = v;
            assert!(!bad.is_finite(), "{v}");
            let mut bad = qp.clone();
            let last = bad.rate_upper.len() - 1;
            bad.rate_upper[last] = v;
            assert!(!bad.is_finite(), "{v} in the last array");
        }
    }
}
