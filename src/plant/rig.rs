//! The rig registry: names, default parameters, JSON parameter files, and the open-loop
//! simulators behind `pamkit sim`.

use crate::error::{keep_log, Error};
use crate::log::Log;
use crate::plant::carbonell::{CarbonellParams, CarbonellPma};
use crate::plant::disturbance::DisturbanceParams;
use crate::plant::drive::AntagonisticDrive;
use crate::plant::high_speed_axis::HighSpeedAxisParams;
use crate::plant::ikerlan_arm::IkerlanArmParams;
use crate::plant::ikerlan_models::IkerlanLinearModel;
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::simulate::{simulate, SimOptions};
use nalgebra::{DVector, SVector};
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
    /// The embedded default of `name`.
    pub fn default_for(name: RigName) -> RigParams {
        match name {
            RigName::CarbonellPma => RigParams::CarbonellPma(CarbonellParams::default()),
            RigName::LinearAxis => RigParams::LinearAxis(LinearAxisParams::default()),
            RigName::HighSpeedAxis => RigParams::HighSpeedAxis(HighSpeedAxisParams::default()),
            RigName::IkerlanArm => RigParams::IkerlanArm(IkerlanArmParams::default()),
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

    /// Reads and validates a parameter file.
    pub fn from_file(name: RigName, path: &Path) -> Result<RigParams, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        RigParams::from_json(name, &text, path)
    }

    /// Pretty JSON of the parameters (the format `--rig-file` reads).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("parameters serialise")
    }

    /// Builds the open-loop simulator (validating every field).
    pub fn simulator(&self) -> Result<Box<dyn SimRig>, Error> {
        Ok(match self {
            RigParams::CarbonellPma(p) => {
                let model = CarbonellPma::new(p.clone())?;
                Box::new(CarbonellSim {
                    x0: model.initial_state(),
                    disturbance: p.disturbance,
                    model,
                })
            }
            RigParams::LinearAxis(p) => Box::new(DriveSim {
                drive: p.build()?,
                x0: p.initial_state(),
                disturbance: p.disturbance,
                labels: DriveLabels::AXIS_X,
            }),
            RigParams::HighSpeedAxis(p) => Box::new(DriveSim {
                drive: p.build()?,
                x0: p.initial_state(),
                disturbance: p.disturbance,
                labels: DriveLabels::AXIS_Z,
            }),
            RigParams::IkerlanArm(p) => match p.model.linear() {
                Some(model) => {
                    p.validate()?;
                    Box::new(LinearArmSim { model })
                }
                None => Box::new(DriveSim {
                    drive: p.build()?,
                    x0: p.initial_state(),
                    disturbance: p.disturbance,
                    labels: DriveLabels::ARM,
                }),
            },
        })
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
    /// now and then.
    fn run(
        &mut self,
        input: &mut dyn FnMut(f64, &mut [f64]),
        options: &SimOptions,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<Log, Error>;
}

const PROGRESS_EVERY: u64 = 1000;

/// Copies a finite state of the right length into `x0`.
fn set_state<const N: usize>(x0: &mut SVector<f64, N>, x: &[f64]) -> Result<(), Error> {
    if x.len() != N || x.iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid(
            "initial_state",
            format!("needs {N} finite values, got {x:?}"),
        ));
    }
    x0.copy_from_slice(x);
    Ok(())
}

/// Steps per sample so that `rate * h <= 1`, within [`crate::limits::SUBSTEPS`].
fn substeps_for(rate_per_s: f64, sample_time_s: f64) -> u32 {
    let most = crate::limits::SUBSTEPS.max as f64;
    (rate_per_s * sample_time_s).ceil().clamp(1.0, most) as u32
}

