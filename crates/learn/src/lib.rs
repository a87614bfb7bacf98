//! `repro-learn`: learning (`learn`: the networks on `gemm`, bit for bit as dfdx computes them,
//! the replay, DDPG / TD3 / DDPG-3C as one configurable update, the training loop and its
//! checkpoints), policies (`policy`: trained actors, scripted controllers, the two-stage switch)
//! and evaluation (`eval`: a policy over seeded episodes on many worlds at once, SPEC §5's
//! metrics, rollouts), over the simulator crate. It knows no manifest, store or report.

pub mod eval;
pub mod learn;
pub mod policy;

// The crates below, under the paths this crate's code names them by.
pub use repro_io as io;
pub use repro_sim::{env, rng};
