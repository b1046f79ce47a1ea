//! Polytropic exponent and valve flow characteristic from a dynamic log: seed 001 eq. 3,
//!
//! ```text
//!   p' (V + n p dV/dp) = n (R T mdot(u, p) - p dV/ddl dl'),   mdot = C G(u, p; b)
//! ```
//!
//! with the ISO 6358 valve of `crate::plant::valve` (`G = mdot / C`, [`ValveParams::unit_flow_db`])
//! and the volume characteristic known (static log). With `n` in the left-hand side frozen at
//! a previous estimate `n_0`, the model is linear in `(n C, n)` for a fixed critical ratio `b`:
//!
//! ```text
//!   p' (V + n_0 p V_p) = (n C) R T G(u, p; b) - n (p V_dl dl')
//! ```
//!
//! fitted by the one-parameter variable projection of the identification crate
//! ([`fit_separable`], both muscles' rows stacked: one valve type, one gas), twice, the second
//! time with `n_0` the first (coarser) fit's `n` (the term it multiplies is about 5 % of `V` at 5 bar, so
//! one update leaves an error of a few 1e-4 in `n`).
//!
//! Rows: the log's sample intervals, where the command is held (a zero-order hold) and
//! `p' = (p_(k+1) - p_k) / dt` is the exact mean rate, averaged in blocks of `block` intervals
//! (each block one row). The average acts on both sides alike, so it loses nothing of the
//! model. The mean rate of a block telescopes to `(p_end - p_start) / (block dt)`, dividing
//! the pressure sensors' noise on it by `block`. Neighbouring blocks share their end sample,
//! so the noise's part of their residuals is negatively correlated (about -0.5) and largely
//! cancels over the log: the estimates are more precise than the white-residual standard
//! errors say (on the six rigs of `docs/identify-then-control.md` the exponent's error is at
//! most a third of its standard error), which makes those errors conservative. Leaving a sample
//! out between blocks would make the residuals independent, at the price of that
//! cancellation: tried, it spread the exponent's error over -2.4 to +0.1 % where contiguous
//! blocks give +0.1 to +0.4 %.
//!
//! Identifiability: scaling the volume and `C` together leaves every pressure rate unchanged,
//! so the volume must come from the static log (or be assumed); the exponent is told apart
//! from `C` by the compression term `p V_dl dl'`, which needs the carriage to move while the
//! flow varies independently (the dither of `crate::identify::excitation`).

use crate::error::Error;
use crate::identify::rig_logs::DynamicLog;
use crate::plant::muscle::Muscle;
use crate::plant::pressure::GasParams;
use crate::plant::valve::ValveParams;
use pamkit_identification::separable::{fit_separable, SeparableSettings, SeparableStatus};
use pamkit_identification::FitMetrics;

/// The smallest share of samples with the valve opened beyond 10 % of its full scale that
/// identifies its flow: 1 %.
pub const MIN_OPEN_SHARE: f64 = 0.01;
/// The smallest peak contraction rate that identifies the polytropic exponent, m/s: 0.02.
pub const MIN_CONTRACTION_RATE_MPS: f64 = 0.02;

/// One sample interval of one muscle.
#[derive(Clone, Copy, Debug)]
struct Interval {
    /// [`ValveParams::flow_geometry`]: `G = scale psi(r)`.
    scale: f64,
    r: f64,
    u: f64,
    p: f64,
    /// `p'` (mean over the interval).
    rate: f64,
    v: f64,
    v_p: f64,
    /// `p V_dl dl'`.
    compression: f64,
}

/// The fitted pressure dynamics.
#[derive(Clone, Debug)]
pub struct PressureFit {
    /// Polytropic exponent `n` and its standard error.
    pub exponent: (f64, f64),
    /// Valve conductance `C`, kg/(s Pa), and its standard error.
    pub conductance: (f64, f64),
    /// Critical pressure ratio `b` and its standard error.
    pub critical_ratio: (f64, f64),
    /// Nominal flow (l/min ANR) that gives `C` at `b`, and its standard error.
    pub nominal_flow_l_per_min: (f64, f64),
    /// Metrics of the model's block-mean `p'` (times the effective volume) against the log's.
    pub metrics: FitMetrics,
    /// Whether `b` ended at the end of its interval.
    pub at_bound: bool,
}

