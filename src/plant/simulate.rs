//! The open-loop simulation loop: zero-order-hold inputs per sample, a fixed-step or adaptive
//! integrator inside the sample, the model's memory committed at the end of each sample.
//!
//! The loop allocates nothing per sample; what is recorded is up to the `on_sample` callback.

use crate::error::Error;
use crate::plant::integrate::{
    advance_fixed, all_finite, integrate_adaptive, AdaptiveSettings, FixedMethod,
};
use crate::plant::model::ContinuousModel;
use nalgebra::SVector;

pub use crate::limits::MAX_SAMPLES;

/// The number of samples after the initial one of a run of `duration_s` at `sample_time_s`
/// (both already checked positive), or an error naming `duration_s` beyond [`MAX_SAMPLES`].
pub fn sample_count(duration_s: f64, sample_time_s: f64) -> Result<u64, Error> {
    let samples = (duration_s / sample_time_s).round();
    if samples > MAX_SAMPLES {
        return Err(Error::invalid(
            "duration_s",
            format!(
                "{duration_s} s at {sample_time_s} s per sample is {samples:.3e} samples; at most \
                 {MAX_SAMPLES:e} (raise the sample time or shorten the run)"
            ),
        ));
    }
    Ok(samples as u64)
}

/// How to integrate within one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integrator {
    /// A fixed-step method with `substeps` equal steps per sample.
    Fixed {
        /// The method.
        method: FixedMethod,
        /// Steps per sample (at least 1).
        substeps: u32,
    },
    /// Dormand-Prince 5(4) with error control (reference runs).
    Adaptive(AdaptiveSettings),
}

/// Simulation settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimOptions {
    /// Simulated time, s.
    pub duration_s: f64,
    /// Sample time: input hold and logging period, s. Default 1 ms (a 1 kHz rig controller).
    pub sample_time_s: f64,
    /// Integrator. Default RK4, one step per sample; rigs with faster modes ask for more
    /// (see `SimRig::default_substeps`).
    pub integrator: Integrator,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            duration_s: 10.0,
            sample_time_s: 1e-3,
            integrator: Integrator::Fixed {
                method: FixedMethod::Rk4,
                substeps: 1,
            },
        }
    }
}

impl SimOptions {
    /// Validates the settings.
    pub fn validate(&self) -> Result<(), Error> {
        crate::error::require_positive("duration_s", self.duration_s)?;
        crate::error::require_positive("sample_time_s", self.sample_time_s)?;
        sample_count(self.duration_s, self.sample_time_s)?;
        match &self.integrator {
            Integrator::Adaptive(a) => a
                .validate()
                .map_err(|e| Error::invalid("adaptive", e.to_string()))?,
            Integrator::Fixed { substeps: 0, .. } => {
                return Err(Error::invalid("substeps", "must be at least 1"))
            }
            Integrator::Fixed { substeps, .. } => {
                crate::limits::check(&crate::limits::SUBSTEPS, "substeps", *substeps)?
            }
        }
        Ok(())
    }

    /// Number of samples after the initial one.
    pub fn steps(&self) -> u64 {
        (self.duration_s / self.sample_time_s).round() as u64
    }
}

/// Runs `model` from `x0` for `options.duration_s`.
///
/// `input(t, u)` writes the input held over the sample starting at `t`; `disturbance(t)` is
/// evaluated at every integrator stage. `on_sample(k, t, model, x, u)` is called for every sample
/// `k = 0..=steps` with the input applied from `t` on (the last sample repeats the previous
/// input). Returns [`Error::Diverged`] if the state becomes non-finite.
pub fn simulate<const N: usize, const M: usize, R: ContinuousModel<N, M>>(
    model: &mut R,
    x0: SVector<f64, N>,
    options: &SimOptions,
    mut input: impl FnMut(f64, &mut [f64; M]),
    disturbance: impl Fn(f64) -> f64,
    mut on_sample: impl FnMut(u64, f64, &R, &SVector<f64, N>, &SVector<f64, M>),
) -> Result<(), Error> {
    options.validate()?;
    let dt = options.sample_time_s;
    let steps = options.steps();
    let mut x = x0;
    let mut u_arr = [0.0; M];
    for k in 0..=steps {
        let t = k as f64 * dt;
        if crate::interrupt::requested() {
            return Err(Error::Interrupted { t_s: t });
        }
        input(t, &mut u_arr);
        let u = SVector::from(u_arr);
        on_sample(k, t, model, &x, &u);
        if k == steps {
            break;
        }
        x = advance_sample(model, &x, &u, t, options, &disturbance)?;
    }
    Ok(())
}

/// One sample of [`simulate`]: `x` at `t` advanced to `t + sample_time_s` with the input `u`
/// held, the disturbance evaluated at every integrator stage, checked finite
/// ([`Error::Diverged`] otherwise) and committed to the model's memory. The closed-loop engine
/// (`crate::cascade::engine`) integrates its plants with it.
pub fn advance_sample<const N: usize, const M: usize, R: ContinuousModel<N, M>>(
    model: &mut R,
    x: &SVector<f64, N>,
    u: &SVector<f64, M>,
    t: f64,
    options: &SimOptions,
    disturbance: &impl Fn(f64) -> f64,
) -> Result<SVector<f64, N>, Error> {
    let dt = options.sample_time_s;
    let mut f = |tau: f64, xs: &SVector<f64, N>| model.derivative(xs, u, disturbance(tau));
    let x = match options.integrator {
        Integrator::Fixed { method, substeps } => advance_fixed(method, &mut f, t, x, dt, substeps),
        Integrator::Adaptive(settings) => {
            integrate_adaptive(&mut f, t, t + dt, x, &settings)
                .map_err(|e| Error::Diverged {
                    t_s: t,
                    detail: e.to_string(),
                })?
                .0
        }
    };
    if !all_finite(&x) {
        let bad = x.iter().position(|v| !v.is_finite()).unwrap_or(0);
        return Err(Error::Diverged {
            t_s: t + dt,
            detail: format!("state component {bad} = {}", x[bad]),
        });
    }
    model.commit(&x);
    Ok(x)
}
