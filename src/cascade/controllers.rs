//! The controller registry: the built-in controllers by typed id ([`ControllerId`], keyed by
//! their command-line names), which fit a scenario, and building one for a rig: what
//! `pamkit sim --controller NAME` and `pamkit compare` build.
//!
//! Seed 000 (`carbonell-pma`): `backstepping`, `backstepping-high-gain` (Theorem 1's gains
//! doubled, to show the ultimate bound shrinking), `sliding-mode`, `sliding-mode-sat`,
//! `gain-scheduling`. Seed 002 (`ikerlan-arm`, on its linear models): `pi`, `hinf`,
//! `enhanced-pid`, `sliding-mode-observer`; on the nonlinear arm `pressure-loops`. Seed 003
//! (`high-speed-axis`): `adaptive-backstepping-aspi`, `backstepping-aspi`, `backstepping`
//! (underlying pressure control, Fig. 5 a-c) and `adaptive-backstepping-force` (underlying
//! force control). Seed 001 (`linear-axis`): the full cascade `nmpc-hjb` and its ablations
//! `nmpc-hjb-no-observer`, `nmpc-hjb-no-feedforward`, `nmpc-hjb-linear`, `nmpc-qp-hjb`
//! (`crate::cascade::linear_axis_cascade`). Every rig
//! also runs `feedforward` (open loop, `crate::cascade::feedforward`).

use crate::cascade::controller_design::ControllerDesign;
pub use crate::cascade::controller_id::ControllerId;
use crate::cascade::scenario::{Scenario, SEED002_SAMPLE_TIME_S};
use crate::cascade::tunables::{
    backstepping_base, seed003_knobs, sliding_mode_base, sliding_mode_knobs, BACKSTEPPING,
    ENHANCED_PID, GAIN_SCHEDULING, PI, PRESSURE_LOOPS, SLIDING_MODE_OBSERVER,
};
use crate::control::arm_pressure_loops::{PressureLoopGains, PressureLoops};
use crate::control::backstepping::{Backstepping, BacksteppingGains};
use crate::control::controller::Controller;
use crate::control::enhanced_pid::{EnhancedPid, EnhancedPidGains, ENHANCED_PID_FILTER};
use crate::control::gain_scheduled_lqr::{GainScheduleSettings, GainScheduledLqr};
use crate::control::linear_controller::{
    hinf_transfer_function, pi_transfer_function, LinearController, PI_GAINS,
};
use crate::control::pma_bounds::PmaBounds;
use crate::control::seed003_cascade::{InnerLoop, Seed003Cascade, Seed003Design};
use crate::control::sliding_mode::SlidingMode;
use crate::control::sliding_mode_observer::{
    SlidingModeObserver, SlidingModeObserverDesign, SlidingModeSpec,
};
use crate::control::tunable::Tuning;
use crate::error::Error;
use crate::plant::ikerlan_arm_circuit::ValveCircuit;
use crate::plant::ikerlan_models::IkerlanLinearModel;
use crate::plant::simulate::SimOptions;
use crate::plant::{RigName, RigParams};

/// The controllers that fit `scenario`'s plant, in the order of the comparison tables: every
/// controller of its rig, except on the arm's linear models (`-linear` scenarios, whose one
/// input is the valve voltage) those that declare two valves ([`Controller::valve_circuit`]:
/// `pressure-loops`, which has no linear model).
pub fn controllers_for(scenario: &Scenario) -> Vec<ControllerId> {
    let linear_arm = scenario.rig == RigName::IkerlanArm && scenario.plant.is_linear_arm();
    ControllerId::for_rig(scenario.rig)
        .iter()
        .copied()
        .filter(|id| !(linear_arm && declares_two_valves(*id)))
        .collect()
}

/// Whether the arm controller `id`, built on the default arm, declares two valves.
fn declares_two_valves(id: ControllerId) -> bool {
    let params = RigParams::default_for(RigName::IkerlanArm);
    id.build(&params, SEED002_SAMPLE_TIME_S)
        .is_ok_and(|c| c.valve_circuit() == ValveCircuit::Two)
}

/// The command-line names of `ids`.
pub fn controller_names_of(ids: &[ControllerId]) -> Vec<&'static str> {
    ids.iter().map(|c| c.as_str()).collect()
}

