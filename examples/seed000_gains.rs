//! Seed 000's comparison as the gains change: the backstepping error shrinking as `k1`, `k2`
//! grow (Theorem 1), and the gain-scheduled LQR's error against its input weight (the seed
//! gives no weights), on `seed000` and `seed000-slow`.
//!
//! `cargo run --release --example seed000_gains`

use pamkit::cascade::closed_loop::{run_closed_loop, Controller};
use pamkit::cascade::compare::metrics_of;
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::control::backstepping::{Backstepping, BacksteppingGains};
use pamkit::control::gain_scheduled_lqr::{GainScheduleSettings, GainScheduledLqr};
use pamkit::control::pma_bounds::PmaBounds;
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::{RigName, RigParams};

fn run(params: &RigParams, name: ScenarioName, controller: &mut dyn Controller) -> String {
    let scenario = Scenario::builtin(name);
    let options = SimOptions {
        duration_s: scenario.duration_s,
        sample_time_s: 1e-3,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: 1,
        },
    };
    match run_closed_loop(params, &scenario, controller, &options, &mut |_, _| {}) {
        Ok(r) => {
            let m = metrics_of(&r, &scenario);
            format!(
                "max {:.4} mm, rms {:.4} mm",
                m.tracking_max_abs * 1e3,
                m.tracking_rms * 1e3
            )
        }
        Err(e) => format!("{e}"),
    }
}

fn main() -> Result<(), pamkit::Error> {
    let params = RigParams::default_for(RigName::CarbonellPma);
    let RigParams::CarbonellPma(p) = &params else {
        unreachable!("the carbonell-pma defaults")
    };
    let model = PmaBounds::of(p);
    for (k1, k2, gamma) in [(10.0, 200.0, 2e4), (20.0, 400.0, 2e4), (40.0, 800.0, 2e4)] {
        let gains = BacksteppingGains { k1, k2, gamma };
        let mut c = Backstepping::new("backstepping", gains, model.clone())?;
        println!(
            "backstepping k1 {k1} k2 {k2} gamma {gamma}: ultimate bound of V {:.3e}",
            c.ultimate_bound()
        );
        for name in [ScenarioName::Seed000, ScenarioName::Seed000Slow] {
            println!("  {}: {}", name.as_str(), run(&params, name, &mut c));
        }
    }
    for input_scale_n in [100.0, 35.0, 18.0] {
        let settings = GainScheduleSettings {
            input_scale_n,
            ..GainScheduleSettings::default()
        };
        let mut c = GainScheduledLqr::new(&settings, &model)?;
        println!(
            "gain-scheduling, input scale {input_scale_n} N: position gain at 40 mm {:.0} N/m",
            c.scheduled(0.04).1[0]
        );
        for name in [ScenarioName::Seed000, ScenarioName::Seed000Slow] {
            println!("  {}: {}", name.as_str(), run(&params, name, &mut c));
        }
    }
    Ok(())
}
