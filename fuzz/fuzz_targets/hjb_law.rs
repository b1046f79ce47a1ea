//! The law loader of `pamkit eval` (output of `pamkit synth hjb`): parse and validate, then
//! evaluate at the origin and at a state of the right length; nothing may panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pamkit_hjb::Law;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(law) = Law::from_json(text) else {
        return;
    };
    let n = law.nstates().min(64);
    let x: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 - 0.2).collect();
    let mut u = vec![0.0; law.ninputs().min(64)];
    let _ = law.control(&x, &mut u);
    let _ = law.value_at(&x);
    let _ = law.value_at(&[]);
});
