//! Seed derivation: every random draw of the project comes from a ChaCha stream named by
//! (run seed, purpose label).
//!
//! The key of a stream is `sha256(seed as little-endian u64 || purpose)`, so two purposes never
//! share draws and changing how one purpose is used cannot shift another. Within a purpose,
//! ChaCha's 64-bit stream id separates independent sequences (one per episode, say), so that an
//! episode's draws depend only on (seed, purpose, episode) and not on what ran before it.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sha2::{Digest, Sha256};

/// The generator used everywhere. ChaCha with 8 rounds: a reproducible, portable stream that is
/// cheap enough for per-step draws in the simulator.
pub type Rng = ChaCha8Rng;

/// Purpose labels. A new use of randomness gets a new label; existing labels never change
/// meaning, or committed results would change.
pub mod purpose {
    /// Episode starts: obstacle centres, UAV and target positions and velocities.
    pub const ENV_RESET: &str = "env.reset";
    /// The `random` policy's uniform thrusts.
    pub const POLICY_RANDOM: &str = "policy.random";
    /// Network initialization: stream 0 the actor, stream 1 + i critic i.
    pub const INIT: &str = "agent.init";
    /// Training episode starts (kept apart from evaluation's `env.reset`, so that a training
    /// seed equal to the evaluation seed never trains on the evaluation episodes).
    pub const TRAIN_RESET: &str = "train.env.reset";
    /// Warm-up actions and Gaussian exploration noise.
    pub const EXPLORE: &str = "train.explore";
    /// Replay sampling.
    pub const REPLAY: &str = "train.replay";
    /// TD3's target-policy smoothing noise.
    pub const TARGET_NOISE: &str = "train.target_noise";
    /// The report's bootstrap resamples over seeds.
    pub const REPORT_BOOTSTRAP: &str = "report.bootstrap";
    /// The report's random relabellings, where a permutation test has too many to enumerate.
    pub const REPORT_PERMUTATION: &str = "report.permutation";
}

/// The 32-byte ChaCha key of (seed, purpose).
pub fn key(seed: u64, purpose: &str) -> [u8; 32] {
    let mut hasher = Sha256::new();
    hasher.update(seed.to_le_bytes());
    hasher.update(purpose.as_bytes());
    hasher.finalize().into()
}

/// A family of independent streams under one (seed, purpose): stream `i` is the `i`-th member.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Streams {
    key: [u8; 32],
}

impl Streams {
    pub fn new(seed: u64, purpose: &str) -> Self {
        Self {
            key: key(seed, purpose),
        }
    }

    /// The generator of member `index`, positioned at its first draw.
    pub fn get(&self, index: u64) -> Rng {
        let mut rng = Rng::from_seed(self.key);
        rng.set_stream(index);
        rng
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngCore;

    #[test]
    fn purposes_and_members_are_independent() {
        let a = Streams::new(7, "a").get(0).next_u64();
        assert_eq!(a, Streams::new(7, "a").get(0).next_u64());
        assert_ne!(a, Streams::new(7, "b").get(0).next_u64());
        assert_ne!(a, Streams::new(8, "a").get(0).next_u64());
        assert_ne!(a, Streams::new(7, "a").get(1).next_u64());
    }
}