/// Column labels of a drive rig.
#[derive(Clone, Copy, Debug)]
struct DriveLabels {
    position: &'static str,
    velocity: &'static str,
    force_unit: &'static str,
    sides: [&'static str; 2],
}

impl DriveLabels {
    const AXIS_X: DriveLabels = DriveLabels {
        position: "x_m",
        velocity: "v_mps",
        force_unit: "n",
        sides: ["l", "r"],
    };
    const AXIS_Z: DriveLabels = DriveLabels {
        position: "z_m",
        ..DriveLabels::AXIS_X
    };
    const ARM: DriveLabels = DriveLabels {
        position: "theta_rad",
        velocity: "omega_radps",
        force_unit: "n",
        sides: ["1", "2"],
    };
}

struct DriveSim {
    drive: AntagonisticDrive,
    x0: SVector<f64, 4>,
    disturbance: DisturbanceParams,
    labels: DriveLabels,
}

impl DriveSim {
    fn input_columns(&self) -> Vec<String> {
        self.labels
            .sides
            .iter()
            .map(|s| format!("u_{s}_v"))
            .collect()
    }
}

impl SimRig for DriveSim {
    fn excitation(&self) -> Excitation {
        Excitation {
            input_columns: self.input_columns(),
            nominal: vec![self.drive.valve.params().neutral_v; 2],
            pattern: vec![1.0, -1.0],
            // 0.2 V of 5 V full scale: 4 % valve opening; pressures swing by about 1 bar at
            // 0.5 Hz on the linear axis.
            amplitude: 0.2,
            frequency_hz: 0.5,
        }
    }
    fn default_substeps(&self, sample_time_s: f64) -> u32 {
        // Fastest mode: a pressure filling through the fully open valve near supply pressure
        // (about 390 1/s for the 1.5 m linear-axis muscles, 2900 1/s for the 0.2 m Ikerlan ones).
        substeps_for(self.drive.fastest_pressure_rate(), sample_time_s)
    }
    fn set_initial_state(&mut self, x0: &[f64]) -> Result<(), Error> {
        set_state(&mut self.x0, x0)
    }
    fn run(
        &mut self,
        input: &mut dyn FnMut(f64, &mut [f64]),
        options: &SimOptions,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<Log, Error> {
        let l = self.labels;
        let mut columns = vec!["t_s".to_string(), l.position.into(), l.velocity.into()];
        for s in l.sides {
            columns.push(format!("p_{s}_bar"));
        }
        columns.extend(self.input_columns());
        for s in l.sides {
            columns.push(format!("f_{s}_{}", l.force_unit));
        }
        for s in l.sides {
            columns.push(format!("mdot_{s}_kgps"));
        }
        columns.push("p_mean_bar".into());
        let mut log = Log::new(columns);
        let total = options.steps();
        log.reserve_rows(total as usize + 1);
        self.drive.reset_hysteresis(self.x0[0]);
        let d = self.disturbance;
        let mut row = [0.0; 12];
        let result = simulate(
            &mut self.drive,
            self.x0,
            options,
            |t, u| input(t, u),
            |t| d.at(t),
            |k, t, drive, x, u| {
                row[0] = t;
                row[1] = x[0];
                row[2] = x[1];
                row[3] = x[2] * 1e-5;
                row[4] = x[3] * 1e-5;
                row[5] = u[0];
                row[6] = u[1];
                row[7] = drive.side_force(0, x);
                row[8] = drive.side_force(1, x);
                row[9] = drive.side_mass_flow(0, x, u);
                row[10] = drive.side_mass_flow(1, x, u);
                row[11] = 0.5 * (x[2] + x[3]) * 1e-5;
                log.push_row(&row);
                if k % PROGRESS_EVERY == 0 {
                    progress(k, total);
                }
            },
        );
        keep_log(result, log)
    }
}

struct CarbonellSim {
    model: CarbonellPma,
    x0: SVector<f64, 2>,
    disturbance: DisturbanceParams,
}

impl SimRig for CarbonellSim {
    fn excitation(&self) -> Excitation {
        Excitation {
            input_columns: vec!["u_n".into()],
            nominal: vec![self.model.holding_input(self.x0[0])],
            pattern: vec![1.0],
            // About 5 mm of contraction against the default spring (K near 2.3e4 N/m).
            amplitude: 100.0,
            // The seed's sine-tracking frequency (seed 000 section 6).
            frequency_hz: 0.1,
        }
    }
    fn default_substeps(&self, sample_time_s: f64) -> u32 {
        // Fastest mode: the damping, B/M (2900/4.54 = 640 1/s for the defaults).
        let p = self.model.params();
        let b = p.damping_inflation[0]
            .abs()
            .max(p.damping_deflation[0].abs());
        substeps_for(b / p.mass_kg, sample_time_s)
    }
    fn set_initial_state(&mut self, x0: &[f64]) -> Result<(), Error> {
        set_state(&mut self.x0, x0)
    }
    fn run(
        &mut self,
        input: &mut dyn FnMut(f64, &mut [f64]),
        options: &SimOptions,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<Log, Error> {
        let mut log = Log::new(
            ["t_s", "x_m", "v_mps", "u_n", "d_n"]
                .map(String::from)
                .to_vec(),
        );
        let total = options.steps();
        log.reserve_rows(total as usize + 1);
        let d = self.disturbance;
        let outcome = simulate(
            &mut self.model,
            self.x0,
            options,
            |t, u| input(t, u),
            |t| d.at(t),
            |k, t, _, x, u| {
                log.push_row(&[t, x[0], x[1], u[0], d.at(t)]);
                if k % PROGRESS_EVERY == 0 {
                    progress(k, total);
                }
            },
        );
        keep_log(outcome, log)
    }
}

struct LinearArmSim {
    model: IkerlanLinearModel,
}

impl SimRig for LinearArmSim {
    fn excitation(&self) -> Excitation {
        Excitation {
            input_columns: vec!["du_v".into()],
            nominal: vec![0.0],
            pattern: vec![1.0],
            // About 3 degrees of swing at 1 Hz on G3N (|G3N(j 2 pi)| near 6 deg/V).
            amplitude: 0.5,
            frequency_hz: 1.0,
        }
    }
    fn default_substeps(&self, _sample_time_s: f64) -> u32 {
        // Exact zero-order-hold discretisation: no integrator.
        1
    }
    fn set_initial_state(&mut self, _x0: &[f64]) -> Result<(), Error> {
        Err(Error::invalid(
            "initial_state",
            "the linear arm models start at rest in their own coordinates",
        ))
    }
    fn run(
        &mut self,
        input: &mut dyn FnMut(f64, &mut [f64]),
        options: &SimOptions,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<Log, Error> {
        options.validate()?;
        let ss = crate::plant::linear_system::StateSpace::from_transfer_function(
            &self.model.transfer_function(),
        );
        let dss = ss
            .discretize_zoh(options.sample_time_s)
            .map_err(|e| Error::invalid("sample_time_s", e.to_string()))?;
        let mut x = DVector::zeros(dss.order());
        let mut scratch = DVector::zeros(dss.order());
        let mut log = Log::new(["t_s", "du_v", "theta_deg"].map(String::from).to_vec());
        let total = options.steps();
        let mut u = [0.0];
        for k in 0..=total {
            let t = k as f64 * options.sample_time_s;
            if crate::interrupt::requested() {
                return keep_log(Err(Error::Interrupted { t_s: t }), log);
            }
            input(t, &mut u);
            let y = dss.step(&mut x, u[0], &mut scratch);
            if !y.is_finite() {
                let detail = format!("{} output = {y}", self.model.name());
                return keep_log(Err(Error::Diverged { t_s: t, detail }), log);
            }
            log.push_row(&[t, u[0], y]);
            if k % PROGRESS_EVERY == 0 {
                progress(k, total);
            }
        }
        Ok(log)
    }
}
