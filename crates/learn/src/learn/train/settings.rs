//! The training settings a run may depart in from SPEC §4, declared once (issue 36), as
//! `WorldOverlay` declares the world's: [`Settings`] is what a manifest's `training:` gives for
//! one task (`experiment::manifest::Training::for_task`), what the flags of `repro train` give
//! and what `repro plan --commands` writes back (`to_flags`), and `apply` is the one place a
//! setting reaches a run's spec. A test walks every setting through all of them.

use serde::{Deserialize, Serialize};

use super::{Exploration, TrainSpec};
use crate::learn::nn::Kernel;

/// Departures from SPEC §4's training; an absent field keeps the value `TrainSpec::new` gives.
/// Each field is named as the spec's field it sets (`gamma` is the agent's).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub batch: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hidden: Option<Vec<usize>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub warmup: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replay_capacity: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exploration_sigma: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exploration: Option<Exploration>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ou_theta: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reward_scale: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kernel: Option<Kernel>,
}

/// Every training setting's field, in the struct's order; a test holds them to its fields, and
/// the flag of each is `--` and its field with hyphens.
pub const FIELDS: [&str; 11] = [
    "steps",
    "batch",
    "hidden",
    "warmup",
    "replay_capacity",
    "gamma",
    "exploration_sigma",
    "exploration",
    "ou_theta",
    "reward_scale",
    "kernel",
];

/// The flag of a training setting's field.
pub fn flag_of(field: &str) -> Option<String> {
    FIELDS
        .contains(&field)
        .then(|| format!("--{}", field.replace('_', "-")))
}

impl Settings {
    /// `spec` with these departures.
    pub fn apply(&self, spec: &mut TrainSpec) {
        spec.steps = self.steps.unwrap_or(spec.steps);
        spec.batch = self.batch.unwrap_or(spec.batch);
        if let Some(h) = &self.hidden {
            spec.agent.hidden = h.clone();
        }
        spec.warmup = self.warmup.unwrap_or(spec.warmup);
        spec.replay_capacity = self.replay_capacity.unwrap_or(spec.replay_capacity);
        spec.agent.gamma = self.gamma.unwrap_or(spec.agent.gamma);
        spec.exploration_sigma = self.exploration_sigma.unwrap_or(spec.exploration_sigma);
        spec.exploration = self.exploration.unwrap_or(spec.exploration);
        spec.ou_theta = self.ou_theta.unwrap_or(spec.ou_theta);
        spec.reward_scale = self.reward_scale.unwrap_or(spec.reward_scale);
        spec.kernel = self.kernel.unwrap_or(spec.kernel);
    }

    /// The settings that give `spec`'s training on a fresh spec of its task, algorithm and seed:
    /// the budget, batch, widths, warm-up and replay always (a reader of a command sees them),
    /// the others where they depart from SPEC §4.
    pub fn of(spec: &TrainSpec) -> Settings {
        let base = TrainSpec::new(spec.task, spec.algorithm, spec.steps, spec.batch, spec.seed);
        fn given<T: PartialEq + Clone>(here: &T, base: &T) -> Option<T> {
            (here != base).then(|| here.clone())
        }
        Settings {
            steps: Some(spec.steps),
            batch: Some(spec.batch),
            hidden: Some(spec.agent.hidden.clone()),
            warmup: Some(spec.warmup),
            replay_capacity: Some(spec.replay_capacity),
            gamma: given(&spec.agent.gamma, &base.agent.gamma),
            exploration_sigma: given(&spec.exploration_sigma, &base.exploration_sigma),
            exploration: given(&spec.exploration, &base.exploration),
            ou_theta: given(&spec.ou_theta, &base.ou_theta),
            reward_scale: given(&spec.reward_scale, &base.reward_scale),
            kernel: given(&spec.kernel, &base.kernel),
        }
    }

    /// The settings given, as the command-line words of `repro train` that set them, in the
    /// fields' order (`--steps 400000 --gamma 0.95 …`).
    pub fn to_flags(&self) -> Vec<String> {
        let value = |field: &str| -> Option<String> {
            match field {
                "steps" => self.steps.map(|v| v.to_string()),
                "batch" => self.batch.map(|v| v.to_string()),
                "hidden" => self
                    .hidden
                    .as_ref()
                    .map(|h| h.iter().map(usize::to_string).collect::<Vec<_>>().join(",")),
                "warmup" => self.warmup.map(|v| v.to_string()),
                "replay_capacity" => self.replay_capacity.map(|v| v.to_string()),
                "gamma" => self.gamma.map(|v| v.to_string()),
                "exploration_sigma" => self.exploration_sigma.map(|v| v.to_string()),
                "exploration" => self.exploration.map(|e| e.name().to_string()),
                "ou_theta" => self.ou_theta.map(|v| v.to_string()),
                "reward_scale" => self.reward_scale.map(|v| v.to_string()),
                "kernel" => self.kernel.map(|k| k.name().to_string()),
                other => unreachable!("`{other}` is in FIELDS but has no value here"),
            }
        };
        FIELDS
            .iter()
            .filter_map(|f| Some([flag_of(f)?, value(f)?]))
            .flatten()
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::Task;
    use crate::learn::agent::Algorithm;

    /// Every setting given, each at a value of its own that SPEC does not give.
    pub(crate) fn every_setting() -> Settings {
        Settings {
            steps: Some(12_345),
            batch: Some(96),
            hidden: Some(vec![48, 24]),
            warmup: Some(777),
            replay_capacity: Some(54_321),
            gamma: Some(0.93),
            exploration_sigma: Some(0.27),
            exploration: Some(Exploration::Ou),
            ou_theta: Some(0.3),
            reward_scale: Some(0.5),
            kernel: Some(Kernel::Native),
        }
    }

    #[test]
    fn every_setting_is_declared_reaches_the_spec_and_reads_back() {
        let s = every_setting();
        let yaml: serde_yaml::Mapping =
            serde_yaml::from_value(serde_yaml::to_value(&s).unwrap()).unwrap();
        let fields: Vec<&str> = yaml.keys().map(|k| k.as_str().unwrap()).collect();
        assert_eq!(fields, FIELDS, "every field declared, in order");
        let mut spec = TrainSpec::new(Task::Tracking, Algorithm::Ddpg3c, 1, 1, 3);
        s.apply(&mut spec);
        assert_eq!(Settings::of(&spec), s);
        assert_eq!(s.to_flags().len(), 2 * FIELDS.len());
        // A spec at SPEC's values gives the settings every command states, and no other.
        let plain = TrainSpec::new(Task::Search, Algorithm::Td3, 5000, 64, 0);
        assert_eq!(
            Settings::of(&plain).to_flags().join(" "),
            "--steps 5000 --batch 64 --hidden 400,300 --warmup 10000 --replay-capacity 1000000"
        );
    }
}
