//! The settings a manifest's item and a profile give (`Training`, `Evaluation`), settings given
//! once or per task (every training setting), and training seeds given once or per algorithm.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use repro_learn::learn::agent::Algorithm;
use repro_learn::learn::train::Settings;
use repro_sim::env::Task;

/// A manifest's or a profile's `training:`, made from the one declaration of the training
/// settings (`repro_learn::training_settings!`): each setting once for every task, or one per
/// task (`{search: 240000, tracking: 400000}`), which must then name every task the manifest
/// needs; absent fields keep SPEC §4's values.
macro_rules! define_training {
    ($($(#[doc = $doc:literal])* $field:ident: $ty:ty => $($path:ident).+, $when:ident, $what:literal;)*) => {
        #[derive(Clone, Debug, Default, PartialEq, Serialize)]
        pub struct Training {
            $(
                $(#[doc = $doc])*
                pub $field: Option<PerTask<$ty>>,
            )*
        }

        /// Read key by key, so that an error names its setting (`training: kernel: unknown
        /// variant`), which a derive cannot where every value may be one or one per task.
        impl<'de> Deserialize<'de> for Training {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                struct Visitor;
                impl<'de> serde::de::Visitor<'de> for Visitor {
                    type Value = Training;
                    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                        f.write_str("a mapping of training settings")
                    }
                    fn visit_map<A: serde::de::MapAccess<'de>>(
                        self,
                        mut map: A,
                    ) -> Result<Training, A::Error> {
                        use serde::de::Error;
                        const FIELDS: &[&str] = &[$(stringify!($field)),*];
                        let mut out = Training::default();
                        while let Some(name) = map.next_key::<String>()? {
                            $(if name == stringify!($field) {
                                if out.$field.is_some() {
                                    return Err(A::Error::custom(format!(
                                        "duplicate entry with key \"{name}\""
                                    )));
                                }
                                // Read whole, then as the setting: its error names it.
                                let value: serde_yaml::Value = map.next_value()?;
                                out.$field = serde_yaml::from_value(value)
                                    .map_err(|e| A::Error::custom(format!("{name}: {e}")))?;
                                continue;
                            })*
                            return Err(A::Error::unknown_field(&name, FIELDS));
                        }
                        Ok(out)
                    }
                }
                d.deserialize_map(Visitor)
            }
        }

        impl Training {
            /// These settings over `base`'s, field by field (a profile's over the paper's, a
            /// profile's over the one it `extends`).
            pub fn over(&self, base: &Training) -> Training {
                Training {$(
                    $field: self.$field.clone().or_else(|| base.$field.clone()),
                )*}
            }

            /// The settings of `task`'s runs (`learn::train::Settings`: one type for a
            /// manifest's training, `repro train`'s flags and what a command writes back); a
            /// per-task setting that leaves `task` out gives none (`validate` refuses such a
            /// manifest).
            pub fn for_task(&self, task: Task) -> Settings {
                Settings {$(
                    $field: self.$field.as_ref().and_then(|v| v.of(task)),
                )*}
            }

            /// Each setting given per task: its field, what an error calls it, and the tasks
            /// it names.
            pub(crate) fn per_task(&self) -> Vec<(&'static str, &'static str, Vec<Task>)> {
                let mut out = Vec::new();
                $(if let Some(v) = &self.$field {
                    out.push((stringify!($field), $what, v.tasks()));
                })*
                out
            }
        }
    };
}

repro_learn::training_settings!(define_training);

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

impl<T: Clone> PerTask<T> {
    /// The setting of a `task` run; `None` where a per-task setting does not name it.
    pub fn of(&self, task: Task) -> Option<T> {
        match self {
            PerTask::All(x) => Some(x.clone()),
            PerTask::ByTask(by_task) => by_task.get(&task).cloned(),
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
