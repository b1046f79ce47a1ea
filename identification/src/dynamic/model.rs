//! The fitted dynamic hysteresis model (module docs of [`super`]): its check, its poles
//! `a_i = exp(-dt / tau_i)` and its free-run simulation.

use super::columns::{force_lag, pole, relaxation, slowest_pole, unit_decay, Columns};
use crate::error::FitError;
use serde::{Deserialize, Serialize};

/// The fitted model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicHysteresisModel {
    /// Input scale `s` (max |input| of the fitting runs), input units.
    pub input_scale: f64,
    /// `g_0 .. g_d` of the static curve in `z = input / s`.
    pub g: Vec<f64>,
    /// Knots `c_l` of the static curve's hinges `max(z - c_l, 0)`, in `z` (empty in a model
    /// file written before the knots existed: a plain polynomial curve).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub knots: Vec<f64>,
    /// Hinge weights `h_l`, one per knot.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub knot_weights: Vec<f64>,
    /// Play thresholds `r_j` in `z`.
    pub play_thresholds: Vec<f64>,
    /// Play weights `w_j`.
    pub play_weights: Vec<f64>,
    /// Relaxation time constants `tau_i`, s.
    pub time_constants_s: Vec<f64>,
    /// Relaxation weights `b_i`.
    pub relaxation_weights: Vec<f64>,
    /// Sample time `dt`, s.
    pub dt_s: f64,
    /// Samples at the start of a run whose measured output sets the slowest state's initial
    /// value in [`DynamicHysteresisModel::simulate_from`] (0: states start at rest).
    pub start_samples: usize,
    /// Time constant `tau_F` of the force lag `F(k) = a F(k-1) + (1 - a) H(k)`, s, `H` the
    /// rest of the model (none: `F = H`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force_time_constant_s: Option<f64>,
}

impl DynamicHysteresisModel {
    /// Checks lengths and ranges (a model read from a file).
    pub fn validate(&self) -> Result<(), FitError> {
        let bad = |field: &'static str, reason: String| FitError::InvalidSetting { field, reason };
        if !(self.input_scale > 0.0 && self.input_scale.is_finite()) {
            return Err(bad(
                "input_scale",
                format!("must be > 0, got {}", self.input_scale),
            ));
        }
        if !(self.dt_s > 0.0 && self.dt_s.is_finite()) {
            return Err(bad("dt_s", format!("must be > 0, got {}", self.dt_s)));
        }
        if self
            .time_constants_s
            .iter()
            .chain(&self.force_time_constant_s)
            .any(|t| !(*t > 0.0 && t.is_finite()))
        {
            return Err(bad("time_constants_s", "must be finite and > 0".into()));
        }
        if self.g.is_empty() {
            return Err(bad("g", "needs at least the constant g_0".into()));
        }
        for (what, a, b) in [
            ("knot_weights", &self.knot_weights, &self.knots),
            ("play_weights", &self.play_weights, &self.play_thresholds),
            (
                "relaxation_weights",
                &self.relaxation_weights,
                &self.time_constants_s,
            ),
        ] {
            if a.len() != b.len() {
                return Err(FitError::LengthMismatch {
                    what,
                    expected: b.len(),
                    found: a.len(),
                });
            }
        }
        Ok(())
    }

    /// The poles `a_i = exp(-dt / tau_i)` of the relaxation states, all in `(0, 1)`.
    pub fn poles(&self) -> Vec<f64> {
        poles(self.dt_s, &self.time_constants_s)
    }

    /// The force lag's pole `exp(-dt / tau_F)` in `(0, 1)`, if the model has one.
    pub fn force_pole(&self) -> Option<f64> {
        self.force_time_constant_s.map(|t| pole(self.dt_s, t))
    }

    /// Free-run output for one run's input, the slowest state's initial value estimated from
    /// the first `start_samples` of `measured` (least squares on the decay `a^k`); the rest of
    /// the run is simulated from the input alone.
    pub fn simulate_from(&self, input: &[f64], measured: &[f64]) -> Vec<f64> {
        let mut y = self.simulate(input);
        let m = self.start_samples.min(measured.len()).min(y.len());
        let theta: Vec<f64> = self.time_constants_s.iter().map(|t| t.ln()).collect();
        let a = slowest_pole(self.dt_s, &theta);
        if m == 0 || a == 0.0 {
            return y;
        }
        // The unit decay a^k (through the force lag, if any), its amplitude by least squares
        // on the first m samples.
        let mut decay = unit_decay(a, y.len());
        if let Some(lag) = self.force_pole() {
            force_lag(&mut decay, lag);
        }
        let num: f64 = (0..m).map(|k| (measured[k] - y[k]) * decay[k]).sum();
        let den: f64 = decay[..m].iter().map(|e| e * e).sum();
        let d = num / den;
        y.iter_mut().zip(decay).for_each(|(v, e)| *v += d * e);
        y
    }

    /// Free-run output for one run's input (states start at rest).
    pub fn simulate(&self, input: &[f64]) -> Vec<f64> {
        let theta: Vec<f64> = self.time_constants_s.iter().map(|t| t.ln()).collect();
        let cols = Columns::new(
            input,
            self.input_scale,
            self.g.len() - 1,
            &self.knots,
            &self.play_thresholds,
        );
        let relax = relaxation(&cols.z, self.dt_s, &theta);
        let coef: Vec<f64> = self
            .g
            .iter()
            .chain(&self.knot_weights)
            .chain(&self.play_weights)
            .chain(&self.relaxation_weights)
            .copied()
            .collect();
        let mut h: Vec<f64> = (0..input.len())
            .map(|k| {
                cols.fixed
                    .iter()
                    .chain(&relax)
                    .zip(&coef)
                    .map(|(c, w)| c[k] * w)
                    .sum()
            })
            .collect();
        if let Some(a) = self.force_pole() {
            force_lag(&mut h, a);
        }
        h
    }
}

pub(super) fn poles(dt: f64, taus: &[f64]) -> Vec<f64> {
    taus.iter().map(|t| pole(dt, *t)).collect()
}
