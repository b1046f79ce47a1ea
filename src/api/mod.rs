//! Library entry points of the workflows that the command line, the Python package
//! (`python/`) and other embedders share: a scenario run with its checks ([`scenario_run`]) and
//! a fit of in-memory columns ([`fit_columns`]). The command line reads files and prints; these
//! functions take values and return values, with the same checks and the same error messages.

pub mod fit_columns;
pub mod open_loop;
pub mod scenario_run;
