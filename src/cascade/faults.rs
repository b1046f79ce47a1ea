//! Faults injected into a linear-axis closed loop (`pamkit sim --fault KIND@START[:DURATION]`),
//! to check that the cascade keeps running, falls back and recovers:
//!
//! | kind | what happens while it is active | default duration |
//! |---|---|---|
//! | `dropout` | every measurement is NaN (sensor or bus dropout) | 20 ms |
//! | `spike` | the measured position jumps by +5 mm (an encoder glitch) | one sample |
//! | `valve-stuck` | both valves keep the command they had when the fault began | 100 ms |
//! | `supply-drop` | the supply pressure is 30 % lower | 2 s |
//! | `mass` | the carriage mass is doubled | to the end of the run |
//! | `solver-fail` | every outer solve fails (it is handed a non-finite state), so the shifted previous solution is applied | 100 ms |
//! | `solver-overrun` | every outer solve overruns its budget: its late result is discarded and the input the previous solve planned for the sample is applied (status `TimeLimit`) | 100 ms |
//!
//! The defaults are the (100 ms stuck valve, 30 % supply drop, doubled mass) or the
//! engineering size of each event (a 20 ms bus dropout is four outer samples; a 5 mm spike is
//! 500 encoder counts, far outside any plausible motion in one 1 ms sample).

use crate::error::Error;
use crate::log::Log;
use pamkit_nmpc::Status;
use serde::Serialize;

/// Position jump of a `spike`, m.
pub const SPIKE_M: f64 = 5e-3;
/// Supply pressure during a `supply-drop`, as a fraction of the nominal.
pub const SUPPLY_FACTOR: f64 = 0.7;
/// Carriage-mass factor of a `mass` fault.
pub const MASS_FACTOR: f64 = 2.0;

/// What goes wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaultKind {
    /// Every measurement NaN.
    Dropout,
    /// The measured position jumps by [`SPIKE_M`].
    Spike,
    /// Both valve commands frozen.
    ValveStuck,
    /// Supply pressure times [`SUPPLY_FACTOR`].
    SupplyDrop,
    /// Carriage mass times [`MASS_FACTOR`].
    Mass,
    /// Every outer solve fails.
    SolverFail,
    /// Every outer solve overruns its budget.
    SolverOverrun,
}

impl FaultKind {
    /// Every kind.
    pub const ALL: [FaultKind; 7] = [
        FaultKind::Dropout,
        FaultKind::Spike,
        FaultKind::ValveStuck,
        FaultKind::SupplyDrop,
        FaultKind::Mass,
        FaultKind::SolverFail,
        FaultKind::SolverOverrun,
    ];

    /// The name on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            FaultKind::Dropout => "dropout",
            FaultKind::Spike => "spike",
            FaultKind::ValveStuck => "valve-stuck",
            FaultKind::SupplyDrop => "supply-drop",
            FaultKind::Mass => "mass",
            FaultKind::SolverFail => "solver-fail",
            FaultKind::SolverOverrun => "solver-overrun",
        }
    }

    /// The default duration, s (see the module docs; infinite: to the end of the run).
    pub fn default_duration_s(self, sample_time_s: f64) -> f64 {
        match self {
            FaultKind::Dropout => 0.02,
            FaultKind::Spike => sample_time_s,
            FaultKind::ValveStuck | FaultKind::SolverFail | FaultKind::SolverOverrun => 0.1,
            FaultKind::SupplyDrop => 2.0,
            FaultKind::Mass => f64::INFINITY,
        }
    }
}

/// One fault: its kind and when it is active, `[start_s, start_s + duration_s)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fault {
    /// What goes wrong.
    pub kind: FaultKind,
    /// When it begins, s.
    pub start_s: f64,
    /// How long it lasts, s.
    pub duration_s: f64,
}

impl Fault {
    /// Parses `KIND@START[:DURATION]` (seconds), e.g. `valve-stuck@20:0.1`; a missing duration
    /// is the kind's default at `sample_time_s`.
    pub fn parse(text: &str, sample_time_s: f64) -> Result<Fault, Error> {
        let bad = |reason: String| Error::invalid("fault", format!("`{text}`: {reason}"));
        let (name, when) = text
            .split_once('@')
            .ok_or_else(|| bad("write KIND@START[:DURATION], e.g. dropout@10:0.02".into()))?;
        let kind = FaultKind::ALL
            .into_iter()
            .find(|k| k.as_str() == name)
            .ok_or_else(|| {
                bad(format!(
                    "unknown kind (valid: {})",
                    FaultKind::ALL.map(FaultKind::as_str).join(", ")
                ))
            })?;
        let number = |s: &str, what: &str| {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v >= 0.0)
                .ok_or_else(|| {
                    bad(format!(
                        "{what} `{s}` is not a non-negative number of seconds"
                    ))
                })
        };
        let (start, duration) = match when.split_once(':') {
            Some((s, d)) => (number(s, "start")?, number(d, "duration")?),
            None => (
                number(when, "start")?,
                kind.default_duration_s(sample_time_s),
            ),
        };
        if duration <= 0.0 {
            return Err(bad("the duration must be positive".into()));
        }
        Ok(Fault {
            kind,
            start_s: start,
            duration_s: duration,
        })
    }

    /// Whether the fault is active at `t_s`.
    #[inline]
    pub fn active(&self, t_s: f64) -> bool {
        t_s >= self.start_s && t_s < self.start_s + self.duration_s
    }
}

