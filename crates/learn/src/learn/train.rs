//! The training loop of SPEC §4: warm-up with uniform random actions, then exploration around
//! μ(s) (per-step Gaussian noise, SPEC's, or an Ornstein–Uhlenbeck process restarted at every
//! episode, DDPG's own), one update per env step, the budget counted in env steps. It records one point
//! per finished episode and the mean target y per block of updates, and can stop at an episode
//! boundary and continue from a checkpoint exactly as if it had not stopped.
//!
//! Invariant: training does no IO of its own; callers save checkpoints and results.

use rand::Rng as _;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::env::{Env, EnvConfig, EpisodeStarts, Task};
use crate::learn::agent::{Agent, AgentConfig, Algorithm};
use crate::learn::nn::Kernel;
use crate::learn::replay::{Replay, Transition};
use crate::rng::{purpose, Rng, Streams};

mod checkpoint;
pub mod settings;
pub use checkpoint::checkpoint_steps;
pub use settings::Settings;

/// Updates averaged into one point of the target-Q curve.
pub const Q_BLOCK: u64 = 1000;

/// Everything that determines a training run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainSpec {
    pub task: Task,
    /// The algorithm `agent` was derived from (a label; `agent` is what runs).
    pub algorithm: Algorithm,
    pub agent: AgentConfig,
    pub env: EnvConfig,
    /// Episode step limit.
    pub max_steps: u32,
    /// Budget in env steps.
    pub steps: u64,
    /// Mini-batch size.
    pub batch: usize,
    /// Env steps of uniform random actions before learning starts.
    pub warmup: u64,
    /// σ of the exploration noise on the tanh scale (the Gaussian's, or the OU process's).
    pub exploration_sigma: f32,
    /// The exploration noise after the warm-up. Left out of a spec's YAML when Gaussian, so
    /// that runs made before the field existed keep their names.
    #[serde(default, skip_serializing_if = "Exploration::is_gaussian")]
    pub exploration: Exploration,
    /// θ of the Ornstein–Uhlenbeck noise, per step (DDPG's 0.15); read only under
    /// `exploration: ou`. Left out of a spec's YAML at 0.15.
    #[serde(
        default = "default_ou_theta",
        skip_serializing_if = "is_default_ou_theta"
    )]
    pub ou_theta: f32,
    /// The factor rewards are stored in the replay with, so the critics learn Q in scaled units
    /// (1: SPEC; a departure, docs/CHOICES.md). Episode returns and the logged target Q stay in
    /// the env's units. Left out of a spec's YAML at 1, so that runs made before the field
    /// existed keep their names.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub reward_scale: f32,
    pub replay_capacity: usize,
    pub seed: u64,
    /// The networks' matmul. Left out of a spec's YAML when portable, so that runs made before
    /// the field existed keep their names; a native run is another spec, so another name, and
    /// the two kernels' bytes never meet in one lock.
    #[serde(default, skip_serializing_if = "Kernel::is_portable")]
    pub kernel: Kernel,
}

/// The exploration noise added to μ(s) after the warm-up (SPEC §4; the paper states none).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Exploration {
    /// a = clip(μ(s) + σ·ε, −1, 1), ε ~ N(0, 1) afresh each step and axis (SPEC §4's).
    #[default]
    Gaussian,
    /// a = clip(μ(s) + x, −1, 1) with x ← x − θ·x + σ·ε each step and axis, x = 0 at every
    /// episode's start: Ornstein–Uhlenbeck noise as DDPG's paper (Lillicrap et al. 2016) uses it,
    /// θ 0.15, σ 0.2, Δt 1. Its stationary spread is σ/√(θ(2 − θ)), 0.38 at DDPG's values.
    Ou,
}

impl Exploration {
    /// Every exploration noise, in the order a flag's help lists them.
    pub const ALL: [Exploration; 2] = [Exploration::Gaussian, Exploration::Ou];

    /// The name a manifest, a flag and a spec's YAML use.
    pub fn name(self) -> &'static str {
        match self {
            Exploration::Gaussian => "gaussian",
            Exploration::Ou => "ou",
        }
    }

    /// Whether this is SPEC's noise (serde's `skip_serializing_if` takes a reference).
    pub fn is_gaussian(&self) -> bool {
        *self == Exploration::Gaussian
    }
}

fn default_ou_theta() -> f32 {
    defaults::OU_THETA
}

