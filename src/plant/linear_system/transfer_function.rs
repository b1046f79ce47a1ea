//! SISO transfer functions `num(s)/den(s)` in descending powers of `s` (module docs of
//! [`super`]): validation, order, frequency response and DC gain.

use super::{check_finite, LinearSystemError};
use nalgebra::Complex;
use serde::{Deserialize, Serialize};

/// A proper SISO transfer function `num(s)/den(s)`, coefficients in
/// descending powers of `s`. Invariants (enforced by [`TransferFunction::new`]
/// and by deserialisation): finite coefficients, `den[0] != 0`, no leading
/// zeros in `num` (except the zero polynomial `[0.0]`), `deg num <= deg den`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawTransferFunction")]
pub struct TransferFunction {
    pub(super) num: Vec<f64>,
    pub(super) den: Vec<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTransferFunction {
    num: Vec<f64>,
    den: Vec<f64>,
}

impl TryFrom<RawTransferFunction> for TransferFunction {
    type Error = LinearSystemError;
    fn try_from(raw: RawTransferFunction) -> Result<Self, Self::Error> {
        Self::new(raw.num, raw.den)
    }
}

fn horner(coeffs: &[f64], s: Complex<f64>) -> Complex<f64> {
    coeffs
        .iter()
        .fold(Complex::new(0.0, 0.0), |acc, &c| acc * s + c)
}

impl TransferFunction {
    /// Validates and builds `num(s)/den(s)` (descending powers of `s`).
    /// Leading zeros of `num` are stripped; `den[0]` must be nonzero.
    pub fn new(num: Vec<f64>, den: Vec<f64>) -> Result<Self, LinearSystemError> {
        if num.is_empty() {
            return Err(LinearSystemError::EmptyCoefficients("num"));
        }
        if den.is_empty() {
            return Err(LinearSystemError::EmptyCoefficients("den"));
        }
        check_finite("num", &num)?;
        check_finite("den", &den)?;
        if den[0] == 0.0 {
            return Err(LinearSystemError::ZeroLeadingDenominator);
        }
        let first = num.iter().position(|&c| c != 0.0).unwrap_or(num.len() - 1);
        let num = num[first..].to_vec();
        if num.len() > den.len() {
            return Err(LinearSystemError::Improper(num.len() - 1, den.len() - 1));
        }
        Ok(Self { num, den })
    }

    /// Numerator coefficients, descending powers of `s`.
    pub fn num(&self) -> &[f64] {
        &self.num
    }

    /// Denominator coefficients, descending powers of `s`.
    pub fn den(&self) -> &[f64] {
        &self.den
    }

    /// Order of the system: the degree of the denominator.
    pub fn order(&self) -> usize {
        self.den.len() - 1
    }

    /// Evaluates `G(s)` at a complex `s` (Horner's scheme). Non-finite at a pole.
    pub fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        horner(&self.num, s) / horner(&self.den, s)
    }

    /// Frequency response `G(jω)`, `ω` in rad/s.
    pub fn frequency_response(&self, omega_rad_s: f64) -> Complex<f64> {
        self.eval(Complex::new(0.0, omega_rad_s))
    }

    /// Static gain `G(0) = num[last]/den[last]`; error for a pole at `s = 0`.
    pub fn dc_gain(&self) -> Result<f64, LinearSystemError> {
        let a0 = self.den[self.den.len() - 1];
        if a0 == 0.0 {
            return Err(LinearSystemError::PoleAtOrigin(self.den.len() - 1));
        }
        Ok(self.num[self.num.len() - 1] / a0)
    }
}
