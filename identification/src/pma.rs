//! The single pneumatic muscle of seed 000 eq. 1-3 from a motion log,
//!
//! ```text
//!   M x'' = u - K(x) x - B(x') x' + d,   K(x) = sum_(i<=2) a_i x^i,  B(x') = sum_(i<=2) b_i x'^i
//! ```
//!
//! with one `K` and one `B` per mode, inflation (`x' > 0`) and deflation (`x' < 0`) (seed 000
//! section 2). Velocity and acceleration come from Savitzky-Golay differentiation of `x`
//! ([`crate::savgol`]); the model is linear in `M` and the 12 coefficients, so
//! `u = M x'' + sum_mode 1_mode (sum_i a_i x^(i+1) + sum_i b_i x'^(i+1))` is solved by
//! [`least_squares`]; `d` is the residual. With `mass_kg` given, `M x''` moves to the left.
//!
//! With `input_hold` (default), the input is taken as held over each sample (zero-order hold,
//! as digital rig controllers and `pamkit sim` apply it): the motion answers to `u_k` over
//! `[t_k, t_k+1)`, so `x`, `x'`, `x''` are evaluated at its middle, `t_k + dt/2` (otherwise the
//! half-sample lag, about `B dt/2`, shows up as extra mass).
//!
//! Samples with `|x'| < min_speed` are left out: there the mode is ambiguous (seed 000 blends
//! the two modes smoothly across `x' = 0`, eq. 18).

use crate::error::FitError;
use crate::least_squares::{least_squares, LeastSquares, LsSettings};
use crate::metrics::FitMetrics;
use crate::savgol::{SavGol, SavGolSettings};
use faer::Mat;
use serde::{Deserialize, Serialize};

/// Settings of [`fit_pma`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PmaSettings {
    /// Known driven mass, kg; `None` (default) estimates it.
    pub mass_kg: Option<f64>,
    /// Samples slower than this are left out, m/s: 0.005 (five times the `carbonell-pma`
    /// rig's mode-blend velocity of 1 mm/s, where its blend `tanh(x'/v_b)` is within 1e-4 of
    /// the sign).
    pub min_speed_mps: f64,
    /// The differentiating filter.
    pub savgol: SavGolSettings,
    /// The input is held over each sample (module docs): true.
    pub input_hold: bool,
}

impl Default for PmaSettings {
    fn default() -> Self {
        PmaSettings {
            mass_kg: None,
            min_speed_mps: 0.005,
            savgol: SavGolSettings::default(),
            input_hold: true,
        }
    }
}

/// The fitted muscle model.
#[derive(Clone, Debug)]
pub struct PmaFit {
    /// Driven mass `M`, kg (given or estimated).
    pub mass_kg: f64,
    /// `K` coefficients `a_0..a_2` in inflation.
    pub spring_inflation: [f64; 3],
    /// `K` coefficients in deflation.
    pub spring_deflation: [f64; 3],
    /// `B` coefficients `b_0..b_2` in inflation.
    pub damping_inflation: [f64; 3],
    /// `B` coefficients in deflation.
    pub damping_deflation: [f64; 3],
    /// Coefficient names in the order of `ls.theta`.
    pub names: Vec<String>,
    /// The least-squares solution (standard errors, covariance).
    pub ls: LeastSquares,
    /// Metrics of the predicted input `u` on the samples used.
    pub metrics: FitMetrics,
    /// Indices of the samples used.
    pub used: Vec<usize>,
}

/// `x`, `x'`, `x''` at the instants the input acts on (module docs).
fn motion(x_m: &[f64], dt: f64, settings: &PmaSettings) -> Result<[Vec<f64>; 3], FitError> {
    let shift = if settings.input_hold { 0.5 } else { 0.0 };
    let d = |order| SavGol::shifted(settings.savgol, order, shift)?.apply(x_m, dt);
    Ok([d(0)?, d(1)?, d(2)?])
}

