//! Open-loop input signals for `pamkit sim`: a rig's nominal input plus an excitation
//! `u(t) = u_0 + A e s(t)` with a per-channel pattern `e` (for antagonistic rigs `(+1, -1)`:
//! one valve opens while the other closes) and a shape `s(t)` (step, sine, linear chirp), or
//! a table of inputs read from CSV and interpolated linearly.

use crate::error::Error;
use crate::table::Table;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Shape of a generated excitation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind", deny_unknown_fields)]
pub enum Waveform {
    /// `s(t) = 0` before `at_s`, 1 after.
    Step {
        /// Step time, s.
        at_s: f64,
    },
    /// `s(t) = sin(2 pi f t)`.
    Sine {
        /// Frequency, Hz.
        frequency_hz: f64,
    },
    /// Linear chirp from `start_hz` to `end_hz` over `duration_s`:
    /// `s(t) = sin(2 pi (f0 t + (f1 - f0) t^2 / (2 T)))`.
    Chirp {
        /// Start frequency, Hz.
        start_hz: f64,
        /// End frequency, Hz.
        end_hz: f64,
        /// Sweep duration, s.
        duration_s: f64,
    },
}

impl Waveform {
    /// `s(t)`.
    pub fn at(&self, t: f64) -> f64 {
        use std::f64::consts::TAU;
        match *self {
            Waveform::Step { at_s } => {
                if t >= at_s {
                    1.0
                } else {
                    0.0
                }
            }
            Waveform::Sine { frequency_hz } => (TAU * frequency_hz * t).sin(),
            Waveform::Chirp {
                start_hz,
                end_hz,
                duration_s,
            } => {
                let tc = t.min(duration_s);
                let phase = start_hz * tc + (end_hz - start_hz) * tc * tc / (2.0 * duration_s);
                let extra = (t - tc) * end_hz;
                (TAU * (phase + extra)).sin()
            }
        }
    }

