//! Control-effort figures of a run: what the inputs cost the actuator, reported beside every
//! tracking figure (summary `effort`, comparison rows, `pamkit demo`'s table).
//!
//! For one input sequence `u_0 .. u_(N-1)` sampled every `T_s`:
//!
//! - **high-frequency RMS** `input_hf_rms` (the input's unit): the RMS of
//!   `u_k - (1/W) sum_(j = k - W/2)^(k + W/2 - 1) u_j`, the input minus its centred `W`-sample
//!   moving average ([`HF_WINDOW_SAMPLES`] = 20), over `k = E .. N - E - 1` with the first and
//!   last `E` samples excluded ([`EDGE_SAMPLES`] = 100), so that start-up transients and the
//!   window's edges do not count. At 1 ms sampling the moving average passes what changes
//!   slower than about 50 Hz (its first zero is at `1 / (W T_s)`): the rest is what a
//!   proportional valve's spool cannot follow usefully and what makes it buzz and wear. White
//!   noise of variance `s^2` gives `s sqrt(1 - 1/W)`; a ramp or a sine well below 50 Hz gives
//!   (almost) zero.
//! - **mean absolute rate** `input_mean_abs_rate` (unit per second):
//!   `sum_k |u_k - u_(k-1)| / ((N - 1) T_s)` over the whole run: the total variation per
//!   second, what the spool travels.
//! - **saturated fraction** `saturated_fraction`: the fraction of samples within `1e-9` of the
//!   span of either limit of the input's range (the valve's `neutral +- full_scale`), `null`
//!   for an input without limits.
//!
//! Runs shorter than `2 E + W` samples use edges of `W / 2` instead of `E` (the window must
//! fit); a run shorter than `W + 1` samples has no high-frequency figure (0).
//!
//! The summary reports each input and the worst over them (the largest of each figure).

use crate::log::Log;
use crate::plant::valve::ValveParams;
use crate::plant::RigParams;
use serde::Serialize;

/// Moving-average window of the high-frequency RMS, samples (20; the definition).
pub const HF_WINDOW_SAMPLES: usize = 20;

/// Samples excluded at each end of the high-frequency RMS (100: 0.1 s at 1 ms).
pub const EDGE_SAMPLES: usize = 100;

/// The three effort figures of one input (or the worst over several).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct InputEffort {
    /// RMS of the input minus its centred 20-sample moving average, the input's unit.
    pub input_hf_rms: f64,
    /// Mean absolute change per second, the input's unit per second.
    pub input_mean_abs_rate: f64,
    /// Fraction of samples at a limit (`null` without limits).
    pub saturated_fraction: Option<f64>,
}

impl InputEffort {
    /// The larger of each figure of `self` and `other`.
    pub fn worst(self, other: InputEffort) -> InputEffort {
        InputEffort {
            input_hf_rms: self.input_hf_rms.max(other.input_hf_rms),
            input_mean_abs_rate: self.input_mean_abs_rate.max(other.input_mean_abs_rate),
            saturated_fraction: match (self.saturated_fraction, other.saturated_fraction) {
                (Some(a), Some(b)) => Some(a.max(b)),
                (a, b) => a.or(b),
            },
        }
    }
}

/// One input's figures, by its log column.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NamedEffort {
    /// The input's log column (`u_l_v`).
    pub input: String,
    /// Its figures.
    #[serde(flatten)]
    pub effort: InputEffort,
}

/// The summary's `effort` object: the worst over the inputs, and each input.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Effort {
    /// The largest of each figure over the inputs.
    #[serde(flatten)]
    pub worst: InputEffort,
    /// Each input's figures.
    pub inputs: Vec<NamedEffort>,
}

/// A saturated fraction as a table cell: percent with two decimals, `-` without limits.
pub fn percent_cell(fraction: Option<f64>) -> String {
    fraction.map_or("-".into(), |f| format!("{:.2}", 100.0 * f))
}

/// The high-frequency RMS of `u` (see the module docs).
pub fn hf_rms(u: &[f64]) -> f64 {
    let w = HF_WINDOW_SAMPLES;
    let n = u.len();
    if n < w + 1 {
        return 0.0;
    }
    let edge = if n >= 2 * EDGE_SAMPLES + w {
        EDGE_SAMPLES
    } else {
        w / 2
    };
    // Running sum of the window u[k - w/2 .. k + w/2).
    let mut sum: f64 = u[edge - w / 2..edge + w / 2].iter().sum();
    let (mut acc, mut count) = (0.0, 0usize);
    for k in edge..n - edge {
        if k > edge {
            sum += u[k + w / 2 - 1] - u[k - w / 2 - 1];
        }
        let d = u[k] - sum / w as f64;
        acc += d * d;
        count += 1;
    }
    (acc / count.max(1) as f64).sqrt()
}

/// The figures of the input `u` sampled every `sample_time_s`, with its range `limits`.
pub fn input_effort(u: &[f64], sample_time_s: f64, limits: Option<(f64, f64)>) -> InputEffort {
    let rate = if u.len() > 1 {
        let tv: f64 = u.windows(2).map(|p| (p[1] - p[0]).abs()).sum();
        tv / ((u.len() - 1) as f64 * sample_time_s)
    } else {
        0.0
    };
    let saturated = limits.map(|(lo, hi)| {
        let tol = 1e-9 * (hi - lo).abs();
        let at = u
            .iter()
            .filter(|v| **v <= lo + tol || **v >= hi - tol)
            .count();
        at as f64 / u.len().max(1) as f64
    });
    InputEffort {
        input_hf_rms: hf_rms(u),
        input_mean_abs_rate: rate,
        saturated_fraction: saturated,
    }
}

