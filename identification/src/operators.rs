//! The play and shift operators of the Prandtl-Ishlinskii models (seed 003 eq. 6-9), the one
//! implementation that the fits here and the plant's hysteresis both use.
//!
//! ```text
//!   y_j(k) = max(z(k) - r_j, min(z(k) + r_j, y_j(k-1)))     play, threshold r_j >= 0 (eq. 6)
//!   W_l(k) = max(c_l z(k), min(z(k), W_l(k-1)))             shift, factor c_l > 0     (eq. 8)
//! ```
//!
//! Both are generic over [`Scalar`] (the branch taken follows the real part), so the plant can
//! differentiate its hysteresis force with dual numbers.

use faer::Mat;
use pamkit_poly::Scalar;

/// The play operator (eq. 6): output for input `z` given the previous output `prev`.
#[inline]
pub fn play<T: Scalar>(z: T, r: f64, prev: f64) -> T {
    let zr = z.re();
    if zr - r > (zr + r).min(prev) {
        z - r
    } else if zr + r < prev {
        z + r
    } else {
        T::from(prev)
    }
}

/// The shift operator (eq. 8): output for input `z` given the previous output `prev`.
#[inline]
pub fn shift<T: Scalar>(z: T, c: f64, prev: f64) -> T {
    let zr = z.re();
    if c * zr > zr.min(prev) {
        z * c
    } else if zr < prev {
        z
    } else {
        T::from(prev)
    }
}

/// Which operator a column of [`operator_columns`] holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Operator {
    /// Play with threshold `r`.
    Play(f64),
    /// Shift with factor `c`.
    Shift(f64),
}

impl Operator {
    /// One step of the operator.
    #[inline]
    pub fn step(self, z: f64, prev: f64) -> f64 {
        match self {
            Operator::Play(r) => play(z, r, prev),
            Operator::Shift(c) => shift(z, c, prev),
        }
    }
}

/// Runs every operator over the whole `input` from its initial memory `initial[j]` (the
/// `y_j0`, `W_l0` of eq. 7, 9); column `j` of the result is operator `j`'s output series.
pub fn operator_columns(input: &[f64], operators: &[Operator], initial: &[f64]) -> Mat<f64> {
    let mut out = Mat::<f64>::zeros(input.len(), operators.len());
    for (j, (op, &y0)) in operators.iter().zip(initial).enumerate() {
        let mut col = out.col_mut(j);
        let mut prev = y0;
        for (k, &z) in input.iter().enumerate() {
            prev = op.step(z, prev);
            col[k] = prev;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn play_matches_its_max_min_definition() {
        for &(z, r, prev) in &[
            (0.3f64, 0.1, 0.0),
            (-0.3, 0.1, 0.0),
            (0.05, 0.1, 0.0),
            (1.0, 0.0, 5.0),
        ] {
            let expected = (z - r).max((z + r).min(prev));
            assert_relative_eq!(play(z, r, prev), expected);
        }
        for &(z, c, prev) in &[
            (1.0f64, 0.5f64, 0.8),
            (2.0, 0.5, 0.8),
            (0.3, 0.7, 0.8),
            (-1.0, 0.5, 0.0),
        ] {
            let expected = (c * z).max(z.min(prev));
            assert_relative_eq!(shift(z, c, prev), expected);
        }
    }

    #[test]
    fn a_play_column_traces_the_parallelogram() {
        let input: Vec<f64> = (0..=10)
            .chain((0..10).rev())
            .map(|i| 0.1 * i as f64)
            .collect();
        let cols = operator_columns(&input, &[Operator::Play(0.25)], &[0.0]);
        assert_relative_eq!(cols[(2, 0)], 0.0);
        assert_relative_eq!(cols[(10, 0)], 0.75, epsilon = 1e-12);
        assert_relative_eq!(cols[(13, 0)], 0.75, epsilon = 1e-12);
        assert_relative_eq!(cols[(20, 0)], 0.25, epsilon = 1e-12);
    }
}
