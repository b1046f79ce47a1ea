//! A controller designed once and shared by every plant it runs on: what `pamkit robustness`
//! and `pamkit tune --samples M` build before their runs, instead of repeating the design per
//! run.
//!
//! The design is what does not depend on the run: the rig model, the tuned values, and on the
//! linear axis the cascade's settings and its two inner HJB tables (seed 001 section 3.1,
//! 0.5-0.9 s of synthesis; `crate::control::inner_pressure_loops`). A run builds its
//! controller from the design ([`ControllerDesign::build_for_scenario`]): on the linear axis a
//! cascade around a copy of the tables (`LinearAxisCascade::with_inner_loops`, nothing
//! synthesised), on the other rigs the controller itself, whose design is closed-form and
//! takes microseconds.

use crate::cascade::cascade_settings::{cascade_settings, inner_loop_settings, CascadeSettings};
use crate::cascade::controller_id::ControllerId;
use crate::cascade::linear_axis_cascade::LinearAxisCascade;
use crate::cascade::scenario::Scenario;
use crate::cascade::tunables::cascade_knobs;
use crate::control::controller::Controller;
use crate::control::inner_pressure_loops::{InnerPressureLoops, DEFAULT_TABLE_GRID};
use crate::control::tunable::Tuning;
use crate::error::Error;
use crate::plant::simulate::SimOptions;
use crate::plant::{RigName, RigParams};

/// Sample time of the check build of a closed-form design, s: 1 ms, valid for every rig.
const CHECK_SAMPLE_TIME_S: f64 = 1e-3;

/// The linear axis's part of a design: the settings with the tuned values, and the tables.
#[derive(Clone, Debug)]
struct CascadeDesign {
    settings: CascadeSettings,
    inner: InnerPressureLoops,
}

/// A controller's design on a rig model (module docs).
#[derive(Clone, Debug)]
pub struct ControllerDesign {
    id: ControllerId,
    params: RigParams,
    tuning: Tuning,
    cascade: Option<CascadeDesign>,
}

impl ControllerDesign {
    /// Designs `id` on the rig model `params` with the tuned values `tuning` (empty: the
    /// defaults); a controller of another rig, or a tuned value it does not declare, is an
    /// error.
    pub fn new(
        id: ControllerId,
        params: &RigParams,
        tuning: &Tuning,
    ) -> Result<ControllerDesign, Error> {
        let cascade = match params {
            RigParams::LinearAxis(p) => {
                let settings = cascade_settings(id.as_str())
                    .filter(|_| id.runs_on(RigName::LinearAxis))
                    .ok_or_else(|| Error::UnknownName {
                        what: "controller",
                        name: id.as_str().into(),
                        valid: ControllerId::valid_on(RigName::LinearAxis),
                    })?;
                let settings = tuning.apply(id.as_str(), &cascade_knobs(&settings), settings)?;
                let inner = InnerPressureLoops::synthesise(
                    p,
                    &inner_loop_settings(&settings),
                    DEFAULT_TABLE_GRID,
                )?;
                Some(CascadeDesign { settings, inner })
            }
            _ => {
                // The closed-form designs are made per run; build one now so that a tuning it
                // refuses (an undeclared name, a value out of range) is an error here, once,
                // not a failure of every run. The sample time only has to be valid.
                id.build_tuned(params, CHECK_SAMPLE_TIME_S, tuning)?;
                None
            }
        };
        Ok(ControllerDesign {
            id,
            params: params.clone(),
            tuning: tuning.clone(),
            cascade,
        })
    }

    /// A controller of this design for a run along `scenario` with `options`
    /// (`outer_sample_time_s` overrides a cascade's 5 ms outer sample).
    pub fn build_for_scenario(
        &self,
        scenario: &Scenario,
        options: &SimOptions,
        outer_sample_time_s: Option<f64>,
    ) -> Result<Box<dyn Controller>, Error> {
        let (RigParams::LinearAxis(p), Some(design)) = (&self.params, &self.cascade) else {
            return self
                .id
                .build_tuned(&self.params, options.sample_time_s, &self.tuning);
        };
        let settings = CascadeSettings {
            outer_sample_time_s: outer_sample_time_s.unwrap_or(design.settings.outer_sample_time_s),
            ..design.settings.clone()
        };
        let mut cascade = LinearAxisCascade::with_inner_loops(
            self.id.as_str(),
            p,
            settings,
            &scenario.reference,
            options.sample_time_s,
            design.inner.clone(),
        )?;
        cascade.reserve(options.steps());
        Ok(Box::new(cascade))
    }
}
