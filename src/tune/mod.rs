//! `pamkit tune`: every closed-loop controller tuned by one optimiser on one cost, so that a
//! comparison of controllers is on equal terms by construction.
//!
//! - What is free: each controller's declared tunables (`crate::control::tunable`,
//!   `crate::cascade::tunables`), defaults as built untuned.
//! - The cost: `J = tracking + w * input HF RMS` inside hard limits ([`objective`]), of the
//!   figures `pamkit compare` reports ([`figures`]), over one or several plants.
//! - The optimiser: argmin's particle swarm, candidates in parallel, deterministic for a
//!   seed whatever the thread count, the best so far kept on a stop ([`search`]).
//! - The result: the tuned file `--tuned FILE` reads ([`outcome`]).

pub mod figures;
pub mod objective;
pub mod outcome;
pub mod search;
