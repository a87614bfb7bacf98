//! A peers manifest (`experiments/peers/<store>.yaml`, issue 50): learners of another library,
//! trained outside repro (`python/peers/`), whose final actors repro evaluates on the episodes
//! of a paper item's runs under a profile and locks in `results/<store>/` (the store is named
//! by the file). A peer run is named like a run of ours, `<task>-<learner>-s<seed>-<id>`, its id
//! the sha256 of its `spec.yaml` (`PeerSpec`): what it was trained with (the learner's
//! settings, its library and version, the steps and seed) and the world, step limit and
//! episodes it is evaluated on, which are the item's runs' own.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::manifest::{Manifest, ManifestError, Metric, MAX_SEEDS};
use super::profiles::check_name;
use super::runs::RunSpec;
use repro_learn::learn::nn::Kernel;
use repro_sim::env::{EnvConfig, Task, WorldOverlay};

/// The folder of the peers manifests, under the manifests' (`experiments/peers/`).
pub const DIR: &str = "peers";

/// A peers manifest as written.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct Written {
    profile: String,
    beside: String,
    task: Task,
    steps: u64,
    seeds: Vec<u64>,
    margins: BTreeMap<Metric, f64>,
    learners: BTreeMap<String, Learner>,
}

/// One learner of another library, as the trainer is to build it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Learner {
    /// The library (`stable-baselines3`).
    pub library: String,
    /// Its class of the learner (`TD3`).
    pub class: String,
    /// Its keyword arguments, as the trainer passes them; `net_arch` (the hidden widths) is
    /// required, since the actor repro evaluates has them.
    pub settings: BTreeMap<String, serde_yaml::Value>,
}

impl Learner {
    /// The hidden widths of its networks (`settings.net_arch`).
    pub fn hidden(&self) -> Result<Vec<usize>, String> {
        let arch = self
            .settings
            .get("net_arch")
            .ok_or("no `net_arch`: the hidden widths of its networks")?;
        let hidden: Vec<usize> = serde_yaml::from_value(arch.clone())
            .map_err(|_| "`net_arch` is a list of widths, such as [64, 64]".to_string())?;
        repro_learn::learn::agent::check_hidden(&hidden).map_err(|m| format!("`net_arch`: {m}"))?;
        Ok(hidden)
    }
}

/// A peers manifest, validated, with the run of the item its peers are evaluated beside.
#[derive(Clone, Debug, PartialEq)]
pub struct Peers {
    pub file: PathBuf,
    /// `results/<store>/`: the file's stem.
    pub store: String,
    pub profile: String,
    /// The paper item whose runs they join (`table6`: `experiments/table6.yaml`).
    pub beside: String,
    pub task: Task,
    pub steps: u64,
    pub seeds: Vec<u64>,
    /// The equivalence margin of each metric the peers are decided on (a rate's, as a fraction).
    pub margins: BTreeMap<Metric, f64>,
    pub learners: BTreeMap<String, Learner>,
    /// The item's first run of `task` under `profile`: the world, step limit, kernel and
    /// evaluation the peers share with it.
    pub reference: RunSpec,
}

/// A peer run's `spec.yaml`: everything that determines it, as far as repro can know.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PeerSpec {
    pub task: Task,
    /// The manifest's name of the learner (`td3`).
    pub learner: String,
    pub library: String,
    /// The library's version that trained it (its `made.yaml`).
    pub version: String,
    pub class: String,
    pub settings: BTreeMap<String, serde_yaml::Value>,
    pub hidden: Vec<usize>,
    pub steps: u64,
    pub seed: u64,
    /// The world it was trained and is evaluated in, and its episodes' step limit.
    pub env: EnvConfig,
    pub max_steps: u32,
    /// Its evaluation: episodes of evaluation seed `eval_seed`, on `kernel`.
    pub episodes: u64,
    pub eval_seed: u64,
    #[serde(default, skip_serializing_if = "Kernel::is_portable")]
    pub kernel: Kernel,
}

