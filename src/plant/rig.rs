//! The rig registry: names, default parameters, JSON parameter files, and the interface of
//! the open-loop simulators behind `pamkit sim` ([`SimRig`]; they are built by
//! `RigParams::simulator` in `crate::cascade::open_loop` and run on the closed-loop engine).

use crate::error::Error;
use crate::log::Log;
use crate::plant::carbonell::CarbonellParams;
use crate::plant::high_speed_axis::HighSpeedAxisParams;
use crate::plant::ikerlan_arm::IkerlanArmParams;
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::simulate::SimOptions;
use crate::run_outcome::RunOutcome;
use serde::Serialize;
use std::path::Path;
use std::str::FromStr;

/// The rigs of the seeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RigName {
    /// Seed 000: single muscle and mass.
    CarbonellPma,
    /// Seed 001: linear axis with two antagonistic muscles.
    LinearAxis,
    /// Seed 003: high-speed axis with pulley tackles and hysteresis.
    HighSpeedAxis,
    /// Seed 002: 1-DoF arm.
    IkerlanArm,
}

impl RigName {
    /// Every rig.
    pub const ALL: [RigName; 4] = [
        RigName::CarbonellPma,
        RigName::LinearAxis,
        RigName::HighSpeedAxis,
        RigName::IkerlanArm,
    ];

    /// The command-line name.
    pub fn as_str(self) -> &'static str {
        match self {
            RigName::CarbonellPma => "carbonell-pma",
            RigName::LinearAxis => "linear-axis",
            RigName::HighSpeedAxis => "high-speed-axis",
            RigName::IkerlanArm => "ikerlan-arm",
        }
    }

    /// One line on what the rig is.
    pub fn description(self) -> &'static str {
        match self {
            RigName::CarbonellPma => {
                "seed 000: one muscle driving 10 lb, K/B polynomials per inflation/deflation mode"
            }
            RigName::LinearAxis => {
                "seed 001: 30 kg carriage between two DMSP-20 muscles, polytropic pressures, valves"
            }
            RigName::HighSpeedAxis => {
                "seed 003: pulley-tackle axis, four DMSP-20-1083N muscles, ASPI hysteresis"
            }
            RigName::IkerlanArm => {
                "seed 002: 1-DoF arm, two DMSP-20-200N muscles (or linear models G0/G3N/G6)"
            }
        }
    }
}

impl FromStr for RigName {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        RigName::ALL
            .into_iter()
            .find(|r| r.as_str() == s)
            .ok_or_else(|| Error::UnknownName {
                what: "rig",
                name: s.to_string(),
                valid: RigName::ALL.map(RigName::as_str).join(", "),
            })
    }
}

/// The parameters of one rig.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum RigParams {
    /// `carbonell-pma`.
    CarbonellPma(CarbonellParams),
    /// `linear-axis`.
    LinearAxis(LinearAxisParams),
    /// `high-speed-axis`.
    HighSpeedAxis(HighSpeedAxisParams),
    /// `ikerlan-arm`.
    IkerlanArm(IkerlanArmParams),
}

impl RigParams {
    /// Checks that these parameters, `what` (`plant`), are of the rig `rig` (the model's),
    /// else an error naming both.
    pub fn require_rig(&self, rig: RigName, what: &str) -> Result<(), Error> {
        if self.name() == rig {
            return Ok(());
        }
        Err(Error::invalid(
            what,
            format!(
                "the {what} is a {} rig, the model a {}",
                self.name().as_str(),
                rig.as_str()
            ),
        ))
    }

    /// The embedded default of `name`.
    pub fn default_for(name: RigName) -> RigParams {
        match name {
            RigName::CarbonellPma => RigParams::CarbonellPma(CarbonellParams::default()),
            RigName::LinearAxis => RigParams::LinearAxis(LinearAxisParams::default()),
            RigName::HighSpeedAxis => RigParams::HighSpeedAxis(HighSpeedAxisParams::default()),
            RigName::IkerlanArm => RigParams::IkerlanArm(IkerlanArmParams::default()),
        }
    }

