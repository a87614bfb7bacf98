//! `repro`: a deterministic reproduction of Liu, Wei & Liu, "A Two-Stage Target Search and
//! Tracking Method for UAV Based on Deep Reinforcement Learning", Drones 2024, 8, 544.
//! See ARCHITECTURE.md for the code map: each folder is one part, and `layers` checks the
//! import rules between them.

pub mod experiment;
#[cfg(test)]
mod layers;
pub mod make;
pub mod outcomes;
pub mod progress;
pub mod provenance;
pub mod report;
pub mod stats;
pub mod store;

// The crates below this one, under the paths the rest of the code names them by.
pub use repro_io as io;
pub use repro_learn::{eval, learn, policy};
pub use repro_sim::{env, rng};
