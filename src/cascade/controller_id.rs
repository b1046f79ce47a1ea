//! The built-in controllers by typed id: [`ControllerId`], its command-line names
//! (`pamkit sim --controller NAME`, `pamkit.run(..., controller=NAME)`) and each rig's list in
//! the order of the comparison tables. `crate::cascade::controllers` builds them.

use crate::cascade::cascade_settings::CASCADE_NAMES;
use crate::error::Error;
use crate::plant::RigName;
use std::fmt;

/// A built-in closed-loop controller. One name can serve two rigs: `backstepping` is seed
/// 000's on `carbonell-pma` and seed 003's pressure cascade on `high-speed-axis`, as on the
/// command line; which one is built follows the rig.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ControllerId {
    /// `backstepping`: seed 000's Theorem 1 (single muscle); seed 003's backstepping on
    /// underlying pressure control without ASPI compensation (high-speed axis, Fig. 5 c).
    Backstepping,
    /// `backstepping-high-gain`: seed 000's with `k1`, `k2` doubled.
    BacksteppingHighGain,
    /// `sliding-mode`: seed 000's sliding mode with a sign switch.
    SlidingMode,
    /// `sliding-mode-sat`: the same with a saturated switch.
    SlidingModeSat,
    /// `gain-scheduling`: seed 000's gain-scheduled LQR.
    GainScheduling,
    /// `pi`: seed 002's PI.
    Pi,
    /// `hinf`: seed 002's H-infinity controller.
    Hinf,
    /// `enhanced-pid`: seed 002's enhanced PID.
    EnhancedPid,
    /// `sliding-mode-observer`: seed 002's sliding mode with an observer.
    SlidingModeObserver,
    /// `pressure-loops`: seed 002's position loop over two pressure loops (two valves).
    PressureLoops,
    /// `adaptive-backstepping-aspi`: seed 003, Fig. 5 a.
    AdaptiveBacksteppingAspi,
    /// `backstepping-aspi`: seed 003, Fig. 5 b.
    BacksteppingAspi,
    /// `adaptive-backstepping-force`: seed 003 on underlying force control (Fig. 4).
    AdaptiveBacksteppingForce,
    /// `nmpc-hjb`: seed 001's full cascade.
    NmpcHjb,
    /// `nmpc-hjb-no-observer`: without the disturbance observer.
    NmpcHjbNoObserver,
    /// `nmpc-hjb-no-feedforward`: without the feedforward.
    NmpcHjbNoFeedforward,
    /// `nmpc-hjb-linear`: degree-1 inner tables.
    NmpcHjbLinear,
    /// `nmpc-qp-hjb`: the QP outer loop.
    NmpcQpHjb,
    /// `nmpc-hjb-stiff`: seed 001's inner tuning on the raw measurements.
    NmpcHjbStiff,
}

impl ControllerId {
    /// Every built-in controller.
    pub const ALL: [ControllerId; 19] = [
        ControllerId::Backstepping,
        ControllerId::BacksteppingHighGain,
        ControllerId::SlidingMode,
        ControllerId::SlidingModeSat,
        ControllerId::GainScheduling,
        ControllerId::Pi,
        ControllerId::Hinf,
        ControllerId::EnhancedPid,
        ControllerId::SlidingModeObserver,
        ControllerId::PressureLoops,
        ControllerId::AdaptiveBacksteppingAspi,
        ControllerId::BacksteppingAspi,
        ControllerId::AdaptiveBacksteppingForce,
        ControllerId::NmpcHjb,
        ControllerId::NmpcHjbNoObserver,
        ControllerId::NmpcHjbNoFeedforward,
        ControllerId::NmpcHjbLinear,
        ControllerId::NmpcQpHjb,
        ControllerId::NmpcHjbStiff,
    ];

