//! The one cost every controller is tuned on (`pamkit tune --objective`):
//!
//! `J = tracking + w * input_hf_rms`
//!
//! with the rig's tracking figure and the worst input's high-frequency RMS
//! (`crate::tune::figures`), and hard limits that reject a candidate: the fraction of samples
//! at a valve (input) limit, solver failures, and where given the input HF RMS, the first
//! input's total variation and peak, and settling before the end of a single-move scenario
//! (the arm's ramps; a multi-move scenario has no settling figure and the limit does not
//! apply). A rejected candidate costs [`REJECTED`] times `1 + v`, `v` the summed relative
//! excess over its limits (capped, so that it stays below [`FAILED`]; the swarm is still led
//! towards the feasible set), and a candidate whose run errs, diverges or panics costs
//! [`FAILED`].
//!
//! Default weight `w` (the rig's tracking unit per input unit), chosen so that the effort
//! limit the issues of this project hold valves to (0.1 V of HF RMS) is worth about the error
//! target of the same rig:
//! - the two axes: 10 mm/V (0.1 V is worth 1 mm, seed 001's error scale);
//! - the arm: 10 deg/V (0.1 V is worth 1 deg of RMS error, a tenth of the 10 deg ramp);
//! - the single muscle: 0.01 mm/N (its input is a force near 1.6 kN: 10 N of HF RMS, under
//!   1 % of it, is worth 0.1 mm, the seed's error level).
//!
//! Default limits: at most 5 % of samples at an input limit (a valve at its stop one sample in
//! twenty is a loop that is bang-bang, not tuned), no solver failure; the others off.

use crate::error::Error;
use crate::plant::RigName;
use crate::tune::figures::Figures;
use serde::{Deserialize, Serialize};

/// Cost of a candidate that breaks a hard limit, before its excess factor.
pub const REJECTED: f64 = 1e6;

/// Cost of a candidate whose run errs, diverges or panics.
pub const FAILED: f64 = 1e9;

/// How a candidate tuned on several plants (`--samples M`) is judged.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OverPlants {
    /// Each figure's worst over the plants (the default: a tuning must hold on all of them).
    Worst,
    /// Each figure's mean (limits still on the worst: a limit is a limit on every plant).
    Mean,
}

/// The cost and its limits (module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Objective {
    /// Weight `w` of the input HF RMS, tracking unit per input unit.
    pub effort_weight: f64,
    /// Largest fraction of samples at an input limit.
    pub max_saturated_fraction: f64,
    /// Largest input HF RMS (input unit), if limited.
    pub max_input_hf_rms: Option<f64>,
    /// Largest input total variation (input unit), if limited.
    pub max_input_total_variation: Option<f64>,
    /// Largest |input| over the whole run (input unit), if limited.
    pub max_input_peak: Option<f64>,
    /// A move scenario must settle within 2 % before its end.
    pub require_settled: bool,
    /// Largest number of failed steps or solver failures.
    pub max_failures: u64,
    /// Over several plants: worst or mean.
    pub over_plants: OverPlants,
}

impl Objective {
    /// The defaults of `rig` (module docs).
    pub fn default_for(rig: RigName) -> Objective {
        Objective {
            effort_weight: match rig {
                RigName::CarbonellPma => 0.01,
                _ => 10.0,
            },
            max_saturated_fraction: 0.05,
            max_input_hf_rms: None,
            max_input_total_variation: None,
            max_input_peak: None,
            require_settled: false,
            max_failures: 0,
            over_plants: OverPlants::Worst,
        }
    }

