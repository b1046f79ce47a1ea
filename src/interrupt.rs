//! A graceful stop: after [`install`], SIGTERM or SIGINT only raises a flag, which the
//! simulation loops read between samples ([`requested`]); they then end with
//! [`crate::error::Error::Interrupted`], and the caller keeps the log up to the last sample.

use crate::error::Error;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

static STOP: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// Routes SIGTERM and SIGINT to the stop flag (once per process; later calls do nothing).
pub fn install() -> Result<(), Error> {
    if STOP.get().is_some() {
        return Ok(());
    }
    let flag = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGTERM, signal_hook::consts::SIGINT] {
        signal_hook::flag::register(signal, Arc::clone(&flag))
            .map_err(|e| Error::invalid("signal", format!("cannot install the handler: {e}")))?;
    }
    let _ = STOP.set(flag);
    Ok(())
}

/// Whether a stop was requested (never, before [`install`]).
#[inline]
pub fn requested() -> bool {
    STOP.get().is_some_and(|f| f.load(Ordering::Relaxed))
}
