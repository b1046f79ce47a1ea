//! The rest-to-rest polynomial transition (see the crate docs).

use crate::FlatnessError;

/// Highest supported smoothness: degree 2k + 1 = 21 keeps the monomial coefficients (up to
/// about 1.8e5 for k = 10) far from any loss of precision on [0, 1].
pub const MAX_SMOOTHNESS: u32 = 10;

/// A rest-to-rest shape `s(tau)` of smoothness `C^k`, degree `2k + 1`.
#[derive(Clone, Debug, PartialEq)]
pub struct RestToRest {
    smoothness: u32,
    /// Monomial coefficients of `s`, ascending.
    coefs: Vec<f64>,
}

fn binomial(n: u64, k: u64) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

impl RestToRest {
    /// The transition with `k` vanishing derivatives at both ends (`C^k`), `1 <= k <= 10`.
    pub fn new(smoothness: u32) -> Result<RestToRest, FlatnessError> {
        if !(1..=MAX_SMOOTHNESS).contains(&smoothness) {
            return Err(FlatnessError::Smoothness(smoothness));
        }
        let k = smoothness as usize;
        let mut coefs = vec![0.0; 2 * k + 2];
        // tau^(k+1) C(k+j, j) (1 - tau)^j, with (1 - tau)^j = sum_i C(j, i) (-tau)^i.
        for j in 0..=k {
            let c = binomial((k + j) as u64, j as u64);
            for i in 0..=j {
                let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                coefs[k + 1 + i] += c * sign * binomial(j as u64, i as u64);
            }
        }
        Ok(RestToRest { smoothness, coefs })
    }

    /// The smoothness `k`.
    pub fn smoothness(&self) -> u32 {
        self.smoothness
    }

    /// Polynomial degree `2k + 1`.
    pub fn degree(&self) -> usize {
        self.coefs.len() - 1
    }

    /// `out[n] = d^n s / d tau^n` for `n < out.len()` at `tau`, held constant outside
    /// `[0, 1]` (0 before, 1 after, derivatives 0). Allocates nothing.
    pub fn shape(&self, tau: f64, out: &mut [f64]) {
        out.iter_mut().for_each(|o| *o = 0.0);
        if tau <= 0.0 {
            return;
        }
        if tau >= 1.0 {
            if let Some(first) = out.first_mut() {
                *first = 1.0;
            }
            return;
        }
        // The monomial form starts at tau^(k+1) and is well conditioned near 0; near 1 it
        // cancels, so the upper half uses the symmetry s(tau) = 1 - s(1 - tau), i.e.
        // s^(n)(tau) = (-1)^(n+1) s^(n)(1 - tau) for n >= 1.
        let mirrored = tau > 0.5;
        let z = if mirrored { 1.0 - tau } else { tau };
        for (n, o) in out.iter_mut().enumerate() {
            // Horner on the n-th derivative: coefficient i contributes i!/(i-n)! c_i z^(i-n).
            let mut acc = 0.0;
            for i in (n..self.coefs.len()).rev() {
                let falling: f64 = (0..n).map(|r| (i - r) as f64).product();
                acc = acc * z + falling * self.coefs[i];
            }
            *o = match (mirrored, n) {
                (false, _) => acc,
                (true, 0) => 1.0 - acc,
                (true, n) if n % 2 == 1 => acc,
                (true, _) => -acc,
            };
        }
    }

