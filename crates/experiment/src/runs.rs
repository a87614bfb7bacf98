//! A manifest's runs for one profile: the profile's settings over the manifest's, expanded
//! into `RunSpec`s, each named by the sha256 of its canonical training spec, with the
//! self-contained command that makes it.

use std::path::Path;

use sha2::{Digest, Sha256};

use super::manifest::{Manifest, Seeds, Training};
use repro_learn::learn::train::{defaults, Settings, TrainSpec};
use repro_sim::env::{EnvConfig, WorldOverlay};

/// A run a manifest needs, fully resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    /// `<task>-<algorithm>-s<seed>-<first 12 hex of the id>`.
    pub name: String,
    /// sha256 of the canonical YAML of `train`.
    pub id: String,
    pub train: TrainSpec,
    pub eval_episodes: u64,
    pub eval_seed: u64,
}

/// The distinct training seeds of `runs`, ascending (a manifest's runs come task by task, each
/// over all seeds).
pub fn seeds<'a>(runs: impl IntoIterator<Item = &'a RunSpec>) -> Vec<u64> {
    let mut seeds: Vec<u64> = runs.into_iter().map(|r| r.train.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    seeds
}

impl Manifest {
    /// The world of `profile`: SPEC's, with the manifest's and the profile's departures.
    pub fn world_config(&self, profile: &str) -> EnvConfig {
        let overlay = self
            .profiles
            .get(profile)
            .map(|p| p.world)
            .unwrap_or_default();
        overlay.over(&self.world).config()
    }

    /// The training settings of `profile`: the profile's over the manifest's, field by field.
    pub(super) fn training_of(&self, profile: &str) -> Training {
        self.profiles
            .get(profile)
            .map(|p| p.training.over(&self.training))
            .unwrap_or_else(|| self.training.clone())
    }

    /// The manifest with `profile`'s training seeds replaced by `seeds` for every algorithm
    /// (`repro run --seeds`, and the report of a store made so), validated again: the field of
    /// an error is the profile's `seeds`.
    pub fn with_seeds(
        mut self,
        profile: &str,
        seeds: &[u64],
        file: &Path,
    ) -> Result<Self, super::manifest::ManifestError> {
        if let Some(p) = self.profiles.get_mut(profile) {
            p.seeds = Some(Seeds::All(seeds.to_vec()));
        }
        self.validate()
            .map_err(|(field, message)| super::manifest::ManifestError::Invalid {
                file: file.to_path_buf(),
                field,
                message,
            })?;
        Ok(self)
    }

    /// The runs of `profile`: one per (task, algorithm, seed), in manifest order.
    pub fn resolve(&self, profile: &str) -> Vec<RunSpec> {
        let env = self.world_config(profile);
        let overlay = self.profiles.get(profile).cloned().unwrap_or_default();
        let training = self.training_of(profile);
        let episodes = overlay
            .evaluation
            .episodes
            .or(self.evaluation.episodes)
            .unwrap_or(defaults::EVAL_EPISODES);
        let eval_seed = overlay
            .evaluation
            .seed
            .or(self.evaluation.seed)
            .unwrap_or(0);
        let seeds = overlay
            .seeds
            .clone()
            .unwrap_or_else(|| Seeds::All(self.seeds.clone()));
        let mut runs = Vec::new();
        let pairs = self
            .needs
            .iter()
            .flat_map(|n| n.algorithms.iter().map(|&a| (n.task, a)));
        for (task, algorithm) in pairs {
            for &seed in seeds.of(algorithm) {
                let mut train = training.for_task(task).spec(task, algorithm, seed);
                train.env = env.for_task(task);
                runs.push(RunSpec::new(train, episodes, eval_seed));
            }
        }
        runs
    }
}

impl RunSpec {
    pub fn new(train: TrainSpec, eval_episodes: u64, eval_seed: u64) -> Self {
        let id = run_id(&train);
        let name = format!(
            "{}-{}-s{}-{}",
            train.task.name(),
            train.algorithm.name(),
            train.seed,
            &id[..12]
        );
        Self {
            name,
            id,
            train,
            eval_episodes,
            eval_seed,
        }
    }

    /// The self-contained command that makes this run in `dir`.
    pub fn command(&self, dir: &Path) -> String {
        let t = &self.train;
        let words: Vec<String> = Settings::of(t)
            .to_flags()
            .into_iter()
            .chain(["--seed".to_string(), t.seed.to_string()])
            .chain(WorldOverlay::departures(&t.env).to_flags())
            .collect();
        format!(
            "repro train --task {} --algorithm {} {} --threads 1 --eval-episodes {} --eval-seed {} --out {}",
            t.task.name(),
            t.algorithm.name(),
            words.join(" "),
            self.eval_episodes,
            self.eval_seed,
            sh_quote(&dir.to_string_lossy())
        )
    }
}

/// `word` as one POSIX shell word: as it is if it holds only characters no shell treats
/// specially, else single-quoted (a `'` inside becomes `'\''`).
pub fn sh_quote(word: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "_./-=:,+@%".contains(c);
    if !word.is_empty() && word.chars().all(plain) {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}

/// sha256 of the canonical YAML of a training spec (serde's field order is the struct's).
pub fn run_id(spec: &TrainSpec) -> String {
    let canonical = serde_yaml::to_string(spec).expect("a training spec serializes");
    format!("{:x}", Sha256::digest(canonical.as_bytes()))
}