/// The intervals of `log` (SI), one per muscle side.
fn intervals(
    log: &DynamicLog,
    dl_max: f64,
    muscle: &Muscle,
    valve: &ValveParams,
) -> [Vec<Interval>; 2] {
    let n = log.len();
    let dt = log.dt;
    [0usize, 1].map(|side| {
        (0..n.saturating_sub(1))
            .map(|k| {
                let x = 0.5 * (log.x_m[k] + log.x_m[k + 1]);
                let (dl, sign) = if side == 0 {
                    (x, 1.0)
                } else {
                    (dl_max - x, -1.0)
                };
                let dl_rate = sign * (log.x_m[k + 1] - log.x_m[k]) / dt;
                let p = 0.5 * (log.p_pa[side][k] + log.p_pa[side][k + 1]);
                let vp = muscle.volume_partials(dl, p);
                let (scale, r) = valve.flow_geometry(log.u_v[side][k], p);
                Interval {
                    scale,
                    r,
                    u: log.u_v[side][k],
                    p,
                    rate: (log.p_pa[side][k + 1] - log.p_pa[side][k]) / dt,
                    v: vp.v,
                    v_p: vp.v_p,
                    compression: p * vp.v_dl * dl_rate,
                }
            })
            .collect()
    })
}

/// Fits the module's model to `logs` (the fitting parts), stroke `dl_max`, muscle volume of
/// `muscle`, the gas constants of `gas` and the valve's fixed parameters of `valve`, with the
/// exponent started at `gas.polytropic_exponent`.
pub fn fit_pressure(
    logs: &[DynamicLog],
    dl_max: f64,
    muscle: &Muscle,
    gas: &GasParams,
    valve: &ValveParams,
    block: usize,
) -> Result<PressureFit, Error> {
    let block = block.max(1);
    let mut all: Vec<Interval> = Vec::new();
    let mut blocks_of: Vec<usize> = Vec::new();
    let mut rows = 0usize;
    for log in logs {
        for side in intervals(log, dl_max, muscle, valve) {
            let whole = side.len() / block;
            for (k, iv) in side.into_iter().take(whole * block).enumerate() {
                all.push(iv);
                blocks_of.push(rows + k / block);
            }
            rows += whole;
        }
    }
    if rows < 10 {
        return Err(Error::invalid(
            "polytropic exponent and valve flow",
            format!("the logs give {rows} blocks of {block} samples; at least 10 are needed"),
        ));
    }
    let open = all
        .iter()
        .filter(|iv| (iv.u - valve.neutral_v).abs() > 0.1 * valve.full_scale_v)
        .count() as f64
        / all.len() as f64;
    if open < MIN_OPEN_SHARE {
        return Err(Error::invalid(
            "valve flow",
            format!(
                "the valves are opened beyond 10 % of full scale in {:.2} % of the samples; \
                 at least {} % are needed (excite the valve commands)",
                100.0 * open,
                100.0 * MIN_OPEN_SHARE
            ),
        ));
    }
    // Over 20 samples, so that a one-count jitter of the encoder (10 mm/s from one sample to
    // the next at 1 kHz) does not count as motion.
    let peak_rate = logs
        .iter()
        .flat_map(|l| {
            l.x_m
                .windows(21)
                .map(move |w| ((w[20] - w[0]) / (20.0 * l.dt)).abs())
        })
        .fold(0.0f64, f64::max);
    if peak_rate < MIN_CONTRACTION_RATE_MPS {
        return Err(Error::invalid(
            "polytropic exponent",
            format!(
                "the muscles' contraction rate never exceeds {MIN_CONTRACTION_RATE_MPS} m/s \
                 (peak {peak_rate:.4} m/s): the carriage must move"
            ),
        ));
    }
    let inv = 1.0 / block as f64;
    let average = |values: &mut dyn Iterator<Item = (usize, f64)>, out: &mut [f64]| {
        out.fill(0.0);
        for (j, v) in values {
            out[j] += v * inv;
        }
    };
    let rt = gas.rt();
    let bounds = (1e-3, valve.laminar_pressure_ratio - 1e-3);
    let mut y = vec![0.0; rows];
    let mut compression = vec![0.0; rows];
    average(
        &mut all
            .iter()
            .zip(&blocks_of)
            .map(|(iv, &j)| (j, -iv.compression)),
        &mut compression,
    );
    let mut run = |n0: f64, bounds: (f64, f64), settings: SeparableSettings| {
        average(
            &mut all
                .iter()
                .zip(&blocks_of)
                .map(|(iv, &j)| (j, iv.rate * (iv.v + n0 * iv.p * iv.v_p))),
            &mut y,
        );
        let model = |b: f64, g: &mut [f64], dg: &mut [f64]| {
            let trial = ValveParams {
                critical_pressure_ratio: b,
                ..*valve
            };
            let w = rt * inv;
            for (iv, &j) in all.iter().zip(&blocks_of) {
                let (psi, dpsi) = trial.psi_db(iv.r);
                g[j] += w * iv.scale * psi;
                dg[j] += w * iv.scale * dpsi;
            }
            g[rows..].copy_from_slice(&compression);
        };
        fit_separable(&y, 2, bounds, model, &settings)
            .map_err(|e| Error::invalid("polytropic exponent and valve flow", e.to_string()))
    };
    // The first pass only sets n_0: a coarse search (32 cells, bracket 1e-4 wide). The second
    // searches 0.05 either side of its b (16 cells, the default tolerance), and the whole
    // interval again if its minimum lies at an end of that window.
    let first = run(
        gas.polytropic_exponent,
        bounds,
        SeparableSettings {
            grid_points: 32,
            tolerance: 1e-4,
        },
    )?;
    let n0 = first.linear[1];
    let window = (
        (first.beta - 0.05).max(bounds.0),
        (first.beta + 0.05).min(bounds.1),
    );
    let mut fit = run(
        n0,
        window,
        SeparableSettings {
            grid_points: 16,
            ..SeparableSettings::default()
        },
    )?;
    if fit.status == SeparableStatus::AtBound && window != bounds {
        fit = run(n0, bounds, SeparableSettings::default())?;
    }
    let (nc, n, b) = (fit.linear[0], fit.linear[1], fit.beta);
    let cov = &fit.ls.covariance;
    let c = nc / n;
    // Delta method for C = (n C) / n.
    let var_c =
        c * c * (cov[(0, 0)] / (nc * nc) + cov[(1, 1)] / (n * n) - 2.0 * cov[(0, 1)] / (nc * n));
    let per_l_per_min = ValveParams {
        critical_pressure_ratio: b,
        nominal_flow_l_per_min: 1.0,
        ..*valve
    }
    .conductance();
    // A variance that comes out negative (cancellation) or NaN is no evidence: infinite.
    let se = |var: f64| {
        if var >= 0.0 {
            var.sqrt()
        } else {
            f64::INFINITY
        }
    };
    let se_c = se(var_c);
    Ok(PressureFit {
        exponent: (n, se(cov[(1, 1)])),
        conductance: (c, se_c),
        critical_ratio: (b, se(cov[(2, 2)])),
        // The nominal flow's error also carries b's (through psi at the ISO point); C's
        // dominates and is what is given.
        nominal_flow_l_per_min: (c / per_l_per_min, se_c / per_l_per_min),
        metrics: fit.metrics,
        at_bound: fit.status == SeparableStatus::AtBound,
    })
}
