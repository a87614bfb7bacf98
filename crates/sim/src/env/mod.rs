//! The paper's 2-D search-and-rescue world (§2.2, §4, §5; SPEC §1–§3).
//!
//! ## World
//! A square arena `[0, 800]²` m with walls, static disc obstacles of radius 50 m, a UAV that is a
//! point mass of 10 kg under thrust control, and a target that moves at 30 m/s and reflects
//! elastically off walls and discs. The UAV senses within 200 m and collides when it comes closer
//! than 10 m to a wall or an obstacle surface.
//!
//! ## Action
//! `[F_x, F_y]` in newtons, each clipped to `[−400, 400]` (a learner's tanh output × 400).
//!
//! ## Observation ([`Observation`])
//! | task | state | length |
//! |---|---|---|
//! | search | `[p_UAV, v_UAV, d_obs]` | 6 |
//! | tracking (full perception), single_stage, whole_period | `[p_UAV, v_UAV, d_target, v_target, d_obs]` | 10 |
//!
//! Encodings and sentinels in [`obs`]; whole_period exposes both states and the sensed flag.
//!
//! ## Reward
//! - search (Eq. 15–16): `−0.1 + 0.001·(m² newly covered) + 300 at ≥ 95 % covered − 200 on collision`
//! - tracking (Eq. 17–18): `5/(d + 0.5) − 200 on collision`
//! - single_stage (Eq. 20): `5/(d + 0.5) + 100 on first detection − 200 on collision`
//! - whole_period: 0 (evaluation only)
//!
//! ## Start state
//! Random (SPEC §1 "spawning", [`Env::reset_random`]) or fixed ([`Start`], from a scenario file).
//!
//! ## Episode end
//! - termination: collision; in search also coverage ≥ 95 %.
//! - truncation: the step limit (500 for search and tracking, 1000 otherwise); a learner
//!   bootstraps through it.
//!
//! ## Departures from SPEC's world ([`WorldOverlay`])
//! The settings a manifest's `world:` or a world flag may change, each declared once in the
//! overlay's `world_settings!` (whence `WorldOverlay::SETTINGS`; the binary builds its flags
//! from them).
//!
//! This module knows nothing of tensors or files and parses no command line; its randomness
//! comes only from the generator handed to [`Env::reset_random`].

pub mod config;
pub mod coverage;
pub mod geometry;
pub mod obs;
pub mod overlay;
pub mod task;
pub mod vec;
pub mod world;

pub use config::{EnvConfig, ObstacleReading};
pub use geometry::Vec2;
pub use obs::Observation;
pub use overlay::{SettingValue, WorldOverlay};
pub use task::{Env, SpawnError, Start, StepOutcome, Task};
pub use vec::{EpisodeStarts, StepContext, VecEnv};
pub use world::{Body, World};
