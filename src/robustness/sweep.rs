//! Running the samples: each a complete closed loop, the controller a copy of one design on
//! the nominal parameters ([`ControllerDesign`], made once per sweep: on the linear axis the
//! inner tables are not synthesised again per sample) and [`run_closed_loop_streamed`] on the
//! sample's plant, in parallel on the current rayon pool. A sample whose parameters are
//! invalid, whose run errs, stops early (a divergence) or panics is a failure with its reason;
//! the sweep goes on.

use crate::cascade::closed_loop::{run_closed_loop_streamed, ClosedLoopRun};
use crate::cascade::controller_design::ControllerDesign;
use crate::cascade::scenario::Scenario;
use crate::error::Error;
use crate::plant::simulate::SimOptions;
use crate::robustness::figures::figures;
use crate::robustness::plan::SweepPlan;
use crate::robustness::report::SampleRow;
use rayon::prelude::*;

/// The closed loop of a sweep: scenario, controller, simulation options.
#[derive(Clone, Debug)]
pub struct SweepLoop<'a> {
    /// The scenario.
    pub scenario: &'a Scenario,
    /// The controller, designed once on the plan's nominal model (`SweepPlan::nominal`) with
    /// its tuned values (`crate::cascade::controller_design`): every sample runs a copy of it.
    pub design: &'a ControllerDesign,
    /// The simulation options.
    pub options: &'a SimOptions,
    /// The cascade's outer sample time, if not its default.
    pub outer_sample_time_s: Option<f64>,
}

impl SweepLoop<'_> {
    /// Runs sample `index` of `plan` to its end: its row, and the run when it finished.
    pub fn run(&self, plan: &SweepPlan, index: u64) -> (SampleRow, Option<ClosedLoopRun>) {
        let draw = plan.draw(index);
        let mut row = SampleRow {
            index,
            parameters: draw.values,
            figures: Default::default(),
            failure: None,
        };
        let outcome = draw.plant.and_then(|plant| {
            let caught =
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.closed_loop(&plant)));
            caught.unwrap_or_else(|panic| {
                let what = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "unknown".into());
                Err(Error::invalid("run", format!("panicked: {what}")))
            })
        });
        match outcome {
            Ok(run) => {
                row.figures = figures(&run.summary);
                match row.figures.iter().find(|(_, v)| !v.is_finite()) {
                    Some((name, v)) => row.failure = Some(format!("figure {name} is {v}")),
                    None => return (row, Some(run)),
                }
                row.figures.clear();
            }
            Err(e) => row.failure = Some(e.to_string()),
        }
        (row, None)
    }

    fn closed_loop(&self, plant: &crate::plant::RigParams) -> Result<ClosedLoopRun, Error> {
        // The controller is the design's on the nominal model; the plant is the sample's.
        let mut c = self.design.build_for_scenario(
            self.scenario,
            self.options,
            self.outer_sample_time_s,
        )?;
        let (run, stopped) = run_closed_loop_streamed(
            plant,
            self.scenario,
            c.as_mut(),
            self.options,
            None,
            &mut |_, _| {},
        )?
        .completed()?;
        match stopped {
            Some(e) => Err(e),
            None => Ok(run),
        }
    }

    /// Runs the samples `indices` of `plan` in parallel, calling `done()` after each; rows
    /// in index order.
    pub fn run_all(
        &self,
        plan: &SweepPlan,
        indices: &[u64],
        done: &(dyn Fn() + Sync),
    ) -> Vec<SampleRow> {
        let mut rows: Vec<SampleRow> = indices
            .par_iter()
            .map(|&i| {
                let (row, _) = self.run(plan, i);
                done();
                row
            })
            .collect();
        rows.sort_by_key(|r| r.index);
        rows
    }
}
