//! Online lookups of a scheduled table allocate nothing: a counting global allocator watches
//! many `control` and `value` calls (inside, on and outside the grid) after synthesis.

use nalgebra::dmatrix;
use pamkit_hjb::{GridAxis, PolySystem, ScheduledTable};
use pamkit_poly::Poly;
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
fn lookups_allocate_nothing() {
    // Two states, two inputs, scheduled on (s0, s1).
    let problem = |s0: f64, s1: f64| {
        let v = |k| Poly::variable(4, k);
        let f0 = &(&v(1) + &(&v(0) * &v(1)).scale(s0)) + &v(2);
        let f1 = &(&v(0).scale(-1.0 - s1) + &(&v(0) * &v(0))) + &v(3);
        PolySystem::new(
            2,
            vec![f0, f1],
            dmatrix![1.0, 0.0; 0.0, 2.0],
            dmatrix![1.0, 0.0; 0.0, 1.0],
            None,
            None,
        )
    };
    let axes = [
        GridAxis {
            name: "s0".into(),
            min: 0.0,
            max: 1.0,
            points: 4,
        },
        GridAxis {
            name: "s1".into(),
            min: -1.0,
            max: 1.0,
            points: 3,
        },
    ];
    let table = ScheduledTable::synthesise(axes, 3, problem, &|| {}).unwrap();
    let mut u = [0.0; 2];
    let mut acc = 0.0;
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for k in 0..2000 {
        let s = k as f64 / 1000.0 - 0.5;
        let x = [0.1 * s, -0.2 * s];
        table.control(s, 2.0 * s, &x, &mut u);
        acc += u[0] + u[1] + table.value(s, -s, &x);
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert!(acc.is_finite());
    assert_eq!(after - before, 0, "lookups allocated");
}
