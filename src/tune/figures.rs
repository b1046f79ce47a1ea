//! The figures of one candidate's closed-loop runs that the objective weighs: the scenario's
//! tracking figure and the input effort, as `pamkit compare` reports them
//! (`crate::cascade::compare::metrics_of`, `crate::cascade::phase_compare::phase_metrics`).
//!
//! The tracking figure of a rig (in its display unit, `crate::cascade::compare::DisplayUnits`):
//! - the two axes (seeds 001 and 003): the largest error while the reference moves, mm (the
//!   figure both seeds' plots compare, and the one `compare` tables by phase);
//! - the single muscle (seed 000): the largest error after the 5 s transient, mm (the
//!   seed's figure of Fig. 2-4);
//! - the arm (seed 002): the RMS error from the start of the move, deg (a ramp's error is its
//!   lag while it moves and its offset after; the RMS weighs both, the maximum only the lag).

use crate::cascade::closed_loop::ClosedLoopRun;
use crate::cascade::compare::{metrics_of, DisplayUnits};
use crate::cascade::phase_compare::phase_metrics;
use crate::cascade::scenario::Scenario;
use crate::plant::RigName;
use serde::{Deserialize, Serialize};

/// What a candidate's runs measured (over several plants: the worst or the mean of each
/// figure, `crate::tune::objective::OverPlants`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Figures {
    /// The rig's tracking figure (module docs), in `tracking_unit`.
    pub tracking: f64,
    /// Its unit (`mm`, `deg`).
    pub tracking_unit: String,
    /// High-frequency RMS of the inputs, the worst input (`crate::cascade::effort`), in
    /// `input_unit`.
    pub input_hf_rms: f64,
    /// Total variation `sum |u_k - u_(k-1)|` of the first input in the metrics window.
    pub input_total_variation: f64,
    /// Largest |input| of the first input over the whole run (transient included).
    pub input_peak: f64,
    /// Its unit (`V`, `N`).
    pub input_unit: String,
    /// Fraction of samples at an input limit, the worst input (0 without limits).
    pub saturated_fraction: f64,
    /// Move scenarios: whether the output settled within 2 % of the move before the end.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub settled: Option<bool>,
    /// Failed controller steps and outer-solver failures.
    pub failures: u64,
}

/// The figures of `run` on `scenario`.
pub fn figures_of(run: &ClosedLoopRun, scenario: &Scenario) -> Figures {
    let m = metrics_of(run, scenario);
    let units = DisplayUnits::of(scenario.rig);
    let tracking = match scenario.rig {
        RigName::LinearAxis | RigName::HighSpeedAxis => {
            phase_metrics(run, &scenario.reference).max_error_moving_m
        }
        RigName::CarbonellPma => m.tracking_max_abs,
        RigName::IkerlanArm => m.tracking_rms,
    } * units.output_scale;
    let summary = &run.summary;
    Figures {
        tracking,
        tracking_unit: units.output.into(),
        input_hf_rms: m.input_hf_rms,
        input_total_variation: m.control_total_variation,
        input_peak: m.control_peak_abs,
        input_unit: units.input.into(),
        saturated_fraction: m.saturated_fraction.unwrap_or(0.0),
        settled: m.settling_time_s.map(|s| s.is_some()),
        failures: summary.solver.failures + summary.failed_steps.unwrap_or(0),
    }
}

impl Figures {
    /// Each figure's worst over `all` (largest error, effort and failures, settled only if no
    /// run failed to settle); `None` for none.
    pub fn worst(all: &[Figures]) -> Option<Figures> {
        let first = all.first()?.clone();
        // A NaN stays NaN (`f64::max` would drop it) so that the cost rejects it.
        let worse = |x: f64, y: f64| {
            if x.is_nan() || y.is_nan() {
                f64::NAN
            } else {
                x.max(y)
            }
        };
        Some(all[1..].iter().fold(first, |a, b| Figures {
            tracking: worse(a.tracking, b.tracking),
            input_hf_rms: worse(a.input_hf_rms, b.input_hf_rms),
            input_total_variation: worse(a.input_total_variation, b.input_total_variation),
            input_peak: worse(a.input_peak, b.input_peak),
            saturated_fraction: worse(a.saturated_fraction, b.saturated_fraction),
            settled: match (a.settled, b.settled) {
                (Some(false), _) | (_, Some(false)) => Some(false),
                (None, None) => None,
                _ => Some(true),
            },
            failures: a.failures.max(b.failures),
            ..a
        }))
    }

    /// Each figure's mean over `all` (settled and failures as the worst); `None` for none.
    pub fn mean(all: &[Figures]) -> Option<Figures> {
        let n = all.len() as f64;
        let worst = Figures::worst(all)?;
        let mean = |f: fn(&Figures) -> f64| all.iter().map(f).sum::<f64>() / n;
        Some(Figures {
            tracking: mean(|f| f.tracking),
            input_hf_rms: mean(|f| f.input_hf_rms),
            input_total_variation: mean(|f| f.input_total_variation),
            input_peak: mean(|f| f.input_peak),
            saturated_fraction: mean(|f| f.saturated_fraction),
            ..worst
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(tracking: f64, hf: f64, settled: bool) -> Figures {
        Figures {
            tracking,
            tracking_unit: "mm".into(),
            input_hf_rms: hf,
            input_total_variation: 10.0 * hf,
            input_peak: 1.0,
            input_unit: "V".into(),
            saturated_fraction: 0.0,
            settled: Some(settled),
            failures: 1,
        }
    }

    #[test]
    fn worst_and_mean_take_each_figure_on_its_own() {
        let all = [f(1.0, 0.3, true), f(2.0, 0.1, false)];
        let w = Figures::worst(&all).unwrap();
        assert_eq!(
            (w.tracking, w.input_hf_rms, w.settled, w.failures),
            (2.0, 0.3, Some(false), 1)
        );
        // A run that did not settle is not hidden by one without a settling figure, and a NaN
        // is kept.
        let mut none = f(f64::NAN, 0.1, true);
        none.settled = None;
        let w = Figures::worst(&[f(1.0, 0.3, false), none]).unwrap();
        assert_eq!(w.settled, Some(false));
        assert!(w.tracking.is_nan());
        let m = Figures::mean(&all).unwrap();
        assert!((m.tracking - 1.5).abs() < 1e-15 && (m.input_hf_rms - 0.2).abs() < 1e-15);
        assert_eq!(m.settled, Some(false));
        assert!(Figures::worst(&[]).is_none());
    }
}
