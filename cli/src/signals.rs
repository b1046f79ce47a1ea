//! SIGTERM and SIGINT routed to the library's stop flag (`pamkit::interrupt`): a simulation
//! then ends after its current sample with its log complete, instead of the process dying.

use pamkit::error::Error;
use std::sync::Arc;
use std::sync::OnceLock;

/// Routes SIGTERM and SIGINT to the stop flag (once per process; later calls do nothing).
pub(crate) fn install() -> Result<(), Error> {
    static INSTALLED: OnceLock<()> = OnceLock::new();
    if INSTALLED.get().is_some() {
        return Ok(());
    }
    let flag = pamkit::interrupt::stop_flag();
    for signal in [signal_hook::consts::SIGTERM, signal_hook::consts::SIGINT] {
        signal_hook::flag::register(signal, Arc::clone(flag))
            .map_err(|e| Error::invalid("signal", format!("cannot install the handler: {e}")))?;
    }
    let _ = INSTALLED.set(());
    Ok(())
}
