//! The per-sample NMPC path allocates nothing: a counting global allocator watches a run of
//! solves (moving targets, active penalties, line-search backtracks, a NaN fallback) after
//! setup.

use nalgebra::SVector;
use pamkit::cascade::outer_loop::schedule_target;
use pamkit::cascade::setpoints::Schedule;
use pamkit::control::linear_axis_nmpc::{linear_axis_nmpc, outer_loop_settings, pressure_bounds};
use pamkit::plant::linear_axis::LinearAxisParams;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn solves_allocate_nothing() {
    let params = LinearAxisParams::default();
    let bounds = pressure_bounds(&params);
    let schedule = Schedule::seed001_experiment();
    for horizon in [15, 60] {
        let mut settings = outer_loop_settings(&params, horizon);
        settings.iterations = 3;
        settings.time_limit_s = Some(1.0);
        let mut nmpc = linear_axis_nmpc(&params, settings, 0.155, 4e5).unwrap();
        let mut x = SVector::from([0.155, 0.0]);
        let mut p = [4e5];
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        let mut statuses = 0u32;
        for k in 0..3000 {
            let t = k as f64 * 5e-3;
            // Every 500th sample is a bad measurement.
            let measured = if k % 500 == 250 {
                SVector::from([f64::NAN, 0.0])
            } else {
                x
            };
            let target = schedule_target(&nmpc, &schedule, t, &mut p, bounds);
            let (_, info) = nmpc.solve(&measured, &target).unwrap();
            statuses += u32::from(info.status.is_fallback());
            x = nmpc.predicted_states()[1];
            if !x.iter().all(|v| v.is_finite()) {
                x = SVector::from([schedule.at(t).x_m, 0.0]);
            }
        }
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(
            after - before,
            0,
            "M = {horizon}: {} allocations in 3000 solves",
            after - before
        );
        assert!(
            statuses >= 6,
            "the NaN samples must have gone through the fallback"
        );
    }
}
