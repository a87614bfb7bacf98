//! Policies by name: the command line's and the manifests' `--policy` values, and the factory
//! that builds a fresh instance per evaluation thread.

use std::path::Path;

use super::scripted::{Lawnmower, Pursuit};
use super::{ActorPolicy, Policy, Random, Thrusts, TwoStage, Zero};
use crate::env::EnvConfig;
use crate::learn::nn::Kernel;

/// A policy named on the command line or in a manifest.
#[derive(Clone)]
pub enum PolicySpec {
    Zero,
    /// Uniform thrust, seeded.
    Random,
    /// Scripted tracking controller (`scripted::Pursuit`).
    Pursuit,
    /// Scripted search controller (`scripted::Lawnmower`).
    Lawnmower,
    /// Lawnmower until the target is sensed, pursuit while it is.
    TwoStageScripted,
    /// Thrust rows from a CSV file.
    Thrusts(Thrusts),
    /// A trained actor (a `.safetensors` file written by training).
    Actor(Box<ActorPolicy>),
}

impl PolicySpec {
    /// `zero`, `random`, `pursuit`, `lawnmower`, `two_stage_scripted`, or a path to a `.csv`
    /// thrust file.
    pub fn parse(s: &str) -> Result<Self, String> {
        Ok(match s {
            "zero" => Self::Zero,
            "random" => Self::Random,
            "pursuit" => Self::Pursuit,
            "lawnmower" => Self::Lawnmower,
            "two_stage_scripted" => Self::TwoStageScripted,
            path if path.ends_with(".csv") => Self::Thrusts(
                Thrusts::load(Path::new(path)).map_err(|e| crate::io::error_chain(&e))?,
            ),
            path if path.ends_with(".safetensors") => Self::Actor(Box::new(
                ActorPolicy::load(Path::new(path)).map_err(|e| crate::io::error_chain(&e))?,
            )),
            folder if Path::new(folder).join("actor.safetensors").is_file() => {
                return Err(format!(
                    "`{folder}` is a run's folder: give its actor, {}",
                    Path::new(folder).join("actor.safetensors").display()
                ))
            }
            other => {
                return Err(format!(
                    "unknown policy `{other}`: expected zero, random, pursuit, lawnmower, \
                     two_stage_scripted, a .csv file of thrusts or a .safetensors actor"
                ))
            }
        })
    }

    /// Whether the policy can act on `task` in world `cfg`: an actor on the task it was trained
    /// on (or on the whole period, which reads both stages' states), reading its observations
    /// as it was trained to.
    pub fn check(&self, task: crate::env::Task, cfg: &EnvConfig) -> Result<(), String> {
        let Self::Actor(a) = self else {
            return Ok(());
        };
        let trained = a.info().task;
        if task != trained && task != crate::env::Task::WholePeriod {
            return Err(format!(
                "the actor was trained on {}; evaluate it on {} or whole_period, not {}",
                trained.name(),
                trained.name(),
                task.name()
            ));
        }
        a.check_world(cfg)
    }

    /// The spec with a trained actor's network on `kernel` (the others run no network).
    pub fn on(self, kernel: Kernel) -> Self {
        match self {
            Self::Actor(a) => Self::Actor(Box::new(a.on(kernel))),
            other => other,
        }
    }

    /// A fresh instance; `seed` drives the random policy.
    pub fn build(&self, cfg: &EnvConfig, seed: u64) -> Box<dyn Policy> {
        match self {
            Self::Zero => Box::new(Zero),
            Self::Random => Box::new(Random::new(seed, cfg.thrust_max)),
            Self::Pursuit => Box::new(Pursuit::new(*cfg)),
            Self::Lawnmower => Box::new(Lawnmower::new(*cfg)),
            Self::TwoStageScripted => Box::new(TwoStage::new(
                Box::new(Lawnmower::new(*cfg)),
                Box::new(Pursuit::new(*cfg)),
            )),
            Self::Thrusts(r) => Box::new(r.clone()),
            Self::Actor(a) => Box::new(a.as_ref().clone()),
        }
    }
}
