//! Declared tunables: the free parameters of a controller's design, each with its name, unit,
//! default (the value the controller is built with untuned), search bounds and scale, and the
//! values a tuner chose ([`Tuning`]) applied to a design struct through the same declaration.
//!
//! A design struct `G` (gains, weights, poles) declares its tunables as a slice of [`Knob<G>`]:
//! a [`Parameter`]'s description with a getter and a setter, so the default is read from the
//! struct the controller is built with and the tuned value written back into it. What the
//! optimiser searches is the unit cube: on a [`Scale::Log`] parameter `u in [0, 1]` maps to
//! `lower (upper / lower)^u`, on a [`Scale::Linear`] one to `lower + (upper - lower) u`.

use crate::error::Error;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// How a parameter is searched between its bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scale {
    /// Evenly in the value (offsets, pressures, ratios near one).
    Linear,
    /// Evenly in the logarithm (gains, poles, weights: a factor of two matters as much at 1 as
    /// at 1000).
    Log,
}

/// The search bounds of a knob, from its default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Span {
    /// `[default / f, default * f]`.
    Factor(f64),
    /// `[lower, upper]`.
    Between(f64, f64),
}

/// One declared tunable of a design struct `G`.
pub struct Knob<G> {
    /// Name (`pamkit tune --list`, the `parameters` of a tuned file).
    pub name: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// What it sets, in a few words.
    pub about: &'static str,
    /// Search scale.
    pub scale: Scale,
    /// Search bounds.
    pub span: Span,
    /// The values the design accepts, `(lowest, highest)`, inclusive: bounds given by a user
    /// outside them are refused.
    pub valid: (f64, f64),
    /// Whole numbers only (a horizon); the value is rounded.
    pub integer: bool,
    /// Reads the parameter from the design.
    pub get: fn(&G) -> f64,
    /// Writes it.
    pub set: fn(&mut G, f64),
}

impl<G> Clone for Knob<G> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<G> Copy for Knob<G> {}

/// A declared tunable as data: what `pamkit tune --list` prints and a tuned file records.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Parameter {
    /// Name.
    pub name: String,
    /// Unit.
    pub unit: String,
    /// What it sets.
    pub about: String,
    /// The value the controller is built with untuned.
    pub default: f64,
    /// Lower search bound.
    pub lower: f64,
    /// Upper search bound.
    pub upper: f64,
    /// Search scale.
    pub scale: Scale,
    /// Whole numbers only.
    pub integer: bool,
    /// The values the design accepts, `[lowest, highest]`.
    pub valid: [f64; 2],
}

impl<G> Knob<G> {
    /// This knob as a [`Parameter`], its default read from `base`.
    pub fn declare(&self, base: &G) -> Parameter {
        let default = (self.get)(base);
        let (lower, upper) = match self.span {
            Span::Factor(f) => (default / f, default * f),
            Span::Between(lo, hi) => (lo, hi),
        };
        let (lower, upper) = (lower.max(self.valid.0), upper.min(self.valid.1));
        Parameter {
            name: self.name.into(),
            unit: self.unit.into(),
            about: self.about.into(),
            default,
            lower,
            upper,
            scale: self.scale,
            integer: self.integer,
            valid: [self.valid.0, self.valid.1],
        }
    }
}

/// Every knob of `knobs` declared on `base`.
pub fn declare<G>(knobs: &[Knob<G>], base: &G) -> Vec<Parameter> {
    knobs.iter().map(|k| k.declare(base)).collect()
}

impl Parameter {
    /// The value at `u` of the unit interval (clamped to it; rounded if whole).
    pub fn value_at(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        let v = match self.scale {
            Scale::Linear => self.lower + (self.upper - self.lower) * u,
            Scale::Log => self.lower * (self.upper / self.lower).powf(u),
        };
        if self.integer {
            v.round()
        } else {
            v
        }
    }

    /// Where `value` lies on the unit interval (clamped).
    pub fn unit_of(&self, value: f64) -> f64 {
        let u = match self.scale {
            Scale::Linear => (value - self.lower) / (self.upper - self.lower),
            Scale::Log => (value / self.lower).ln() / (self.upper / self.lower).ln(),
        };
        if u.is_finite() {
            u.clamp(0.0, 1.0)
        } else {
            0.5
        }
    }

    /// Sets the search bounds to `[lower, upper]`: finite, ordered, inside the valid range,
    /// positive on a log scale, else an error naming the parameter.
    pub fn with_bounds(mut self, lower: f64, upper: f64) -> Result<Parameter, Error> {
        let field = format!("bound {}", self.name);
        let [lo, hi] = self.valid;
        if !(lower.is_finite() && upper.is_finite() && lower < upper) {
            return Err(Error::invalid(
                field,
                format!("{lower}:{upper} is not a finite range with lower < upper"),
            ));
        }
        if lower < lo || upper > hi {
            return Err(Error::invalid(
                field,
                format!(
                    "{lower}:{upper} leaves the values {} accepts, [{lo}, {hi}] {}",
                    self.name, self.unit
                ),
            ));
        }
        if self.scale == Scale::Log && lower <= 0.0 {
            return Err(Error::invalid(
                field,
                format!(
                    "{} is searched on a log scale: its lower bound must be > 0",
                    self.name
                ),
            ));
        }
        self.lower = lower;
        self.upper = upper;
        Ok(self)
    }

