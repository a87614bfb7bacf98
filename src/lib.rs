//! `repro`: a deterministic reproduction of Liu, Wei & Liu, "A Two-Stage Target Search and
//! Tracking Method for UAV Based on Deep Reinforcement Learning", Drones 2024, 8, 544.
//! See ARCHITECTURE.md for the code map.

pub mod adam;
pub mod agent;
#[cfg(test)]
mod dfdx_oracle;
pub mod env;
pub mod eval;
pub mod io;
#[cfg(test)]
mod layers;
pub mod layout;
pub mod lock;
pub mod manifest;
pub mod nn;
pub mod policy;
pub mod provenance;
pub mod replay;
pub mod report;
pub mod rng;
pub mod rollout;
pub mod runner;
pub mod scenario;
pub mod scripted;
pub mod stats;
pub mod store;
pub mod train;
pub mod weights;
