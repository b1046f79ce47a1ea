//! Library entry points of the workflows that the command line, the Python package
//! (`python/`) and other embedders share: a scenario run with its checks ([`scenario_run`]), a
//! comparison of a scenario's controllers ([`compare`]), a tune of a controller's declared
//! tunables ([`tune`]), a fit of in-memory columns ([`fit_columns`]) and settings that name
//! only what they change ([`partial_settings`]). The
//! command line reads files and prints; these functions take values and return values, with
//! the same checks and the same error messages.

pub mod compare;
pub mod fit_columns;
pub mod open_loop;
pub mod partial_settings;
pub mod scenario_run;
pub mod tune;