/// The command-line names of the closed-loop controllers of `rig`, in the order of the
/// comparison tables ([`ControllerId::for_rig`]).
pub fn controller_names(rig: RigName) -> Vec<&'static str> {
    controller_names_of(ControllerId::for_rig(rig))
}

/// Gains of `backstepping-high-gain`: `k1` and `k2` of the default doubled (`k2/2 t_s = 0.4`
/// at 1 ms). `gamma` stays: the doubled `k1` doubles the transient's velocity (0.8 m/s on
/// seed000), which quadruples the robust rate `gamma x2^2 / M`; doubling `gamma` as well
/// takes it to 5700 1/s and the 1 ms loop diverges (it holds at 0.2 ms).
pub fn high_gains() -> BacksteppingGains {
    let g = BacksteppingGains::default();
    BacksteppingGains {
        k1: 2.0 * g.k1,
        k2: 2.0 * g.k2,
        gamma: g.gamma,
    }
}

/// Builds the controller `name` for the rig `params` along `scenario` with `options`
/// ([`ControllerId::build_for_scenario`]); an unknown name, or one of another rig, is
/// `Error::UnknownName` listing the rig's.
pub fn controller_for_scenario(
    name: &str,
    params: &RigParams,
    scenario: &Scenario,
    options: &SimOptions,
    outer_sample_time_s: Option<f64>,
) -> Result<Box<dyn Controller>, Error> {
    ControllerId::parse_on(name, params.name())?.build_for_scenario(
        params,
        scenario,
        options,
        outer_sample_time_s,
    )
}

/// Builds the controller `name` for the rig `params`, sampled every `sample_time_s`
/// ([`ControllerId::build`]).
pub fn controller_for(
    name: &str,
    params: &RigParams,
    sample_time_s: f64,
) -> Result<Box<dyn Controller>, Error> {
    if let RigParams::LinearAxis(_) = params {
        return Err(needs_scenario(name));
    }
    ControllerId::parse_on(name, params.name())?.build(params, sample_time_s)
}

/// A linear-axis cascade built without its scenario.
fn needs_scenario(name: &str) -> Error {
    Error::invalid(
        "controller",
        format!("{name} on linear-axis needs its scenario's reference (controller_for_scenario)"),
    )
}

impl ControllerId {
    /// Builds this controller for the rig `params` along `scenario` with `options`: the
    /// linear axis's cascades (which preview the reference and size their records to the
    /// run; `outer_sample_time_s` overrides their 5 ms outer sample), every other rig's
    /// controllers by [`ControllerId::build`].
    pub fn build_for_scenario(
        self,
        params: &RigParams,
        scenario: &Scenario,
        options: &SimOptions,
        outer_sample_time_s: Option<f64>,
    ) -> Result<Box<dyn Controller>, Error> {
        self.build_tuned_for_scenario(
            params,
            scenario,
            options,
            outer_sample_time_s,
            &Tuning::none(),
        )
    }

    /// As [`ControllerId::build_for_scenario`], with the tuned values `tuning` in place of
    /// their defaults (`crate::cascade::tunables`).
    pub fn build_tuned_for_scenario(
        self,
        params: &RigParams,
        scenario: &Scenario,
        options: &SimOptions,
        outer_sample_time_s: Option<f64>,
        tuning: &Tuning,
    ) -> Result<Box<dyn Controller>, Error> {
        match params {
            // Only the cascade has a design worth making apart (its inner tables).
            RigParams::LinearAxis(_) => ControllerDesign::new(self, params, tuning)?
                .build_for_scenario(scenario, options, outer_sample_time_s),
            _ => self.build_tuned(params, options.sample_time_s, tuning),
        }
    }

    /// Builds this controller for the rig `params`, sampled every `sample_time_s` (the
    /// linear axis's cascades need their scenario: [`ControllerId::build_for_scenario`]); a
    /// controller of another rig is `Error::UnknownName` listing the rig's.
    pub fn build(
        self,
        params: &RigParams,
        sample_time_s: f64,
    ) -> Result<Box<dyn Controller>, Error> {
        self.build_tuned(params, sample_time_s, &Tuning::none())
    }