    /// The closed-loop controllers of `rig`, in the order of the comparison tables.
    pub fn for_rig(rig: RigName) -> &'static [ControllerId] {
        use ControllerId as C;
        match rig {
            RigName::CarbonellPma => &[
                C::Backstepping,
                C::BacksteppingHighGain,
                C::SlidingMode,
                C::SlidingModeSat,
                C::GainScheduling,
            ],
            RigName::IkerlanArm => &[
                C::Pi,
                C::Hinf,
                C::EnhancedPid,
                C::SlidingModeObserver,
                C::PressureLoops,
            ],
            RigName::HighSpeedAxis => &[
                C::AdaptiveBacksteppingAspi,
                C::BacksteppingAspi,
                C::Backstepping,
                C::AdaptiveBacksteppingForce,
            ],
            RigName::LinearAxis => &[
                C::NmpcHjb,
                C::NmpcHjbNoObserver,
                C::NmpcHjbNoFeedforward,
                C::NmpcHjbLinear,
                C::NmpcQpHjb,
                C::NmpcHjbStiff,
            ],
        }
    }

    /// Whether the controller runs on `rig`.
    pub fn runs_on(self, rig: RigName) -> bool {
        ControllerId::for_rig(rig).contains(&self)
    }

    /// The name on the command line.
    pub fn as_str(self) -> &'static str {
        use ControllerId as C;
        match self {
            C::Backstepping => "backstepping",
            C::BacksteppingHighGain => "backstepping-high-gain",
            C::SlidingMode => "sliding-mode",
            C::SlidingModeSat => "sliding-mode-sat",
            C::GainScheduling => "gain-scheduling",
            C::Pi => "pi",
            C::Hinf => "hinf",
            C::EnhancedPid => "enhanced-pid",
            C::SlidingModeObserver => "sliding-mode-observer",
            C::PressureLoops => "pressure-loops",
            C::AdaptiveBacksteppingAspi => "adaptive-backstepping-aspi",
            C::BacksteppingAspi => "backstepping-aspi",
            C::AdaptiveBacksteppingForce => "adaptive-backstepping-force",
            C::NmpcHjb => CASCADE_NAMES[0],
            C::NmpcHjbNoObserver => CASCADE_NAMES[1],
            C::NmpcHjbNoFeedforward => CASCADE_NAMES[2],
            C::NmpcHjbLinear => CASCADE_NAMES[3],
            C::NmpcQpHjb => CASCADE_NAMES[4],
            C::NmpcHjbStiff => CASCADE_NAMES[5],
        }
    }

    /// The names a scenario run on `rig` accepts, as listed in an unknown-name error:
    /// `feedforward` (open loop), then the rig's controllers.
    pub fn valid_on(rig: RigName) -> String {
        std::iter::once("feedforward")
            .chain(ControllerId::for_rig(rig).iter().map(|c| c.as_str()))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The controller `name` on `rig`: an unknown name, or one of another rig, is
    /// `Error::UnknownName` listing [`ControllerId::valid_on`] `rig`.
    pub fn parse_on(name: &str, rig: RigName) -> Result<ControllerId, Error> {
        name.parse::<ControllerId>()
            .ok()
            .filter(|c| c.runs_on(rig))
            .ok_or_else(|| Error::UnknownName {
                what: "controller",
                name: name.into(),
                valid: ControllerId::valid_on(rig),
            })
    }
}

impl fmt::Display for ControllerId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for ControllerId {
    type Err = Error;
    /// A command-line name; an unknown one is `Error::UnknownName` listing every name.
    fn from_str(s: &str) -> Result<ControllerId, Error> {
        ControllerId::ALL
            .into_iter()
            .find(|c| c.as_str() == s)
            .ok_or_else(|| Error::UnknownName {
                what: "controller",
                name: s.into(),
                valid: ControllerId::ALL.map(ControllerId::as_str).join(", "),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_every_controller_runs_on_some_rig() {
        for c in ControllerId::ALL {
            assert_eq!(c.as_str().parse::<ControllerId>().unwrap(), c);
            assert_eq!(c.to_string(), c.as_str());
            assert!(RigName::ALL.iter().any(|r| c.runs_on(*r)), "{c}");
        }
        let names: Vec<&str> = ControllerId::for_rig(RigName::LinearAxis)
            .iter()
            .map(|c| c.as_str())
            .collect();
        assert_eq!(names, CASCADE_NAMES);
        let e = "pid".parse::<ControllerId>().unwrap_err().to_string();
        assert!(e.contains("pid") && e.contains("nmpc-qp-hjb"), "{e}");
    }

    #[test]
    fn a_controller_of_another_rig_is_unknown_on_this_one_with_the_rigs_names() {
        let e = ControllerId::parse_on("pi", RigName::CarbonellPma).unwrap_err();
        let Error::UnknownName { valid, .. } = &e else {
            panic!("{e}")
        };
        assert_eq!(
            valid,
            "feedforward, backstepping, backstepping-high-gain, sliding-mode, \
             sliding-mode-sat, gain-scheduling"
        );
        assert_eq!(
            ControllerId::parse_on("backstepping", RigName::HighSpeedAxis).unwrap(),
            ControllerId::Backstepping
        );
    }
}
