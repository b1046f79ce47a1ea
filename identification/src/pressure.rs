//! The polytropic exponent `n` of the pressure dynamics of seed 001 eq. 3 from a pressure log,
//!
//! ```text
//!   p' (V + n p dV/dp) = n (R T mdot - p dV/ddl dl')
//!   =>  p' V = n (R T mdot - p dV/ddl dl' - p dV/dp p')
//! ```
//!
//! (absolute pressure `p`, inflowing mass flow `mdot`): linear in `n` with the single regressor
//! on the right, solved by [`least_squares`]. The volume and its partials along the log come
//! from the muscle's volume characteristic (supplied by the caller); `p'` and `dl'` from
//! Savitzky-Golay differentiation.

use crate::error::FitError;
use crate::least_squares::{least_squares, LeastSquares, LsSettings};
use crate::metrics::FitMetrics;
use crate::savgol::{SavGol, SavGolSettings};
use faer::Mat;

/// The volume `V`, `dV/ddl` and `dV/dp` at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeSample {
    /// `V`, m^3.
    pub v: f64,
    /// `dV/ddl`, m^2.
    pub v_dl: f64,
    /// `dV/dp`, m^3/Pa.
    pub v_p: f64,
}

/// A fitted polytropic exponent.
#[derive(Clone, Debug)]
pub struct PolytropicFit {
    /// The exponent `n`.
    pub exponent: f64,
    /// Least squares of `p' V = n phi`.
    pub ls: LeastSquares,
    /// Metrics of `p'` predicted by eq. 3 with the fitted `n` against the differentiated `p'`.
    pub metrics: FitMetrics,
}

/// Fits `n` from absolute pressure `p_pa`, contraction `dl_m` and inflow `mdot_kgps` sampled
/// every `dt` s; `volume[i]` is the volume characteristic at sample `i`, `rt` is `R T` (J/kg).
pub fn fit_polytropic(
    p_pa: &[f64],
    dl_m: &[f64],
    mdot_kgps: &[f64],
    volume: &[VolumeSample],
    rt: f64,
    dt: f64,
    savgol: SavGolSettings,
) -> Result<PolytropicFit, FitError> {
    let n = p_pa.len();
    for (what, len) in [
        ("dl", dl_m.len()),
        ("mdot", mdot_kgps.len()),
        ("volume", volume.len()),
    ] {
        if len != n {
            return Err(FitError::LengthMismatch {
                what,
                expected: n,
                found: len,
            });
        }
    }
    let d1 = SavGol::new(savgol, 1)?;
    let dp = d1.apply(p_pa, dt)?;
    let ddl = d1.apply(dl_m, dt)?;
    let phi = Mat::<f64>::from_fn(n, 1, |i, _| {
        let vs = volume[i];
        rt * mdot_kgps[i] - p_pa[i] * vs.v_dl * ddl[i] - p_pa[i] * vs.v_p * dp[i]
    });
    let y: Vec<f64> = (0..n).map(|i| dp[i] * volume[i].v).collect();
    let ls = least_squares(phi.as_ref(), &y, None, &LsSettings::default())?;
    let exponent = ls.theta[0];
    let predicted: Vec<f64> = (0..n)
        .map(|i| {
            let vs = volume[i];
            exponent * (rt * mdot_kgps[i] - p_pa[i] * vs.v_dl * ddl[i])
                / (vs.v + exponent * p_pa[i] * vs.v_p)
        })
        .collect();
    let metrics = FitMetrics::compute(&dp, &predicted)?;
    Ok(PolytropicFit {
        exponent,
        ls,
        metrics,
    })
}
