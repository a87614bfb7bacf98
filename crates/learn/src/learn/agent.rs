//! DDPG, TD3 and DDPG-3C as one agent (paper §3, SPEC §4). They differ only in the values of
//! `AgentConfig`: how many critics, how the target critics are reduced, the policy delay and the
//! target-policy noise. A fourth variant (five critics, the mean of all, …) is another value.

use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::learn::adam::Adam;
use crate::learn::nn::{Activations, Arch, Kernel, Mlp, Output, Wants, CHUNK};
use crate::learn::replay::Batch;
use crate::rng::{purpose, Rng, Streams};

/// How the target critics' values are reduced to one per sample in the target y (Eq. 9).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Reduce {
    /// The only critic (DDPG).
    Single,
    /// The smallest (TD3's clipped double Q).
    Min,
    /// The mean of the k smallest (DDPG-3C: k = 2 of 3; k = critics gives the plain mean).
    MeanLowest(usize),
}

impl Reduce {
    /// Reduces one sample's target-critic values (sorted in place).
    pub fn apply(self, q: &mut [f32]) -> f32 {
        match self {
            Reduce::Single => q[0],
            Reduce::Min => q.iter().copied().fold(f32::INFINITY, f32::min),
            Reduce::MeanLowest(k) => {
                q.sort_by(f32::total_cmp);
                q[..k].iter().sum::<f32>() / k as f32
            }
        }
    }
}

/// TD3's target-policy smoothing: clip(N(0, σ), −c, c) added to μ′(s′), then clipped to [−1, 1].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetNoise {
    /// σ of the Gaussian, on the tanh scale.
    pub sigma: f32,
    /// The clip c of the noise.
    pub clip: f32,
}

/// Everything that tells the algorithms apart, and their shared hyperparameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AgentConfig {
    /// Number of critics (and target critics).
    pub critics: usize,
    /// How the target critics are reduced in y.
    pub reduce: Reduce,
    /// The actor and all targets are updated every `policy_delay`-th update.
    pub policy_delay: u32,
    /// Target-policy smoothing noise; `None` for none.
    pub target_noise: Option<TargetNoise>,
    /// Index of the critic whose value the actor ascends (Q₁ = 0, paper §3.2).
    pub actor_critic: usize,
    /// Discount γ.
    pub gamma: f32,
    /// Soft-update rate τ (Eq. 8, 12).
    pub tau: f32,
    /// Adam learning rate of the actor.
    pub lr_actor: f32,
    /// Adam learning rate of every critic.
    pub lr_critic: f32,
    /// Hidden widths of actor and critics (Table 2: 400, 300).
    pub hidden: Vec<usize>,
}

/// The paper's three algorithms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Algorithm {
    Ddpg,
    Td3,
    Ddpg3c,
}

impl Algorithm {
    pub const ALL: [Algorithm; 3] = [Algorithm::Ddpg, Algorithm::Td3, Algorithm::Ddpg3c];

    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Ddpg => "ddpg",
            Algorithm::Td3 => "td3",
            Algorithm::Ddpg3c => "ddpg3c",
        }
    }

    /// How a reader calls it: the paper's name.
    pub fn label(self) -> &'static str {
        match self {
            Algorithm::Ddpg => "DDPG",
            Algorithm::Td3 => "TD3",
            Algorithm::Ddpg3c => "DDPG-3C",
        }
    }

    /// SPEC §4's settings.
    pub fn config(self) -> AgentConfig {
        let shared = AgentConfig {
            critics: 1,
            reduce: Reduce::Single,
            policy_delay: 1,
            target_noise: None,
            actor_critic: 0,
            gamma: 0.99,
            tau: 0.005,
            lr_actor: 1e-3,
            lr_critic: 1e-3,
            hidden: vec![400, 300],
        };
        match self {
            Algorithm::Ddpg => shared,
            Algorithm::Td3 => AgentConfig {
                critics: 2,
                reduce: Reduce::Min,
                policy_delay: 2,
                target_noise: Some(TargetNoise {
                    sigma: 0.2,
                    clip: 0.5,
                }),
                ..shared
            },
            Algorithm::Ddpg3c => AgentConfig {
                critics: 3,
                reduce: Reduce::MeanLowest(2),
                ..shared
            },
        }
    }
}

