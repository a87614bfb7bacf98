//! `repro-sim`: the simulator of Liu, Wei & Liu, Drones 2024, 8, 544 (docs/SPEC.md §1–§3):
//! the world and its bodies, the search, tracking, single-stage and whole-period tasks, the
//! observation and the rewards (`env`), fixed starts read from files (`scenario`), and the ChaCha
//! streams, named by seed and purpose, that
//! every random draw of the project comes from (`rng`). It depends on nothing that trains,
//! stores or draws: the `repro` crate and the Python environment both build on it.

pub mod env;
pub mod rng;
pub mod scenario;
