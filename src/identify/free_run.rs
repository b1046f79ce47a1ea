//! Free-run validation of an identified linear axis: the rig file simulated from the log's
//! first state, driven by the log's valve commands alone (no measurement fed back), against
//! the logged position and pressures: `fit % = 100 (1 - ||y - y_sim|| / ||y - mean(y)||)` per
//! channel (`pamkit_identification::FitMetrics`).
//!
//! The initial state is the log's first smoothed position, velocity and pressures; the
//! commands are held over each sample as the logger held them.

use crate::error::Error;
use crate::identify::mechanics_fit::MotionSignals;
use crate::identify::rig_logs::DynamicLog;
use crate::plant::integrate::FixedMethod;
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::simulate::{advance_sample, Integrator, SimOptions};
use nalgebra::SVector;
use pamkit_identification::FitMetrics;
use serde::Serialize;

/// Fit % of the three channels.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FreeRun {
    /// The log validated on.
    pub log: String,
    /// Its index among the fit's dynamic logs.
    pub log_index: usize,
    /// The first held-out sample, counted in that log.
    pub first_sample: usize,
    /// Samples and their span, s.
    pub samples: usize,
    /// Duration, s.
    pub duration_s: f64,
    /// Fit % of the position.
    pub x_fit_percent: f64,
    /// Fit % of the left pressure.
    pub p_l_fit_percent: f64,
    /// Fit % of the right pressure.
    pub p_r_fit_percent: f64,
    /// RMS position error, m.
    pub x_rmse_m: f64,
    /// RMS pressure error over both muscles, Pa.
    pub p_rmse_pa: f64,
    /// The simulated position (for the plot), m.
    #[serde(skip)]
    pub x_sim_m: Vec<f64>,
}

/// Fewest samples a free run is scored on: the 21 of the initial state's filter
/// ([`MotionSignals`] with a half window of 10).
pub const MIN_FREE_RUN_SAMPLES: usize = 21;

/// Simulates `params` along `log`, samples `first_sample..` of the dynamic log `log_index`
/// (module docs).
pub fn free_run(
    params: &LinearAxisParams,
    log: &DynamicLog,
    (log_index, first_sample): (usize, usize),
) -> Result<FreeRun, Error> {
    let mut drive = params.build()?;
    // The initial state needs the filter at the first sample only: its first window.
    let signals = MotionSignals::new(&log.slice(0..MIN_FREE_RUN_SAMPLES.min(log.len())), 10)?;
    let options = SimOptions {
        duration_s: log.duration_s().max(log.dt),
        sample_time_s: log.dt,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: ((drive.fastest_pressure_rate() * log.dt).ceil() as u32).max(1),
        },
    };
    let mut x = SVector::from([signals.x[0], signals.v[0], signals.p[0][0], signals.p[1][0]]);
    let n = log.len();
    let mut sim = [
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    ];
    for k in 0..n {
        sim[0].push(x[0]);
        sim[1].push(x[2]);
        sim[2].push(x[3]);
        if k + 1 == n {
            break;
        }
        let u = SVector::from([log.u_v[0][k], log.u_v[1][k]]);
        let disturbance = |tau: f64| params.disturbance.at(tau);
        x = advance_sample(
            &mut drive,
            &x,
            &u,
            k as f64 * log.dt,
            &options,
            &disturbance,
        )
        .map_err(|e| Error::invalid("free-run validation", format!("{}: {e}", log.label)))?;
    }
    let metric = |measured: &[f64], simulated: &[f64]| {
        FitMetrics::compute(measured, simulated)
            .map_err(|e| Error::invalid("free-run validation", format!("{}: {e}", log.label)))
    };
    let mx = metric(&log.x_m, &sim[0])?;
    let ml = metric(&log.p_pa[0], &sim[1])?;
    let mr = metric(&log.p_pa[1], &sim[2])?;
    Ok(FreeRun {
        log: log.label.clone(),
        log_index,
        first_sample,
        samples: n,
        duration_s: log.duration_s(),
        x_fit_percent: mx.fit_percent,
        p_l_fit_percent: ml.fit_percent,
        p_r_fit_percent: mr.fit_percent,
        x_rmse_m: mx.rmse,
        p_rmse_pa: (0.5 * (ml.rmse * ml.rmse + mr.rmse * mr.rmse)).sqrt(),
        x_sim_m: std::mem::take(&mut sim[0]),
    })
}