/// The widest hidden layer a run may ask for: 4096² weights are 64 MiB of f32, and every
/// network is held four times (parameters, target, two Adam moments). A wider request is an
/// error before anything is allocated.
pub const MAX_WIDTH: usize = 4096;
/// The deepest network a run may ask for.
pub const MAX_DEPTH: usize = 16;

/// Whether hidden widths describe a network this project builds: 1 to `MAX_DEPTH` layers, each
/// 1 to `MAX_WIDTH` wide (checked before anything is allocated).
pub fn check_hidden(hidden: &[usize]) -> Result<(), String> {
    if hidden.is_empty() || hidden.contains(&0) {
        return Err("needs at least one layer, each wider than 0".into());
    }
    if hidden.len() > MAX_DEPTH {
        return Err(format!("{} layers; at most {MAX_DEPTH}", hidden.len()));
    }
    if let Some(&w) = hidden.iter().find(|&&w| w > MAX_WIDTH) {
        return Err(format!(
            "a layer of {w} is wider than the {MAX_WIDTH} this project allows"
        ));
    }
    Ok(())
}

impl AgentConfig {
    /// Checks the combination; the error names the field.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        if self.critics == 0 || self.critics > 16 {
            return Err(("critics", format!("must be 1 to 16, got {}", self.critics)));
        }
        match self.reduce {
            Reduce::Single if self.critics != 1 => {
                return Err((
                    "reduce",
                    format!("`single` needs 1 critic, not {}", self.critics),
                ))
            }
            Reduce::MeanLowest(k) if k == 0 || k > self.critics => {
                return Err((
                    "reduce",
                    format!("mean_lowest({k}) needs 1 ≤ k ≤ critics = {}", self.critics),
                ))
            }
            _ => {}
        }
        if self.actor_critic >= self.critics {
            return Err((
                "actor_critic",
                format!("must be below critics = {}", self.critics),
            ));
        }
        if self.policy_delay == 0 {
            return Err(("policy_delay", "must be at least 1".into()));
        }
        if !(0.0..=1.0).contains(&self.gamma) {
            return Err(("gamma", format!("must be in [0, 1], got {}", self.gamma)));
        }
        if !(self.tau > 0.0 && self.tau <= 1.0) {
            return Err(("tau", format!("must be in (0, 1], got {}", self.tau)));
        }
        check_hidden(&self.hidden).map_err(|m| ("hidden", m))?;
        for (field, lr) in [("lr_actor", self.lr_actor), ("lr_critic", self.lr_critic)] {
            if !(lr.is_finite() && lr > 0.0) {
                return Err((field, format!("must be a finite number > 0, got {lr}")));
            }
        }
        Ok(())
    }
}

impl AgentConfig {
    /// Floating-point operations of the matmuls of one update on `obs_dim`-value states at
    /// `batch`, 2·M·N·K each, as `nn` computes them: a forward pass costs F (the sum over
    /// layers); a backward pass the weights' gradients (F) and the gradient of every layer's
    /// input but the first's (F − F₀), plus the action part of the first layer's for the
    /// critic the actor steps through. Per update: the target actor and target critics forward,
    /// every critic forward and backward; every `policy_delay`-th update the actor forward and
    /// backward and the critic forward and backward to its action input only.
    pub fn update_flops(&self, obs_dim: usize, batch: usize) -> f64 {
        let layers = |input: usize, output: usize| -> Vec<f64> {
            let mut dims = vec![input];
            dims.extend(&self.hidden);
            dims.push(output);
            dims.windows(2)
                .map(|w| 2.0 * (batch * w[0] * w[1]) as f64)
                .collect()
        };
        let (actor, critic) = (layers(obs_dim, 2), layers(obs_dim + 2, 1));
        let (a, q): (f64, f64) = (actor.iter().sum(), critic.iter().sum());
        let (a_below, q_below) = (a - actor[0], q - critic[0]);
        let to_action = 2.0 * (batch * 2 * self.hidden[0]) as f64;
        let c = self.critics as f64;
        let every = a + c * q + c * (q + q + q_below);
        let actor_step = a + a + a_below + q + q_below + to_action;
        every + actor_step / f64::from(self.policy_delay)
    }
}

