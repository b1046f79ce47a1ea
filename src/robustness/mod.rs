//! Closed-loop Monte Carlo (`pamkit robustness`): how likely is a controller to meet its
//! targets on a rig whose model is known only to its fit's uncertainty?
//!
//! A sweep of `N` samples: sample `i` is a complete plant, the rig's parameters with
//!
//! - the muscle force characteristic `F(dl, p) = sum theta_k dl^a_k p^b_k` (seed 001 eq. 4 or
//!   seed 003 eq. 4) with its coefficients drawn from the fit's normal `theta ~ N(theta_hat,
//!   Sigma)`, `Sigma = sigma^2 (Phi^T Phi)^-1` the least-squares covariance of the fit report
//!   ([`mvn`], [`force_fit`]): `theta = theta_hat + L z` with `L L^T = Sigma`;
//! - each `--spread FIELD=PERCENT` drawn as `v0 (1 + PERCENT/100 z)` ([`spread`]),
//!
//! all from a generator seeded by `(seed, i)` alone ([`rng`]), so a sample is the same whatever
//! the thread count or the shard ([`report::Shard`]: `K/N` runs `i % N == K - 1`). The
//! controller keeps the nominal model (the fit's `theta_hat`); on a mismatch scenario
//! (`seed001-mismatch`) the scenario's own perturbations (hysteresis, force +10 %, friction,
//! spools, sensors) apply on top of the sampled plant, as they do on the rig file's.
//!
//! Each sample runs the loop of `pamkit sim --scenario S --controller C` ([`sweep`]) and keeps
//! its summary's figures ([`figures`]); the report ([`report`]) holds the rows, the failures
//! with reasons, per figure the mean, p50, p90, p99 and max, and the fraction of samples
//! meeting each of the scenario's targets ([`targets`]).

pub mod figures;
pub mod force_fit;
pub mod mvn;
pub mod plan;
pub mod report;
pub mod rng;
pub mod spread;
pub mod sweep;
pub mod targets;
