//! The force characteristic's uncertainty from a fit: the model (`pamkit fit force --out`,
//! the nominal polynomial the controller keeps) and its report (`--report`: the coefficient
//! names `dl^a p^b`, the coefficients and their covariance `sigma^2 (Phi^T Phi)^-1`).
//! A sample's plant has the polynomial with the coefficients drawn from `N(theta, Sigma)`.

use crate::error::Error;
use crate::robustness::mvn::MultivariateNormal;
use pamkit_poly::Poly;
use serde_json::Value;
use std::path::Path;

/// A fitted force characteristic and the distribution of its coefficients.
#[derive(Clone, Debug)]
pub struct ForceFit {
    /// The fitted polynomial `F(dl_m, p_gauge_pa)`.
    pub nominal: Poly,
    /// The coefficient names of the report, in order.
    pub names: Vec<String>,
    /// The exponents `(dl, p)` of each coefficient.
    exponents: Vec<Vec<u32>>,
    /// The coefficients' distribution.
    pub distribution: MultivariateNormal,
}

fn read_json(path: &Path) -> Result<Value, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    serde_json::from_str(&text).map_err(|e| Error::json(path, &e))
}

/// `dl^a p^b` as `[a, b]`.
fn exponents_of(name: &str) -> Option<Vec<u32>> {
    let (dl, p) = name.split_once(' ')?;
    let a = dl.strip_prefix("dl^")?.parse().ok()?;
    let b = p.strip_prefix("p^")?.parse().ok()?;
    Some(vec![a, b])
}

fn numbers(v: &Value) -> Option<Vec<f64>> {
    v.as_array()?.iter().map(Value::as_f64).collect()
}

impl ForceFit {
    /// Reads and checks a force model and its fit report.
    pub fn read(model_path: &Path, report_path: &Path) -> Result<ForceFit, Error> {
        let model = read_json(model_path)?;
        let report = read_json(report_path)?;
        let field = |path: &Path, name: &str| format!("{}: {name}", path.display());
        for (path, json) in [(model_path, &model), (report_path, &report)] {
            if json["kind"] != "force" {
                return Err(Error::invalid(
                    field(path, "kind"),
                    format!(
                        "must be \"force\" (`pamkit fit force`), got {}",
                        json["kind"]
                    ),
                ));
            }
        }
        let nominal: Poly = serde_json::from_value(model["force_n"].clone())
            .map_err(|e| Error::invalid(field(model_path, "force_n"), e.to_string()))?;
        let names: Vec<String> = report["coefficient_names"]
            .as_array()
            .and_then(|a| a.iter().map(|n| n.as_str().map(String::from)).collect())
            .ok_or_else(|| {
                Error::invalid(
                    field(report_path, "coefficient_names"),
                    "must be a list of names",
                )
            })?;
        let exponents = names
            .iter()
            .enumerate()
            .map(|(i, n)| {
                exponents_of(n).ok_or_else(|| {
                    Error::invalid(
                        field(report_path, &format!("coefficient_names[{i}]")),
                        format!("`{n}` is not of the form dl^a p^b"),
                    )
                })
            })
            .collect::<Result<Vec<_>, Error>>()?;
        let coefficients = numbers(&report["coefficients"])
            .filter(|c| c.len() == names.len())
            .ok_or_else(|| {
                Error::invalid(
                    field(report_path, "coefficients"),
                    format!("must be {} numbers, one per name", names.len()),
                )
            })?;
        let covariance: Vec<Vec<f64>> = match &report["covariance"] {
            Value::Null => {
                return Err(Error::invalid(
                    field(report_path, "covariance"),
                    "missing: re-run `pamkit fit force`, whose reports carry the covariance",
                ))
            }
            v => v
                .as_array()
                .and_then(|rows| rows.iter().map(numbers).collect())
                .ok_or_else(|| {
                    Error::invalid(
                        field(report_path, "covariance"),
                        "must be a matrix (a list of rows of numbers)",
                    )
                })?,
        };
        let origin = field(report_path, "covariance");
        let distribution = MultivariateNormal::new(coefficients, &covariance, &origin)?;
        let fit = ForceFit {
            nominal,
            names,
            exponents,
            distribution,
        };
        // The model file and the report must describe the same polynomial.
        let from_report = fit.polynomial(fit.distribution.mean())?;
        for (e, c) in fit.nominal.terms().chain(from_report.terms()) {
            let (a, b) = (fit.nominal.coefficient(e), from_report.coefficient(e));
            if (a - b).abs() > 1e-9 * c.abs().max(1e-300) {
                return Err(Error::invalid(
                    field(model_path, "force_n"),
                    format!(
                        "term {e:?} is {a} here but {b} in {}: the model and the report \
                         come from different fits",
                        report_path.display()
                    ),
                ));
            }
        }
        Ok(fit)
    }

    /// The polynomial with coefficients `theta` (in the report's order).
    pub fn polynomial(&self, theta: &[f64]) -> Result<Poly, Error> {
        let terms = self.exponents.iter().cloned().zip(theta.iter().copied());
        Poly::from_terms(2, terms).map_err(|e| Error::invalid("force_n", e.to_string()))
    }
}