/// What one update measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UpdateStats {
    /// Batch mean of the target y (Figures 7b, 8b).
    pub y_mean: f32,
    /// Σᵢ MSE(Qᵢ, y) before the step.
    pub critic_loss: f32,
    /// −mean Q(s, μ(s)) when the actor stepped.
    pub actor_loss: Option<f32>,
}

/// Actor, critics, their targets and their optimizers.
#[derive(Clone, Debug)]
pub struct Agent {
    pub cfg: AgentConfig,
    pub obs_dim: usize,
    pub actor: Mlp,
    pub actor_target: Mlp,
    pub critics: Vec<Mlp>,
    pub critic_targets: Vec<Mlp>,
    pub actor_opt: Adam,
    pub critic_opts: Vec<Adam>,
    /// Updates done.
    pub updates: u64,
}

impl Agent {
    /// Fresh networks for `obs_dim`-value states, initialized from the (seed, "agent.init")
    /// streams; targets start equal to their networks.
    pub fn new(cfg: AgentConfig, obs_dim: usize, seed: u64) -> Self {
        let init = Streams::new(seed, purpose::INIT);
        let actor = Mlp::new(
            Arch {
                inputs: vec![obs_dim],
                hidden: cfg.hidden.clone(),
                output: 2,
            },
            Output::Tanh,
            &mut init.get(0),
        );
        let critics: Vec<Mlp> = (0..cfg.critics)
            .map(|i| {
                Mlp::new(
                    Arch {
                        inputs: vec![obs_dim, 2],
                        hidden: cfg.hidden.clone(),
                        output: 1,
                    },
                    Output::Linear,
                    &mut init.get(1 + i as u64),
                )
            })
            .collect();
        Self {
            actor_opt: Adam::new(&actor, cfg.lr_actor),
            critic_opts: critics
                .iter()
                .map(|c| Adam::new(c, cfg.lr_critic))
                .collect(),
            actor_target: actor.clone(),
            critic_targets: critics.clone(),
            actor,
            critics,
            obs_dim,
            cfg,
            updates: 0,
        }
    }

    /// The agent with every network (targets too) on `kernel`.
    pub fn on(mut self, kernel: Kernel) -> Self {
        for net in [&mut self.actor, &mut self.actor_target]
            .into_iter()
            .chain(&mut self.critics)
            .chain(&mut self.critic_targets)
        {
            net.kernel = kernel;
        }
        self
    }

    /// The deterministic action μ(s) on the tanh scale for a batch of states `[n, obs_dim]`,
    /// returned as `[n, 2]` row-major.
    pub fn act(&self, obs: &[f32]) -> Vec<f32> {
        self.actor.forward(&[obs], obs.len() / self.obs_dim)
    }

    /// One update on `batch` (SPEC §4, Algorithm 1): the target y, a step of every critic, and
    /// every `policy_delay`-th update a step of the actor and the soft update of all targets.
    /// `noise` drives the target-policy smoothing.
    pub fn update(&mut self, batch: &Batch, noise: &mut Rng) -> UpdateStats {
        let (s, a, n) = (&batch.obs[..], &batch.action[..], batch.size);
        let actor_steps = (self.updates + 1).is_multiple_of(u64::from(self.cfg.policy_delay));
        // Three pieces of work that read the same networks and change none, side by side: the
        // target y, every critic's forward on (s, a), and μ(s) when the actor steps (its
        // parameters do not change before it does).
        let this = &*self;
        let ((y, q_sa), mu) = rayon::join(
            || {
                rayon::join(
                    || this.targets(batch, &this.target_actions(&batch.next_obs, noise)), // [n]
                    || this.critics_forward(s, a),
                )
            },
            || actor_steps.then(|| this.actor.forward_traced(&[s], n)), // [n, 2]
        );
        let y_mean = y.iter().sum::<f32>() / y.len() as f32;
        let critic_loss = self.critic_step(s, a, &q_sa, &y);
        self.updates += 1;
        let actor_loss = mu.map(|mu| {
            let loss = self.actor_step(s, &mu);
            self.soft_update_targets();
            loss
        });
        UpdateStats {
            y_mean,
            critic_loss,
            actor_loss,
        }
    }

