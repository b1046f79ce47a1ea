//! A user's own controller on a built-in rig: a PD on the carriage position plus pamkit's
//! flatness feedforward, implementing [`Controller`], on the linear axis (seed 001) along the
//! built-in `seed001` scenario, with pamkit's sensor model (seed 001's encoder and noise),
//! three injected faults, and the same log, summary and effort as a built-in controller.
//!
//! The law, with `e = x_ref - x_meas` and `e' = x_ref' - x_meas'`:
//!
//! ```text
//!   du  = k_p e + k_d e'                    (V)
//!   u_l = sat(u_ff,l + du),  u_r = sat(u_ff,r - du)
//! ```
//!
//! where `u_ff` is the valve commands of the rig's inverse dynamics along the reference
//! (`pamkit::cascade::feedforward::feedforward_for`) and `sat` keeps each command within the
//! valve's `neutral +- full_scale`. The left muscle pulls the carriage towards `+x`, so a
//! positive error opens the left valve further and closes the right one. While the
//! measurement is not finite (a sensor dropout) the step applies the feedforward alone and
//! reports a failed step.
//!
//! `cargo run --release --example custom_controller`

use pamkit::cascade::closed_loop::{run_closed_loop, ClosedLoopRun, Controller, StepStatus};
use pamkit::cascade::faults::Fault;
use pamkit::cascade::feedforward::{feedforward_for, Feedforward};
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::cascade::seed001_mismatch::seed001_sensors;
use pamkit::control::drive_inverse::DriveInverse;
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::valve::ValveParams;
use pamkit::plant::{RigName, RigParams};
use pamkit::Error;
use pamkit_flatness::Jet;

/// The gains of the law (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdGains {
    /// Position gain `k_p`, V per m.
    pub kp_v_per_m: f64,
    /// Velocity gain `k_d`, V s per m.
    pub kd_v_s_per_m: f64,
    /// Pressure-difference gain `k_dp`, V per Pa.
    pub kdp_v_per_pa: f64,
}

impl PdGains {
    /// The example's gains.
    pub const DEFAULT: PdGains = PdGains {
        kp_v_per_m: 100.0,
        kd_v_s_per_m: 5.0,
        kdp_v_per_pa: 2e-5,
    };
}
/// The run's sample time, s.
pub const SAMPLE_TIME_S: f64 = 1e-3;
/// The faults injected during seed 001's first move (2 s to 3.5 s): a 20 ms sensor dropout,
/// a 0.3 s supply drop and a 50 ms stuck valve.
pub const FAULTS: [&str; 3] = [
    "dropout@2.4:0.02",
    "supply-drop@2.8:0.3",
    "valve-stuck@3.3:0.05",
];

/// The user's PD-plus-feedforward controller.
pub struct PdFeedforward {
    gains: PdGains,
    feedforward: Box<dyn Feedforward>,
    inverse: DriveInverse,
    valve: ValveParams,
    u_ff: [f64; 2],
    du_v: f64,
}

impl PdFeedforward {
    /// The controller for the linear axis `params` along `scenario`'s reference.
    pub fn new(
        params: &RigParams,
        scenario: &Scenario,
        gains: PdGains,
    ) -> Result<PdFeedforward, Error> {
        let RigParams::LinearAxis(p) = params else {
            return Err(Error::invalid(
                "rig",
                "PdFeedforward drives the linear axis",
            ));
        };
        Ok(PdFeedforward {
            gains,
            inverse: DriveInverse::linear_axis(p)?,
            feedforward: feedforward_for(params, scenario.reference.columns())?,
            valve: p.valve,
            u_ff: [p.valve.neutral_v; 2],
            du_v: 0.0,
        })
    }

    /// `u` within the valve's range.
    fn saturate(&self, u: f64) -> f64 {
        let v = &self.valve;
        u.clamp(v.neutral_v - v.full_scale_v, v.neutral_v + v.full_scale_v)
    }
}

impl Controller for PdFeedforward {
    fn name(&self) -> &str {
        "pd-feedforward"
    }

    fn reset(&mut self, _t_s: f64, _measurement: &[f64]) {
        self.u_ff = [self.valve.neutral_v; 2];
        self.du_v = 0.0;
    }

    fn step(&mut self, _t_s: f64, reference: &[Jet], m: &[f64], u: &mut [f64]) -> StepStatus {
        if self
            .feedforward
            .input_at(reference, &mut self.u_ff)
            .is_err()
        {
            self.u_ff = [self.valve.neutral_v; 2];
        }
        let measured = m[..4].iter().all(|v| v.is_finite());
        let dp_ref = self
            .inverse
            .pressures(&[reference[0], reference[1]])
            .map_or(f64::NAN, |p| p[0] - p[1]);
        self.du_v = if measured {
            let (g, x) = (&self.gains, &reference[0]);
            let dp = if dp_ref.is_finite() {
                dp_ref - (m[2] - m[3])
            } else {
                0.0
            };
            g.kp_v_per_m * (x[0] - m[0]) + g.kd_v_s_per_m * (x[1] - m[1]) + g.kdp_v_per_pa * dp
        } else {
            0.0
        };
        u[0] = self.saturate(self.u_ff[0] + self.du_v);
        u[1] = self.saturate(self.u_ff[1] - self.du_v);
        if measured {
            StepStatus::Ok
        } else {
            StepStatus::Failed
        }
    }

    fn signal_names(&self) -> &[&'static str] {
        &["du_pd_v"]
    }

    fn signals(&self, out: &mut [f64]) {
        out[0] = self.du_v;
    }
}

/// The built-in `seed001` scenario with seed 001's sensors and [`FAULTS`], for `duration_s`.
pub fn scenario(duration_s: f64) -> Result<Scenario, Error> {
    let mut scenario = Scenario::builtin(ScenarioName::Seed001);
    scenario.sensors = Some(seed001_sensors());
    for f in FAULTS {
        scenario.faults.faults.push(Fault::parse(f, SAMPLE_TIME_S)?);
    }
    scenario.duration_s = duration_s;
    Ok(scenario)
}

/// Runs the user's controller on the default linear axis along [`scenario`] for `duration_s`.
pub fn run(duration_s: f64) -> Result<ClosedLoopRun, Error> {
    run_with(duration_s, PdGains::DEFAULT)
}

/// [`run`] with the gains `gains`.
pub fn run_with(duration_s: f64, gains: PdGains) -> Result<ClosedLoopRun, Error> {
    let params = RigParams::default_for(RigName::LinearAxis);
    let scenario = scenario(duration_s)?;
    let options = SimOptions {
        duration_s,
        sample_time_s: SAMPLE_TIME_S,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: params.simulator()?.default_substeps(SAMPLE_TIME_S),
        },
    };
    let mut controller = PdFeedforward::new(&params, &scenario, gains)?;
    run_closed_loop(
        &params,
        &scenario,
        &mut controller,
        &options,
        &mut |_, _| {},
    )
}

fn main() -> Result<(), Error> {
    let duration_s = Scenario::builtin(ScenarioName::Seed001).duration_s;
    let run = run(duration_s)?;
    let text = serde_json::to_string_pretty(&run.summary).expect("the summary serialises");
    println!("{text}");
    println!(
        "logged {} samples of {} columns ({} ...)",
        run.log.rows(),
        run.log.columns().len(),
        run.log.columns()[..6].join(", ")
    );
    Ok(())
}
