//! Helpers shared by the library's integration tests: allocation counting, the arm's runs,
//! the seed 001 schedule, a tune request.
// Each test binary compiles this module and uses a subset of it.
#![allow(dead_code)]

pub mod alloc;
pub mod arm_run;
pub mod schedule;
pub mod tune_request;