    /// a′ = μ′(s′) for the next states `s2` `[n, obs_dim]`, plus clip(N(0, σ), −c, c) under
    /// target-policy smoothing (TD3), clipped to [−1, 1]. Returns `[n, 2]`.
    pub fn target_actions(&self, s2: &[f32], noise: &mut Rng) -> Vec<f32> {
        let mut a2 = self.actor_target.forward(&[s2], s2.len() / self.obs_dim);
        if let Some(TargetNoise { sigma, clip }) = self.cfg.target_noise {
            for x in &mut a2 {
                let eps: f32 = StandardNormal.sample(noise);
                *x = (*x + (eps * sigma).clamp(-clip, clip)).clamp(-1.0, 1.0);
            }
        }
        a2
    }

    /// Eq. 9: y = r + γ(1 − terminated)·reduce(Q′₁(s′, a′), …, Q′ₙ(s′, a′)), where reduce is
    /// the single critic (DDPG), the min (TD3) or the mean of the two lowest (DDPG-3C). A
    /// truncated step bootstraps: only `terminal` masks.
    pub fn targets(&self, batch: &Batch, a2: &[f32]) -> Vec<f32> {
        let q_next: Vec<Vec<f32>> = self
            .critic_targets
            .par_iter()
            .map(|q| q.forward(&[&batch.next_obs, a2], batch.size)) // [n, 1] each
            .collect();
        let mut values = vec![0.0f32; q_next.len()];
        (0..batch.size)
            .map(|i| {
                values.iter_mut().zip(&q_next).for_each(|(v, q)| *v = q[i]);
                let q = self.cfg.reduce.apply(&mut values);
                batch.reward[i] + self.cfg.gamma * (1.0 - batch.terminal[i]) * q
            })
            .collect()
    }

    /// Every critic's forward pass on (s, a), kept for `critic_step`.
    pub fn critics_forward(&self, s: &[f32], a: &[f32]) -> Vec<Activations> {
        let n = s.len() / self.obs_dim;
        self.critics
            .par_iter()
            .map(|q| q.forward_traced(&[s, a], n)) // [n, 1] each
            .collect()
    }

    /// Eq. 10: L = Σᵢ MSE(Qᵢ(s, a), y), with `q_sa` the critics' forward passes on (s, a).
    /// Critic i's parameters appear only in its own term, so ∇φᵢ L = ∇φᵢ MSE(Qᵢ, y): one
    /// backward pass and one Adam step per critic, the critics side by side. Returns L.
    pub fn critic_step(&mut self, s: &[f32], a: &[f32], q_sa: &[Activations], y: &[f32]) -> f32 {
        let n = y.len();
        // The mean's factor, as dfdx computes it: (1/n in f64) rounded to f32.
        let inv_n = (1.0 / n as f64) as f32;
        let critics = self.critics.par_iter_mut().zip(&mut self.critic_opts);
        let losses: Vec<f32> = critics
            .zip(q_sa)
            .map(|((q, opt), trace)| {
                let diff: Vec<f32> = trace.output().iter().zip(y).map(|(p, y)| p - y).collect();
                // MSE = (Σ diff²)·(1/n); ∂MSE/∂pred = (diff + diff)·(1/n).
                let loss = diff.iter().fold(0.0f32, |acc, d| acc + d.powi(2)) * inv_n;
                let grad: Vec<f32> = diff.iter().map(|d| 0.0 + (d + d) * inv_n).collect();
                let wants = Wants {
                    params: true,
                    input: None,
                };
                let grads = q.backward(&[s, a], trace, &grad, wants);
                opt.step(q, &grads.params);
                loss
            })
            .collect();
        losses.iter().fold(0.0, |total, l| total + l)
    }

    /// Eq. 5: the actor ascends Q₁(s, μ(s)) (the critic `actor_critic`): loss −mean Q₁(s, μ(s)),
    /// with `mu` the actor's forward pass on s. Only the actor steps; the critic is read, never
    /// changed, and only the gradient of its action input is computed. Returns the loss.
    pub fn actor_step(&mut self, s: &[f32], mu: &Activations) -> f32 {
        let n = mu.rows;
        let inv_n = (1.0 / n as f64) as f32;
        let critic = &self.critics[self.cfg.actor_critic];
        let q = critic.forward_traced(&[s, mu.output()], n); // [n, 1]
        let loss = -(q.output().iter().fold(0.0f32, |acc, q| acc + q) * inv_n);
        // ∂(−mean Q)/∂Q = −1/n for every sample.
        let grad_q = vec![0.0 + -inv_n; n];
        let to_action = Wants {
            params: false,
            input: Some(1),
        };
        let grad_mu = critic
            .backward(&[s, mu.output()], &q, &grad_q, to_action)
            .input
            .expect("asked for the action's gradient");
        let to_params = Wants {
            params: true,
            input: None,
        };
        let grads = self.actor.backward(&[s], mu, &grad_mu, to_params);
        self.actor_opt.step(&mut self.actor, &grads.params);
        loss
    }