/// The effort of the inputs `(column, limits)` of `log` (sampled every `sample_time_s`);
/// columns the log lacks are skipped, and `None` if it has none of them.
pub fn log_effort(
    log: &Log,
    inputs: &[(&str, Option<(f64, f64)>)],
    sample_time_s: f64,
) -> Option<Effort> {
    let named: Vec<NamedEffort> = inputs
        .iter()
        .filter_map(|(name, limits)| {
            let u = log.column(name)?;
            Some(NamedEffort {
                input: (*name).to_string(),
                effort: input_effort(&u, sample_time_s, *limits),
            })
        })
        .collect();
    let worst = named.iter().map(|n| n.effort).reduce(InputEffort::worst)?;
    Some(Effort {
        worst,
        inputs: named,
    })
}

/// The input columns a rig's closed-loop and open-loop logs carry, with their ranges: the
/// valve commands `neutral +- full_scale` (V) of the valve-driven rigs, the arm's linear-model
/// increment `du_v` within `+- full_scale`, and the single muscle's force `u_n` (no limits).
pub fn rig_inputs(params: &RigParams) -> Vec<(&'static str, Option<(f64, f64)>)> {
    let range =
        |v: &ValveParams| Some((v.neutral_v - v.full_scale_v, v.neutral_v + v.full_scale_v));
    match params {
        RigParams::CarbonellPma(_) => vec![("u_n", None)],
        RigParams::LinearAxis(p) => vec![("u_l_v", range(&p.valve)), ("u_r_v", range(&p.valve))],
        RigParams::HighSpeedAxis(p) => {
            vec![("u_l_v", range(&p.valve)), ("u_r_v", range(&p.valve))]
        }
        RigParams::IkerlanArm(p) => vec![
            ("u_1_v", range(&p.valve)),
            ("u_2_v", range(&p.valve)),
            ("du_v", Some((-p.valve.full_scale_v, p.valve.full_scale_v))),
        ],
    }
}

/// The effort of `log` from the rig `params`, sampled every `sample_time_s`.
pub fn rig_effort(log: &Log, params: &RigParams, sample_time_s: f64) -> Option<Effort> {
    log_effort(log, &rig_inputs(params), sample_time_s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_xorshift::XorShiftRng;

    /// The definition written out directly: an O(N W) loop, a second algorithm for the
    /// running sum.
    fn hf_rms_direct(u: &[f64]) -> f64 {
        let (w, e) = (HF_WINDOW_SAMPLES, EDGE_SAMPLES);
        let ks: Vec<usize> = (e..u.len() - e).collect();
        let ms: f64 = ks
            .iter()
            .map(|&k| {
                let avg = u[k - w / 2..k + w / 2].iter().sum::<f64>() / w as f64;
                (u[k] - avg).powi(2)
            })
            .sum();
        (ms / ks.len() as f64).sqrt()
    }

    #[test]
    fn hf_rms_matches_the_direct_definition_and_the_white_noise_value() {
        let mut rng = XorShiftRng::seed_from_u64(7);
        let u: Vec<f64> = (0..200_000)
            .map(|k| 5.0 + (k as f64 * 1e-3).sin() + (rng.random::<f64>() - 0.5))
            .collect();
        let fast = hf_rms(&u);
        assert!((fast - hf_rms_direct(&u)).abs() < 1e-9 * fast);
        // Uniform noise of width 1: s^2 = 1/12; u_k is inside its own window, so the
        // residual's variance is s^2 (1 - 1/W); the slow sine adds < 1e-6.
        let expected = (1.0 / 12.0 * (1.0 - 1.0 / HF_WINDOW_SAMPLES as f64)).sqrt();
        assert!(
            (fast - expected).abs() < 0.01 * expected,
            "{fast} {expected}"
        );
    }

    #[test]
    fn a_ramp_has_no_high_frequency_content_and_its_rate_is_its_slope() {
        let u: Vec<f64> = (0..1000).map(|k| 2.0 + 0.003 * k as f64).collect();
        let e = input_effort(&u, 1e-3, Some((0.0, 10.0)));
        // The centred window of an even length lags half a sample: 0.5 * slope.
        assert!(
            (e.input_hf_rms - 0.0015).abs() < 1e-12,
            "{}",
            e.input_hf_rms
        );
        assert!((e.input_mean_abs_rate - 3.0).abs() < 1e-9);
        assert_eq!(e.saturated_fraction, Some(0.0));
    }

    #[test]
    fn saturation_counts_samples_at_either_limit() {
        let u = [0.0, 0.0, 5.0, 10.0, 7.0, 10.0, 10.0, 3.0];
        let e = input_effort(&u, 1e-3, Some((0.0, 10.0)));
        assert_eq!(e.saturated_fraction, Some(5.0 / 8.0));
        assert_eq!(input_effort(&u, 1e-3, None).saturated_fraction, None);
    }

    #[test]
    fn the_worst_is_taken_per_figure_and_missing_columns_are_skipped() {
        let mut log = Log::new(vec!["t_s".into(), "a_v".into(), "b_v".into()]);
        for k in 0..500 {
            let a = if k % 2 == 0 { 1.0 } else { 0.0 };
            log.push_row(&[k as f64 * 1e-3, a, 0.01 * k as f64]);
        }
        let e = log_effort(
            &log,
            &[
                ("a_v", Some((0.0, 1.0))),
                ("b_v", None),
                ("missing_v", None),
            ],
            1e-3,
        )
        .unwrap();
        assert_eq!(e.inputs.len(), 2);
        assert_eq!(e.worst.input_hf_rms, e.inputs[0].effort.input_hf_rms);
        assert_eq!(e.worst.input_mean_abs_rate, 1000.0);
        assert_eq!(e.worst.saturated_fraction, Some(1.0));
        assert!(log_effort(&log, &[("missing_v", None)], 1e-3).is_none());
    }
}
