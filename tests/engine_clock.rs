//! The engine's clock and stops (`pamkit::cascade::engine`), on a toy rig whose state after
//! `n` advances is known in closed form: an integrator `x' = u` stepped exactly over each
//! sample, driven by a constant input. Checks which samples are logged, how many intervals are
//! integrated (with and without `advance_after_last`), what `progress` is told, and that an
//! error the controller reports ends the run after its step, before the row is logged.

use pamkit::cascade::engine::{run_engine, Clock, LoopSpec, Rig};
use pamkit::control::controller::{Controller, StepStatus};
use pamkit::error::Error;
use pamkit_flatness::Jet;

const TS: f64 = 0.5;
const U: f64 = 2.0;

/// `x' = u`, exact over a sample: `x_(k+1) = x_k + u t_s`; counts its advances.
#[derive(Default)]
struct Integrator {
    x: f64,
    advances: u64,
    /// Advancing from this time on diverges.
    diverge_from_s: Option<f64>,
}

impl Rig for Integrator {
    fn columns(&self) -> Vec<String> {
        ["t_s", "x", "u", "outputs"].map(String::from).to_vec()
    }
    fn sizes(&self) -> (usize, usize) {
        (1, 1)
    }
    fn measure(&self, m: &mut [f64]) {
        m[0] = self.x;
    }
    fn row(&self, t_s: f64, r: &[Jet], _m: &[f64], u: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[t_s, self.x, u[0], r.len() as f64]);
    }
    fn advance(&mut self, t_s: f64, u: &[f64]) -> Result<(), Error> {
        if self.diverge_from_s.is_some_and(|t| t_s >= t) {
            return Err(Error::Diverged {
                t_s: t_s + TS,
                detail: "toy".into(),
            });
        }
        self.x += u[0] * TS;
        self.advances += 1;
        Ok(())
    }
}

/// `u = U`; from `fail_at_s` on, reports an error.
struct Constant {
    fail_at_s: Option<f64>,
    failed: Option<Error>,
}

impl Controller for Constant {
    fn name(&self) -> &str {
        "constant"
    }
    fn reset(&mut self, _t_s: f64, _m: &[f64]) {}
    fn step(&mut self, t_s: f64, _r: &[Jet], _m: &[f64], u: &mut [f64]) -> StepStatus {
        u[0] = U;
        if self.fail_at_s.is_some_and(|t| t_s >= t) {
            self.failed = Some(Error::invalid("target", "toy"));
            return StepStatus::Failed;
        }
        StepStatus::Ok
    }
    fn take_error(&mut self) -> Option<Error> {
        self.failed.take()
    }
}

fn constant() -> Constant {
    Constant {
        fail_at_s: None,
        failed: None,
    }
}

fn clock(samples: u64, advance_after_last: bool) -> Clock {
    Clock {
        sample_time_s: TS,
        samples,
        advance_after_last,
        progress_every: 2,
    }
}

/// Runs `rig` with `controller` on `clock` without a reference; the run and the progress calls.
fn run_toy(
    rig: &mut Integrator,
    controller: &mut Constant,
    clock: Clock,
) -> (pamkit::cascade::engine::EngineRun, Vec<(u64, u64)>) {
    let mut calls = Vec::new();
    let spec = LoopSpec::new(None, clock);
    let run = run_engine(rig, controller, spec, &mut |k, n| calls.push((k, n))).unwrap();
    (run, calls)
}

#[test]
fn a_run_logs_its_samples_and_integrates_between_them_or_one_interval_more() {
    for (advance_after_last, intervals) in [(false, 4u64), (true, 5)] {
        let mut rig = Integrator::default();
        let (run, calls) = run_toy(&mut rig, &mut constant(), clock(5, advance_after_last));
        assert!(run.error.is_none());
        assert_eq!(run.log.column("t_s").unwrap(), [0.0, 0.5, 1.0, 1.5, 2.0]);
        // Row k holds x(t_k) = U t_k: the state before the input of sample k acts.
        assert_eq!(run.log.column("x").unwrap(), [0.0, 1.0, 2.0, 3.0, 4.0]);
        // No reference: the controller and the rig see no flat outputs.
        assert!(run.log.column("outputs").unwrap().iter().all(|&n| n == 0.0));
        assert_eq!(rig.advances, intervals);
        assert_eq!(rig.x, intervals as f64 * U * TS);
        assert_eq!(calls, [(0, intervals), (2, intervals), (4, intervals)]);
    }
}

#[test]
fn a_divergence_over_the_interval_after_the_last_sample_is_the_runs_error() {
    let mut rig = Integrator {
        diverge_from_s: Some(2.0),
        ..Integrator::default()
    };
    let (run, _) = run_toy(&mut rig, &mut constant(), clock(5, true));
    assert!(matches!(run.error, Some(Error::Diverged { t_s, .. }) if t_s == 2.5));
    assert_eq!((run.log.rows(), rig.advances), (5, 4));
    // An empty clock runs nothing.
    let mut rig = Integrator::default();
    let (run, calls) = run_toy(&mut rig, &mut constant(), clock(0, true));
    assert_eq!((run.log.rows(), rig.advances, calls.len()), (0, 0, 0));
}

#[test]
fn an_error_of_the_controller_ends_the_run_after_its_step() {
    let mut rig = Integrator::default();
    let mut controller = Constant {
        fail_at_s: Some(1.0),
        failed: None,
    };
    let (run, _) = run_toy(&mut rig, &mut controller, clock(5, false));
    assert!(matches!(run.error, Some(Error::InvalidParameter { .. })));
    // Samples 0 and 1 logged and integrated; sample 2's step failed, so no row and no advance.
    assert_eq!(run.log.rows(), 2);
    assert_eq!(rig.advances, 2);
    assert_eq!(run.step_us.len(), 3);
}
