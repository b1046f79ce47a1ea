//! The figures of one run that a sweep keeps per sample (from the run's summary, DESIGN.md),
//! and their statistics over the samples.
//!
//! Kept: the tracking errors, the phase figures where the run has them, the worst input's
//! effort, the controller's failed steps and solver failures. Not kept: the solve times,
//! which are wall-clock and would make a sample's row depend on the machine and the load
//! (a shard's rows must equal the single run's).
//!
//! Statistics over the `n` successful samples: the mean, the quantiles `p50, p90, p99` by
//! nearest rank (the sorted value at `ceil(q n) - 1`, a value that occurred) and the max.
//! The quantile is hand-written because it is one line and the definition is the point: the
//! statistics crates interpolate between ranks (statrs' `quantile`, Hyndman and Fan's type 8), which would
//! report a value no sample had; `pamkit_nmpc::TimingStats` uses the same nearest rank.

use crate::cascade::summary::SimSummary;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The figures of a run, by name (`tracking.position_max_abs_m`, `phases.max_error_moving_m`,
/// `effort.input_hf_rms`, ...).
pub fn figures(s: &SimSummary) -> BTreeMap<String, f64> {
    let mut f = BTreeMap::new();
    let mut put = |name: &str, v: f64| {
        f.insert(name.to_string(), v);
    };
    let t = &s.tracking;
    put("tracking.position_max_abs_m", t.position_max_abs_m);
    put("tracking.position_rms_m", t.position_rms_m);
    if let Some(p) = t.mean_pressure_max_abs_bar {
        put("tracking.mean_pressure_max_abs_bar", p);
    }
    if let Some(v) = t.mean_force_max_abs_n {
        put("tracking.mean_force_max_abs_n", v);
    }
    if let Some(m) = &s.phases {
        put("phases.max_error_moving_m", m.max_error_moving_m);
        put("phases.steady_state_error_m", m.steady_state_error_m);
        put("phases.rms_error_m", m.rms_error_m);
        put("phases.peak_estimate_n", m.peak_estimate_n);
    }
    if let Some(e) = &s.effort {
        put("effort.input_hf_rms", e.worst.input_hf_rms);
        put("effort.input_mean_abs_rate", e.worst.input_mean_abs_rate);
        if let Some(v) = e.worst.saturated_fraction {
            put("effort.saturated_fraction", v);
        }
    }
    if let Some(n) = s.failed_steps {
        put("failed_steps", n as f64);
    }
    put("solver.failures", s.solver.failures as f64);
    f
}

/// The statistics of one figure over the successful samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FigureStats {
    /// Samples with the figure.
    pub samples: usize,
    /// Mean.
    pub mean: f64,
    /// Median (nearest rank).
    pub p50: f64,
    /// 90th percentile (nearest rank).
    pub p90: f64,
    /// 99th percentile (nearest rank).
    pub p99: f64,
    /// Largest.
    pub max: f64,
}

/// The nearest-rank `q` quantile of the ascending `sorted` (not empty).
pub fn nearest_rank(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    let k = ((q * n as f64).ceil() as usize).clamp(1, n);
    sorted[k - 1]
}

impl FigureStats {
    /// The statistics of `values` (finite, in sample order; `None` if empty). The mean sums
    /// in the order given, so the same samples in the same order give the same bits.
    pub fn of(values: &[f64]) -> Option<FigureStats> {
        if values.is_empty() {
            return None;
        }
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        Some(FigureStats {
            samples: values.len(),
            mean: values.iter().sum::<f64>() / values.len() as f64,
            p50: nearest_rank(&sorted, 0.5),
            p90: nearest_rank(&sorted, 0.9),
            p99: nearest_rank(&sorted, 0.99),
            max: sorted[sorted.len() - 1],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_by_nearest_rank() {
        let v: Vec<f64> = (1..=100).rev().map(f64::from).collect();
        let s = FigureStats::of(&v).unwrap();
        assert_eq!((s.p50, s.p90, s.p99, s.max), (50.0, 90.0, 99.0, 100.0));
        assert_eq!(s.mean, 50.5);
        let one = FigureStats::of(&[3.0]).unwrap();
        assert_eq!((one.p50, one.p99, one.max, one.mean), (3.0, 3.0, 3.0, 3.0));
        assert!(FigureStats::of(&[]).is_none());
    }
}