    /// The move from `from` to `to` starting at `t0_s` and lasting `duration_s`, at time
    /// `t_s`: `out[n]` is the `n`-th time derivative. A zero duration is a jump at `t0_s`.
    pub fn sample(
        &self,
        t_s: f64,
        t0_s: f64,
        duration_s: f64,
        from: f64,
        to: f64,
        out: &mut [f64],
    ) {
        if duration_s <= 0.0 {
            out.iter_mut().for_each(|o| *o = 0.0);
            if let Some(first) = out.first_mut() {
                *first = if t_s >= t0_s { to } else { from };
            }
            return;
        }
        self.shape((t_s - t0_s) / duration_s, out);
        let delta = to - from;
        let mut scale = delta;
        for (n, o) in out.iter_mut().enumerate() {
            if n == 0 {
                *o = from + delta * *o;
            } else {
                scale /= duration_s;
                *o *= scale;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn quintic_is_the_minimum_jerk_profile() {
        let s = RestToRest::new(2).unwrap();
        let expected = [0.0, 0.0, 0.0, 10.0, -15.0, 6.0];
        for (c, e) in s.coefs.iter().zip(expected) {
            assert_relative_eq!(*c, e, epsilon = 1e-12);
        }
    }

    #[test]
    fn boundary_conditions_make_it_exactly_c_k() {
        // Directly on the monomial coefficients: s^(n)(0) = n! c_n and
        // s^(n)(1) = sum_i i!/(i-n)! c_i, compared with tolerances scaled by the size of the
        // terms summed (backward-error style), not by the clamped `shape`.
        for k in 1..=MAX_SMOOTHNESS {
            let s = RestToRest::new(k).unwrap();
            let at_one = |n: usize| {
                let terms = (n..s.coefs.len())
                    .map(|i| (0..n).map(|r| (i - r) as f64).product::<f64>() * s.coefs[i]);
                let (sum, size) = terms.fold((0.0, 0.0), |(a, b), t: f64| (a + t, b + t.abs()));
                (sum, size)
            };
            let (v1, size) = at_one(0);
            assert!((v1 - 1.0).abs() <= 1e-14 * size, "k = {k}: s(1) = {v1}");
            for n in 1..=k as usize {
                assert_eq!(s.coefs[n], 0.0, "k = {k}: s^({n})(0) must vanish");
                let (d1, size) = at_one(n);
                assert!(d1.abs() <= 1e-14 * size, "k = {k}: s^({n})(1) = {d1}");
            }
            assert_eq!(s.coefs[0], 0.0);
            // The (k+1)-th derivative does not vanish at 0: C^k and no more.
            assert!(s.coefs[k as usize + 1].abs() > 0.5, "k = {k}");
        }
    }

    #[test]
    fn derivatives_match_finite_differences_and_the_factored_form_and_rise_monotonically() {
        for k in [1u32, 2, 3, 4, 6] {
            let s = RestToRest::new(k).unwrap();
            let (mut a, mut b, mut c) = ([0.0; 4], [0.0; 4], [0.0; 4]);
            let h = 1e-6;
            let mut last = 0.0;
            for i in 1..100 {
                let tau = i as f64 / 100.0;
                s.shape(tau - h, &mut a);
                s.shape(tau, &mut b);
                s.shape(tau + h, &mut c);
                for d in 0..3 {
                    let fd = (c[d] - a[d]) / (2.0 * h);
                    assert!(
                        (fd - b[d + 1]).abs() < 1e-5 * (1.0 + b[d + 1].abs()),
                        "k = {k}, tau = {tau}, d = {d}"
                    );
                }
                // Against the factored closed form tau^(k+1) sum_j C(k+j, j) (1 - tau)^j.
                let factored: f64 = tau.powi(k as i32 + 1)
                    * (0..=k as u64)
                        .map(|j| binomial(k as u64 + j, j) * (1.0 - tau).powi(j as i32))
                        .sum::<f64>();
                assert_relative_eq!(b[0], factored, epsilon = 1e-12);
                assert!(b[0] >= last && b[1] >= 0.0);
                last = b[0];
            }
        }
    }

    #[test]
    fn sample_scales_by_amplitude_and_duration() {
        let s = RestToRest::new(3).unwrap();
        let (mut unit, mut out) = ([0.0; 4], [0.0; 4]);
        s.shape(0.3, &mut unit);
        s.sample(2.0 + 0.3 * 1.5, 2.0, 1.5, 0.1, 0.4, &mut out);
        assert_relative_eq!(out[0], 0.1 + 0.3 * unit[0], epsilon = 1e-12);
        assert_relative_eq!(out[1], 0.3 * unit[1] / 1.5, epsilon = 1e-12);
        assert_relative_eq!(out[3], 0.3 * unit[3] / 1.5f64.powi(3), epsilon = 1e-12);
        s.sample(1.0, 2.0, 0.0, 0.1, 0.4, &mut out);
        assert_eq!(out, [0.1, 0.0, 0.0, 0.0]);
        s.sample(2.0, 2.0, 0.0, 0.1, 0.4, &mut out);
        assert_eq!(out, [0.4, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn unsupported_smoothness_is_an_error() {
        assert_eq!(
            RestToRest::new(0).unwrap_err(),
            FlatnessError::Smoothness(0)
        );
        assert!(RestToRest::new(11)
            .unwrap_err()
            .to_string()
            .contains("C^11"));
    }
}
