//! The JSON contract: `{"nvars": 2, "terms": [{"exp": [1, 0], "coef": 2.0}, …]}`.
//!
//! Deserialization goes through the private [`PolyRepr`] (`#[serde(try_from)]`) and is
//! validated term by term; serialization writes the canonical order.

use crate::poly::Poly;
use crate::PolyError;
use serde::de::{self, SeqAccess, Visitor};
use serde::ser::{self, SerializeSeq};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;

/// Wire form of a [`Poly`] as read.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PolyRepr {
    nvars: usize,
    terms: Terms,
}

/// Wire form of one term as read.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TermRepr {
    exp: Vec<u32>,
    coef: f64,
}

/// The `terms` array, read element by element so that every error names the term index.
struct Terms(Vec<TermRepr>);

impl<'de> Deserialize<'de> for Terms {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Terms, D::Error> {
        deserializer.deserialize_seq(TermsVisitor)
    }
}

struct TermsVisitor;

impl<'de> Visitor<'de> for TermsVisitor {
    type Value = Terms;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("an array of terms {\"exp\": [...], \"coef\": number}")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Terms, A::Error> {
        let mut terms = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(4096));
        loop {
            let index = terms.len();
            // Read each element as a generic value first, so that field errors inside it can
            // be reported with the term index (and without a second source position).
            let value = match seq.next_element::<serde_json::Value>() {
                Ok(Some(v)) => v,
                Ok(None) => break,
                Err(e) => return Err(de::Error::custom(format_args!("term {index}: {e}"))),
            };
            let term = TermRepr::deserialize(value)
                .map_err(|e| de::Error::custom(format_args!("term {index}: {e}")))?;
            terms.push(term);
        }
        Ok(Terms(terms))
    }
}

impl TryFrom<PolyRepr> for Poly {
    type Error = PolyError;

    fn try_from(repr: PolyRepr) -> Result<Poly, PolyError> {
        Poly::from_terms(
            repr.nvars,
            repr.terms.0.into_iter().map(|t| (t.exp, t.coef)),
        )
    }
}

impl<'de> Deserialize<'de> for Poly {
    /// Reads the JSON contract (see the crate docs), validating every term.
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Poly, D::Error> {
        let repr = PolyRepr::deserialize(deserializer)?;
        Poly::try_from(repr).map_err(de::Error::custom)
    }
}

/// Wire form of a [`Poly`] as written.
#[derive(Serialize)]
struct PolyOut<'a> {
    nvars: usize,
    terms: TermsOut<'a>,
}

/// Wire form of one term as written.
#[derive(Serialize)]
struct TermOut<'a> {
    exp: &'a [u32],
    coef: f64,
}

struct TermsOut<'a>(&'a Poly);

impl Serialize for TermsOut<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut seq = serializer.serialize_seq(Some(self.0.len()))?;
        for (index, (exp, coef)) in self.0.terms().enumerate() {
            if !coef.is_finite() {
                return Err(ser::Error::custom(format_args!(
                    "term {index}: coef {coef} is not finite"
                )));
            }
            seq.serialize_element(&TermOut { exp, coef })?;
        }
        seq.end()
    }
}

impl Serialize for Poly {
    /// Writes the JSON contract in canonical term order; fails on a non-finite coefficient.
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        PolyOut {
            nvars: self.nvars,
            terms: TermsOut(self),
        }
        .serialize(serializer)
    }
}

impl Poly {
    /// Parses the JSON contract (see the crate docs).
    ///
    /// # Errors
    /// [`PolyError::Json`] with a message naming the term index or field at fault.
    pub fn from_json(text: &str) -> Result<Poly, PolyError> {
        serde_json::from_str(text).map_err(|e| PolyError::Json(e.to_string()))
    }

    /// Writes the JSON contract (compact, canonical term order).
    ///
    /// # Errors
    /// [`PolyError::Json`] if a coefficient is not finite (naming the term).
    pub fn to_json(&self) -> Result<String, PolyError> {
        serde_json::to_string(self).map_err(|e| PolyError::Json(e.to_string()))
    }
}
