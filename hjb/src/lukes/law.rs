//! A synthesised feedback law and its value function, and the law JSON contract.

use pamkit_poly::Poly;
use serde::{Deserialize, Serialize};

use crate::HjbError;

/// `u = feedback(x)`, `V = value(x)`: the output of [`crate::synthesise`].
///
/// JSON contract (DESIGN.md): `{"degree": d, "feedback": [poly x M], "value": poly}` with the
/// polynomials in the `pamkit-poly` JSON form, all in the same `n` state variables. Unknown
/// fields are rejected.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Law {
    /// Degree `k` of the feedback (the value function has degree `k + 1`).
    pub degree: u32,
    /// The `m` components of the feedback `u(x)`.
    pub feedback: Vec<Poly>,
    /// The value function `V(x)`.
    pub value: Poly,
}

impl Law {
    /// Checks the shape: `degree ≥ 1`, at least one feedback component, all polynomials in
    /// the same number of variables.
    ///
    /// # Errors
    /// [`HjbError::Invalid`] naming `degree`, `feedback` or `feedback[j]`.
    pub fn new(degree: u32, feedback: Vec<Poly>, value: Poly) -> Result<Law, HjbError> {
        let law = Law {
            degree,
            feedback,
            value,
        };
        law.validate()?;
        Ok(law)
    }

    fn validate(&self) -> Result<(), HjbError> {
        if self.degree == 0 {
            return Err(HjbError::invalid("degree", "must be at least 1"));
        }
        if self.feedback.is_empty() {
            return Err(HjbError::invalid(
                "feedback",
                "needs at least one component",
            ));
        }
        let n = self.value.nvars();
        if n == 0 {
            return Err(HjbError::invalid("value", "needs at least one variable"));
        }
        crate::limits::check_degree("degree", n, self.degree)?;
        for (j, p) in self.feedback.iter().enumerate() {
            if p.nvars() != n {
                return Err(HjbError::invalid(
                    format!("feedback[{j}]"),
                    format!("has nvars = {}, value has {n}", p.nvars()),
                ));
            }
        }
        Ok(())
    }

    /// Reads and validates a law from JSON text.
    ///
    /// # Errors
    /// [`HjbError::Json`] (naming the field, line and column) or [`HjbError::Invalid`].
    pub fn from_json(text: &str) -> Result<Law, HjbError> {
        let law: Law = serde_json::from_str(text).map_err(|e| HjbError::json(&e))?;
        law.validate()?;
        Ok(law)
    }

    /// Pretty-printed JSON text.
    pub fn to_json(&self) -> Result<String, HjbError> {
        serde_json::to_string_pretty(self).map_err(|e| HjbError::json(&e))
    }

    /// Number of states `n`.
    pub fn nstates(&self) -> usize {
        self.value.nvars()
    }

    /// Number of inputs `m`.
    pub fn ninputs(&self) -> usize {
        self.feedback.len()
    }

    /// Writes `u(x)` into `u` (no allocation). `x.len()` must be `n`, `u.len()` must be `m`.
    ///
    /// # Errors
    /// [`HjbError::Invalid`] naming `x` or `u` for a wrong length.
    pub fn control(&self, x: &[f64], u: &mut [f64]) -> Result<(), HjbError> {
        self.check_state(x)?;
        if u.len() != self.ninputs() {
            return Err(HjbError::invalid(
                "u",
                format!(
                    "has {} entries, the law has {} inputs",
                    u.len(),
                    self.ninputs()
                ),
            ));
        }
        for (uj, p) in u.iter_mut().zip(&self.feedback) {
            *uj = p.eval(x);
        }
        Ok(())
    }

    /// `V(x)`.
    ///
    /// # Errors
    /// [`HjbError::Invalid`] naming `x` for a wrong length.
    pub fn value_at(&self, x: &[f64]) -> Result<f64, HjbError> {
        self.check_state(x)?;
        Ok(self.value.eval(x))
    }

    fn check_state(&self, x: &[f64]) -> Result<(), HjbError> {
        if x.len() != self.nstates() {
            return Err(HjbError::invalid(
                "x",
                format!(
                    "has {} entries, the law has {} states",
                    x.len(),
                    self.nstates()
                ),
            ));
        }
        Ok(())
    }
}
