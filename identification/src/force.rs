//! Static muscle force characteristics `F(dl, p)` (contraction in m, gauge pressure in Pa):
//!
//! - seed 001 eq. 4: `F = F1(dl) p - F2(dl)`, `F1` of degree `a`, `F2` of degree `b`;
//! - seed 003 eq. 4: the double sum `F = sum_(m<=M) sum_(n<=N) a_mn dl^n p^m`.
//!
//! Both are linear in their coefficients and fitted by [`fit_polynomial`] on the samples with
//! `F > 0` only (both seeds define the characteristic where the muscle pulls, `F = 0`
//! elsewhere: a slack muscle says nothing about the polynomial).

use crate::error::FitError;
use crate::least_squares::LsSettings;
use crate::polynomial::{fit_polynomial, PolynomialFit};
use serde::{Deserialize, Serialize};

/// The structure of the force polynomial.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "form", deny_unknown_fields)]
pub enum ForceForm {
    /// `F1(dl) p - F2(dl)` (seed 001 eq. 4).
    Separable {
        /// Degree of `F1`.
        f1_degree: u32,
        /// Degree of `F2`.
        f2_degree: u32,
    },
    /// `sum_(m<=M) sum_(n<=N) a_mn dl^n p^m` (seed 003 eq. 4).
    DoubleSum {
        /// Highest power of the pressure `M`.
        pressure_degree: u32,
        /// Highest power of the contraction `N`.
        contraction_degree: u32,
    },
}

impl Default for ForceForm {
    /// Cubic `F1`, quintic `F2`: the degrees that fit the DMSP-20 datasheet (see
    /// `pamkit::plant::datasheet`).
    fn default() -> Self {
        ForceForm::Separable {
            f1_degree: 3,
            f2_degree: 5,
        }
    }
}

impl ForceForm {
    /// Exponent vectors `(dl, p)` of the basis. For the separable form the coefficients of
    /// `F2` come out with the sign of the polynomial, i.e. as `-F2`'s coefficients.
    pub fn basis(self) -> Vec<Vec<u32>> {
        match self {
            ForceForm::Separable {
                f1_degree,
                f2_degree,
            } => (0..=f1_degree)
                .map(|i| vec![i, 1])
                .chain((0..=f2_degree).map(|i| vec![i, 0]))
                .collect(),
            ForceForm::DoubleSum {
                pressure_degree,
                contraction_degree,
            } => (0..=pressure_degree)
                .flat_map(|m| (0..=contraction_degree).map(move |n| vec![n, m]))
                .collect(),
        }
    }

    /// Human-readable coefficient names, in basis order.
    pub fn names(self) -> Vec<String> {
        self.basis()
            .iter()
            .map(|e| format!("dl^{} p^{}", e[0], e[1]))
            .collect()
    }
}

/// Fits the force characteristic to the samples with `force_n > 0`.
pub fn fit_force(
    dl_m: &[f64],
    p_gauge_pa: &[f64],
    force_n: &[f64],
    form: ForceForm,
    settings: &LsSettings,
) -> Result<PolynomialFit, FitError> {
    if dl_m.len() != force_n.len() || p_gauge_pa.len() != force_n.len() {
        return Err(FitError::LengthMismatch {
            what: "force samples",
            expected: force_n.len(),
            found: dl_m.len().min(p_gauge_pa.len()),
        });
    }
    let keep: Vec<usize> = (0..force_n.len()).filter(|&i| force_n[i] > 0.0).collect();
    let pick = |v: &[f64]| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let (dl, p, f) = (pick(dl_m), pick(p_gauge_pa), pick(force_n));
    fit_polynomial(&[&dl, &p], &f, &form.basis(), settings)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bases_have_the_seed_structures() {
        let b = ForceForm::Separable {
            f1_degree: 1,
            f2_degree: 2,
        }
        .basis();
        assert_eq!(
            b,
            vec![vec![0, 1], vec![1, 1], vec![0, 0], vec![1, 0], vec![2, 0]]
        );
        let d = ForceForm::DoubleSum {
            pressure_degree: 1,
            contraction_degree: 1,
        }
        .basis();
        assert_eq!(d, vec![vec![0, 0], vec![1, 0], vec![0, 1], vec![1, 1]]);
    }

    #[test]
    fn slack_samples_are_left_out() {
        // F = 100 p on p > 0, and 0 (slack) with a wild "measurement" excluded by F > 0.
        let dl = [0.0, 0.0, 0.0, 0.0, 0.01];
        let p = [1.0, 2.0, 3.0, 4.0, 5.0];
        let f = [100.0, 200.0, 300.0, 400.0, -50.0];
        let form = ForceForm::DoubleSum {
            pressure_degree: 1,
            contraction_degree: 0,
        };
        let fit = fit_force(&dl, &p, &f, form, &LsSettings::default()).unwrap();
        assert!(fit.coefficients()[0].abs() < 1e-9);
        assert!((fit.coefficients()[1] - 100.0).abs() < 1e-9);
        assert_eq!(fit.metrics.samples, 4);
    }
}
