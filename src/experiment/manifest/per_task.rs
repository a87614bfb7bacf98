//! Settings given once or per task (`steps`, `gamma`), and training seeds given once or per
//! algorithm.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::env::Task;
use crate::learn::agent::Algorithm;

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
    pub(super) fn tasks(&self) -> Vec<Task> {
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
    pub(super) fn algorithms(&self) -> Vec<Algorithm> {
        match self {
            Seeds::All(_) => Vec::new(),
            Seeds::ByAlgorithm(by) => by.keys().copied().collect(),
        }
    }

    /// Every seed named, with repeats.
    pub(super) fn all(&self) -> Vec<u64> {
        match self {
            Seeds::All(seeds) => seeds.clone(),
            Seeds::ByAlgorithm(by) => by.values().flatten().copied().collect(),
        }
    }
}
