//! A user's own rig under a built-in controller: a single pneumatic muscle lifting a mass,
//! written by the user as an engine [`Rig`] adapter (its own state, physics, integration and
//! log columns), run under seed 000's backstepping controller (`backstepping`, built for the
//! default `carbonell-pma` model) along the built-in `seed000` scenario's sine, with the same
//! summary and effort as a built-in rig's run.
//!
//! The user's muscle is simpler than pamkit's seed 000 rig: the published quadratic spring
//! `K(x) = a_0 + a_1 x + a_2 x^2` (Serres et al. 2009, as fitted for seed 000) and one viscous
//! damper `b` for both directions of motion (no inflation/deflation modes), with the force `u`
//! as the input,
//!
//! ```text
//!   M x'' = u - K(x) x - b x'
//! ```
//!
//! integrated by semi-implicit Euler over [`SUBSTEPS`] substeps per sample. The controller
//! does not know this model: it compensates with its own, the mean of the seed's two damping
//! modes, and `b` differs from that mean by less than the half-difference of the modes that
//! its robust term is designed to absorb (seed 000 Theorem 1). The rig starts at rest at the
//! reference's start.
//!
//! `cargo run --release --example custom_rig`

use pamkit::cascade::controllers::ControllerId;
use pamkit::cascade::engine::Rig;
use pamkit::cascade::rig_run::{run_rig, RigReport, RigRun};
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::cascade::summary::RigColumns;
use pamkit::plant::carbonell::CarbonellParams;
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::RigParams;
use pamkit::Error;
use pamkit_flatness::{Jet, JET_LEN};

/// The moving mass, kg (seed 000's 10 lb).
pub const MASS_KG: f64 = 4.536;
/// The damper, N s/m: 2.0 N s/mm, between Serres et al.'s contraction (2.90) and relaxation
/// (1.57) values.
pub const DAMPING_N_S_PER_M: f64 = 2.0e3;
/// Integration substeps per sample.
pub const SUBSTEPS: u32 = 20;
/// The run's sample time, s.
pub const SAMPLE_TIME_S: f64 = 1e-3;

/// The user's single-muscle rig: contraction `x` (m) and its rate (m/s).
pub struct UserMuscle {
    /// The spring's `a_0, a_1, a_2` (N/m, N/m^2, N/m^3).
    spring: [f64; 3],
    x: f64,
    v: f64,
}

impl UserMuscle {
    /// The muscle with the spring `spring` at rest at contraction `x_m`.
    pub fn at_rest(spring: [f64; 3], x_m: f64) -> UserMuscle {
        UserMuscle {
            spring,
            x: x_m,
            v: 0.0,
        }
    }

    /// The spring force `K(x) x`, N.
    fn spring_force(&self) -> f64 {
        let [a0, a1, a2] = self.spring;
        (a0 + a1 * self.x + a2 * self.x * self.x) * self.x
    }
}

impl Rig for UserMuscle {
    fn columns(&self) -> Vec<String> {
        ["t_s", "x_m", "v_mps", "u_n", "x_ref_m", "e_x_m"]
            .map(String::from)
            .to_vec()
    }
    fn sizes(&self) -> (usize, usize) {
        // The controller measures (x, x') and writes the force.
        (2, 1)
    }
    fn measure(&self, m: &mut [f64]) {
        m.copy_from_slice(&[self.x, self.v]);
    }
    fn row(&self, t_s: f64, r: &[Jet], _measured: &[f64], u: &[f64], out: &mut [f64]) {
        let x_ref = r[0][0];
        out.copy_from_slice(&[t_s, self.x, self.v, u[0], x_ref, x_ref - self.x]);
    }
    fn advance(&mut self, t_s: f64, u: &[f64]) -> Result<(), Error> {
        let h = SAMPLE_TIME_S / f64::from(SUBSTEPS);
        for _ in 0..SUBSTEPS {
            let a = (u[0] - self.spring_force() - DAMPING_N_S_PER_M * self.v) / MASS_KG;
            self.v += h * a;
            self.x += h * self.v;
        }
        if self.x.is_finite() && self.v.is_finite() {
            Ok(())
        } else {
            Err(Error::Diverged {
                t_s: t_s + SAMPLE_TIME_S,
                detail: format!("user muscle x = {}, v = {}", self.x, self.v),
            })
        }
    }
}

/// Runs seed 000's backstepping on the user's muscle along `seed000` for `duration_s`.
pub fn run(duration_s: f64) -> Result<RigRun, Error> {
    let scenario = Scenario {
        duration_s,
        ..Scenario::builtin(ScenarioName::Seed000)
    };
    // The built-in controller, with the knowledge it has of the default single muscle.
    let seed000 = CarbonellParams::default();
    let params = RigParams::CarbonellPma(seed000.clone());
    let mut controller = ControllerId::Backstepping.build(&params, SAMPLE_TIME_S)?;
    let mut y = [[0.0; JET_LEN]; 1];
    scenario.reference.sample_si(0.0, &mut y);
    let mut rig = UserMuscle::at_rest(seed000.spring_inflation, y[0][0]);
    let options = SimOptions {
        duration_s,
        sample_time_s: SAMPLE_TIME_S,
        // The user's rig integrates itself; the engine only reads the clock from here.
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: 1,
        },
    };
    let report = RigReport {
        columns: RigColumns {
            rig: "user-muscle",
            inputs: &[("u_n", None)],
        },
        error_column: "e_x_m",
    };
    run_rig(
        &mut rig,
        controller.as_mut(),
        &scenario,
        &options,
        report,
        &mut |_, _| {},
    )?
    .completed()
}

fn main() -> Result<(), Error> {
    let run = run(Scenario::builtin(ScenarioName::Seed000).duration_s)?;
    let text = serde_json::to_string_pretty(&run.summary).expect("the summary serialises");
    println!("{text}");
    Ok(())
}
