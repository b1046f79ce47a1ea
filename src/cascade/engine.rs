//! The one closed-loop engine every runner of pamkit is a configuration of.
//!
//! At each sample `t_k = k t_s`, `k = 0..samples` (the [`Clock`]):
//!
//! 1. a SIGINT/SIGTERM ends the run ([`crate::interrupt`], `Error::Interrupted`);
//! 2. the reference of the flat outputs is sampled (SI jets; an open-loop run has none);
//! 3. the rig publishes its measurement ([`Rig::measure`]), which passes through the sensor
//!    model if there is one and the measurement faults (dropout, spike) if any are scheduled;
//! 4. the plant-side faults are applied ([`Rig::prepare`], e.g. a lowered supply or a heavier
//!    carriage) and the controller's outer-solver faults switched;
//! 5. the controller steps, timed, and writes the input slots (a valve-stuck fault then holds
//!    the previous input); an error it reports ([`Controller::take_error`]) ends the run;
//! 6. the log row is written ([`Rig::row`], then the fault code and the step's failure, then
//!    the controller's signals), streamed to a file as it is written if asked, and `progress`
//!    is called every [`Clock::progress_every`] samples;
//! 7. unless it is the last sample (and the clock does not [`Clock::advance_after_last`]),
//!    the plant advances to `t_(k+1)` with the input held ([`Rig::advance`]; a non-finite
//!    state is `Error::Diverged`).
//!
//! The rig adapters (one per plant: `crate::cascade::rigs`, `crate::cascade::linear_arm_rig`,
//! `crate::cascade::high_speed_loop`, `crate::cascade::linear_axis_loop`, the outer loop's
//! carriage in `crate::cascade::outer_loop`, the open-loop simulators of
//! `crate::cascade::open_loop`) say what is measured, how the input is applied and what is
//! logged; the summary of a closed-loop run comes out of `crate::cascade::summary::summarise`. The multi-rate controllers keep their outer rate
//! themselves (the linear axis's cascade solves its NMPC every `outer_sample_time_s`, a whole
//! number of inner samples) and report their outer solves through
//! [`Controller::outer_solves`].

use crate::cascade::faults::{FaultKind, FaultSchedule, SPIKE_M};
use crate::cascade::reference::Reference;
use crate::control::controller::{Controller, StepStatus};
use crate::error::Error;
use crate::log::{Log, LogWriter};
use crate::plant::sensors::Sensors;
use crate::plant::simulate::SimOptions;
use crate::run_outcome::{RunOutcome, StoppedRun};
use pamkit_flatness::{Jet, JET_LEN};
use std::path::Path;
use std::time::Instant;

/// A plant as the engine drives it: its state lives inside the adapter.
pub trait Rig {
    /// The rig's log columns (units in the names); the engine appends its own after them.
    fn columns(&self) -> Vec<String>;
    /// Entries of the measurement the controller sees, and the input slots it writes (the
    /// plant's inputs, then any reported extras).
    fn sizes(&self) -> (usize, usize);
    /// Writes the measurement of the current state.
    fn measure(&self, m: &mut [f64]);
    /// Before the controller's step at `t_s`: plant-side faults of `faults`, and any slot the
    /// controller may leave unwritten. Nothing by default.
    fn prepare(&mut self, _t_s: f64, _faults: &FaultSchedule, _u: &mut [f64]) {}
    /// The rig's part of the log row at `t_s`: reference jets `r`, the measurement the
    /// controller saw, the input slots.
    fn row(&self, t_s: f64, r: &[Jet], measured: &[f64], u: &[f64], out: &mut [f64]);
    /// Advances the plant from `t_s` over one sample with the input slots `u` held.
    fn advance(&mut self, t_s: f64, u: &[f64]) -> Result<(), Error>;
}

/// The sampling of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clock {
    /// Sample time, s.
    pub sample_time_s: f64,
    /// Samples to run and log, at `t_k = k t_s` for `k = 0..samples`.
    pub samples: u64,
    /// Whether the plant also advances after the last sample: the NMPC outer loop's clock,
    /// where every sample is followed by its integration (so that a state diverging over the
    /// last sample is reported). Otherwise the run ends at the last sample's time.
    pub advance_after_last: bool,
    /// `progress(k, total)` is called after every sample `k` that is a multiple of this, with
    /// `total` the number of sample intervals the run integrates ([`Clock::intervals`]).
    pub progress_every: u64,
}

