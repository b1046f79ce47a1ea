//! A graceful stop: a front end routes SIGTERM and SIGINT (or its own stop request) to the
//! stop flag ([`stop_flag`]; the command line does it with signal-hook), and the simulation
//! loops read it between samples ([`requested`]); they then end with
//! [`crate::error::Error::Interrupted`], and the caller keeps the log up to the last sample.
//! The library installs no signal handler itself: that is the embedding program's choice.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

static STOP: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// The process-wide stop flag: set it (from a signal handler, another thread or
/// [`request_stop`]) and every running simulation ends after its current sample.
pub fn stop_flag() -> &'static Arc<AtomicBool> {
    STOP.get_or_init(|| Arc::new(AtomicBool::new(false)))
}

/// Asks every running simulation to stop after its current sample.
pub fn request_stop() {
    stop_flag().store(true, Ordering::Relaxed);
}

/// Whether a stop was requested (never, unless the flag was set).
#[inline]
pub fn requested() -> bool {
    STOP.get().is_some_and(|f| f.load(Ordering::Relaxed))
}