    /// As [`ControllerId::build`], with the tuned values `tuning` in place of their defaults
    /// (`crate::cascade::tunables`); a name this controller does not declare is an error.
    pub fn build_tuned(
        self,
        params: &RigParams,
        sample_time_s: f64,
        tuning: &Tuning,
    ) -> Result<Box<dyn Controller>, Error> {
        use ControllerId as C;
        let name = self.as_str();
        let unknown = || self.unknown_on(params.name());
        match params {
            RigParams::CarbonellPma(p) => {
                let model = PmaBounds::of(p);
                Ok::<Box<dyn Controller>, Error>(match self {
                    C::Backstepping | C::BacksteppingHighGain => {
                        let gains = tuning.apply(name, BACKSTEPPING, backstepping_base(self))?;
                        Box::new(Backstepping::new(name, gains, model)?)
                    }
                    C::SlidingMode | C::SlidingModeSat => {
                        let base = sliding_mode_base(self);
                        let gains = tuning.apply(name, &sliding_mode_knobs(&base), base)?;
                        Box::new(SlidingMode::new(name, gains, model)?)
                    }
                    C::GainScheduling => {
                        let base = GainScheduleSettings::default();
                        let settings = tuning.apply(name, GAIN_SCHEDULING, base)?;
                        Box::new(GainScheduledLqr::new(&settings, &model)?)
                    }
                    _ => return Err(unknown()),
                })
            }
            RigParams::LinearAxis(_) => Err(needs_scenario(name)),
            RigParams::HighSpeedAxis(p) => {
                // (inner loop, adaptive, ASPI compensation): Fig. 5's a), b), c) and Fig. 4's
                // force cascade.
                let (inner, adaptive, aspi) = match self {
                    C::AdaptiveBacksteppingAspi => (InnerLoop::Pressure, true, true),
                    C::BacksteppingAspi => (InnerLoop::Pressure, false, true),
                    C::Backstepping => (InnerLoop::Pressure, false, false),
                    C::AdaptiveBacksteppingForce => (InnerLoop::Force, true, true),
                    _ => return Err(unknown()),
                };
                let design =
                    tuning.apply(name, &seed003_knobs(adaptive), Seed003Design::default())?;
                Ok(Box::new(Seed003Cascade::designed(
                    name,
                    p,
                    (inner, adaptive, aspi),
                    sample_time_s,
                    &design,
                )?))
            }
            RigParams::IkerlanArm(p) => Ok::<Box<dyn Controller>, Error>(match self {
                C::PressureLoops => {
                    let gains = tuning.apply(name, PRESSURE_LOOPS, PressureLoopGains::SEED)?;
                    Box::new(PressureLoops::new(gains, p.valve))
                }
                C::EnhancedPid => Box::new(EnhancedPid::new(
                    tuning.apply(name, ENHANCED_PID, EnhancedPidGains::SEED)?,
                    ENHANCED_PID_FILTER,
                    sample_time_s,
                    p.valve.full_scale_v,
                )?),
                C::SlidingModeObserver => {
                    let spec = tuning.apply(name, SLIDING_MODE_OBSERVER, SlidingModeSpec::SEED)?;
                    let design = SlidingModeObserverDesign::derive(
                        &IkerlanLinearModel::G3N.transfer_function(),
                        &spec,
                    )?;
                    Box::new(SlidingModeObserver::new(
                        design,
                        sample_time_s,
                        p.valve.full_scale_v,
                    )?)
                }
                C::Pi => {
                    let (kp, ki) = tuning.apply(name, PI, PI_GAINS)?;
                    let tf = pi_transfer_function(kp, ki)?;
                    Box::new(LinearController::new(name, &tf, sample_time_s)?)
                }
                C::Hinf => {
                    // Nothing of the printed transfer function is free: any value is refused.
                    tuning.check_names(name, &[])?;
                    Box::new(LinearController::new(
                        name,
                        &hinf_transfer_function(),
                        sample_time_s,
                    )?)
                }
                _ => return Err(unknown()),
            }),
        }
    }

    /// This controller named on `rig`, where it does not run.
    fn unknown_on(self, rig: RigName) -> Error {
        Error::UnknownName {
            what: "controller",
            name: self.as_str().into(),
            valid: ControllerId::valid_on(rig),
        }
    }
}