/// The faults of one run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaultSchedule {
    /// The faults, in any order (they may overlap).
    pub faults: Vec<Fault>,
}

impl FaultSchedule {
    /// Whether a fault of `kind` is active at `t_s`.
    #[inline]
    pub fn active(&self, kind: FaultKind, t_s: f64) -> bool {
        self.faults.iter().any(|f| f.kind == kind && f.active(t_s))
    }

    /// A code of the faults active at `t_s` for the log: the sum of `2^k` over the active
    /// kinds, `k` their position in [`FaultKind::ALL`] (0: none).
    pub fn code(&self, t_s: f64) -> f64 {
        FaultKind::ALL
            .iter()
            .enumerate()
            .filter(|(_, k)| self.active(**k, t_s))
            .map(|(i, _)| f64::from(1u32 << i))
            .sum()
    }
}

/// What happened during one fault, from the run's log (summary JSON `faults`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FaultReport {
    /// The kind's name.
    pub kind: String,
    /// When it began, s.
    pub start_s: f64,
    /// When it ended, s (`null`: at the end of the run).
    pub end_s: Option<f64>,
    /// Controller steps that failed (a non-finite measurement: valves held closed) from the
    /// start to one second after the end.
    pub failed_steps: u64,
    /// Outer solves that fell back (the shifted previous solution, or after an overrun the
    /// planned input, status `TimeLimit`) in the same window.
    pub fallbacks: u64,
    /// Largest |position error| while the fault was active, m.
    pub max_error_during_m: f64,
    /// Largest |position error| from one to two seconds after the fault ended, m (`null` if
    /// the run ended before).
    pub max_error_after_m: Option<f64>,
}

/// Seconds after a fault's end over which its failures still count, and after which the
/// recovery is measured (the issue: tracking recovers within 1 s).
pub const RECOVERY_S: f64 = 1.0;

/// The reports of every fault of `schedule` in `log` (columns `t_s`, `e_x_m`, `step_failed`,
/// `outer_status`).
pub fn fault_reports(log: &Log, schedule: &FaultSchedule) -> Vec<FaultReport> {
    fault_reports_on(log, schedule, "e_x_m")
}

/// [`fault_reports`] with the tracking error in the column `error_column` (a user's rig).
pub fn fault_reports_on(
    log: &Log,
    schedule: &FaultSchedule,
    error_column: &str,
) -> Vec<FaultReport> {
    let column = |name: &str| log.column(name).unwrap_or_default();
    let (t, e, failed, status) = (
        column("t_s"),
        column(error_column),
        column("step_failed"),
        column("outer_status"),
    );
    let fallback = |code: f64| {
        code >= 0.0
            && Status::ALL
                .get(code as usize)
                .is_some_and(|s| s.is_fallback() || *s == Status::TimeLimit)
    };
    schedule
        .faults
        .iter()
        .map(|f| {
            let end = f.start_s + f.duration_s;
            let (mut failed_steps, mut fallbacks, mut during) = (0, 0, 0.0f64);
            let mut after: Option<f64> = None;
            for (k, &tk) in t.iter().enumerate() {
                let err = e.get(k).map_or(0.0, |v| v.abs());
                if tk >= f.start_s && tk < end + RECOVERY_S {
                    failed_steps += u64::from(failed.get(k).is_some_and(|v| *v != 0.0));
                    fallbacks += u64::from(status.get(k).is_some_and(|c| fallback(*c)));
                }
                if f.active(tk) {
                    during = during.max(err);
                }
                if tk >= end + RECOVERY_S && tk < end + 2.0 * RECOVERY_S {
                    after = Some(after.unwrap_or(0.0).max(err));
                }
            }
            FaultReport {
                kind: f.kind.as_str().into(),
                start_s: f.start_s,
                end_s: end.is_finite().then_some(end),
                failed_steps,
                fallbacks,
                max_error_during_m: during,
                max_error_after_m: after,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_kinds_times_and_defaults() {
        let f = Fault::parse("valve-stuck@20:0.1", 1e-3).unwrap();
        assert_eq!(
            (f.kind, f.start_s, f.duration_s),
            (FaultKind::ValveStuck, 20.0, 0.1)
        );
        let f = Fault::parse("spike@3", 1e-3).unwrap();
        assert_eq!(f.duration_s, 1e-3);
        assert!(f.active(3.0) && !f.active(3.001));
        assert_eq!(
            Fault::parse("mass@1", 1e-3).unwrap().duration_s,
            f64::INFINITY
        );
        for bad in [
            "stuck@1",
            "dropout",
            "dropout@-1",
            "dropout@1:0",
            "dropout@x:1",
        ] {
            let e = Fault::parse(bad, 1e-3).unwrap_err().to_string();
            assert!(e.contains("fault") && e.contains(bad), "{e}");
        }
        let s = FaultSchedule {
            faults: vec![
                Fault::parse("dropout@1:1", 1e-3).unwrap(),
                Fault::parse("mass@1.5", 1e-3).unwrap(),
            ],
        };
        assert_eq!(s.code(0.5), 0.0);
        assert_eq!(s.code(1.2), 1.0);
        assert_eq!(s.code(1.7), 1.0 + 16.0);
    }
}
