//! [`FitKind`]: the model classes of `pamkit fit KIND`, with their column roles.

use crate::error::Error;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// A model class fitted to a log (the `KIND` of `pamkit fit KIND`, the `kind` of a model file
/// and of a fit report). Serialised, parsed and displayed by its kebab-case command-line name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FitKind {
    /// Muscle force `F(dl, p)`: seed 001 eq. 4 (separable) or seed 003 eq. 4 (double sum).
    Force,
    /// Muscle volume `V(dl, p)`: seed 001 eq. 2 (product) or a bivariate polynomial.
    Volume,
    /// Prandtl-Ishlinskii hysteresis with its inverse.
    Hysteresis,
    /// Asymmetric shifted Prandtl-Ishlinskii hysteresis (seed 003 eq. 6-10).
    Aspi,
    /// Dynamic hysteresis, stable by construction (`pamkit_identification::dynamic`).
    DynamicHysteresis,
    /// Single-muscle mass, spring and damper per inflation/deflation mode (seed 000 eq. 1-3).
    Pma,
    /// Polytropic exponent of the pressure dynamics (seed 001 eq. 3), with a valve-command
    /// column also the valve's ISO 6358 conductance and critical pressure ratio.
    Pressure,
}

impl FitKind {
    /// Every kind, in the command line's order.
    pub const ALL: [FitKind; 7] = [
        FitKind::Force,
        FitKind::Volume,
        FitKind::Hysteresis,
        FitKind::Aspi,
        FitKind::DynamicHysteresis,
        FitKind::Pma,
        FitKind::Pressure,
    ];

    /// The command-line name (`dynamic-hysteresis`).
    pub fn as_str(self) -> &'static str {
        match self {
            FitKind::Force => "force",
            FitKind::Volume => "volume",
            FitKind::Hysteresis => "hysteresis",
            FitKind::Aspi => "aspi",
            FitKind::DynamicHysteresis => "dynamic-hysteresis",
            FitKind::Pma => "pma",
            FitKind::Pressure => "pressure",
        }
    }

    /// The column roles with their default column names (DESIGN.md), in role order; the
    /// trailing [`FitKind::optional_roles`] of them may be absent from a log.
    pub fn roles(self) -> &'static [(&'static str, &'static str)] {
        match self {
            FitKind::Force => &[("dl", "dl_m"), ("p", "p_bar"), ("force", "force_n")],
            FitKind::Volume => &[("dl", "dl_m"), ("p", "p_bar"), ("volume", "volume_m3")],
            FitKind::Hysteresis | FitKind::Aspi => &[("input", "input"), ("output", "output")],
            FitKind::DynamicHysteresis => {
                &[("input", "input"), ("output", "output"), ("t", "time_s")]
            }
            FitKind::Pma => &[("t", "t_s"), ("x", "x_m"), ("u", "u_n")],
            FitKind::Pressure => &[
                ("t", "t_s"),
                ("p", "p_bar"),
                ("dl", "dl_m"),
                ("mdot", "mdot_kgps"),
                ("u", "u_v"),
            ],
        }
    }

    /// How many trailing roles of [`FitKind::roles`] a log may lack (unless renamed): the
    /// pressure log's valve command, the dynamic-hysteresis log's time.
    pub fn optional_roles(self) -> usize {
        usize::from(matches!(
            self,
            FitKind::Pressure | FitKind::DynamicHysteresis
        ))
    }

    /// Whether several logs can be fitted jointly (the kinds whose fit needs no single time
    /// axis, and dynamic hysteresis, whose runs each start afresh).
    pub fn joint_logs(self) -> bool {
        !matches!(self, FitKind::Pma | FitKind::Pressure)
    }
}

impl fmt::Display for FitKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for FitKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<FitKind, Error> {
        FitKind::ALL
            .into_iter()
            .find(|k| k.as_str() == s)
            .ok_or_else(|| Error::UnknownName {
                what: "fit kind",
                name: s.to_string(),
                valid: FitKind::ALL.map(FitKind::as_str).join(", "),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_through_from_str_display_and_serde() {
        for kind in FitKind::ALL {
            assert_eq!(kind.to_string().parse::<FitKind>().unwrap(), kind);
            let json = serde_json::to_string(&kind).unwrap();
            assert_eq!(json, format!("\"{kind}\""));
            assert_eq!(serde_json::from_str::<FitKind>(&json).unwrap(), kind);
        }
    }

    #[test]
    fn an_unknown_kind_names_itself_and_the_valid_ones() {
        let e = "forse".parse::<FitKind>().unwrap_err().to_string();
        assert!(e.contains("forse"), "{e}");
        assert!(
            e.contains("force, volume, hysteresis, aspi, dynamic-hysteresis, pma, pressure"),
            "{e}"
        );
    }

    #[test]
    fn optional_roles_are_trailing_roles_of_the_kind() {
        assert_eq!(FitKind::Pressure.roles()[4], ("u", "u_v"));
        assert_eq!(FitKind::DynamicHysteresis.roles()[2], ("t", "time_s"));
        for kind in FitKind::ALL {
            assert!(kind.optional_roles() < kind.roles().len());
        }
    }
}
