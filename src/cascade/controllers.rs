//! The controllers by name, for a rig: what `pamkit sim --controller NAME` and
//! `pamkit compare` build.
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

use crate::cascade::closed_loop::Controller;
use crate::cascade::linear_axis_cascade::{
    cascade_settings, CascadeSettings, LinearAxisCascade, CASCADE_NAMES,
};
use crate::cascade::scenario::Scenario;
use crate::control::arm_pressure_loops::{PressureLoopGains, PressureLoops};
use crate::control::backstepping::{Backstepping, BacksteppingGains};
use crate::control::enhanced_pid::{EnhancedPid, EnhancedPidGains, ENHANCED_PID_FILTER};
use crate::control::gain_scheduled_lqr::{GainScheduleSettings, GainScheduledLqr};
use crate::control::linear_controller::{
    hinf_transfer_function, pi_transfer_function, LinearController, PI_GAINS,
};
use crate::control::pma_bounds::PmaBounds;
use crate::control::seed003_cascade::{InnerLoop, Seed003Cascade};
use crate::control::sliding_mode::{SlidingMode, SlidingModeGains};
use crate::control::sliding_mode_observer::{
    SlidingModeObserver, SlidingModeObserverDesign, SlidingModeSpec,
};
use crate::error::Error;
use crate::plant::ikerlan_arm_circuit::TWO_VALVE_CONTROLLERS;
use crate::plant::ikerlan_models::IkerlanLinearModel;
use crate::plant::simulate::SimOptions;
use crate::plant::{RigName, RigParams};

/// The controllers that fit `scenario`'s plant: on the nonlinear arm all five of seed 002
/// (each on its own valve circuit), on the linear models (`-linear` scenarios) the four
/// single-valve ones, `pressure-loops` having no linear model.
pub fn controllers_for(scenario: &Scenario) -> Vec<&'static str> {
    let linear_arm = scenario.arm_model().is_some_and(|m| m.linear().is_some());
    controller_names(scenario.rig)
        .iter()
        .copied()
        .filter(|name| !(linear_arm && TWO_VALVE_CONTROLLERS.contains(name)))
        .collect()
}

