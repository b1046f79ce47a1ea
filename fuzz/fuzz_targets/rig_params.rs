//! The rig parameter loader (`pamkit sim --rig-file`): the first byte picks the rig, the rest
//! is the JSON text. Parsing and validation (which builds the simulator) must not panic; an
//! accepted file must simulate a few samples without panicking.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pamkit::plant::simulate::SimOptions;
use pamkit::plant::{RigName, RigParams};
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Some((&pick, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    let name = RigName::ALL[usize::from(pick) % RigName::ALL.len()];
    let Ok(params) = RigParams::from_json(name, text, Path::new("fuzz.json")) else {
        return;
    };
    let mut sim = params.simulator().expect("validated parameters build");
    let options = SimOptions {
        duration_s: 0.005,
        ..SimOptions::default()
    };
    let nominal = sim.excitation().nominal;
    // A run may end in `Error::Diverged`; it must not panic.
    let _ = sim.run(
        &mut |_, u| u.copy_from_slice(&nominal),
        &options,
        &mut |_, _| {},
    );
});
