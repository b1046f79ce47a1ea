//! Gain-scheduled laws: one synthesis per point of a 2-D grid of scheduling variables,
//! stored as coefficient arrays and interpolated bilinearly online (seed 001 section 3.1).

use pamkit_poly::{monomial_basis, Poly};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::{synthesise, HjbError, Law, PolySystem};

/// One axis of the scheduling grid: `points` equally spaced values from `min` to `max`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridAxis {
    /// What the axis is, with its unit (e.g. `x_s_m`).
    pub name: String,
    /// First grid value.
    pub min: f64,
    /// Last grid value.
    pub max: f64,
    /// Number of grid values (at least 2).
    pub points: usize,
}

impl GridAxis {
    /// The `i`-th grid value.
    pub fn value(&self, i: usize) -> f64 {
        self.min + (self.max - self.min) * i as f64 / (self.points - 1) as f64
    }

    /// Cell index and weight of the upper node for `s` (clamped to the axis).
    #[inline]
    fn locate(&self, s: f64) -> (usize, f64) {
        let t = ((s - self.min) / (self.max - self.min) * (self.points - 1) as f64)
            .clamp(0.0, (self.points - 1) as f64);
        let t = if t.is_nan() { 0.0 } else { t };
        let i = (t.floor() as usize).min(self.points - 2);
        (i, t - i as f64)
    }

    fn validate(&self, field: &str) -> Result<(), HjbError> {
        if self.points < 2 {
            return Err(HjbError::invalid(
                format!("{field}.points"),
                "must be at least 2",
            ));
        }
        if !(self.min.is_finite() && self.max.is_finite() && self.max > self.min) {
            return Err(HjbError::invalid(
                format!("{field}.max"),
                format!("must be finite and exceed min = {}", self.min),
            ));
        }
        Ok(())
    }
}

/// Laws of one degree on a grid over two scheduling variables `(s0, s1)`.
///
/// Coefficients are stored densely: for every grid point (`s0` index major), the `m`
/// feedback components over `feedback_exponents` (all monomials of degree `1..=k` in the `n`
/// states, graded order), then the value function over `value_exponents` (degrees
/// `2..=k+1`). [`ScheduledTable::control`] blends the four surrounding grid points'
/// coefficients bilinearly (clamping the scheduling variables to the grid) and evaluates,
/// without allocating.
///
/// JSON: the struct's fields by name; `metadata` is free-form (how the table was made).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScheduledTable {
    /// The `s0` and `s1` axes.
    pub axes: [GridAxis; 2],
    /// Number of states `n`.
    pub nstates: usize,
    /// Number of inputs `m`.
    pub ninputs: usize,
    /// Degree `k` of the feedback.
    pub degree: u32,
    /// Monomials of the feedback, degrees `1..=k`.
    pub feedback_exponents: Vec<Vec<u32>>,
    /// Monomials of the value function, degrees `2..=k+1`.
    pub value_exponents: Vec<Vec<u32>>,
    /// Feedback coefficients, `[s0 index][s1 index][input][monomial]` flattened.
    pub feedback_coefficients: Vec<f64>,
    /// Value coefficients, `[s0 index][s1 index][monomial]` flattened.
    pub value_coefficients: Vec<f64>,
    /// Free-form description of the table's origin (settings, rig).
    #[serde(default)]
    pub metadata: serde_json::Value,
}