fn is_default_ou_theta(theta: &f32) -> bool {
    *theta == defaults::OU_THETA
}

/// SPEC §4's values where a spec, a manifest or `repro train` leaves a setting out: one place
/// for every default (the networks' sizes and the algorithms' constants are `Algorithm::config`).
pub mod defaults {
    /// Env steps of a run (the paper's budgets are 2.8–7 M; a profile sets its own).
    pub const STEPS: u64 = 1_000_000;
    /// Mini-batch (Table 2).
    pub const BATCH: usize = 1024;
    /// Env steps of uniform random actions before learning.
    pub const WARMUP: u64 = 10_000;
    /// σ of the Gaussian exploration noise on the tanh scale.
    pub const EXPLORATION_SIGMA: f32 = 0.1;
    /// θ of the Ornstein–Uhlenbeck exploration, per step (DDPG's paper).
    pub const OU_THETA: f32 = 0.15;
    /// Replay capacity, transitions.
    pub const REPLAY_CAPACITY: usize = 1_000_000;
    /// Episodes an actor is evaluated on after training.
    pub const EVAL_EPISODES: u64 = 1000;
    /// A checkpoint at the first episode start after every this many env steps.
    pub const CHECKPOINT_EVERY: u64 = 10_000;
}

impl TrainSpec {
    /// SPEC §4 defaults for `algorithm` on `task` with the given budget, batch and seed.
    pub fn new(task: Task, algorithm: Algorithm, steps: u64, batch: usize, seed: u64) -> Self {
        Self {
            task,
            algorithm,
            agent: algorithm.config(),
            env: EnvConfig::default(),
            max_steps: task.default_max_steps(),
            steps,
            batch,
            warmup: defaults::WARMUP,
            exploration_sigma: defaults::EXPLORATION_SIGMA,
            exploration: Exploration::Gaussian,
            ou_theta: defaults::OU_THETA,
            reward_scale: 1.0,
            replay_capacity: defaults::REPLAY_CAPACITY,
            seed,
            kernel: Kernel::Portable,
        }
    }
}

fn one() -> f32 {
    1.0
}

fn is_one(x: &f32) -> bool {
    *x == 1.0
}

/// The largest factor rewards may be stored in the replay with.
pub const MAX_REWARD_SCALE: f32 = 100.0;
/// The largest mini-batch a run may ask for.
pub const MAX_BATCH: usize = 65_536;
/// The most memory the replay buffer may take, bytes (the machines have 24 GiB).
pub const MAX_REPLAY_BYTES: usize = 8 << 30;

impl TrainSpec {
    /// Whether the spec describes a run that can be made and that updates its networks; the
    /// error names the field. `repro train` and manifests both call it, so they accept the same
    /// specs.
    pub fn validate(&self) -> Result<(), (String, String)> {
        let err = |f: &str, m: String| Err((f.to_string(), m));
        self.agent.validate().map_err(|(f, m)| (f.to_string(), m))?;
        self.env.validate().map_err(|(f, m)| (f.to_string(), m))?;
        if self.task == crate::env::Task::WholePeriod {
            return err(
                "task",
                "whole_period is evaluation only: train search, tracking or single_stage".into(),
            );
        }
        if self.steps == 0 {
            return err("steps", "must be positive".into());
        }
        if self.warmup >= self.steps {
            return err(
                "warmup",
                format!(
                    "{} warm-up steps leave none of the {} to learn in",
                    self.warmup, self.steps
                ),
            );
        }
        if self.batch == 0 || self.batch > MAX_BATCH {
            return err(
                "batch",
                format!("must be 1 to {MAX_BATCH}, got {}", self.batch),
            );
        }
        if self.replay_capacity == 0 {
            return err("replay_capacity", "must be positive".into());
        }
        let filled = self.replay_capacity.min(self.steps as usize);
        if self.batch as u64 > self.steps || self.batch > self.replay_capacity {
            return err(
                "batch",
                format!(
                    "a batch of {} never fits a replay of {filled} transitions: no update would run",
                    self.batch
                ),
            );
        }
        let row = 4 * (2 * self.task.obs_dim() + 5);
        if filled.saturating_mul(row) > MAX_REPLAY_BYTES {
            return err(
                "replay_capacity",
                format!(
                    "{filled} transitions take {} GiB; at most {} GiB",
                    filled.saturating_mul(row) >> 30,
                    MAX_REPLAY_BYTES >> 30
                ),
            );
        }
        let sigma = self.exploration_sigma;
        if !(sigma.is_finite() && sigma >= 0.0) {
            return err(
                "exploration_sigma",
                format!("must be a finite number >= 0, got {sigma}"),
            );
        }
        let theta = self.ou_theta;
        if !(theta.is_finite() && theta > 0.0 && theta <= 1.0) {
            return err(
                "ou_theta",
                format!("must be a number > 0 and at most 1 (per step), got {theta}"),
            );
        }
        let scale = self.reward_scale;
        if !(scale.is_finite() && scale > 0.0 && scale <= MAX_REWARD_SCALE) {
            return err(
                "reward_scale",
                format!("must be a number > 0 and at most {MAX_REWARD_SCALE}, got {scale}"),
            );
        }
        if self.max_steps == 0 {
            return err("max_steps", "must be positive".into());
        }
        Ok(())
    }
}

