//! Unit conversion at the edge of the force, volume and pressure fits: pressure columns to
//! gauge Pa by their unit suffix, contraction columns to m.

use crate::error::Error;
use crate::fit::{FitData, FitOptions, PressureReference};
use crate::plant::muscle::P_ATM_PA;
use crate::units::unit_of;

/// Gauge pressure in Pa from column `j`, whose unit is its name's suffix.
pub(crate) fn gauge_pa(
    log: &FitData,
    j: usize,
    reference: PressureReference,
) -> Result<Vec<f64>, Error> {
    let name = &log.names[j];
    let scale = match unit_of(name) {
        "bar" => 1e5,
        "kpa" => 1e3,
        "pa" => 1.0,
        _ => {
            return Err(log.error_at(
                Some(0),
                format!(
                "cannot tell the unit of pressure column `{name}`: name it *_bar, *_kpa or *_pa"
            ),
            ))
        }
    };
    let offset = match reference {
        PressureReference::Gauge => 0.0,
        PressureReference::Absolute => P_ATM_PA,
    };
    Ok(log.col(j).iter().map(|v| v * scale - offset).collect())
}

/// Contraction in m from column `j`: as is for `_m` columns, else relative times
/// `nominal_length_m`.
pub(crate) fn contraction_m(
    log: &FitData,
    j: usize,
    options: &FitOptions,
) -> Result<Vec<f64>, Error> {
    let name = &log.names[j];
    match (unit_of(name), options.nominal_length_m) {
        ("m", _) => Ok(log.col(j).to_vec()),
        (_, Some(l0)) if l0 > 0.0 && l0.is_finite() => Ok(log.col(j).iter().map(|c| c * l0).collect()),
        _ => Err(log.error_at(
            Some(0),
            format!("contraction column `{name}` is not in m (*_m): give --nominal-length-m for a relative contraction"),
        )),
    }
}
