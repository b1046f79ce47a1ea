//! What every per-kind fitter hands back ([`Outcome`]: the model, scores, coefficients,
//! residuals, solver diagnostics and plot), and the small helpers they share.

use crate::figure::XySeries;
use crate::fit::{FitOptions, FittedModel};
use pamkit_identification::savgol::SavGolSettings;
use pamkit_identification::{FitMetrics, LeastSquares};
use serde_json::Value;

/// The chart of a fit (measured against model, a hysteresis loop, a time series): data only,
/// drawn by the caller (`pamkit fit --plot` with the command line's `plot_xy`).
#[derive(Clone, Debug)]
pub struct FitPlot {
    /// The series.
    pub series: Vec<XySeries>,
    /// Chart title.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
}

/// Everything a fit hands to the report, the model file and the plot.
pub(crate) struct Outcome {
    pub model: FittedModel,
    pub metrics: FitMetrics,
    pub validation: Option<FitMetrics>,
    pub names: Vec<String>,
    pub coefficients: Vec<f64>,
    pub std_errors: Vec<f64>,
    /// Parameter covariance `sigma^2 (Phi^T Phi)^-1`, row by row (empty where the kind has none).
    pub covariance: Vec<Vec<f64>>,
    pub condition: f64,
    pub residuals: Vec<f64>,
    pub solver: Value,
    pub warnings: Vec<String>,
    pub plot: FitPlot,
}

/// A least-squares covariance matrix as rows (the fit report's `covariance`).
pub(crate) fn covariance_rows(ls: &LeastSquares) -> Vec<Vec<f64>> {
    let c = &ls.covariance;
    (0..c.nrows())
        .map(|i| (0..c.ncols()).map(|j| c[(i, j)]).collect())
        .collect()
}

/// Three sample series (inputs and output, or time, measured and model).
pub(crate) type Series3 = (Vec<f64>, Vec<f64>, Vec<f64>);

/// Paired points of two series.
pub(crate) fn pairs(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    x.iter().copied().zip(y.iter().copied()).collect()
}

/// The Savitzky-Golay differentiator of the pma and pressure fits.
pub(crate) fn savgol(options: &FitOptions) -> SavGolSettings {
    SavGolSettings {
        half_window: options.half_window.unwrap_or(10),
        ..SavGolSettings::default()
    }
}