/// One finished training episode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodePoint {
    /// Env steps done when it ended.
    pub step: u64,
    #[serde(rename = "return")]
    pub episode_return: f64,
    pub length: u32,
    pub collided: bool,
    /// Covered fraction at the end.
    pub coverage: f64,
    /// UAV–target distance at the end, m.
    pub final_distance: f64,
}

/// The mean target y over a block of `Q_BLOCK` updates (the last block may be shorter).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QPoint {
    /// Env steps done when the block closed.
    pub step: u64,
    pub updates: u64,
    pub mean_y: f64,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Curves {
    pub episodes: Vec<EpisodePoint>,
    pub q: Vec<QPoint>,
}

pub struct Trainer {
    pub spec: TrainSpec,
    pub agent: Agent,
    pub curves: Curves,
    env: Env,
    starts: EpisodeStarts,
    replay: Replay,
    explore: Rng,
    sample: Rng,
    noise: Rng,
    /// The Ornstein–Uhlenbeck state per action axis (0 at every episode's start, so a
    /// checkpoint, taken at an episode's start, need not hold it).
    ou: [f32; 2],
    step: u64,
    episode: u64,
    episode_return: f64,
    obs: Vec<f32>,
    q_sum: f64,
    q_count: u64,
}

impl Trainer {
    pub fn new(spec: TrainSpec) -> Self {
        let obs_dim = spec.task.obs_dim();
        let mut env = Env::new(spec.task, spec.env, spec.max_steps);
        let starts = EpisodeStarts::training(spec.seed);
        starts.reset(&mut env, 0).expect("a valid world spawns");
        let obs = env.observe().for_task(spec.task).to_vec();
        Self {
            agent: Agent::new(spec.agent.clone(), obs_dim, spec.seed).on(spec.kernel),
            replay: Replay::new(
                spec.replay_capacity.min(spec.steps.max(1) as usize),
                obs_dim,
            ),
            explore: Streams::new(spec.seed, purpose::EXPLORE).get(0),
            sample: Streams::new(spec.seed, purpose::REPLAY).get(0),
            noise: Streams::new(spec.seed, purpose::TARGET_NOISE).get(0),
            curves: Curves::default(),
            ou: [0.0; 2],
            env,
            starts,
            step: 0,
            episode: 0,
            episode_return: 0.0,
            obs,
            q_sum: 0.0,
            q_count: 0,
            spec,
        }
    }

    /// Env steps done.
    pub fn steps(&self) -> u64 {
        self.step
    }

    pub fn done(&self) -> bool {
        self.step >= self.spec.steps
    }

    /// Whether the current episode has just started (a checkpoint may be taken).
    pub fn at_episode_start(&self) -> bool {
        self.env.steps() == 0
    }

