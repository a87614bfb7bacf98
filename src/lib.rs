//! `repro`: a deterministic reproduction of Liu, Wei & Liu, "A Two-Stage Target Search and
//! Tracking Method for UAV Based on Deep Reinforcement Learning", Drones 2024, 8, 544.
//! This crate is the pipeline (`make`: what `repro run` trains, evaluates, derives and locks)
//! and, in `src/main.rs` and `src/cli/`, the binary. The parts below it are crates, named by
//! their own names (ARCHITECTURE.md): repro-sim, repro-io, repro-learn, repro-experiment,
//! repro-store, repro-outcomes and repro-report.

#[cfg(test)]
mod layers;
pub mod make;
