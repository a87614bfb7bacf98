//! dfdx 0.13's autograd as the oracle of `nn` and `agent`: the networks written with dfdx's
//! tensor ops and differentiated by its tape (how the project computed every update before
//! `nn` wrote the passes out), run on copies of the same agent. The hand-written path must give
//! the same bits: forward outputs, every parameter, every Adam moment, every loss.

use dfdx::losses::mse_loss;
use dfdx::prelude::*;
use rand_distr::{Distribution, StandardNormal};

use crate::learn::agent::{Agent, AgentConfig, Algorithm, TargetNoise, UpdateStats};
use crate::learn::nn::{Arch, Mlp, Output};
use crate::learn::replay::Batch;
use crate::rng::{Rng, Streams};

type Matrix<T = NoneTape> = Tensor<(usize, usize), f32, Cpu, T>;
type Vector = Tensor<(usize,), f32, Cpu>;

/// An `Mlp`'s parameters as dfdx tensors.
struct Net {
    output: Output,
    /// Per layer: one weight matrix per input part, then the bias.
    layers: Vec<(Vec<Matrix>, Vector)>,
}

impl Net {
    fn of(dev: &Cpu, net: &Mlp) -> Self {
        let layers = net
            .layers
            .iter()
            .map(|l| {
                let w = l
                    .weights
                    .iter()
                    .map(|w| dev.tensor_from_vec(w.values.clone(), (w.dims[0], w.dims[1])))
                    .collect();
                (
                    w,
                    dev.tensor_from_vec(l.bias.values.clone(), (l.bias.len(),)),
                )
            })
            .collect();
        Self {
            output: net.output,
            layers,
        }
    }

    /// Each parameter's gradient in `grads`, in `Mlp::params` order.
    fn grads(&self, grads: &mut Gradients<f32, Cpu>) -> Vec<Vec<f32>> {
        let mut out = Vec::new();
        for (weights, bias) in &self.layers {
            for w in weights {
                out.push(grads.get_or_alloc_mut(w).unwrap().to_vec());
            }
            out.push(grads.get_or_alloc_mut(bias).unwrap().to_vec());
        }
        out
    }

    /// The forward pass with the parameters on the input's tape (`params_taped`) or not.
    fn forward<T>(&self, parts: Vec<Matrix<T>>, params_taped: bool) -> Matrix<T>
    where
        T: Tape<f32, Cpu> + Merge<T> + Merge<NoneTape>,
    {
        let tape = |w: &Matrix| -> Matrix<T> {
            if params_taped {
                w.retaped::<T>()
            } else {
                w.clone().put_tape(T::default())
            }
        };
        let bias = |b: &Vector, shape: (usize, usize)| -> Matrix<T> {
            let b = if params_taped {
                b.retaped::<T>()
            } else {
                b.clone().put_tape(T::default())
            };
            b.broadcast_like::<_, Axis<0>>(&shape)
        };
        let mut x: Option<Matrix<T>> = Some(
            parts
                .into_iter()
                .zip(&self.layers[0].0)
                .map(|(part, w)| part.matmul(tape(w).permute::<_, Axes2<1, 0>>()))
                .reduce(|acc, y| acc + y)
                .expect("one part"),
        );
        for (l, (weights, b)) in self.layers.iter().enumerate() {
            let mut z = x.take().expect("the layer's input");
            if l > 0 {
                z = z.matmul(tape(&weights[0]).permute::<_, Axes2<1, 0>>());
            }
            let shape = *z.shape();
            z = z + bias(b, shape);
            x = Some(if l + 1 < self.layers.len() {
                z.relu()
            } else if self.output == Output::Tanh {
                z.tanh()
            } else {
                z
            });
        }
        x.expect("the output")
    }
}

/// `Agent::update` with every network pass through dfdx (the reduction of the target critics,
/// Adam and the soft update are the agent's own).
fn update(agent: &mut Agent, batch: &Batch, noise: &mut Rng) -> UpdateStats {
    let dev = Cpu::default();
    let d = agent.obs_dim;
    let m = |v: &[f32], cols: usize| -> Matrix {
        dev.tensor_from_vec(v.to_vec(), (v.len() / cols, cols))
    };
    let (s, a, s2) = (m(&batch.obs, d), m(&batch.action, 2), m(&batch.next_obs, d));
    // a′ = μ′(s′) (+ clipped noise)
    let mut a2 = Net::of(&dev, &agent.actor_target)
        .forward(vec![s2.clone()], false)
        .as_vec();
    if let Some(TargetNoise { sigma, clip }) = agent.cfg.target_noise {
        for x in &mut a2 {
            let eps: f32 = StandardNormal.sample(noise);
            *x = (*x + (eps * sigma).clamp(-clip, clip)).clamp(-1.0, 1.0);
        }
    }
    let q_next: Vec<Vec<f32>> = agent
        .critic_targets
        .iter()
        .map(|q| {
            Net::of(&dev, q)
                .forward(vec![s2.clone(), m(&a2, 2)], false)
                .as_vec()
        })
        .collect();
    let mut values = vec![0.0f32; q_next.len()];
    let y: Vec<f32> = (0..batch.size)
        .map(|i| {
            values.iter_mut().zip(&q_next).for_each(|(v, q)| *v = q[i]);
            let q = agent.cfg.reduce.apply(&mut values);
            batch.reward[i] + agent.cfg.gamma * (1.0 - batch.terminal[i]) * q
        })
        .collect();
    let y_mean = y.iter().sum::<f32>() / y.len() as f32;
    let y = m(&y, 1);
    let mut critic_loss = 0.0;
    for (q, opt) in agent.critics.iter_mut().zip(&mut agent.critic_opts) {
        let net = Net::of(&dev, q);
        let pred = net.forward(
            vec![s.clone().traced(Gradients::leaky()), a.clone().retaped()],
            true,
        );
        let loss = mse_loss(pred, y.clone());
        critic_loss += loss.array();
        opt.step(q, &net.grads(&mut loss.backward()));
    }
    agent.updates += 1;
    let mut actor_loss = None;
    if agent
        .updates
        .is_multiple_of(u64::from(agent.cfg.policy_delay))
    {
        let actor = Net::of(&dev, &agent.actor);
        let critic = Net::of(&dev, &agent.critics[agent.cfg.actor_critic]);
        let mu = actor.forward(vec![s.clone().traced(Gradients::leaky())], true);
        let loss = -critic.forward(vec![s.clone().retaped(), mu], false).mean();
        actor_loss = Some(loss.array());
        agent
            .actor_opt
            .step(&mut agent.actor, &actor.grads(&mut loss.backward()));
        agent.soft_update_targets();
    }
    UpdateStats {
        y_mean,
        critic_loss,
        actor_loss,
    }
}