    /// One env step and, once the warm-up is over, one update.
    pub fn step(&mut self) {
        let spec = &self.spec;
        // Warm-up: uniform in [−1, 1]²; then a = clip(μ(s) + noise, −1, 1).
        let action: [f32; 2] = if self.step < spec.warmup {
            [
                self.explore.gen_range(-1.0..=1.0),
                self.explore.gen_range(-1.0..=1.0),
            ]
        } else {
            let mu = self.agent.act(&self.obs);
            let (sigma, theta) = (spec.exploration_sigma, spec.ou_theta);
            let mut out = [0.0f32; 2];
            for (axis, a) in out.iter_mut().enumerate() {
                let eps: f32 = StandardNormal.sample(&mut self.explore);
                let noise = match spec.exploration {
                    // N(0, σ²) afresh.
                    Exploration::Gaussian => sigma * eps,
                    // x ← x − θ·x + σ·ε.
                    Exploration::Ou => {
                        let x = &mut self.ou[axis];
                        *x += -theta * *x + sigma * eps;
                        *x
                    }
                };
                *a = (mu[axis] + noise).clamp(-1.0, 1.0);
            }
            out
        };
        let out = self
            .env
            .step(crate::env::obs::thrust(action, spec.env.thrust_max));
        let next = self.env.observe().for_task(spec.task).to_vec();
        self.replay.push(Transition {
            obs: &self.obs,
            action,
            reward: (out.reward * f64::from(spec.reward_scale)) as f32,
            next_obs: &next,
            terminated: out.terminated,
            truncated: out.truncated,
        });
        self.episode_return += out.reward;
        self.step += 1;
        if self.step > spec.warmup && self.replay.len >= spec.batch {
            let batch = self.replay.sample(spec.batch, &mut self.sample);
            let stats = self.agent.update(&batch, &mut self.noise);
            // The target Q in the env's reward units (the critics learn it scaled).
            self.q_sum += f64::from(stats.y_mean) / f64::from(self.spec.reward_scale);
            self.q_count += 1;
            if self.q_count == Q_BLOCK {
                self.close_q_block();
            }
        }
        if out.done() {
            self.curves.episodes.push(EpisodePoint {
                step: self.step,
                episode_return: self.episode_return,
                length: self.env.steps(),
                collided: out.collided,
                coverage: out.coverage,
                final_distance: out.target_distance,
            });
            self.episode += 1;
            self.episode_return = 0.0;
            self.ou = [0.0; 2];
            self.starts
                .reset(&mut self.env, self.episode)
                .expect("a valid world spawns");
            self.obs = self.env.observe().for_task(self.spec.task).to_vec();
        } else {
            self.obs = next;
        }
        if self.done() && self.q_count > 0 {
            self.close_q_block();
        }
    }

    fn close_q_block(&mut self) {
        self.curves.q.push(QPoint {
            step: self.step,
            updates: self.agent.updates,
            mean_y: self.q_sum / self.q_count as f64,
        });
        self.q_sum = 0.0;
        self.q_count = 0;
    }

    /// Steps until the budget is spent, calling `between(self)` after every step.
    pub fn run(&mut self, mut between: impl FnMut(&Trainer)) {
        while !self.done() {
            self.step();
            between(self);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sha2::{Digest, Sha256};

    fn tiny(task: Task, algorithm: Algorithm) -> TrainSpec {
        let mut spec = TrainSpec::new(task, algorithm, 1500, 32, 7);
        spec.agent.hidden = vec![16, 16];
        spec.warmup = 300;
        spec.replay_capacity = 10_000;
        spec
    }

    /// sha256 of every network parameter, every optimizer moment and the curves.
    fn fingerprint(t: &Trainer) -> String {
        let mut h = Sha256::new();
        let a = &t.agent;
        let nets = [&a.actor, &a.actor_target]
            .into_iter()
            .chain(&a.critics)
            .chain(&a.critic_targets);
        for net in nets {
            for (_, p) in net.params() {
                p.values.iter().for_each(|x| h.update(x.to_le_bytes()));
            }
        }
        for opt in std::iter::once(&a.actor_opt).chain(&a.critic_opts) {
            opt.m
                .iter()
                .chain(&opt.v)
                .flatten()
                .for_each(|x| h.update(x.to_le_bytes()));
        }
        h.update(serde_yaml::to_string(&t.curves).unwrap());
        format!("{:x}", h.finalize())
    }

    fn run(spec: &TrainSpec, threads: usize) -> Trainer {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut t = Trainer::new(spec.clone());
            t.run(|_| {});
            t
        })
    }

