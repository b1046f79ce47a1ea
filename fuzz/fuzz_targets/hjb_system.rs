//! The polynomial-system loader of `pamkit synth hjb --system`: parse, check against n and m
//! (Q PSD, R PD, shapes), and for small accepted systems synthesise a degree-2 law; nothing may
//! panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pamkit_hjb::{synthesise, SystemFile};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(file) = SystemFile::from_json(text) else {
        return;
    };
    let Ok(system) = file.into_system() else {
        return;
    };
    if system.nstates() <= 3 && system.ninputs() <= 2 {
        let _ = synthesise(&system, 2);
    }
});
