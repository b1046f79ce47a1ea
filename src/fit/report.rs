//! [`FitReport`]: the fit report of DESIGN.md (scores, coefficients with uncertainty,
//! residual diagnostics, solver and warnings), as `pamkit fit KIND --report` writes it.

use crate::fit::outcome::Outcome;
use crate::fit::{FitData, FitKind};
use pamkit_identification::{residual_autocorrelation, FitMetrics};
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// The report of one fit. [`FitReport::to_json`] gives the report file's JSON (keys sorted).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitReport {
    /// The kind fitted.
    pub kind: FitKind,
    /// The fitting log's label (`file`, `file:variable`, several joined with ` + `).
    pub log: String,
    /// The columns read, in role order.
    pub columns: Vec<String>,
    /// Samples scored.
    pub samples: usize,
    /// RMSE over the measured output's range.
    pub nrmse: f64,
    /// `100 (1 - NRMSE)`, percent.
    pub fit_percent: f64,
    /// Coefficient of determination.
    pub r2: f64,
    /// Root-mean-square residual, output units.
    pub rmse: f64,
    /// Names of the coefficients, in the order of `coefficients`.
    pub coefficient_names: Vec<String>,
    /// The fitted coefficients.
    pub coefficients: Vec<f64>,
    /// Their standard errors.
    pub std_errors: Vec<f64>,
    /// Parameter covariance `sigma^2 (Phi^T Phi)^-1` row by row (none where the kind has
    /// none).
    pub covariance: Option<Vec<Vec<f64>>>,
    /// Condition number of the regression.
    pub condition_number: f64,
    /// Residual autocorrelation at lags 0 to 10.
    pub residual_autocorrelation: Vec<f64>,
    /// The 95 % band of a white residual's autocorrelation, `1.96 / sqrt(n)`.
    pub autocorrelation_band_95: f64,
    /// The solver's diagnostics (method, status, iterations; each kind its own fields).
    pub solver: Value,
    /// Warnings of the log and the fit.
    pub warnings: Vec<String>,
    /// The scores on the validation log, when there was one.
    pub validation: Option<ValidationReport>,
}

/// The scores of a fit on a validation log.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValidationReport {
    /// The validation log's label.
    pub log: String,
    /// Samples scored.
    pub samples: usize,
    /// RMSE over the measured output's range.
    pub nrmse: f64,
    /// `100 (1 - NRMSE)`, percent.
    pub fit_percent: f64,
    /// Coefficient of determination.
    pub r2: f64,
    /// Root-mean-square residual, output units.
    pub rmse: f64,
}

impl FitReport {
    /// The report of `outcome`, fitted on `train` and scored on `validation`.
    pub(crate) fn new(
        kind: FitKind,
        train: &FitData,
        validation: Option<&FitData>,
        o: &Outcome,
    ) -> FitReport {
        let m: &FitMetrics = &o.metrics;
        let validation = match (&o.validation, validation) {
            (Some(v), Some(log)) => Some(ValidationReport {
                log: log.label.clone(),
                samples: v.samples,
                nrmse: v.nrmse,
                fit_percent: v.fit_percent,
                r2: v.r2,
                rmse: v.rmse,
            }),
            _ => None,
        };
        FitReport {
            kind,
            log: train.label.clone(),
            columns: train.names.clone(),
            samples: m.samples,
            nrmse: m.nrmse,
            fit_percent: m.fit_percent,
            r2: m.r2,
            rmse: m.rmse,
            coefficient_names: o.names.clone(),
            coefficients: o.coefficients.clone(),
            std_errors: o.std_errors.clone(),
            covariance: (!o.covariance.is_empty()).then(|| o.covariance.clone()),
            condition_number: o.condition,
            residual_autocorrelation: residual_autocorrelation(&o.residuals, 10),
            autocorrelation_band_95: 1.96 / (o.residuals.len().max(1) as f64).sqrt(),
            solver: o.solver.clone(),
            warnings: train.warnings.iter().chain(&o.warnings).cloned().collect(),
            validation,
        }
    }

    /// The report file's JSON (keys sorted, as `pamkit fit KIND --report` writes it).
    pub fn to_json(&self) -> Value {
        serde_json::to_value(self).expect("fit reports serialise")
    }
}