/// A trainer's `made.yaml` (`python/peers/`), kept in the run's folder as it was written.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Made {
    pub learner: String,
    pub seed: u64,
    pub steps: u64,
    pub library: String,
    pub version: String,
    /// The world settings its environment was made with (`repro_gym.world_kwargs`).
    pub world: WorldOverlay,
    pub versions: BTreeMap<String, String>,
    pub cpu_model: String,
    pub threads: u32,
    pub wall_seconds: f64,
    /// The steps at which it resumed from a checkpoint (not the run an unbroken one would be).
    pub resumed_at: Vec<u64>,
}

/// A peer run: its name, id and spec.
#[derive(Clone, Debug, PartialEq)]
pub struct PeerRun {
    pub name: String,
    pub id: String,
    pub spec: PeerSpec,
}

impl PeerSpec {
    /// The run this spec is: named `<task>-<learner>-s<seed>-<first 12 hex of its id>`.
    pub fn run(self) -> PeerRun {
        let yaml = serde_yaml::to_string(&self).expect("a peer spec serializes");
        let id = format!("{:x}", Sha256::digest(yaml.as_bytes()));
        let name = format!(
            "{}-{}-s{}-{}",
            self.task.name(),
            self.learner,
            self.seed,
            &id[..12]
        );
        PeerRun {
            name,
            id,
            spec: self,
        }
    }
}

/// Whether the manifest key `key` (`layout::manifest_key`) names a peers manifest.
pub fn is_peers_key(key: &str) -> bool {
    Path::new(key)
        .parent()
        .is_some_and(|p| p.file_name().is_some_and(|n| n == DIR))
}

impl Written {
    /// What serde cannot check of the file as written: a budget, seeds listed once, margins of
    /// rates, learners named as their runs are, with widths; the error names its field.
    fn check(&self) -> Result<(), (String, String)> {
        if self.steps == 0 {
            return Err(("steps".to_string(), "a positive number of env steps".into()));
        }
        if self.seeds.is_empty() || self.seeds.len() > MAX_SEEDS {
            return Err((
                "seeds".to_string(),
                format!("{} seeds; 1 to {MAX_SEEDS}", self.seeds.len()),
            ));
        }
        if let Some(s) = self
            .seeds
            .iter()
            .enumerate()
            .find_map(|(i, s)| self.seeds[..i].contains(s).then_some(s))
        {
            return Err(("seeds".to_string(), format!("seed {s} is listed twice")));
        }
        if self.margins.is_empty() {
            return Err((
                "margins".to_string(),
                "names no metric to decide the peers on".into(),
            ));
        }
        for (metric, margin) in &self.margins {
            if !(metric.is_rate() && *margin > 0.0 && *margin < 1.0) {
                return Err((
                    format!("margins.{}", metric.name()),
                    format!("{margin}: a margin is a rate's, a fraction in (0, 1)"),
                ));
            }
        }
        if self.learners.is_empty() {
            return Err(("learners".to_string(), "names no learner".into()));
        }
        for (name, learner) in &self.learners {
            let field = format!("learners.{name}");
            let word = !name.is_empty()
                && name.len() <= 40
                && name
                    .bytes()
                    .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit());
            if !word {
                return Err((
                    field,
                    "a learner's name is lower-case letters and digits, at most 40 (it names \
                     its runs)"
                        .into(),
                ));
            }
            learner
                .hidden()
                .map_err(|m| (format!("{field}.settings"), m))?;
        }
        Ok(())
    }
}