    /// This objective with the changes of `text`, comma-separated `KEY=VALUE`: `weight`,
    /// `max-saturated` (a fraction, 0-1), `max-hf-rms`, `max-tv`, `max-peak`, `settled`
    /// (`true`/`false`),
    /// `max-failures`, `over` (`worst`/`mean`); `max-hf-rms=none` lifts a limit. Errors name
    /// the key.
    pub fn with(mut self, text: &str) -> Result<Objective, Error> {
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let field = format!("objective {item}");
            let (key, value) = item
                .split_once('=')
                .ok_or_else(|| Error::invalid(&field, "expected KEY=VALUE"))?;
            let number = |min: f64| -> Result<f64, Error> {
                value
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite() && *v >= min)
                    .ok_or_else(|| Error::invalid(&field, format!("expected a number >= {min}")))
            };
            let limit = || -> Result<Option<f64>, Error> {
                match value {
                    "none" => Ok(None),
                    _ => number(0.0).map(Some),
                }
            };
            match key.trim() {
                "weight" => self.effort_weight = number(0.0)?,
                "max-saturated" => {
                    self.max_saturated_fraction = number(0.0)?;
                    if self.max_saturated_fraction > 1.0 {
                        return Err(Error::invalid(&field, "a fraction, 0 to 1"));
                    }
                }
                "max-hf-rms" => self.max_input_hf_rms = limit()?,
                "max-tv" => self.max_input_total_variation = limit()?,
                "max-peak" => self.max_input_peak = limit()?,
                "settled" => {
                    self.require_settled = value
                        .parse()
                        .map_err(|_| Error::invalid(&field, "expected true or false"))?
                }
                "max-failures" => {
                    self.max_failures = value
                        .parse()
                        .map_err(|_| Error::invalid(&field, "expected a whole number"))?
                }
                "over" => {
                    self.over_plants = match value {
                        "worst" => OverPlants::Worst,
                        "mean" => OverPlants::Mean,
                        _ => return Err(Error::invalid(&field, "expected worst or mean")),
                    }
                }
                other => {
                    return Err(Error::invalid(
                        &field,
                        format!(
                            "unknown key {other} (weight, max-saturated, max-hf-rms, max-tv, \
                             max-peak, settled, max-failures, over)"
                        ),
                    ))
                }
            }
        }
        Ok(self)
    }

    /// The limits `figures` break, each with its relative excess (`value / limit - 1`; 1 for
    /// a move that did not settle, or a limit of zero exceeded).
    pub fn violations(&self, figures: &Figures) -> Vec<(String, f64)> {
        let mut out = Vec::new();
        let mut over = |name: &str, value: f64, limit: f64| {
            if value > limit {
                let excess = if limit > 0.0 {
                    value / limit - 1.0
                } else {
                    1.0
                };
                out.push((format!("{name} {value:.4} > {limit}"), excess));
            }
        };
        over(
            "saturated fraction",
            figures.saturated_fraction,
            self.max_saturated_fraction,
        );
        if let Some(l) = self.max_input_hf_rms {
            over("input HF RMS", figures.input_hf_rms, l);
        }
        if let Some(l) = self.max_input_total_variation {
            over("input total variation", figures.input_total_variation, l);
        }
        if let Some(l) = self.max_input_peak {
            over("input peak", figures.input_peak, l);
        }
        over(
            "failures",
            figures.failures as f64,
            self.max_failures as f64,
        );
        if self.require_settled && figures.settled == Some(false) {
            out.push(("not settled before the end".into(), 1.0));
        }
        out
    }

    /// The cost, rejection and figures of a candidate's runs `all` (one per plant, at least
    /// one): the limits on the worst figures, the cost on the worst or the mean
    /// ([`Objective::over_plants`]).
    pub fn judge(&self, all: &[Figures]) -> (f64, Option<String>, Figures) {
        let worst = Figures::worst(all).expect("a candidate runs on at least one plant");
        let (cost, rejected) = self.cost(&worst);
        match (self.over_plants, &rejected) {
            (OverPlants::Mean, None) => {
                let mean = Figures::mean(all).expect("as above");
                let (cost, rejected) = self.cost(&mean);
                (cost, rejected, mean)
            }
            _ => (cost, rejected, worst),
        }
    }

    /// The cost of `figures` (module docs) and why it was rejected, if it was.
    pub fn cost(&self, figures: &Figures) -> (f64, Option<String>) {
        let violations = self.violations(figures);
        if violations.is_empty() {
            let j = figures.tracking + self.effort_weight * figures.input_hf_rms;
            return if j.is_finite() {
                (j, None)
            } else {
                (FAILED, Some("a figure is not finite".into()))
            };
        }
        let excess: f64 = violations.iter().map(|(_, e)| e).sum();
        let reason = violations
            .into_iter()
            .map(|(r, _)| r)
            .collect::<Vec<_>>()
            .join("; ");
        // Capped below FAILED: a rejected candidate is always better than a failed one.
        (REJECTED * (1.0 + excess.min(998.0)), Some(reason))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figures(tracking: f64, hf: f64, saturated: f64) -> Figures {
        Figures {
            tracking,
            tracking_unit: "mm".into(),
            input_hf_rms: hf,
            input_total_variation: 100.0,
            input_peak: 5.0,
            input_unit: "V".into(),
            saturated_fraction: saturated,
            settled: Some(true),
            failures: 0,
        }
    }

    #[test]
    fn the_cost_is_tracking_plus_weighted_effort_inside_the_limits() {
        let o = Objective::default_for(RigName::HighSpeedAxis);
        assert_eq!(o.cost(&figures(0.8, 0.34, 0.0)), (0.8 + 3.4, None));
        let (j, why) = o.cost(&figures(0.8, 0.34, 0.10));
        assert_eq!(j, REJECTED * 2.0); // 10 % against 5 %: excess 1
        assert!(why.unwrap().contains("saturated"));
    }

    #[test]
    fn objective_text_changes_the_weight_and_limits_and_names_bad_keys() {
        let o = Objective::default_for(RigName::IkerlanArm)
            .with("weight=2, max-hf-rms=0.1,settled=true,over=mean")
            .unwrap();
        assert_eq!(o.effort_weight, 2.0);
        assert_eq!(o.max_input_hf_rms, Some(0.1));
        assert!(o.require_settled && o.over_plants == OverPlants::Mean);
        let mut f = figures(1.0, 0.2, 0.0);
        f.settled = Some(false);
        assert_eq!(o.violations(&f).len(), 2);
        for bad in [
            "weight",
            "wieght=1",
            "weight=-1",
            "max-saturated=2",
            "over=best",
        ] {
            let e = Objective::default_for(RigName::IkerlanArm)
                .with(bad)
                .unwrap_err();
            assert!(e.to_string().contains("objective"), "{bad}: {e}");
        }
    }
}
