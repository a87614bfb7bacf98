//! The replay buffer: fixed capacity, stored column-wise, oldest overwritten first. It keeps
//! `terminated` apart from `truncated`: only a terminal state stops the bootstrap.

use rand::Rng as _;

use crate::rng::Rng;

#[derive(Clone, Debug, PartialEq)]
pub struct Replay {
    pub capacity: usize,
    pub obs_dim: usize,
    /// Transitions stored (≤ capacity).
    pub len: usize,
    /// Where the next transition goes.
    pub next: usize,
    /// `[capacity, obs_dim]`
    pub obs: Vec<f32>,
    /// `[capacity, 2]`, on the tanh scale [−1, 1].
    pub action: Vec<f32>,
    pub reward: Vec<f32>,
    /// `[capacity, obs_dim]`: the state after the step (the final state at an episode's end).
    pub next_obs: Vec<f32>,
    pub terminated: Vec<u8>,
    pub truncated: Vec<u8>,
}

/// One stored step.
pub struct Transition<'a> {
    pub obs: &'a [f32],
    pub action: [f32; 2],
    pub reward: f32,
    pub next_obs: &'a [f32],
    pub terminated: bool,
    pub truncated: bool,
}

/// A sampled mini-batch, row-major, ready to become tensors.
#[derive(Clone, Debug, PartialEq)]
pub struct Batch {
    pub size: usize,
    pub obs: Vec<f32>,
    pub action: Vec<f32>,
    pub reward: Vec<f32>,
    pub next_obs: Vec<f32>,
    /// 1 where the next state is terminal, else 0 (truncation bootstraps).
    pub terminal: Vec<f32>,
}

impl Replay {
    pub fn new(capacity: usize, obs_dim: usize) -> Self {
        assert!(capacity > 0, "replay capacity must be positive");
        Self {
            capacity,
            obs_dim,
            len: 0,
            next: 0,
            obs: vec![0.0; capacity * obs_dim],
            action: vec![0.0; capacity * 2],
            reward: vec![0.0; capacity],
            next_obs: vec![0.0; capacity * obs_dim],
            terminated: vec![0; capacity],
            truncated: vec![0; capacity],
        }
    }

    pub fn push(&mut self, t: Transition<'_>) {
        let (i, d) = (self.next, self.obs_dim);
        self.obs[i * d..(i + 1) * d].copy_from_slice(t.obs);
        self.next_obs[i * d..(i + 1) * d].copy_from_slice(t.next_obs);
        self.action[i * 2..i * 2 + 2].copy_from_slice(&t.action);
        self.reward[i] = t.reward;
        self.terminated[i] = u8::from(t.terminated);
        self.truncated[i] = u8::from(t.truncated);
        self.next = (i + 1) % self.capacity;
        self.len = (self.len + 1).min(self.capacity);
    }

    /// `size` transitions drawn uniformly with replacement.
    pub fn sample(&self, size: usize, rng: &mut Rng) -> Batch {
        assert!(self.len > 0, "sampling an empty replay buffer");
        let d = self.obs_dim;
        let mut b = Batch {
            size,
            obs: Vec::with_capacity(size * d),
            action: Vec::with_capacity(size * 2),
            reward: Vec::with_capacity(size),
            next_obs: Vec::with_capacity(size * d),
            terminal: Vec::with_capacity(size),
        };
        for _ in 0..size {
            let i = rng.gen_range(0..self.len);
            b.obs.extend_from_slice(&self.obs[i * d..(i + 1) * d]);
            b.next_obs
                .extend_from_slice(&self.next_obs[i * d..(i + 1) * d]);
            b.action.extend_from_slice(&self.action[i * 2..i * 2 + 2]);
            b.reward.push(self.reward[i]);
            b.terminal.push(f32::from(self.terminated[i]));
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ring_overwrites_oldest_and_keeps_the_flags_apart() {
        let mut r = Replay::new(2, 1);
        for k in 0..3 {
            r.push(Transition {
                obs: &[k as f32],
                action: [0.0, 0.0],
                reward: k as f32,
                next_obs: &[k as f32 + 1.0],
                terminated: k == 1,
                truncated: k == 2,
            });
        }
        assert_eq!(r.len, 2);
        assert_eq!(r.reward, [2.0, 1.0], "the oldest (0) was overwritten");
        assert_eq!(
            (r.terminated.clone(), r.truncated.clone()),
            (vec![0, 1], vec![1, 0])
        );
        let b = r.sample(64, &mut crate::rng::Streams::new(0, "t").get(0));
        for (reward, terminal) in b.reward.iter().zip(&b.terminal) {
            // Only the terminated transition (reward 1) masks the bootstrap.
            assert_eq!(*terminal, if *reward == 1.0 { 1.0 } else { 0.0 });
        }
    }
}