impl Peers {
    /// Loads and validates the peers manifest at `path` (`experiments/peers/<store>.yaml`),
    /// with the item it names beside it (`experiments/<beside>.yaml`).
    pub fn load(path: &Path) -> Result<Self, ManifestError> {
        let invalid = |field: &str, message: String| ManifestError::Invalid {
            file: path.to_path_buf(),
            field: field.to_string(),
            message,
        };
        let text = crate::read_yaml(path, "peers manifest")?;
        repro_io::check_yaml_text(&text).map_err(|message| ManifestError::Parse {
            file: path.to_path_buf(),
            message,
        })?;
        let w: Written = serde_yaml::from_str(&text).map_err(|e| ManifestError::Parse {
            file: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let store = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default()
            .to_string();
        check_name(&store).map_err(|m| invalid("(its file name: the store's)", m))?;
        if path
            .parent()
            .and_then(Path::file_name)
            .is_none_or(|n| n != DIR)
        {
            return Err(invalid(
                "(its folder)",
                format!("a peers manifest lies in the manifests' `{DIR}/` folder"),
            ));
        }
        let experiments = path
            .parent()
            .and_then(Path::parent)
            .unwrap_or(Path::new(""));
        w.check()
            .map_err(|(field, message)| invalid(&field, message))?;
        let item = experiments.join(format!("{}.yaml", w.beside));
        check_name(&w.beside).map_err(|m| invalid("beside", m))?;
        let manifest = Manifest::load_for(&item, &w.profile)?;
        let reference = manifest
            .resolve(&w.profile)
            .into_iter()
            .find(|r| r.train.task == w.task)
            .ok_or_else(|| {
                invalid(
                    "task",
                    format!(
                        "{} has no {} run under profile {}",
                        item.display(),
                        w.task.name(),
                        w.profile
                    ),
                )
            })?;
        Ok(Self {
            file: path.to_path_buf(),
            store,
            profile: w.profile,
            beside: w.beside,
            task: w.task,
            steps: w.steps,
            seeds: w.seeds,
            margins: w.margins,
            learners: w.learners,
            reference,
        })
    }

    /// The spec of `learner`'s run of `seed`, trained by `version` of its library.
    pub fn spec(&self, learner: &str, seed: u64, version: &str) -> PeerSpec {
        let l = &self.learners[learner];
        let r = &self.reference;
        PeerSpec {
            task: self.task,
            learner: learner.to_string(),
            library: l.library.clone(),
            version: version.to_string(),
            class: l.class.clone(),
            settings: l.settings.clone(),
            hidden: l.hidden().expect("validated"),
            steps: self.steps,
            seed,
            env: r.train.env,
            max_steps: r.train.max_steps,
            episodes: r.eval_episodes,
            eval_seed: r.eval_seed,
            kernel: r.train.kernel,
        }
    }

    /// Every (learner, seed) the manifest declares: seed by seed, each learner in name order.
    pub fn pairs(&self) -> Vec<(&str, u64)> {
        self.seeds
            .iter()
            .flat_map(|&s| self.learners.keys().map(move |l| (l.as_str(), s)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sb3() -> Peers {
        let root = crate::repo();
        Peers::load(&root.join("experiments/peers/sb3.yaml")).unwrap()
    }

    fn setting(l: &Learner, key: &str) -> f64 {
        l.settings[key].as_f64().unwrap_or_else(|| panic!("{key}"))
    }

    /// SB3's TD3 and DDPG are the reference's own learners setting by setting (issue 50: "the
    /// reference's settings matched field by field"): each SB3 keyword against the field of
    /// the reference's Table 6 training spec of the same algorithm.
    #[test]
    fn the_sb3_td3_and_ddpg_settings_are_the_reference_runs_own() {
        let peers = sb3();
        let item = crate::repo().join("experiments/table6.yaml");
        let runs = Manifest::load_for(&item, "reference")
            .unwrap()
            .resolve("reference");
        for name in ["td3", "ddpg"] {
            let l = &peers.learners[name];
            let ours = &runs
                .iter()
                .find(|r| r.train.task == Task::Tracking && r.train.algorithm.name() == name)
                .unwrap()
                .train;
            let a = &ours.agent;
            assert_eq!(setting(l, "learning_rate") as f32, a.lr_actor, "{name}");
            assert_eq!(setting(l, "learning_rate") as f32, a.lr_critic, "{name}");
            assert_eq!(setting(l, "gamma") as f32, a.gamma, "{name}");
            assert_eq!(setting(l, "tau") as f32, a.tau, "{name}");
            assert_eq!(setting(l, "batch_size"), ours.batch as f64, "{name}");
            assert_eq!(setting(l, "learning_starts"), ours.warmup as f64, "{name}");
            assert_eq!(
                setting(l, "buffer_size"),
                ours.replay_capacity as f64,
                "{name}"
            );
            assert_eq!(
                setting(l, "action_noise_sigma") as f32,
                ours.exploration_sigma,
                "{name}"
            );
            assert_eq!(l.hidden().unwrap(), a.hidden, "{name}");
            // One update per env step, as ours after the warm-up.
            assert_eq!(setting(l, "train_freq"), 1.0, "{name}");
            assert_eq!(setting(l, "gradient_steps"), 1.0, "{name}");
            match a.target_noise {
                Some(noise) => {
                    assert_eq!(setting(l, "policy_delay"), f64::from(a.policy_delay));
                    assert_eq!(setting(l, "target_policy_noise") as f32, noise.sigma);
                    assert_eq!(setting(l, "target_noise_clip") as f32, noise.clip);
                }
                // SB3's DDPG is its TD3 with one critic, no delay and no target noise: it
                // takes none of the three.
                None => {
                    assert_eq!((a.critics, a.policy_delay), (1, 1));
                    for key in ["policy_delay", "target_policy_noise", "target_noise_clip"] {
                        assert!(!l.settings.contains_key(key), "{name}: {key}");
                    }
                }
            }
        }
        // The peers share the reference's tracking world, step limit and evaluation.
        let r = &peers.reference;
        assert_eq!(
            (r.train.task, r.eval_episodes, r.eval_seed),
            (Task::Tracking, 10_000, 0)
        );
        let spec = peers.spec("sac", 3, "2.9.2");
        assert_eq!((spec.env, spec.max_steps), (r.train.env, r.train.max_steps));
    }

    #[test]
    fn a_peer_run_is_named_by_its_spec() {
        let peers = sb3();
        let a = peers.spec("td3", 0, "2.9.2").run();
        assert!(a.name.starts_with("tracking-td3-s0-"), "{}", a.name);
        assert!(a.name.ends_with(&a.id[..12]));
        assert_ne!(
            a.id,
            peers.spec("td3", 0, "2.9.3").run().id,
            "the version is part of it"
        );
        assert_ne!(a.id, peers.spec("td3", 1, "2.9.2").run().id);
        assert_eq!(
            peers.pairs().len(),
            peers.seeds.len() * peers.learners.len()
        );
        assert!(is_peers_key("experiments/peers/sb3.yaml"));
        assert!(!is_peers_key("experiments/table6.yaml"));
    }

    #[test]
    fn a_bad_peers_manifest_is_refused_naming_its_field() {
        let dir = repro_io::TempDir::new();
        let experiments = crate::repo().join("experiments");
        let here = dir.path().join("experiments");
        std::fs::create_dir_all(here.join(DIR)).unwrap();
        std::fs::copy(experiments.join("table6.yaml"), here.join("table6.yaml")).unwrap();
        copy_dir(&experiments.join("profiles"), &here.join("profiles"));
        let good = std::fs::read_to_string(experiments.join("peers/sb3.yaml")).unwrap();
        let cases = [
            ("steps: 400000", "steps: 0", "field `steps`"),
            (
                "seeds: [0, 1, 2, 3, 4]",
                "seeds: [0, 1, 1]",
                "seed 1 is listed twice",
            ),
            (
                "net_arch: [64, 64]\n  ddpg",
                "net_arch: [0]\n  ddpg",
                "learners.td3.settings",
            ),
            ("profile: reference", "profile: refernce", "refernce"),
            ("beside: table6", "beside: table9", "table9.yaml"),
            (
                "task: tracking",
                "task: whole_period",
                "has no whole_period run",
            ),
            ("learners:", "learnerz:", "unknown field `learnerz`"),
            (
                "collision_rate: 0.02",
                "collision_rate: 2",
                "margins.collision_rate",
            ),
            ("collision_rate: 0.02", "final_q: 0.02", "margins.final_q"),
        ];
        for (from, to, wanted) in cases {
            assert!(good.contains(from), "{from}");
            let file = here.join(DIR).join("sb3.yaml");
            std::fs::write(&file, good.replacen(from, to, 1)).unwrap();
            let e = repro_io::error_chain(&Peers::load(&file).unwrap_err());
            assert!(e.contains(wanted), "{to}: {e}");
        }
        std::fs::write(here.join("sb3.yaml"), &good).unwrap();
        let e = Peers::load(&here.join("sb3.yaml")).unwrap_err().to_string();
        assert!(e.contains("`peers/` folder"), "{e}");
    }

    fn copy_dir(from: &Path, to: &Path) {
        std::fs::create_dir_all(to).unwrap();
        for e in std::fs::read_dir(from).unwrap() {
            let e = e.unwrap();
            if e.file_type().unwrap().is_dir() {
                copy_dir(&e.path(), &to.join(e.file_name()));
            } else {
                std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
            }
        }
    }
}
