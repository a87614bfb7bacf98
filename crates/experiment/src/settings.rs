//! The settings a manifest's item and a profile give (`Training`, `Evaluation`), settings given
//! once or per task (`steps`, `gamma`), and training seeds given once or per algorithm.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use repro_learn::learn::agent::Algorithm;
use repro_learn::learn::nn::Kernel;
use repro_learn::learn::train::{Exploration, Settings};
use repro_sim::env::Task;

/// Training settings; absent fields keep SPEC §4's values.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Training {
    /// Budget in env steps: one for every task, or one per task (`{search: 200000, tracking:
    /// 400000}`), which must then name every task the manifest needs.
    pub steps: Option<Budget>,
    /// Mini-batch size.
    pub batch: Option<usize>,
    /// Hidden widths of actor and critics.
    pub hidden: Option<Vec<usize>>,
    /// Env steps of uniform random actions before learning.
    pub warmup: Option<u64>,
    /// Replay capacity.
    pub replay_capacity: Option<usize>,
    /// σ of the exploration noise on the tanh scale (SPEC §4: 0.1).
    pub exploration_sigma: Option<f32>,
    /// The exploration noise: `gaussian` (SPEC §4) or `ou` (Ornstein–Uhlenbeck, DDPG's).
    pub exploration: Option<Exploration>,
    /// θ of the OU noise per step (DDPG's 0.15).
    pub ou_theta: Option<f32>,
    /// The factor rewards are stored in the replay with (SPEC: 1; a departure).
    pub reward_scale: Option<f32>,
    /// The discount γ (SPEC §4: 0.99, the TD3 authors' default, not the paper's): one for every
    /// task or one per task, like `steps`.
    pub gamma: Option<PerTask<f32>>,
    /// The networks' matmul: `portable` (dfdx's bytes, the default) or `native` (AVX-512 CPUs
    /// only; its runs are named apart).
    pub kernel: Option<Kernel>,
}

impl Training {
    /// These settings over `base`'s, field by field (a profile's over the paper's, a profile's
    /// over the one it `extends`).
    pub fn over(&self, base: &Training) -> Training {
        let (o, base) = (self.clone(), base);
        Training {
            steps: o.steps.or_else(|| base.steps.clone()),
            batch: o.batch.or(base.batch),
            hidden: o.hidden.or_else(|| base.hidden.clone()),
            warmup: o.warmup.or(base.warmup),
            replay_capacity: o.replay_capacity.or(base.replay_capacity),
            exploration_sigma: o.exploration_sigma.or(base.exploration_sigma),
            exploration: o.exploration.or(base.exploration),
            ou_theta: o.ou_theta.or(base.ou_theta),
            reward_scale: o.reward_scale.or(base.reward_scale),
            gamma: o.gamma.or_else(|| base.gamma.clone()),
            kernel: o.kernel.or(base.kernel),
        }
    }

    /// The settings of `task`'s runs (`learn::train::Settings`: one type for a manifest's
    /// training, `repro train`'s flags and what a command writes back); a per-task budget or γ
    /// that leaves `task` out gives none (`validate` refuses such a manifest).
    pub fn for_task(&self, task: Task) -> Settings {
        Settings {
            steps: self.steps.as_ref().and_then(|b| b.of(task)),
            batch: self.batch,
            hidden: self.hidden.clone(),
            warmup: self.warmup,
            replay_capacity: self.replay_capacity,
            gamma: self.gamma.as_ref().and_then(|g| g.of(task)),
            exploration_sigma: self.exploration_sigma,
            exploration: self.exploration,
            ou_theta: self.ou_theta,
            reward_scale: self.reward_scale,
            kernel: self.kernel,
        }
    }
}

/// Evaluation settings.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Evaluation {
    /// Episodes per evaluated policy.
    pub episodes: Option<u64>,
    /// The evaluation seed: it fixes the episodes, the same for every algorithm.
    pub seed: Option<u64>,
}

impl Evaluation {
    /// These settings over `base`'s, field by field.
    pub fn over(&self, base: &Evaluation) -> Evaluation {
        Evaluation {
            episodes: self.episodes.or(base.episodes),
            seed: self.seed.or(base.seed),
        }
    }
}

/// A setting for every task (`400000`), or one per task (`{search: 200000, tracking: 400000}`),
/// which must then name every task the manifest needs and no other.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum PerTask<T> {
    All(T),
    ByTask(BTreeMap<Task, T>),
}

/// Read by hand rather than as an untagged enum, whose one error ("data did not match any
/// variant") names neither the task nor the value at fault.
impl<'de, T: serde::de::DeserializeOwned> Deserialize<'de> for PerTask<T> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let value = serde_yaml::Value::deserialize(d)?;
        let serde_yaml::Value::Mapping(map) = value else {
            return serde_yaml::from_value(value)
                .map(PerTask::All)
                .map_err(|e| D::Error::custom(format!("{e}: one value, or one per task")));
        };
        if map.is_empty() {
            return Err(D::Error::custom(
                "names no task: give one value, or one per task",
            ));
        }
        let mut by_task = BTreeMap::new();
        for (key, v) in map {
            let name = key.as_str().unwrap_or_default().to_string();
            let task = Task::ALL
                .into_iter()
                .find(|t| t.name() == name)
                .ok_or_else(|| {
                    D::Error::custom(format!(
                        "unknown task `{}`; expected search, tracking or single_stage",
                        serde_yaml::to_string(&key).unwrap_or_default().trim()
                    ))
                })?;
            let v =
                serde_yaml::from_value(v).map_err(|e| D::Error::custom(format!("{name}: {e}")))?;
            if by_task.insert(task, v).is_some() {
                return Err(D::Error::custom(format!("{name}: named twice")));
            }
        }
        Ok(PerTask::ByTask(by_task))
    }
}

impl<T: Copy> PerTask<T> {
    /// The setting of a `task` run; `None` where a per-task setting does not name it.
    pub fn of(&self, task: Task) -> Option<T> {
        match self {
            PerTask::All(x) => Some(*x),
            PerTask::ByTask(by_task) => by_task.get(&task).copied(),
        }
    }

    /// The tasks a per-task setting names (none for one setting of every task).
    pub(crate) fn tasks(&self) -> Vec<Task> {
        match self {
            PerTask::All(_) => Vec::new(),
            PerTask::ByTask(by_task) => by_task.keys().copied().collect(),
        }
    }
}

/// A training budget in env steps.
pub type Budget = PerTask<u64>;

/// A profile's training seeds: one list for every algorithm, or one per algorithm.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Seeds {
    All(Vec<u64>),
    ByAlgorithm(BTreeMap<Algorithm, Vec<u64>>),
}

impl Seeds {
    /// The seeds of `algorithm`'s runs (none where a per-algorithm list leaves it out).
    pub fn of(&self, algorithm: Algorithm) -> &[u64] {
        match self {
            Seeds::All(seeds) => seeds,
            Seeds::ByAlgorithm(by) => by.get(&algorithm).map_or(&[], Vec::as_slice),
        }
    }

    /// The algorithms a per-algorithm list names (none for one list of every algorithm).
    pub(crate) fn algorithms(&self) -> Vec<Algorithm> {
        match self {
            Seeds::All(_) => Vec::new(),
            Seeds::ByAlgorithm(by) => by.keys().copied().collect(),
        }
    }

    /// Every seed named, with repeats.
    pub(crate) fn all(&self) -> Vec<u64> {
        match self {
            Seeds::All(seeds) => seeds.clone(),
            Seeds::ByAlgorithm(by) => by.values().flatten().copied().collect(),
        }
    }
}
