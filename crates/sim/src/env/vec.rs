//! Many independent worlds stepped together, for evaluation and batched policy forwards.
//!
//! Invariant: an episode's start is a pure function of (seed, episode index) and each slot runs
//! whole episodes, taking the next unstarted index when its episode ends. So an episode's result
//! depends neither on the number of slots nor on which slot ran it, provided the policy's action
//! depends only on that episode's observations and its (episode, step).

use std::ops::Range;

use super::config::EnvConfig;
use super::obs::Observation;
use super::task::{Env, SpawnError, StepOutcome, Task};
use crate::rng::{purpose, Streams};

/// Where one slot stands: the episode it runs (`None` once the range is used up) and its step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepContext {
    pub episode: Option<u64>,
    pub step: u32,
}

/// Streams of episode starts: episode `i` of seed `s` always starts the same way.
#[derive(Clone, Copy, Debug)]
pub struct EpisodeStarts {
    streams: Streams,
}

impl EpisodeStarts {
    /// The evaluation episodes of `seed`.
    pub fn new(seed: u64) -> Self {
        Self::with_purpose(seed, purpose::ENV_RESET)
    }

    /// The training episodes of `seed`: the trainer's own, never an evaluation episode.
    pub fn training(seed: u64) -> Self {
        Self::with_purpose(seed, purpose::TRAIN_RESET)
    }

    /// The episodes of `seed` in `stream` ("training" or "evaluation"), or `None` for another
    /// name (the Python environments name their stream).
    pub fn of(seed: u64, stream: &str) -> Option<Self> {
        match stream {
            "training" => Some(Self::training(seed)),
            "evaluation" => Some(Self::new(seed)),
            _ => None,
        }
    }

    /// Episodes under another purpose label (training draws its own).
    pub fn with_purpose(seed: u64, label: &str) -> Self {
        Self {
            streams: Streams::new(seed, label),
        }
    }

    /// Resets `env` to the start of episode `index`.
    pub fn reset(&self, env: &mut Env, index: u64) -> Result<(), SpawnError> {
        env.reset_random(&mut self.streams.get(index))
    }
}

pub struct VecEnv {
    envs: Vec<Env>,
    contexts: Vec<StepContext>,
    starts: EpisodeStarts,
    next: u64,
    end: u64,
}

impl VecEnv {
    /// `slots` worlds that together run the episodes `episodes` of `seed`.
    pub fn new(
        task: Task,
        cfg: EnvConfig,
        max_steps: u32,
        seed: u64,
        episodes: Range<u64>,
        slots: usize,
    ) -> Result<Self, SpawnError> {
        let mut v = Self {
            envs: vec![Env::new(task, cfg, max_steps); slots.max(1)],
            contexts: vec![
                StepContext {
                    episode: None,
                    step: 0
                };
                slots.max(1)
            ],
            starts: EpisodeStarts::new(seed),
            next: episodes.start,
            end: episodes.end,
        };
        for slot in 0..v.envs.len() {
            v.start_next(slot)?;
        }
        Ok(v)
    }

    fn start_next(&mut self, slot: usize) -> Result<(), SpawnError> {
        if self.next < self.end {
            self.starts.reset(&mut self.envs[slot], self.next)?;
            self.contexts[slot] = StepContext {
                episode: Some(self.next),
                step: 0,
            };
            self.next += 1;
        } else {
            self.contexts[slot].episode = None;
        }
        Ok(())
    }

    pub fn len(&self) -> usize {
        self.envs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.envs.is_empty()
    }

    /// True once every episode of the range has finished.
    pub fn finished(&self) -> bool {
        self.contexts.iter().all(|c| c.episode.is_none())
    }

    pub fn contexts(&self) -> &[StepContext] {
        &self.contexts
    }

    pub fn env(&self, slot: usize) -> &Env {
        &self.envs[slot]
    }

    /// The observation of every slot (idle slots keep their last one).
    pub fn observe(&self, out: &mut [Observation]) {
        for ((o, env), ctx) in out.iter_mut().zip(&self.envs).zip(&self.contexts) {
            if ctx.episode.is_some() {
                *o = env.observe();
            }
        }
    }

    /// Steps every running slot with its row of `thrust` ([slots, 2], N). `on_step` sees each
    /// step's outcome with the slot's episode index and world before a finished slot moves on to
    /// its next episode.
    pub fn step(
        &mut self,
        thrust: &[[f64; 2]],
        mut on_step: impl FnMut(u64, &StepOutcome, &Env),
    ) -> Result<(), SpawnError> {
        assert_eq!(thrust.len(), self.envs.len(), "one thrust row per slot");
        for (slot, &force) in thrust.iter().enumerate() {
            let Some(episode) = self.contexts[slot].episode else {
                continue;
            };
            let outcome = self.envs[slot].step(force);
            self.contexts[slot].step += 1;
            on_step(episode, &outcome, &self.envs[slot]);
            if outcome.done() {
                self.start_next(slot)?;
            }
        }
        Ok(())
    }
}
