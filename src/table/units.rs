//! Plausibility of a column's values against the unit its name carries (`p_bar`, `x_m`, ...):
//! catches logs written in another unit than their header says (Pa under a `_bar` header, mm
//! under a `_m` header), where the fit or run would otherwise go on with numbers off by 1e3
//! to 1e5.

use crate::units::unit_of;

/// A unit suffix, the largest magnitude a pneumatic-muscle rig can show in it, and the hint
/// given when a value exceeds it.
///
/// The limits are an engineering argument, not data: rig pressures stay below 10 bar (the seeds'
/// supplies are 6 to 8 bar), so 1000 bar or 1e5 kPa can only be a value in a smaller unit;
/// strokes and contractions stay below 2 m (seed 001's 1.5 m muscles), so 10 m is mm or cm.
const LIMITS: [(&str, f64, &str); 3] = [
    (
        "bar",
        1e3,
        "the values look like Pa (divide by 1e5) or kPa (divide by 100), or rename the column",
    ),
    (
        "kpa",
        1e5,
        "the values look like Pa (divide by 1000), or rename the column",
    ),
    (
        "m",
        10.0,
        "the values look like mm (divide by 1000) or cm, or rename the column",
    ),
];

/// The first value of `values` (index and message) that cannot be in the unit of `name`.
pub(crate) fn implausible(name: &str, values: &[f64]) -> Option<(usize, String)> {
    let unit = unit_of(name).to_ascii_lowercase();
    let (_, limit, hint) = LIMITS.iter().find(|(u, _, _)| *u == unit)?;
    let k = values.iter().position(|v| v.abs() > *limit)?;
    Some((
        k,
        format!(
            "column `{name}`: {} is not a plausible value in {unit} (rig values stay below {limit}): {hint}",
            values[k]
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pa_under_a_bar_header_is_caught_at_its_row() {
        let (k, m) = implausible("p_l_bar", &[4.0, 400000.0, 5.0]).unwrap();
        assert_eq!(k, 1);
        assert!(m.contains("p_l_bar") && m.contains("Pa"), "{m}");
        assert!(implausible("p_l_bar", &[0.0, 7.0, -0.9]).is_none());
        assert!(implausible("pressure_kpa", &[600.0]).is_none());
        assert!(implausible("pressure_kpa", &[6e5]).is_some());
        assert!(implausible("x_m", &[0.29]).is_none());
        assert!(implausible("x_m", &[290.0]).unwrap().1.contains("mm"));
        // Other units are not judged.
        assert!(implausible("volume_m3", &[1e9]).is_none());
        assert!(implausible("force_n", &[1e9]).is_none());
    }
}