/// Fits `M`, `K` and `B` per mode to `x(t)`, `u(t)` sampled every `dt` seconds.
pub fn fit_pma(
    x_m: &[f64],
    u_n: &[f64],
    dt: f64,
    settings: &PmaSettings,
) -> Result<PmaFit, FitError> {
    if x_m.len() != u_n.len() {
        return Err(FitError::LengthMismatch {
            what: "u",
            expected: x_m.len(),
            found: u_n.len(),
        });
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(FitError::InvalidSetting {
            field: "dt",
            reason: format!("sample time must be > 0, got {dt}"),
        });
    }
    let [x_m, v, a] = motion(x_m, dt, settings)?;
    let used: Vec<usize> = (0..x_m.len())
        .filter(|&i| v[i].abs() >= settings.min_speed_mps)
        .collect();
    let estimate_mass = settings.mass_kg.is_none();
    let offset = usize::from(estimate_mass);
    let p = offset + 12;
    let mut names = Vec::new();
    if estimate_mass {
        names.push("mass_kg".to_string());
    }
    for mode in ["inflation", "deflation"] {
        for i in 0..3 {
            names.push(format!("spring_{mode}[{i}]"));
        }
        for i in 0..3 {
            names.push(format!("damping_{mode}[{i}]"));
        }
    }
    let phi = Mat::<f64>::from_fn(used.len(), p, |r, j| {
        let k = used[r];
        if estimate_mass && j == 0 {
            return a[k];
        }
        let j = j - offset;
        let inflating = v[k] > 0.0;
        if (j < 6) != inflating {
            return 0.0;
        }
        let i = (j % 6) as i32;
        if i < 3 {
            x_m[k].powi(i + 1)
        } else {
            v[k].powi(i - 2)
        }
    });
    let y: Vec<f64> = used
        .iter()
        .map(|&k| u_n[k] - settings.mass_kg.map_or(0.0, |m| m * a[k]))
        .collect();
    let ls = least_squares(phi.as_ref(), &y, None, &LsSettings::default())?;
    let t = &ls.theta;
    let c = |s: usize| [t[offset + s], t[offset + s + 1], t[offset + s + 2]];
    let mass_kg = settings.mass_kg.unwrap_or(t[0]);
    let measured: Vec<f64> = used.iter().map(|&k| u_n[k]).collect();
    let predicted: Vec<f64> = used
        .iter()
        .zip(&ls.fitted)
        .map(|(&k, f)| f + settings.mass_kg.map_or(0.0, |m| m * a[k]))
        .collect();
    let metrics = FitMetrics::compute(&measured, &predicted)?;
    Ok(PmaFit {
        mass_kg,
        spring_inflation: c(0),
        damping_inflation: c(3),
        spring_deflation: c(6),
        damping_deflation: c(9),
        names,
        ls,
        metrics,
        used,
    })
}

impl PmaFit {
    /// The input `u = M x'' + K(x) x + B(x') x'` the model predicts along `x_m` (sampled every
    /// `dt`), on the samples with `|x'| >= min_speed`: their indices and the predictions.
    pub fn predict(
        &self,
        x_m: &[f64],
        dt: f64,
        settings: &PmaSettings,
    ) -> Result<(Vec<usize>, Vec<f64>), FitError> {
        let [x_m, v, a] = motion(x_m, dt, settings)?;
        let poly = |c: &[f64; 3], z: f64| c[0] + c[1] * z + c[2] * z * z;
        let used: Vec<usize> = (0..x_m.len())
            .filter(|&i| v[i].abs() >= settings.min_speed_mps)
            .collect();
        let u = used
            .iter()
            .map(|&k| {
                let (ks, bs) = if v[k] > 0.0 {
                    (&self.spring_inflation, &self.damping_inflation)
                } else {
                    (&self.spring_deflation, &self.damping_deflation)
                };
                self.mass_kg * a[k] + poly(ks, x_m[k]) * x_m[k] + poly(bs, v[k]) * v[k]
            })
            .collect();
        Ok((used, u))
    }
}
