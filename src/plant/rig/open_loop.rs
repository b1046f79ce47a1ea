//! The open-loop simulators behind `pamkit sim --input`: one per kind of rig model (the
//! antagonistic drives, the single muscle, the arm's linear models), built from validated
//! parameters by [`RigParams::simulator`].

use super::{Excitation, RigParams, SimRig};
use crate::error::{keep_log, Error};
use crate::log::Log;
use crate::plant::carbonell::CarbonellPma;
use crate::plant::disturbance::DisturbanceParams;
use crate::plant::drive::AntagonisticDrive;
use crate::plant::ikerlan_models::IkerlanLinearModel;
use crate::plant::simulate::{simulate, SimOptions};
use nalgebra::{DVector, SVector};

impl RigParams {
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