impl Clock {
    /// The sample intervals the plant is advanced over: `samples - 1`, or `samples` when it
    /// also advances after the last sample.
    pub fn intervals(&self) -> u64 {
        (self.samples + u64::from(self.advance_after_last)).saturating_sub(1)
    }
}

/// What a run is made of beside the rig and the controller.
pub struct LoopSpec<'a> {
    /// The flat-output reference; `None`: none (an open-loop run, whose controller is the
    /// input signal).
    pub reference: Option<&'a Reference>,
    /// The sampling.
    pub clock: Clock,
    /// The sensor model between the plant and the controller, if any.
    pub sensors: Option<Sensors>,
    /// Faults to inject; `Some` also logs `fault_code` and `step_failed`.
    pub faults: Option<&'a FaultSchedule>,
    /// Log the controller's signals ([`Controller::signal_names`]) after the rig's columns.
    pub signals: bool,
    /// Also write every row to this file as it is logged (`<path>.partial`, renamed at the
    /// end, also when the run stops early).
    pub stream: Option<&'a Path>,
    /// What the controller is reset with; `None`: the rig's measurement at the start.
    pub reset_measurement: Option<Vec<f64>>,
}

/// A finished (or stopped) run.
#[derive(Debug)]
pub struct EngineRun {
    /// Every sample logged, up to the last one simulated.
    pub log: Log,
    /// What stopped the run before its end (divergence, a signal, a failed stream), if anything.
    pub error: Option<Error>,
    /// Wall time of every controller step, us.
    pub step_us: Vec<f64>,
    /// Steps the controller reported as failed.
    pub failed_steps: u64,
}

impl EngineRun {
    /// The run if it reached its end; else what stopped it and the log of every sample
    /// before.
    pub fn finished(mut self) -> RunOutcome<EngineRun> {
        match self.error.take() {
            Some(error) => RunOutcome::Stopped(StoppedRun {
                error,
                log: self.log,
            }),
            None => RunOutcome::Completed(self),
        }
    }
}

/// The per-sample buffers, allocated before the first sample.
struct Buffers {
    y: Vec<Jet>,
    m: Vec<f64>,
    u: Vec<f64>,
    last_u: Vec<f64>,
    held: Vec<f64>,
    stuck: bool,
    row: Vec<f64>,
}

/// Runs `controller` on `rig` as `spec` says (see the module docs). Errors before the first
/// sample (an unwritable stream) are `Err`; errors in mid-run are [`EngineRun::error`].
pub fn run_engine(
    rig: &mut dyn Rig,
    controller: &mut dyn Controller,
    spec: LoopSpec<'_>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<EngineRun, Error> {
    let LoopSpec {
        reference,
        clock,
        mut sensors,
        faults,
        signals,
        stream,
        reset_measurement,
    } = spec;
    let (measured, slots) = rig.sizes();
    let mut b = Buffers {
        y: vec![[0.0; JET_LEN]; reference.map_or(0, |r| r.columns().len())],
        m: vec![0.0; measured],
        u: vec![0.0; slots],
        last_u: vec![0.0; slots],
        held: vec![0.0; slots],
        stuck: false,
        row: Vec::new(),
    };
    rig.measure(&mut b.m);
    controller.reset(0.0, reset_measurement.as_deref().unwrap_or(&b.m));
    let mut columns = rig.columns();
    let own = columns.len();
    if faults.is_some() {
        columns.extend(["fault_code", "step_failed"].map(String::from));
    }
    let names = if signals {
        controller.signal_names().to_vec()
    } else {
        Vec::new()
    };
    columns.extend(names.iter().map(|c| c.to_string()));
    let mut writer = stream
        .map(|path| LogWriter::create(path, &columns))
        .transpose()?;
    b.row = vec![0.0; columns.len()];
    let signals_at = columns.len() - names.len();
    let mut log = Log::new(columns);
    log.reserve_rows(clock.samples as usize);
    let none = FaultSchedule::default();
    let mut step_us = Vec::with_capacity(clock.samples as usize);
    let (mut failed_steps, mut error, mut write_error) = (0u64, None, None);
    let last = clock.samples.saturating_sub(1);
    for k in 0..clock.samples {
        let t = k as f64 * clock.sample_time_s;
        if crate::interrupt::requested() {
            error = Some(Error::Interrupted { t_s: t });
            break;
        }
        if let Some(r) = reference {
            r.sample_si(t, &mut b.y);
        }
        rig.measure(&mut b.m);
        if let Some(s) = sensors.as_mut() {
            s.corrupt(&mut b.m);
        }
        let failed = {
            let f = faults.unwrap_or(&none);
            measurement_faults(f, t, &mut b.m);
            rig.prepare(t, f, &mut b.u);
            if faults.is_some() {
                controller.force_outer_failure(f.active(FaultKind::SolverFail, t));
                controller.force_outer_overrun(f.active(FaultKind::SolverOverrun, t));
            }
            let clock = Instant::now();
            let status = controller.step(t, &b.y, &b.m, &mut b.u);
            step_us.push(clock.elapsed().as_secs_f64() * 1e6);
            hold_if_stuck(f, t, &mut b);
            status == StepStatus::Failed
        };
        if let Some(e) = controller.take_error() {
            error = Some(e);
            break;
        }
        failed_steps += u64::from(failed);
        rig.row(t, &b.y, &b.m, &b.u, &mut b.row[..own]);
        if let Some(f) = faults {
            b.row[own] = f.code(t);
            b.row[own + 1] = f64::from(u8::from(failed));
        }
        if signals {
            controller.signals(&mut b.row[signals_at..]);
        }
        log.push_row(&b.row);
        // A failed write keeps the run going: the log in memory is complete.
        if let (Some(w), None) = (writer.as_mut(), &write_error) {
            write_error = w.push_row(&b.row).err();
        }
        if k % clock.progress_every == 0 {
            progress(k, clock.intervals());
        }
        if k == last && !clock.advance_after_last {
            break;
        }
        if let Err(e) = rig.advance(t, &b.u) {
            error = Some(e);
            break;
        }
    }
    let finished = writer.map(LogWriter::finish).transpose().err();
    Ok(EngineRun {
        error: error.or(write_error).or(finished),
        log,
        step_us,
        failed_steps,
    })
}