    /// Checks times and frequencies are finite and positive where they must be.
    pub fn validate(&self) -> Result<(), Error> {
        let bad =
            |field: &str, v: f64| Error::invalid(field, format!("must be finite and > 0, got {v}"));
        match *self {
            Waveform::Step { at_s } if !at_s.is_finite() => {
                Err(Error::invalid("step_time_s", "must be finite"))
            }
            Waveform::Sine { frequency_hz }
                if !(frequency_hz > 0.0 && frequency_hz.is_finite()) =>
            {
                Err(bad("frequency_hz", frequency_hz))
            }
            Waveform::Chirp {
                start_hz,
                end_hz,
                duration_s,
            } => {
                for (f, v) in [
                    ("chirp_start_hz", start_hz),
                    ("chirp_end_hz", end_hz),
                    ("duration_s", duration_s),
                ] {
                    if !(v > 0.0 && v.is_finite()) {
                        return Err(bad(f, v));
                    }
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
}

/// Inputs over time from a table: linear interpolation between rows, held outside them.
#[derive(Clone, Debug, PartialEq)]
pub struct InputTable {
    times_s: Vec<f64>,
    /// `values[k][j]`: channel `j` at row `k`.
    values: Vec<Vec<f64>>,
}

impl InputTable {
    /// Reads a CSV with a `t_s` column and one column per input channel (named as the rig's
    /// input columns, e.g. `u_l_v, u_r_v`). Times must increase strictly.
    pub fn from_csv(path: &Path, channels: &[&str]) -> Result<InputTable, Error> {
        let mut wanted = vec!["t_s"];
        wanted.extend_from_slice(channels);
        let table = Table::read_columns(path, &wanted)?;
        let times_s = table.columns[0].clone();
        for k in 1..times_s.len() {
            if times_s[k] <= times_s[k - 1] {
                return Err(Error::Csv {
                    path: path.to_path_buf(),
                    line: table.lines[k],
                    message: format!(
                        "t_s must increase strictly ({} after {})",
                        times_s[k],
                        times_s[k - 1]
                    ),
                });
            }
        }
        let values = (0..times_s.len())
            .map(|k| table.columns[1..].iter().map(|c| c[k]).collect())
            .collect();
        Ok(InputTable { times_s, values })
    }

    /// A table of `rows` of inputs (one entry per channel, finite) held at the times
    /// `k * sample_time_s` (`pamkit.simulate` with an array: row `k` at sample `k`).
    pub fn from_samples(sample_time_s: f64, rows: Vec<Vec<f64>>) -> Result<InputTable, Error> {
        if !(sample_time_s > 0.0 && sample_time_s.is_finite()) || rows.is_empty() {
            return Err(Error::invalid(
                "input",
                "needs at least one row and a positive sample time",
            ));
        }
        let times_s = (0..rows.len()).map(|k| k as f64 * sample_time_s).collect();
        Ok(InputTable {
            times_s,
            values: rows,
        })
    }

    /// Interpolated inputs at `t`.
    pub fn at(&self, t: f64, out: &mut [f64]) {
        let k = self.times_s.partition_point(|&tk| tk <= t);
        if k == 0 {
            out.copy_from_slice(&self.values[0]);
        } else if k == self.times_s.len() {
            out.copy_from_slice(&self.values[k - 1]);
        } else {
            let (t0, t1) = (self.times_s[k - 1], self.times_s[k]);
            let w = (t - t0) / (t1 - t0);
            for (j, o) in out.iter_mut().enumerate() {
                *o = (1.0 - w) * self.values[k - 1][j] + w * self.values[k][j];
            }
        }
    }
}

/// Where the open-loop input comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum InputSource {
    /// `u_0 + amplitude * pattern * s(t)`.
    Generated {
        /// The shape.
        waveform: Waveform,
        /// Amplitude in the rig's input unit.
        amplitude: f64,
    },
    /// A table.
    Table(InputTable),
}

/// An open-loop input for one rig.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenLoopInput {
    /// The rig's nominal input `u_0`.
    pub nominal: Vec<f64>,
    /// Per-channel excitation pattern `e`.
    pub pattern: Vec<f64>,
    /// The source.
    pub source: InputSource,
}

impl OpenLoopInput {
    /// Writes `u(t)` into `out` (length = number of channels).
    pub fn at(&self, t: f64, out: &mut [f64]) {
        match &self.source {
            InputSource::Generated {
                waveform,
                amplitude,
            } => {
                let s = amplitude * waveform.at(t);
                for ((o, u0), e) in out.iter_mut().zip(&self.nominal).zip(&self.pattern) {
                    *o = u0 + e * s;
                }
            }
            InputSource::Table(table) => table.at(t, out),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn chirp_frequency_sweeps_linearly() {
        // Instantaneous frequency = d(phase)/dt = f0 + (f1 - f0) t / T: check by the phase
        // difference over a short interval at t = T/2 (expected (f0 + f1)/2).
        let w = Waveform::Chirp {
            start_hz: 1.0,
            end_hz: 5.0,
            duration_s: 10.0,
        };
        let phase = |t: f64| 1.0 * t + 4.0 * t * t / 20.0;
        let f_mid = (phase(5.0 + 1e-6) - phase(5.0 - 1e-6)) / 2e-6;
        assert_relative_eq!(f_mid, 3.0, max_relative = 1e-6);
        assert_relative_eq!(w.at(0.3), (std::f64::consts::TAU * phase(0.3)).sin());
    }

    #[test]
    fn generated_input_follows_the_pattern() {
        let input = OpenLoopInput {
            nominal: vec![5.0, 5.0],
            pattern: vec![1.0, -1.0],
            source: InputSource::Generated {
                waveform: Waveform::Step { at_s: 0.5 },
                amplitude: 0.2,
            },
        };
        let mut u = [0.0; 2];
        input.at(0.4, &mut u);
        assert_eq!(u, [5.0, 5.0]);
        input.at(0.5, &mut u);
        assert_relative_eq!(u[0], 5.2);
        assert_relative_eq!(u[1], 4.8);
    }
}
