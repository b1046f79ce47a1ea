//! Timing statistics of repeated solves (acados style: min / median / p99 / max).

use serde::{Deserialize, Serialize};

/// Summary of a set of durations, in microseconds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimingStats {
    /// Number of samples.
    pub samples: usize,
    /// Shortest.
    pub min_us: f64,
    /// Median.
    pub median_us: f64,
    /// 99th percentile (nearest rank).
    pub p99_us: f64,
    /// Longest.
    pub max_us: f64,
    /// Mean.
    pub mean_us: f64,
}

impl TimingStats {
    /// Summarises `durations_us` (sorted in place). `None` for no samples or a NaN.
    pub fn from_samples(durations_us: &mut [f64]) -> Option<TimingStats> {
        if durations_us.is_empty() || durations_us.iter().any(|d| d.is_nan()) {
            return None;
        }
        durations_us.sort_by(f64::total_cmp);
        let n = durations_us.len();
        let rank = |q: f64| durations_us[((q * n as f64).ceil() as usize).clamp(1, n) - 1];
        let median = if n % 2 == 1 {
            durations_us[n / 2]
        } else {
            0.5 * (durations_us[n / 2 - 1] + durations_us[n / 2])
        };
        Some(TimingStats {
            samples: n,
            min_us: durations_us[0],
            median_us: median,
            p99_us: rank(0.99),
            max_us: durations_us[n - 1],
            mean_us: durations_us.iter().sum::<f64>() / n as f64,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_statistics_of_one_to_two_hundred() {
        let mut d: Vec<f64> = (1..=200).rev().map(f64::from).collect();
        let t = TimingStats::from_samples(&mut d).unwrap();
        assert_eq!((t.min_us, t.max_us), (1.0, 200.0));
        assert_eq!(t.median_us, 100.5);
        // Nearest rank: ceil(0.99 * 200) = 198.
        assert_eq!(t.p99_us, 198.0);
        assert_eq!(t.mean_us, 100.5);
        assert!(TimingStats::from_samples(&mut []).is_none());
    }
}