/// The closed-loop controllers of each rig, in the order of the comparison tables.
pub fn controller_names(rig: RigName) -> &'static [&'static str] {
    match rig {
        RigName::CarbonellPma => &[
            "backstepping",
            "backstepping-high-gain",
            "sliding-mode",
            "sliding-mode-sat",
            "gain-scheduling",
        ],
        RigName::IkerlanArm => &[
            "pi",
            "hinf",
            "enhanced-pid",
            "sliding-mode-observer",
            "pressure-loops",
        ],
        RigName::HighSpeedAxis => &[
            "adaptive-backstepping-aspi",
            "backstepping-aspi",
            "backstepping",
            "adaptive-backstepping-force",
        ],
        RigName::LinearAxis => &CASCADE_NAMES,
    }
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

/// Builds the controller `name` for the rig `params` along `scenario` with `options`: the
/// linear axis's cascades (which preview the reference and size their records to the run;
/// `outer_sample_time_s` overrides their 5 ms outer sample), every other rig's controllers by
/// [`controller_for`].
pub fn controller_for_scenario(
    name: &str,
    params: &RigParams,
    scenario: &Scenario,
    options: &SimOptions,
    outer_sample_time_s: Option<f64>,
) -> Result<Box<dyn Controller>, Error> {
    let RigParams::LinearAxis(p) = params else {
        return controller_for(name, params, options.sample_time_s);
    };
    let (name, settings) = CASCADE_NAMES
        .iter()
        .find(|n| **n == name)
        .and_then(|n| cascade_settings(n).map(|s| (*n, s)))
        .ok_or_else(|| Error::UnknownName {
            what: "controller",
            name: name.into(),
            valid: std::iter::once("feedforward")
                .chain(CASCADE_NAMES.iter().copied())
                .collect::<Vec<_>>()
                .join(", "),
        })?;
    let settings = CascadeSettings {
        outer_sample_time_s: outer_sample_time_s.unwrap_or(settings.outer_sample_time_s),
        ..settings
    };
    let mut cascade = LinearAxisCascade::new(
        name,
        p,
        settings,
        &scenario.reference,
        options.sample_time_s,
    )?;
    cascade.reserve(options.steps());
    Ok(Box::new(cascade))
}

/// Builds the controller `name` for the rig `params`, sampled every `sample_time_s`.
pub fn controller_for(
    name: &str,
    params: &RigParams,
    sample_time_s: f64,
) -> Result<Box<dyn Controller>, Error> {
    let unknown = |rig: RigName| Error::UnknownName {
        what: "controller",
        name: name.into(),
        valid: std::iter::once("feedforward")
            .chain(controller_names(rig).iter().copied())
            .collect::<Vec<_>>()
            .join(", "),
    };
    match params {
        RigParams::CarbonellPma(p) => {
            let model = PmaBounds::of(p);
            Ok(match name {
                "backstepping" => Box::new(Backstepping::new(
                    name,
                    BacksteppingGains::default(),
                    model,
                )?),
                "backstepping-high-gain" => Box::new(Backstepping::new(name, high_gains(), model)?),
                "sliding-mode" => Box::new(SlidingMode::new(name, SlidingModeGains::SIGN, model)?),
                "sliding-mode-sat" => {
                    Box::new(SlidingMode::new(name, SlidingModeGains::SATURATED, model)?)
                }
                "gain-scheduling" => Box::new(GainScheduledLqr::new(
                    &GainScheduleSettings::default(),
                    &model,
                )?),
                _ => return Err(unknown(RigName::CarbonellPma)),
            })
        }
        RigParams::LinearAxis(_) => Err(Error::invalid(
            "controller",
            format!(
                "{name} on linear-axis needs its scenario's reference (controller_for_scenario)"
            ),
        )),
        RigParams::HighSpeedAxis(p) => {
            // (inner loop, adaptive, ASPI compensation): Fig. 5's a), b), c) and Fig. 4's
            // force cascade.
            let (inner, adaptive, aspi, name) = match name {
                "adaptive-backstepping-aspi" => (
                    InnerLoop::Pressure,
                    true,
                    true,
                    "adaptive-backstepping-aspi",
                ),
                "backstepping-aspi" => (InnerLoop::Pressure, false, true, "backstepping-aspi"),
                "backstepping" => (InnerLoop::Pressure, false, false, "backstepping"),
                "adaptive-backstepping-force" => {
                    (InnerLoop::Force, true, true, "adaptive-backstepping-force")
                }
                _ => return Err(unknown(RigName::HighSpeedAxis)),
            };
            Ok(Box::new(Seed003Cascade::new(
                name,
                p,
                inner,
                adaptive,
                aspi,
                sample_time_s,
            )?))
        }
        RigParams::IkerlanArm(p) => {
            if name == "pressure-loops" {
                return Ok(Box::new(PressureLoops::new(
                    PressureLoopGains::SEED,
                    p.valve,
                )));
            }
            if name == "enhanced-pid" {
                return Ok(Box::new(EnhancedPid::new(
                    EnhancedPidGains::SEED,
                    ENHANCED_PID_FILTER,
                    sample_time_s,
                    p.valve.full_scale_v,
                )?));
            }
            if name == "sliding-mode-observer" {
                let design = SlidingModeObserverDesign::derive(
                    &IkerlanLinearModel::G3N.transfer_function(),
                    &SlidingModeSpec::SEED,
                )?;
                return Ok(Box::new(SlidingModeObserver::new(
                    design,
                    sample_time_s,
                    p.valve.full_scale_v,
                )?));
            }
            let tf = match name {
                "pi" => pi_transfer_function(PI_GAINS.0, PI_GAINS.1)?,
                "hinf" => hinf_transfer_function(),
                _ => return Err(unknown(RigName::IkerlanArm)),
            };
            Ok(Box::new(LinearController::new(name, &tf, sample_time_s)?))
        }
    }
}
