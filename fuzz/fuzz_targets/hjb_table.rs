//! The scheduled-table loaders (`pamkit_hjb::ScheduledTable` and the linear axis's
//! `PressureLoopTable` read by the cascade): parse and validate, then look the law up inside,
//! on and outside the grid; nothing may panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pamkit::control::pressure_loop::PressureLoopTable;
use pamkit_hjb::ScheduledTable;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = PressureLoopTable::from_json(text);
    let Ok(table) = ScheduledTable::from_json(text) else {
        return;
    };
    if table.nstates > 64 || table.ninputs > 64 {
        return;
    }
    let x = vec![0.3; table.nstates];
    let mut u = vec![0.0; table.ninputs];
    for (s0, s1) in [(0.0, 0.0), (1e9, -1e9), (f64::NAN, 0.5)] {
        table.control(s0, s1, &x, &mut u);
        let _ = table.value(s0, s1, &x);
    }
});