/// A dropout makes the whole measurement non-finite; a spike offsets the measured position.
fn measurement_faults(faults: &FaultSchedule, t_s: f64, m: &mut [f64]) {
    if faults.active(FaultKind::Dropout, t_s) {
        m.fill(f64::NAN);
    }
    if faults.active(FaultKind::Spike, t_s) {
        m[0] += SPIKE_M;
    }
}

/// A stuck valve holds the input applied when it stuck until the fault ends.
fn hold_if_stuck(faults: &FaultSchedule, t_s: f64, b: &mut Buffers) {
    if faults.active(FaultKind::ValveStuck, t_s) {
        if !b.stuck {
            b.held.copy_from_slice(&b.last_u);
            b.stuck = true;
        }
        b.u.copy_from_slice(&b.held);
    } else {
        b.stuck = false;
    }
    b.last_u.copy_from_slice(&b.u);
}

/// Samples between two `progress` calls of the scenario runs.
pub const PROGRESS_EVERY: u64 = 1000;

impl<'a> LoopSpec<'a> {
    /// A run along `reference` (if any) sampled by `clock`, without sensors, faults, signals
    /// or stream, the controller reset with the rig's measurement.
    pub fn new(reference: Option<&'a Reference>, clock: Clock) -> Self {
        LoopSpec {
            reference,
            clock,
            sensors: None,
            faults: None,
            signals: false,
            stream: None,
            reset_measurement: None,
        }
    }

    /// [`LoopSpec::new`] with the clock of `options`, progress every [`PROGRESS_EVERY`]
    /// samples.
    pub fn plain(reference: &'a Reference, options: &SimOptions) -> Self {
        LoopSpec::new(Some(reference), Clock::of(options))
    }

    /// An open-loop run (no reference) with the clock of `options`, progress every
    /// [`PROGRESS_EVERY`] samples.
    pub fn open_loop(options: &SimOptions) -> Self {
        LoopSpec::new(None, Clock::of(options))
    }
}

impl Clock {
    /// The samples `t_k`, `k = 0..=options.steps()`, of a simulation with `options`,
    /// progress every [`PROGRESS_EVERY`] samples.
    pub fn of(options: &SimOptions) -> Clock {
        Clock {
            sample_time_s: options.sample_time_s,
            samples: options.steps() + 1,
            advance_after_last: false,
            progress_every: PROGRESS_EVERY,
        }
    }
}