    /// Checks `value` against the valid range.
    fn check(&self, value: f64) -> Result<(), Error> {
        let [lo, hi] = self.valid;
        if value.is_finite() && value >= lo && value <= hi {
            Ok(())
        } else {
            Err(Error::invalid(
                format!("parameters.{}", self.name),
                format!("{value} is outside [{lo}, {hi}] {}", self.unit),
            ))
        }
    }
}

/// Tuned values by parameter name: what `--tuned FILE` applies. Empty: the defaults.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Tuning {
    /// Value of each tuned parameter (units of its declaration); a parameter left out keeps
    /// its default.
    pub parameters: BTreeMap<String, f64>,
}

impl Tuning {
    /// No tuned values: every controller as declared.
    pub fn none() -> Tuning {
        Tuning::default()
    }

    /// Whether no value is set.
    pub fn is_empty(&self) -> bool {
        self.parameters.is_empty()
    }

    /// `base` with the values of this tuning written through `knobs`; a name no knob declares
    /// (the tuning of another controller), or a value the design does not accept, is an
    /// error naming it.
    pub fn apply<G>(&self, controller: &str, knobs: &[Knob<G>], base: G) -> Result<G, Error> {
        self.check_names(
            controller,
            &knobs.iter().map(|k| k.name).collect::<Vec<_>>(),
        )?;
        let mut design = base;
        for knob in knobs {
            if let Some(&value) = self.parameters.get(knob.name) {
                knob.declare(&design).check(value)?;
                let value = if knob.integer { value.round() } else { value };
                (knob.set)(&mut design, value);
            }
        }
        Ok(design)
    }

    /// Every name set is one of `known`, else an error listing them.
    pub fn check_names(&self, controller: &str, known: &[&str]) -> Result<(), Error> {
        match self
            .parameters
            .keys()
            .find(|n| !known.contains(&n.as_str()))
        {
            None => Ok(()),
            Some(name) => Err(Error::invalid(
                "parameters",
                format!(
                    "{controller} has no tunable {name} (it has: {})",
                    if known.is_empty() {
                        "none".to_string()
                    } else {
                        known.join(", ")
                    }
                ),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Pair {
        a: f64,
        n: usize,
    }

    const KNOBS: &[Knob<Pair>] = &[
        Knob {
            name: "a",
            unit: "1/s",
            about: "a gain",
            scale: Scale::Log,
            span: Span::Factor(10.0),
            valid: (0.0, f64::INFINITY),
            integer: false,
            get: |p| p.a,
            set: |p, v| p.a = v,
        },
        Knob {
            name: "n",
            unit: "samples",
            about: "a horizon",
            scale: Scale::Linear,
            span: Span::Between(3.0, 40.0),
            valid: (1.0, 200.0),
            integer: true,
            get: |p| p.n as f64,
            set: |p, v| p.n = v as usize,
        },
    ];

    #[test]
    fn the_unit_interval_maps_to_the_bounds_and_back() {
        let ps = declare(KNOBS, &Pair { a: 20.0, n: 15 });
        assert_eq!((ps[0].lower, ps[0].upper), (2.0, 200.0));
        assert!((ps[0].value_at(0.5) - 20.0).abs() < 1e-12);
        assert!((ps[0].unit_of(20.0) - 0.5).abs() < 1e-12);
        assert_eq!(ps[1].value_at(0.0), 3.0);
        assert_eq!(ps[1].value_at(1.0), 40.0);
        assert_eq!(ps[1].value_at(0.51), 22.0); // 3 + 37 * 0.51 = 21.87
    }

    #[test]
    fn a_tuning_writes_through_the_knobs_and_refuses_unknown_names_and_bad_values() {
        let mut t = Tuning::none();
        t.parameters.insert("a".into(), 35.0);
        t.parameters.insert("n".into(), 7.4);
        let p = t.apply("c", KNOBS, Pair { a: 20.0, n: 15 }).unwrap();
        assert_eq!((p.a, p.n), (35.0, 7));
        t.parameters.insert("b".into(), 1.0);
        let e = t.apply("c", KNOBS, Pair { a: 20.0, n: 15 });
        assert!(e.err().unwrap().to_string().contains("no tunable b"));
        let mut t = Tuning::none();
        t.parameters.insert("a".into(), -1.0);
        let e = t.apply("c", KNOBS, Pair { a: 20.0, n: 15 });
        assert!(e.err().unwrap().to_string().contains("parameters.a"));
    }

    #[test]
    fn bounds_outside_the_valid_range_are_refused() {
        let p = declare(KNOBS, &Pair { a: 20.0, n: 15 }).remove(1);
        assert!(p.clone().with_bounds(0.0, 10.0).is_err());
        assert!(p.clone().with_bounds(10.0, 5.0).is_err());
        assert!(p.with_bounds(5.0, 10.0).is_ok());
    }
}