impl ScheduledTable {
    /// Synthesises `problem(s0, s1)` to `degree` at every grid point, in parallel (rayon),
    /// calling `progress` once per finished point (from worker threads).
    ///
    /// # Errors
    /// [`HjbError::Invalid`] for a bad axis, or [`HjbError::GridPoint`] with the first
    /// failing point's error (problem construction or synthesis).
    pub fn synthesise<P>(
        axes: [GridAxis; 2],
        degree: u32,
        problem: P,
        progress: &(dyn Fn() + Sync),
    ) -> Result<ScheduledTable, HjbError>
    where
        P: Fn(f64, f64) -> Result<PolySystem, HjbError> + Sync,
    {
        axes[0].validate("axes[0]")?;
        axes[1].validate("axes[1]")?;
        check_cells(&axes)?;
        let (n0, n1) = (axes[0].points, axes[1].points);
        let laws: Vec<Law> = (0..n0 * n1)
            .into_par_iter()
            .map(|k| {
                let (i, j) = (k / n1, k % n1);
                let (s0, s1) = (axes[0].value(i), axes[1].value(j));
                let law = problem(s0, s1)
                    .and_then(|sys| synthesise(&sys, degree))
                    .map(|s| s.law)
                    .map_err(|e| HjbError::GridPoint {
                        i,
                        j,
                        s0,
                        s1,
                        source: Box::new(e),
                    });
                progress();
                law
            })
            .collect::<Result<_, _>>()?;
        let nstates = laws[0].nstates();
        let ninputs = laws[0].ninputs();
        let feedback_exponents = monomial_basis(nstates, 1, degree);
        let value_exponents = monomial_basis(nstates, 2, degree + 1);
        let mut feedback_coefficients = Vec::new();
        let mut value_coefficients = Vec::new();
        for law in &laws {
            for p in &law.feedback {
                feedback_coefficients.extend(feedback_exponents.iter().map(|e| p.coefficient(e)));
            }
            value_coefficients.extend(value_exponents.iter().map(|e| law.value.coefficient(e)));
        }
        Ok(ScheduledTable {
            axes,
            nstates,
            ninputs,
            degree,
            feedback_exponents,
            value_exponents,
            feedback_coefficients,
            value_coefficients,
            metadata: serde_json::Value::Null,
        })
    }

    /// Reads and validates a table from JSON text.
    ///
    /// # Errors
    /// [`HjbError::Json`] or [`HjbError::Invalid`] naming the inconsistent field.
    pub fn from_json(text: &str) -> Result<ScheduledTable, HjbError> {
        let t: ScheduledTable = serde_json::from_str(text).map_err(|e| HjbError::json(&e))?;
        t.validate()?;
        Ok(t)
    }

    /// Pretty-printed JSON text.
    pub fn to_json(&self) -> Result<String, HjbError> {
        serde_json::to_string_pretty(self).map_err(|e| HjbError::json(&e))
    }

    fn validate(&self) -> Result<(), HjbError> {
        self.axes[0].validate("axes[0]")?;
        self.axes[1].validate("axes[1]")?;
        if self.nstates == 0 || self.ninputs == 0 || self.degree == 0 {
            return Err(HjbError::invalid(
                "nstates",
                "nstates, ninputs and degree must be >= 1",
            ));
        }
        // The bases below and the coefficient counts are sized by these fields.
        check_cells(&self.axes)?;
        crate::limits::check_degree("degree", self.nstates, self.degree)?;
        if self.feedback_exponents != monomial_basis(self.nstates, 1, self.degree) {
            return Err(HjbError::invalid(
                "feedback_exponents",
                "must list all monomials of degree 1..=degree in graded order",
            ));
        }
        if self.value_exponents != monomial_basis(self.nstates, 2, self.degree + 1) {
            return Err(HjbError::invalid(
                "value_exponents",
                "must list all monomials of degree 2..=degree+1 in graded order",
            ));
        }
        let points = self.axes[0].points * self.axes[1].points;
        // Checked: `ninputs` comes from the file (a wrong one is reported, not wrapped).
        let want = points
            .checked_mul(self.ninputs)
            .and_then(|c| c.checked_mul(self.feedback_exponents.len()))
            .unwrap_or(usize::MAX);
        if self.feedback_coefficients.len() != want {
            return Err(HjbError::invalid(
                "feedback_coefficients",
                format!(
                    "has {} entries, expected {want}",
                    self.feedback_coefficients.len()
                ),
            ));
        }
        let want = points * self.value_exponents.len();
        if self.value_coefficients.len() != want {
            return Err(HjbError::invalid(
                "value_coefficients",
                format!(
                    "has {} entries, expected {want}",
                    self.value_coefficients.len()
                ),
            ));
        }
        if let Some(k) = self
            .feedback_coefficients
            .iter()
            .chain(&self.value_coefficients)
            .position(|c| !c.is_finite())
        {
            return Err(HjbError::invalid(
                "coefficients",
                format!("entry {k} is not finite"),
            ));
        }
        Ok(())
    }

