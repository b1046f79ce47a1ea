//! Human-readable formatting, e.g. `2 x0^2 x1 - 3.5`.

use crate::poly::Poly;
use std::fmt;

/// Formats the terms from the highest degree down, like `2 x0^2 x1 - 3.5`.
///
/// Unit coefficients of non-constant terms are omitted (`x0 - x1`), the zero polynomial is
/// `0`, and a precision (`{:.3}`) applies to every coefficient. Without one, coefficients use
/// Rust's shortest round-trip form, switching to exponent notation (`1e-9`) for very large or
/// small magnitudes.
impl fmt::Display for Poly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_empty() {
            return f.write_str("0");
        }
        for (k, (exp, c)) in self.terms().rev().enumerate() {
            let sign = if c < 0.0 { "-" } else { "+" };
            match (k, sign) {
                (0, "-") => f.write_str("-")?,
                (0, _) => {}
                _ => write!(f, " {sign} ")?,
            }
            let a = c.abs();
            let constant = exp.iter().all(|&e| e == 0);
            let mut sep = "";
            if constant || a != 1.0 || f.precision().is_some() {
                write_coef(f, a)?;
                sep = " ";
            }
            for (i, &e) in exp.iter().enumerate() {
                match e {
                    0 => continue,
                    1 => write!(f, "{sep}x{i}")?,
                    _ => write!(f, "{sep}x{i}^{e}")?,
                }
                sep = " ";
            }
        }
        Ok(())
    }
}

fn write_coef(f: &mut fmt::Formatter<'_>, a: f64) -> fmt::Result {
    match f.precision() {
        Some(p) => write!(f, "{a:.p$}"),
        None if a != 0.0 && a.is_finite() && !(1e-4..1e15).contains(&a) => write!(f, "{a:e}"),
        None => write!(f, "{a}"),
    }
}