    /// The rig these are the parameters of.
    pub fn name(&self) -> RigName {
        match self {
            RigParams::CarbonellPma(_) => RigName::CarbonellPma,
            RigParams::LinearAxis(_) => RigName::LinearAxis,
            RigParams::HighSpeedAxis(_) => RigName::HighSpeedAxis,
            RigParams::IkerlanArm(_) => RigName::IkerlanArm,
        }
    }

    /// Parses parameters of rig `name` from JSON text (every field required, unknown fields
    /// rejected) and validates them; `origin` names the source in errors.
    pub fn from_json(name: RigName, text: &str, origin: &Path) -> Result<RigParams, Error> {
        let err = |e: serde_json::Error| Error::json(origin, &e);
        let params = match name {
            RigName::CarbonellPma => {
                RigParams::CarbonellPma(serde_json::from_str(text).map_err(err)?)
            }
            RigName::LinearAxis => RigParams::LinearAxis(serde_json::from_str(text).map_err(err)?),
            RigName::HighSpeedAxis => {
                RigParams::HighSpeedAxis(serde_json::from_str(text).map_err(err)?)
            }
            RigName::IkerlanArm => RigParams::IkerlanArm(serde_json::from_str(text).map_err(err)?),
        };
        params.simulator().map_err(|e| match e {
            Error::InvalidParameter { field, reason } => Error::InvalidParameter {
                field: format!("{}: {field}", origin.display()),
                reason,
            },
            other => other,
        })?;
        Ok(params)
    }

    /// The parameters in `path` (a `--rig-file`) when given, else the embedded default of
    /// `name`.
    pub fn from_file_or_default(name: RigName, path: Option<&Path>) -> Result<RigParams, Error> {
        match path {
            Some(path) => RigParams::from_file(name, path),
            None => Ok(RigParams::default_for(name)),
        }
    }

    /// Reads and validates a parameter file.
    pub fn from_file(name: RigName, path: &Path) -> Result<RigParams, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        RigParams::from_json(name, &text, path)
    }

    /// Pretty JSON of the parameters (the format `--rig-file` reads).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("parameters serialise")
    }
}

/// A rig's input channels and default open-loop excitation `u_0 + A e s(t)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation {
    /// Input column names (with units), one per channel.
    pub input_columns: Vec<String>,
    /// Nominal input `u_0` (an equilibrium with the initial state where there is one).
    pub nominal: Vec<f64>,
    /// Per-channel pattern `e`.
    pub pattern: Vec<f64>,
    /// Default amplitude `A`, input units.
    pub amplitude: f64,
    /// Default sine frequency, Hz.
    pub frequency_hz: f64,
}

/// A rig that `pamkit sim` can run open loop.
pub trait SimRig {
    /// The input channels and the default open-loop excitation.
    fn excitation(&self) -> Excitation;
    /// RK4 steps per sample of `sample_time_s` that keep the rig's fastest mode `lambda` at
    /// `|lambda h| <= 1`, well inside RK4's stability region (2.78 on the real axis).
    fn default_substeps(&self, sample_time_s: f64) -> u32;
    /// Starts the next run from state `x0` (the rig's state vector, SI units) instead of the
    /// parameters' initial state.
    fn set_initial_state(&mut self, x0: &[f64]) -> Result<(), Error>;
    /// Runs the simulation with `input(t, u)` writing the input held over the sample that
    /// starts at `t` (an open-loop signal or a feedforward), calling `progress(done, total)`
    /// now and then: the log, or the samples before a stop (a signal, a divergence).
    fn run(
        &mut self,
        input: &mut dyn FnMut(f64, &mut [f64]),
        options: &SimOptions,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<RunOutcome<Log>, Error>;
}
