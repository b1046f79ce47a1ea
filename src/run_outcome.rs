//! How a simulation ended: at its last sample, or early (a divergence, a SIGTERM/SIGINT, an
//! error its controller reported) with every sample before the stop kept, for the caller to
//! write. A stop is an outcome of a run, not an error of its set-up: the entry points return
//! `Result<RunOutcome<T>, Error>`, the `Err` for bad input before the first sample.

use crate::error::Error;
use crate::log::Log;

/// A run that ended before its last sample: what ended it and every sample before it.
#[derive(Debug)]
pub struct StoppedRun {
    /// What stopped it (e.g. `Error::Diverged`, `Error::Interrupted`).
    pub error: Error,
    /// The samples before the stop.
    pub log: Log,
}

/// A run that reached its end (`T`: its log, or its log and summary), or one that stopped.
#[derive(Debug)]
pub enum RunOutcome<T> {
    /// The run reached its last sample.
    Completed(T),
    /// The run stopped early.
    Stopped(StoppedRun),
}

impl<T> RunOutcome<T> {
    /// `Completed(done)` without an error, else `Stopped` with `error` and `log`: what a
    /// runner that logs into `log` as it goes returns.
    pub fn ended(error: Option<Error>, log: Log, done: impl FnOnce(Log) -> T) -> RunOutcome<T> {
        match error {
            None => RunOutcome::Completed(done(log)),
            Some(error) => RunOutcome::Stopped(StoppedRun { error, log }),
        }
    }

    /// The completed run, or what stopped it (its samples dropped), for callers that only
    /// use a whole run.
    pub fn completed(self) -> Result<T, Error> {
        match self {
            RunOutcome::Completed(done) => Ok(done),
            RunOutcome::Stopped(stopped) => Err(stopped.error),
        }
    }

    /// The completed run passed through `f`; a stop is kept as it is.
    pub fn map<U>(self, f: impl FnOnce(T) -> U) -> RunOutcome<U> {
        match self {
            RunOutcome::Completed(done) => RunOutcome::Completed(f(done)),
            RunOutcome::Stopped(stopped) => RunOutcome::Stopped(stopped),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log_of(rows: usize) -> Log {
        let mut log = Log::new(vec!["t_s".into(), "x_m".into()]);
        for k in 0..rows {
            log.push_row(&[k as f64 * 0.01, 2.0 * k as f64]);
        }
        log
    }

    #[test]
    fn a_run_without_an_error_completes_with_its_log() {
        let outcome = RunOutcome::ended(None, log_of(3), |log| log.rows());
        assert!(matches!(outcome, RunOutcome::Completed(3)));
        assert_eq!(outcome.map(|rows| rows * 10).completed().unwrap(), 30);
    }

    #[test]
    fn a_run_with_an_error_stops_with_the_samples_before_it() {
        let error = Some(Error::Interrupted { t_s: 0.02 });
        let outcome = RunOutcome::ended(error, log_of(2), |log| log.rows()).map(|r| r + 1);
        let RunOutcome::Stopped(stopped) = outcome else {
            panic!("a run with an error stopped");
        };
        assert_eq!(stopped.log.rows(), 2);
        assert_eq!(stopped.log.row(1), &[0.01, 2.0]);
        let again = RunOutcome::<usize>::Stopped(stopped)
            .completed()
            .unwrap_err();
        assert_eq!(
            again.to_string(),
            "interrupted by a signal at t = 0.02 s; the log holds every sample before it"
        );
    }
}
