//! Seed 002's internal-pressure-loop controller (section IV.D, eq. 12) on the nonlinear
//! two-valve arm, in the three displacement zones of Fig. 6-8.

use pamkit::cascade::closed_loop::run_closed_loop;
use pamkit::cascade::compare::metrics_of;
use pamkit::cascade::controllers::controller_for;
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::{RigName, RigParams};

#[test]
fn pressure_loops_follow_the_ramps_in_every_zone_at_the_co_contraction_pressure() {
    let params = RigParams::default_for(RigName::IkerlanArm);
    for name in [
        ScenarioName::Seed002Ramp10Upper,
        ScenarioName::Seed002Ramp10Middle,
        ScenarioName::Seed002Ramp10Lower,
    ] {
        let scenario = Scenario::builtin(name);
        // RK4 with the rig's own substeps for its fastest pressure mode.
        let substeps = params.simulator().unwrap().default_substeps(2e-3);
        assert!(substeps > 1);
        let options = SimOptions {
            duration_s: scenario.duration_s,
            sample_time_s: 2e-3,
            integrator: Integrator::Fixed {
                method: FixedMethod::Rk4,
                substeps,
            },
        };
        let mut c = controller_for("pressure-loops", &params, 2e-3).unwrap();
        let run =
            run_closed_loop(&params, &scenario, c.as_mut(), &options, &mut |_, _| {}).unwrap();
        let m = metrics_of(&run, &scenario);
        assert!(m.steady_state_abs.to_degrees() < 0.05, "{name:?}: {m:?}");
        assert!(m.overshoot_percent.unwrap() < 5.0, "{name:?}: {m:?}");
        assert!(m.settling_time_s.unwrap().unwrap() < 1.5, "{name:?}: {m:?}");
        // Eq. 12: the references are P0 +- dP, so at rest the mean gauge pressure is P0 = 3
        // bar and the two pressures differ by twice the position loop's dP.
        let last = run.log.row(run.log.rows() - 1);
        let (p1, p2) = (last[3] - 1.0, last[4] - 1.0);
        assert!((0.5 * (p1 + p2) - 3.0).abs() < 0.02, "{name:?}: {p1} {p2}");
        assert!(
            (p1 - p2).abs() > 0.05,
            "{name:?}: the zones need different pressures"
        );
    }
}
