//! The C ABI's per-sample entries allocate nothing: `pamkit_controller_step`,
//! `pamkit_plant_measure`, `pamkit_plant_step`, `pamkit_controller_reference`, through the
//! rest and the first move of seed001 (outer solves every 5th sample).

#[path = "../../tests/common/alloc.rs"]
mod alloc;

use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::export::ControllerFile;
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::RigParams;
use pamkit_ffi::controller::*;
use pamkit_ffi::plant::*;
use pamkit_ffi::PamkitStatus;
use std::ffi::CString;

#[global_allocator]
static GLOBAL: alloc::Counting = alloc::Counting;

#[test]
fn controller_and_plant_steps_allocate_nothing() {
    let RigParams::LinearAxis(p) = RigParams::default_for(pamkit::plant::RigName::LinearAxis)
    else {
        unreachable!()
    };
    let options = SimOptions {
        duration_s: 4.0,
        sample_time_s: 1e-3,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: 1,
        },
    };
    let scenario = Scenario::builtin(ScenarioName::Seed001);
    let text = ControllerFile::export(&p, &scenario, "nmpc-hjb", &options)
        .unwrap()
        .to_json()
        .unwrap();
    let json = CString::new(text).unwrap();
    let mut err = [0 as std::ffi::c_char; 256];
    let (mut m, mut u, mut r) = ([0.0; 4], [0.0; 2], [0.0; 2]);
    unsafe {
        let ctrl = pamkit_controller_new(json.as_ptr(), err.as_mut_ptr(), err.len());
        let plant = pamkit_plant_new(json.as_ptr(), err.as_mut_ptr(), err.len());
        assert!(!ctrl.is_null() && !plant.is_null());
        let mut step = |k: u32| {
            let t = f64::from(k) * 1e-3;
            assert_eq!(
                pamkit_plant_measure(plant, m.as_mut_ptr(), 4),
                PamkitStatus::Ok
            );
            let s = pamkit_controller_step(ctrl, t, m.as_ptr(), 4, u.as_mut_ptr(), 2);
            assert!(s as i32 >= 0, "{s:?}");
            pamkit_controller_reference(ctrl, t, r.as_mut_ptr(), 2);
            assert_eq!(pamkit_plant_step(plant, u.as_ptr(), 2), PamkitStatus::Ok);
        };
        step(0);
        let before = alloc::allocations();
        for k in 1..4000 {
            step(k);
        }
        assert_eq!(
            alloc::allocations() - before,
            0,
            "allocations in 3999 steps"
        );
        pamkit_controller_free(ctrl);
        pamkit_plant_free(plant);
    }
}
