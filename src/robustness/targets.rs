//! The targets of the built-in scenarios, as the project states them (README's figures table
//! and `tests/cascade_seed001.rs`): a sweep reports the fraction of its samples meeting each.
//!
//! - `seed001`: the largest position error `<= 0.5 mm` (issue 8, the nominal cascade);
//! - `seed001-mismatch`: while moving `<= 1 mm`, at steady state `< 0.1 mm`, mean pressure
//!   `<= 0.12 bar`, valve high-frequency RMS `<= 0.1 V` (issue 16, the noise-robust cascade).
//!
//! Other scenarios state no targets; their sweeps report the statistics only.

use serde::{Deserialize, Serialize};

/// One target on a figure of [`crate::robustness::figures::figures`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// The figure's name.
    pub figure: &'static str,
    /// The limit, in the figure's unit.
    pub limit: f64,
    /// Whether the figure must stay strictly below the limit (else at or below).
    pub strict: bool,
    /// Where the target is stated.
    pub source: &'static str,
}

impl Target {
    /// Whether `value` meets the target.
    pub fn met_by(&self, value: f64) -> bool {
        if self.strict {
            value < self.limit
        } else {
            value <= self.limit
        }
    }
}

const SEED001: [Target; 1] = [Target {
    figure: "tracking.position_max_abs_m",
    limit: 0.5e-3,
    strict: false,
    source: "issue 8: max position error <= 0.5 mm on the nominal plant",
}];

const SEED001_MISMATCH: [Target; 4] = [
    Target {
        figure: "phases.max_error_moving_m",
        limit: 1e-3,
        strict: false,
        source: "issue 16: moving error <= 1 mm",
    },
    Target {
        figure: "phases.steady_state_error_m",
        limit: 0.1e-3,
        strict: true,
        source: "issue 16: steady-state error < 0.1 mm",
    },
    Target {
        figure: "tracking.mean_pressure_max_abs_bar",
        limit: 0.12,
        strict: false,
        source: "issue 16: mean-pressure error <= 0.12 bar",
    },
    Target {
        figure: "effort.input_hf_rms",
        limit: 0.1,
        strict: false,
        source: "issue 16: valve HF RMS <= 0.1 V",
    },
];

/// The targets of the scenario named `scenario` (none for other scenarios).
pub fn targets_for(scenario: &str) -> &'static [Target] {
    match scenario {
        "seed001" => &SEED001,
        "seed001-mismatch" => &SEED001_MISMATCH,
        _ => &[],
    }
}

/// How many of a sweep's samples met a target (failed samples count as missing it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TargetResult {
    /// The figure.
    pub figure: String,
    /// `<=` or `<`.
    pub comparison: String,
    /// The limit.
    pub limit: f64,
    /// Where it is stated.
    pub source: String,
    /// Samples that met it.
    pub met: usize,
    /// `met` over every sample of the sweep, failures included.
    pub fraction_met: f64,
}
