//! `--spread FIELD=PERCENT`: a rig parameter without a fit, drawn per sample as
//! `v = v0 (1 + PERCENT/100 z)`, `z ~ N(0, 1)`: PERCENT is the relative standard deviation
//! (one sigma) around the rig file's value `v0`.
//!
//! `FIELD` is the dotted path of a number in the rig's parameter JSON (`pamkit rig show R`),
//! e.g. `carriage_mass_kg`, `friction.coulomb`, `valve.supply_pa`,
//! `valve.nominal_flow_l_per_min`, `gas.polytropic_exponent` (an array's entry by its index,
//! `damping_inflation.0`). A sample whose draw leaves the
//! field's admissible range (a negative mass) fails with the rig's validation error and is
//! counted as a failure.

use crate::error::Error;
use serde_json::Value;

/// Largest accepted spread, percent: one sigma of 100 % already draws a non-positive value
/// for one sample in six.
pub const MAX_SPREAD_PERCENT: f64 = 100.0;

/// One `--spread`.
#[derive(Clone, Debug, PartialEq)]
pub struct Spread {
    /// Dotted path of the field.
    pub field: String,
    /// Relative standard deviation, percent.
    pub percent: f64,
}

impl Spread {
    /// Parses `FIELD=PERCENT` (a trailing `%` allowed).
    pub fn parse(text: &str) -> Result<Spread, Error> {
        let (field, percent) = text
            .split_once('=')
            .ok_or_else(|| Error::invalid("spread", format!("`{text}` is not FIELD=PERCENT")))?;
        let field = field.trim().to_string();
        let name = format!("spread {field}");
        let number = percent.trim().trim_end_matches('%').trim();
        let percent: f64 = number
            .parse()
            .map_err(|_| Error::invalid(&name, format!("`{percent}` is not a number")))?;
        if !(0.0..=MAX_SPREAD_PERCENT).contains(&percent) {
            return Err(Error::invalid(
                &name,
                format!("must be a percentage in [0, {MAX_SPREAD_PERCENT}], got {percent}"),
            ));
        }
        Ok(Spread { field, percent })
    }

    /// Checks that the field is a number of the rig's parameter JSON `params` (not the force
    /// characteristic, which `--model/--report` sample) and returns its value.
    pub fn nominal(&self, params: &Value) -> Result<f64, Error> {
        let name = format!("spread {}", self.field);
        if self.field.starts_with("muscle.force_n") {
            return Err(Error::invalid(
                &name,
                "the force characteristic is sampled from a fit (--model and --report)",
            ));
        }
        let value = self
            .field
            .split('.')
            .try_fold(params, child)
            .ok_or_else(|| {
                let top: Vec<&str> = params
                    .as_object()
                    .map(|o| o.keys().map(String::as_str).collect())
                    .unwrap_or_default();
                Error::invalid(
                    &name,
                    format!(
                        "the rig has no such field (top-level fields: {}; see `pamkit rig show`)",
                        top.join(", ")
                    ),
                )
            })?;
        let v = value
            .as_f64()
            .ok_or_else(|| Error::invalid(&name, "not a number in the rig's parameters"))?;
        if v == 0.0 && self.percent > 0.0 {
            return Err(Error::invalid(
                &name,
                "its value is 0, which a relative spread leaves unchanged",
            ));
        }
        Ok(v)
    }

    /// Writes `value` into the field of `params` (checked by [`Spread::nominal`]).
    pub fn set(&self, params: &mut Value, value: f64) {
        let slot = self.field.split('.').try_fold(params, child_mut);
        if let Some(slot) = slot {
            *slot = Value::from(value);
        }
    }
}

/// The field `key` of an object, or the entry `key` (a number) of an array.
fn child<'a>(node: &'a Value, key: &str) -> Option<&'a Value> {
    match node {
        Value::Array(a) => a.get(key.parse::<usize>().ok()?),
        other => other.get(key),
    }
}

/// As [`child`], mutable.
fn child_mut<'a>(node: &'a mut Value, key: &str) -> Option<&'a mut Value> {
    match node {
        Value::Array(a) => a.get_mut(key.parse::<usize>().ok()?),
        other => other.get_mut(key),
    }
}

/// Parses every `--spread`, rejecting a field given twice.
pub fn parse_spreads(texts: &[String], params: &Value) -> Result<Vec<(Spread, f64)>, Error> {
    let mut out: Vec<(Spread, f64)> = Vec::with_capacity(texts.len());
    for text in texts {
        let s = Spread::parse(text)?;
        if out.iter().any(|(o, _)| o.field == s.field) {
            return Err(Error::invalid(format!("spread {}", s.field), "given twice"));
        }
        let v0 = s.nominal(params)?;
        out.push((s, v0));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn spreads_parse_and_reach_nested_fields() {
        let mut p = json!({"carriage_mass_kg": 30.0, "friction": {"coulomb": 5.0}, "name": "x",
                           "damping": [2900.0, 0.0]});
        let d = Spread::parse("damping.0=10").unwrap();
        assert_eq!(d.nominal(&p).unwrap(), 2900.0);
        d.set(&mut p, 3000.0);
        assert_eq!(p["damping"][0], 3000.0);
        assert!(Spread::parse("damping.1=10").unwrap().nominal(&p).is_err());
        let s = Spread::parse("friction.coulomb=20%").unwrap();
        assert_eq!(s.percent, 20.0);
        assert_eq!(s.nominal(&p).unwrap(), 5.0);
        s.set(&mut p, 6.0);
        assert_eq!(p["friction"]["coulomb"], 6.0);
        let err = |t: &str| match Spread::parse(t) {
            Ok(s) => s.nominal(&p).unwrap_err().to_string(),
            Err(e) => e.to_string(),
        };
        assert!(err("friction.coulom=5").contains("spread friction.coulom"));
        assert!(err("carriage_mass_kg=-5").contains("[0, 100]"));
        assert!(err("carriage_mass_kg=NaN").contains("carriage_mass_kg"));
        assert!(err("name=5").contains("not a number"));
        assert!(err("carriage_mass_kg").contains("FIELD=PERCENT"));
        let twice = [
            "carriage_mass_kg=1".to_string(),
            "carriage_mass_kg=2".into(),
        ];
        assert!(parse_spreads(&twice, &p)
            .unwrap_err()
            .to_string()
            .contains("twice"));
    }
}