    /// On either kernel, with whatever path this CPU gives it (the native kernel, where the
    /// CPU lacks AVX-512F, is gemm 0.19's FMA fallback: refused by the commands, run here so
    /// that its plumbing is held to determinism on any machine).
    #[test]
    fn same_seed_same_bytes_on_one_or_two_threads() {
        for (algorithm, kernel) in Algorithm::ALL
            .into_iter()
            .map(|a| (a, Kernel::Portable))
            .chain([(Algorithm::Ddpg3c, Kernel::Native)])
        {
            let spec = TrainSpec {
                kernel,
                ..tiny(Task::Tracking, algorithm)
            };
            let a = run(&spec, 1);
            assert_eq!(a.agent.critics[0].kernel, kernel);
            assert!(!a.curves.episodes.is_empty() && !a.curves.q.is_empty());
            assert_eq!(
                fingerprint(&a),
                fingerprint(&run(&spec, 1)),
                "{algorithm:?}"
            );
            assert_eq!(
                fingerprint(&a),
                fingerprint(&run(&spec, 2)),
                "{algorithm:?} 1 vs 2 threads"
            );
            let other = TrainSpec { seed: 8, ..spec };
            assert_ne!(fingerprint(&a), fingerprint(&run(&other, 1)));
        }
    }

    #[test]
    fn stop_and_resume_equals_one_run() {
        for (task, algorithm) in [
            (Task::Tracking, Algorithm::Td3),
            (Task::Search, Algorithm::Ddpg3c),
        ] {
            let spec = tiny(task, algorithm);
            let whole = run(&spec, 1);
            let mut first = Trainer::new(spec.clone());
            // Stop at the first episode start after step 700, in the learning phase.
            while !(first.steps() > 700 && first.at_episode_start()) {
                first.step();
            }
            let bytes = first.checkpoint();
            let mut resumed =
                Trainer::resume(spec.clone(), std::path::Path::new("c"), &bytes).unwrap();
            assert_eq!(
                resumed.checkpoint(),
                bytes,
                "a resumed trainer checkpoints the same bytes"
            );
            resumed.run(|_| {});
            assert_eq!(
                fingerprint(&resumed),
                fingerprint(&whole),
                "{task:?} {algorithm:?}"
            );
        }
    }

    /// Nothing in training depends on the budget: the actor of a longer run after N steps is
    /// the actor a run of N steps ends with (so a study's snapshot stands for a shorter run),
    /// under either exploration noise.
    #[test]
    fn a_snapshot_is_the_shorter_runs_actor() {
        for exploration in [Exploration::Gaussian, Exploration::Ou] {
            let long = TrainSpec {
                exploration,
                ..tiny(Task::Tracking, Algorithm::Ddpg3c)
            };
            let short = TrainSpec {
                steps: 900,
                ..long.clone()
            };
            let mut a = Trainer::new(long);
            while a.steps() < 900 {
                a.step();
            }
            let b = run(&short, 1);
            let params = |t: &Trainer| -> Vec<f32> {
                t.agent
                    .actor
                    .params()
                    .into_iter()
                    .flat_map(|(_, p)| p.values.clone())
                    .collect()
            };
            assert_eq!(params(&a), params(&b), "{exploration:?}");
        }
    }

    /// The OU noise is another stream of actions than the Gaussian, restarted at each episode.
    #[test]
    fn ou_exploration_changes_the_run_and_stays_deterministic() {
        let gaussian = tiny(Task::Tracking, Algorithm::Td3);
        let ou = TrainSpec {
            exploration: Exploration::Ou,
            exploration_sigma: 0.2,
            ..gaussian.clone()
        };
        let a = fingerprint(&run(&ou, 1));
        assert_eq!(a, fingerprint(&run(&ou, 2)));
        assert_ne!(a, fingerprint(&run(&gaussian, 1)));
        let bad = TrainSpec {
            ou_theta: 0.0,
            ..ou.clone()
        };
        assert_eq!(bad.validate().unwrap_err().0, "ou_theta");
        // SPEC's noise leaves the spec's YAML as it was (so runs keep their names).
        let yaml = serde_yaml::to_string(&gaussian).unwrap();
        assert!(
            !yaml.contains("exploration:") && !yaml.contains("ou_theta"),
            "{yaml}"
        );
        assert!(serde_yaml::to_string(&ou)
            .unwrap()
            .contains("exploration: ou"));
    }

    #[test]
    fn a_checkpoint_of_another_spec_is_refused() {
        let spec = tiny(Task::Tracking, Algorithm::Ddpg);
        let t = Trainer::new(spec.clone());
        let other = TrainSpec { batch: 64, ..spec };
        let err = Trainer::resume(
            other,
            std::path::Path::new("c.safetensors"),
            &t.checkpoint(),
        )
        .err()
        .unwrap();
        assert!(err
            .to_string()
            .contains("c.safetensors: the checkpoint belongs to another"));
    }
}