    /// Eq. 8 and 12: θ′ ← τθ + (1 − τ)θ′ for the actor and every critic.
    pub fn soft_update_targets(&mut self) {
        let tau = self.cfg.tau;
        soft_update(&mut self.actor_target, &self.actor, tau);
        for (target, q) in self.critic_targets.iter_mut().zip(&self.critics) {
            soft_update(target, q, tau);
        }
    }
}

/// θ′ ← τθ + (1 − τ)θ′, parameter by parameter.
pub fn soft_update(target: &mut Mlp, source: &Mlp, tau: f32) {
    for (t, (_, s)) in target.params_mut().into_iter().zip(source.params()) {
        let pairs = t
            .values
            .par_chunks_mut(CHUNK)
            .zip(s.values.par_chunks(CHUNK));
        pairs.for_each(|(t, s)| {
            for (x, s) in t.iter_mut().zip(s) {
                *x = tau * s + (1.0 - tau) * *x;
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Makes `net` output the constant `c`: every parameter 0 but the output bias.
    fn constant(net: &mut Mlp, c: f32) {
        let mut params = net.params_mut();
        let last = params.len() - 1;
        for (i, p) in params.iter_mut().enumerate() {
            p.values.fill(if i == last { c } else { 0.0 });
        }
    }

    fn batch(n: usize, obs_dim: usize, terminal: f32) -> Batch {
        Batch {
            size: n,
            obs: (0..n * obs_dim).map(|i| (i % 7) as f32 / 7.0).collect(),
            action: (0..n * 2).map(|i| (i % 5) as f32 / 5.0 - 0.4).collect(),
            reward: (0..n).map(|i| i as f32 * 0.1).collect(),
            next_obs: (0..n * obs_dim).map(|i| (i % 3) as f32 / 3.0).collect(),
            terminal: vec![terminal; n],
        }
    }

    fn small(algo: Algorithm) -> AgentConfig {
        AgentConfig {
            hidden: vec![16, 8],
            ..algo.config()
        }
    }

    fn values(net: &Mlp) -> Vec<Vec<f32>> {
        net.params().iter().map(|(_, p)| p.values.clone()).collect()
    }

    #[test]
    fn reductions() {
        assert_eq!(Reduce::MeanLowest(2).apply(&mut [3.0, 1.0, 2.0]), 1.5);
        assert_eq!(Reduce::Min.apply(&mut [3.0, 1.0]), 1.0);
        assert_eq!(Reduce::Single.apply(&mut [3.0]), 3.0);
        assert_eq!(Reduce::MeanLowest(3).apply(&mut [3.0, 1.0, 2.0]), 2.0);
    }

    #[test]
    fn ddpg3c_target_is_the_mean_of_the_two_lowest_target_critics() {
        let mut agent = Agent::new(small(Algorithm::Ddpg3c), 6, 0);
        for (q, c) in agent.critic_targets.iter_mut().zip([5.0, -1.0, 2.0]) {
            constant(q, c);
        }
        let b = batch(4, 6, 0.0);
        let a2 = agent.target_actions(&b.next_obs, &mut Streams::new(0, "n").get(0));
        let y = agent.targets(&b, &a2);
        for (i, yi) in y.iter().enumerate() {
            // r + γ·(−1 + 2)/2
            assert!((yi - (b.reward[i] + 0.99 * 0.5)).abs() < 1e-6, "{yi}");
        }
        // A terminal next state does not bootstrap.
        let y = agent.targets(&batch(4, 6, 1.0), &a2);
        assert!(y.iter().zip(&b.reward).all(|(y, r)| (y - r).abs() < 1e-7));
    }

    #[test]
    fn td3_target_noise_is_clipped() {
        let mut cfg = small(Algorithm::Td3);
        cfg.target_noise = Some(TargetNoise {
            sigma: 10.0,
            clip: 0.5,
        });
        let mut agent = Agent::new(cfg, 10, 1);
        constant(&mut agent.actor_target, 0.0); // μ′ = tanh(0) = 0
        let s2 = vec![0.3; 64 * 10];
        let a2 = agent.target_actions(&s2, &mut Streams::new(0, "n").get(0));
        assert!(a2.iter().all(|x| x.abs() <= 0.5));
        assert!(
            a2.iter().filter(|x| x.abs() == 0.5).count() > 50,
            "σ = 10 saturates the clip"
        );
        let ddpg = Agent::new(small(Algorithm::Ddpg), 10, 1);
        let plain = ddpg.target_actions(&s2, &mut Streams::new(0, "n").get(0));
        assert_eq!(
            plain,
            ddpg.act(&vec![0.3; 64 * 10]),
            "no noise: a′ = μ′(s′) = μ(s′) at start"
        );
    }

    #[test]
    fn td3_updates_actor_and_targets_every_second_step() {
        let mut agent = Agent::new(small(Algorithm::Td3), 6, 2);
        let b = batch(32, 6, 0.0);
        let mut noise = Streams::new(0, "n").get(0);
        let (actor, target, critic_target) = (
            values(&agent.actor),
            values(&agent.actor_target),
            values(&agent.critic_targets[0]),
        );
        let critic = values(&agent.critics[0]);
        let first = agent.update(&b, &mut noise);
        assert!(first.actor_loss.is_none());
        assert_eq!(values(&agent.actor), actor);
        assert_eq!(values(&agent.actor_target), target);
        assert_eq!(values(&agent.critic_targets[0]), critic_target);
        assert_ne!(
            values(&agent.critics[0]),
            critic,
            "critics step every update"
        );
        let second = agent.update(&b, &mut noise);
        assert!(second.actor_loss.is_some());
        assert_ne!(values(&agent.actor), actor);
        assert_ne!(values(&agent.actor_target), target);
        assert_ne!(values(&agent.critic_targets[0]), critic_target);
    }

    #[test]
    fn soft_update_is_the_convex_combination() {
        let agent = Agent::new(small(Algorithm::Ddpg), 6, 3);
        let mut target = agent.critic_targets[0].clone();
        let other = Agent::new(small(Algorithm::Ddpg), 6, 4).critics[0].clone();
        let before = values(&target);
        soft_update(&mut target, &other, 0.25);
        for ((t, b), s) in values(&target).iter().zip(&before).zip(values(&other)) {
            for ((t, b), s) in t.iter().zip(b).zip(&s) {
                assert!((t - (0.75 * b + 0.25 * s)).abs() < 1e-7);
            }
        }
    }

    #[test]
    fn an_actor_step_leaves_the_critics_unchanged() {
        let mut agent = Agent::new(small(Algorithm::Ddpg3c), 10, 5);
        let b = batch(16, 10, 0.0);
        let critics: Vec<_> = agent.critics.iter().map(values).collect();
        let actor = values(&agent.actor);
        let mu = agent.actor.forward_traced(&[&b.obs], b.size);
        agent.actor_step(&b.obs, &mu);
        assert_eq!(
            agent.critics.iter().map(values).collect::<Vec<_>>(),
            critics
        );
        assert_ne!(values(&agent.actor), actor);
    }

    #[test]
    fn configs_validate() {
        for algo in Algorithm::ALL {
            algo.config().validate().unwrap();
        }
        let bad = AgentConfig {
            reduce: Reduce::MeanLowest(4),
            ..Algorithm::Ddpg3c.config()
        };
        assert_eq!(bad.validate().unwrap_err().0, "reduce");
        // A variant without a new code path: five critics, mean of all.
        let five = AgentConfig {
            critics: 5,
            reduce: Reduce::MeanLowest(5),
            hidden: vec![8],
            ..Algorithm::Ddpg3c.config()
        };
        five.validate().unwrap();
        let mut agent = Agent::new(five, 6, 0);
        let stats = agent.update(&batch(8, 6, 0.0), &mut Streams::new(0, "n").get(0));
        assert!(stats.y_mean.is_finite() && stats.actor_loss.is_some());
    }
}