fn bits(agent: &Agent) -> Vec<u32> {
    let nets = [&agent.actor, &agent.actor_target]
        .into_iter()
        .chain(&agent.critics)
        .chain(&agent.critic_targets);
    let params = nets.flat_map(|n| n.params().into_iter().flat_map(|(_, p)| p.values.clone()));
    let moments = std::iter::once(&agent.actor_opt)
        .chain(&agent.critic_opts)
        .flat_map(|o| {
            o.m.iter()
                .chain(&o.v)
                .flatten()
                .copied()
                .collect::<Vec<_>>()
        });
    params.chain(moments).map(f32::to_bits).collect()
}

fn batch(n: usize, obs_dim: usize, seed: u64) -> Batch {
    use rand::Rng as _;
    let mut rng = Streams::new(seed, "oracle.batch").get(0);
    let mut v = |k: usize, lo: f32, hi: f32| -> Vec<f32> {
        (0..k).map(|_| rng.gen_range(lo..hi)).collect()
    };
    Batch {
        size: n,
        obs: v(n * obs_dim, -1.0, 1.0),
        action: v(n * 2, -1.0, 1.0),
        reward: v(n, -2.0, 1.0),
        next_obs: v(n * obs_dim, -1.0, 1.0),
        terminal: (0..n).map(|i| f32::from(u8::from(i % 9 == 0))).collect(),
    }
}

/// `updates` updates both ways on fresh agents; equal bits after each.
fn check_updates(cfg: AgentConfig, obs_dim: usize, n: usize, updates: usize) {
    let mut ours = Agent::new(cfg, obs_dim, 11);
    let mut oracle = ours.clone();
    let (mut noise_ours, mut noise_oracle) = (
        Streams::new(3, "oracle.noise").get(0),
        Streams::new(3, "oracle.noise").get(0),
    );
    for k in 0..updates {
        let b = batch(n, obs_dim, k as u64);
        let got = ours.update(&b, &mut noise_ours);
        let want = update(&mut oracle, &b, &mut noise_oracle);
        assert_eq!(got.y_mean.to_bits(), want.y_mean.to_bits(), "update {k}");
        assert_eq!(
            got.critic_loss.to_bits(),
            want.critic_loss.to_bits(),
            "update {k}"
        );
        assert_eq!(
            got.actor_loss.map(f32::to_bits),
            want.actor_loss.map(f32::to_bits),
            "update {k}"
        );
        assert!(
            bits(&ours) == bits(&oracle),
            "parameters or moments differ after update {k}"
        );
    }
}

#[test]
fn forward_passes_are_dfdxs() {
    let dev = Cpu::default();
    for (inputs, hidden, output, rows) in [
        (vec![10], vec![400, 300], Output::Tanh, 256),
        (vec![6, 2], vec![64, 64], Output::Linear, 33),
        (vec![10, 2], vec![400, 300], Output::Linear, 1024),
        (vec![6], vec![16], Output::Tanh, 1),
    ] {
        let arch = Arch {
            inputs: inputs.clone(),
            hidden,
            output: 2,
        };
        let net = Mlp::new(arch, output, &mut Streams::new(5, "oracle.net").get(0));
        let parts: Vec<Vec<f32>> = inputs
            .iter()
            .enumerate()
            .map(|(i, &w)| batch(rows * w / 2 + 1, 2, i as u64).obs[..rows * w].to_vec())
            .collect();
        let refs: Vec<&[f32]> = parts.iter().map(Vec::as_slice).collect();
        let want = Net::of(&dev, &net)
            .forward(
                parts
                    .iter()
                    .zip(&inputs)
                    .map(|(p, &w)| dev.tensor_from_vec(p.clone(), (rows, w)))
                    .collect(),
                false,
            )
            .as_vec();
        let got = net.forward(&refs, rows);
        assert!(
            got.iter()
                .map(|x| x.to_bits())
                .eq(want.iter().map(|x| x.to_bits())),
            "{inputs:?} rows {rows}"
        );
        assert_eq!(net.forward_traced(&refs, rows).output(), got.as_slice());
    }
}

#[test]
fn small_updates_are_dfdxs() {
    for algo in Algorithm::ALL {
        let cfg = AgentConfig {
            hidden: vec![64, 48],
            ..algo.config()
        };
        check_updates(cfg, 6, 50, 6);
    }
}

#[test]
fn table2_updates_are_dfdxs() {
    // The paper's networks and batches, where gemm blocks the reductions.
    check_updates(Algorithm::Ddpg3c.config(), 10, 256, 2);
    check_updates(Algorithm::Td3.config(), 10, 1024, 2);
}