    /// The four grid points around `(s0, s1)` (flat indices) and their bilinear weights.
    #[inline]
    fn corners(&self, s0: f64, s1: f64) -> [(usize, f64); 4] {
        let (i, t) = self.axes[0].locate(s0);
        let (j, w) = self.axes[1].locate(s1);
        let n1 = self.axes[1].points;
        [
            (i * n1 + j, (1.0 - t) * (1.0 - w)),
            (i * n1 + j + 1, (1.0 - t) * w),
            ((i + 1) * n1 + j, t * (1.0 - w)),
            ((i + 1) * n1 + j + 1, t * w),
        ]
    }

    /// The scheduled feedback `u(x; s0, s1)` into `u` (length `m`; `x` has length `n`),
    /// coefficients interpolated bilinearly between grid points. Allocates nothing.
    ///
    /// # Panics
    /// If `x` or `u` have the wrong length (a programming error on the hot path).
    pub fn control(&self, s0: f64, s1: f64, x: &[f64], u: &mut [f64]) {
        assert_eq!(x.len(), self.nstates, "state length");
        assert_eq!(u.len(), self.ninputs, "input length");
        let corners = self.corners(s0, s1);
        let nmono = self.feedback_exponents.len();
        let stride = self.ninputs * nmono;
        u.fill(0.0);
        for (k, e) in self.feedback_exponents.iter().enumerate() {
            let mono = monomial(e, x);
            for (j, uj) in u.iter_mut().enumerate() {
                let c: f64 = corners
                    .iter()
                    .map(|&(p, w)| w * self.feedback_coefficients[p * stride + j * nmono + k])
                    .sum();
                *uj += c * mono;
            }
        }
    }

    /// The scheduled value function `V(x; s0, s1)`. Allocates nothing.
    ///
    /// # Panics
    /// If `x` has the wrong length.
    pub fn value(&self, s0: f64, s1: f64, x: &[f64]) -> f64 {
        assert_eq!(x.len(), self.nstates, "state length");
        let corners = self.corners(s0, s1);
        let nmono = self.value_exponents.len();
        self.value_exponents
            .iter()
            .enumerate()
            .map(|(k, e)| {
                let c: f64 = corners
                    .iter()
                    .map(|&(p, w)| w * self.value_coefficients[p * nmono + k])
                    .sum();
                c * monomial(e, x)
            })
            .sum()
    }

    /// The law stored at grid point `(i, j)`.
    pub fn law_at(&self, i: usize, j: usize) -> Law {
        let p = i * self.axes[1].points + j;
        let nmono = self.feedback_exponents.len();
        let feedback = (0..self.ninputs)
            .map(|input| {
                let base = (p * self.ninputs + input) * nmono;
                poly_from(
                    self.nstates,
                    &self.feedback_exponents,
                    &self.feedback_coefficients[base..base + nmono],
                )
            })
            .collect();
        let nv = self.value_exponents.len();
        let value = poly_from(
            self.nstates,
            &self.value_exponents,
            &self.value_coefficients[p * nv..(p + 1) * nv],
        );
        Law {
            degree: self.degree,
            feedback,
            value,
        }
    }
}

fn poly_from(n: usize, exps: &[Vec<u32>], coefs: &[f64]) -> Poly {
    Poly::from_terms(n, exps.iter().cloned().zip(coefs.iter().copied()))
        .expect("validated exponents")
}

#[inline]
fn monomial(e: &[u32], x: &[f64]) -> f64 {
    e.iter().zip(x).map(|(&a, &v)| v.powi(a as i32)).product()
}

/// The grid's points against [`crate::limits::GRID_CELLS`] (multiplied without overflow).
fn check_cells(axes: &[GridAxis; 2]) -> Result<(), HjbError> {
    let cells = axes[0].points as u128 * axes[1].points as u128;
    crate::limits::check(&crate::limits::GRID_CELLS, "axes.points", cells)
}
