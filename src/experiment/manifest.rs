//! Manifests: one YAML file per paper table or figure under `experiments/`, saying what it
//! reproduces, on which task, with which algorithms, seeds and budgets, the paper's values with
//! a tolerance band per profile, and the paper's faults and the choices made about them.
//!
//! A manifest is parsed strictly (`deny_unknown_fields`; errors name the file, the field, the
//! line and column) and expanded once, for one profile, into fully resolved runs that everything
//! downstream takes. A run is named by the sha256 of its canonical resolved training spec, so two
//! manifests that need the same training share one run.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::profiles::Profiles;
use crate::env::{EnvConfig, Task, WorldOverlay};
use crate::experiment::scenario::Scenario;
use crate::learn::agent::Algorithm;
use crate::learn::nn::Kernel;
use crate::learn::train::{Exploration, Settings};

/// A manifest: as written (`experiments/*.yaml`: what the item reproduces, needs, checks and
/// claims, and where it differs from every profile), composed with the profiles that run on its
/// item (`experiments/profiles/profiles.yaml`) and their bands (`experiments/profiles/bands/`) when it is loaded
/// (`Manifest::compose`). The fields marked *composed* are never written in a manifest (an
/// unknown field there); everything downstream reads the composed manifest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// What of the paper this reproduces.
    pub reproduces: Reproduces,
    /// The training runs it needs: per task, the algorithms (times the seeds).
    pub needs: Vec<Need>,
    /// *Composed*: the paper profile's training settings; other profiles overlay them.
    #[serde(skip_deserializing)]
    pub training: Training,
    /// The item's own evaluation where it differs from the paper profile's (Table 7's 20,000
    /// episodes); composed over the paper profile's, and a profile's own overlays it.
    #[serde(default)]
    pub evaluation: Evaluation,
    /// *Composed*: the paper profile's departures from SPEC's world (none); other profiles
    /// overlay them, field by field. They are part of every run's spec (and so its name), and
    /// the derived evaluations (Table 7, Figures 9–10, scripted rows) run in the same world;
    /// docs/CHOICES.md says which profile takes which, and why.
    #[serde(skip_deserializing)]
    pub world: WorldOverlay,
    /// The item's own training seeds as written, for every profile (Figures 9–10 draw one
    /// run); absent, each profile's own.
    #[serde(rename = "seeds", default, skip_serializing)]
    pub own_seeds: Option<Vec<u64>>,
    /// *Composed*: the paper profile's training seeds (the item's own where it has them).
    #[serde(skip_deserializing)]
    pub seeds: Vec<u64>,
    /// *Composed*: the profiles that run on this item, by name (`paper`, `reference`, `smoke`
    /// and the optional ones whose `items` name it), each as it overlays the paper profile.
    #[serde(skip_deserializing)]
    pub profiles: BTreeMap<String, Profile>,
    /// The cells this manifest checks against the paper.
    #[serde(default)]
    pub checks: Vec<Check>,
    /// Faults of the paper that bear on this table or figure, and what the project does.
    #[serde(default)]
    pub faults: Vec<Fault>,
    /// Fixed-start scenario files the figure runs, relative to the manifest.
    #[serde(default)]
    pub scenarios: Vec<PathBuf>,
    /// Whole-period evaluations of controllers built from the trained actors (Table 7).
    #[serde(default)]
    pub whole_period: Option<WholePeriod>,
    /// The paper's qualitative claims this item bears on, each decided on our runs.
    #[serde(default)]
    pub claims: Vec<Claim>,
    /// Scripted controllers evaluated on the same episodes, a yardstick row of the table.
    #[serde(default)]
    pub scripted: Vec<ScriptedRow>,
}

/// A claim that orders rows by a metric: `metric(descending[0]) > metric(descending[1]) > …`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// The claim in the paper's words, with where it is made.
    pub says: String,
    /// The metric that decides it.
    pub metric: Metric,
    /// Rows from the largest value to the smallest.
    pub descending: Vec<Row>,
}

/// A scripted controller's row: evaluated once (it does not depend on a training seed) on
/// episodes `0..episodes` of the manifest's evaluation seed, a superset of the learned rows'.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScriptedRow {
    pub policy: Scripted,
    /// The task it is evaluated on.
    pub task: Task,
    /// Episodes (the paper's counts: 10,000, or 20,000 for the whole period).
    pub episodes: u64,
}

/// The scripted controllers of `scripted.rs`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scripted {
    Lawnmower,
    Pursuit,
    TwoStageScripted,
}

impl Scripted {
    pub fn name(self) -> &'static str {
        match self {
            Scripted::Lawnmower => "lawnmower",
            Scripted::Pursuit => "pursuit",
            Scripted::TwoStageScripted => "two_stage_scripted",
        }
    }

    pub fn spec(self) -> crate::policy::PolicySpec {
        use crate::policy::PolicySpec;
        match self {
            Scripted::Lawnmower => PolicySpec::Lawnmower,
            Scripted::Pursuit => PolicySpec::Pursuit,
            Scripted::TwoStageScripted => PolicySpec::TwoStageScripted,
        }
    }
}

/// Table 7's comparison: each method evaluated on the same whole-period episodes, per seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WholePeriod {
    /// The algorithm whose actors the methods use.
    pub algorithm: Algorithm,
    pub methods: Vec<Method>,
}

/// A whole-period controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Figure 4: the search actor until the target is sensed, the tracking actor while it is.
    TwoStage,
    /// The single-stage actor throughout.
    SingleStage,
}

impl Method {
    pub fn name(self) -> &'static str {
        match self {
            Method::TwoStage => "two_stage",
            Method::SingleStage => "single_stage",
        }
    }

    /// The training tasks whose actors it needs.
    pub fn tasks(self) -> &'static [Task] {
        match self {
            Method::TwoStage => &[Task::Search, Task::Tracking],
            Method::SingleStage => &[Task::SingleStage],
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Need {
    pub task: Task,
    pub algorithms: Vec<Algorithm>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reproduces {
    /// "Table 6", "Figure 8", …
    pub paper: String,
    /// Section of the paper, e.g. "5.2".
    pub section: String,
    /// One line on what it shows.
    pub what: String,
}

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

/// What a profile changes: one entry of `experiments/profiles/profiles.yaml`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    /// The paper items an optional profile runs on (`[Table 5, Table 6, Figure 8]`); `paper`,
    /// `reference` and `smoke` run on every item and name none.
    pub items: Option<Vec<String>>,
    #[serde(default)]
    pub training: Training,
    #[serde(default)]
    pub evaluation: Evaluation,
    /// Departures from SPEC's world.
    #[serde(default)]
    pub world: WorldOverlay,
    /// Training seeds: one list for every algorithm, or one per algorithm (`{ddpg3c: [0, 1],
    /// td3: [0]}`), which must then name every algorithm the manifest needs and no other.
    pub seeds: Option<Seeds>,
    /// Why the profile departs from the paper, where it does.
    pub why: Option<String>,
    /// The training seeds its settings were chosen on (the learning study's): the report also
    /// decides every claim without them, so that a verdict does not rest on the seeds that
    /// picked the settings.
    pub chosen_on_seeds: Option<Vec<u64>>,
}

/// One checked cell: the paper's value and the band ours must fall in, per profile.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Check {
    /// The row: an algorithm (`ddpg`, `td3`, `ddpg3c`) or a method (`two_stage`, `single_stage`).
    pub row: Row,
    /// The metric of the column (`collision_rate`, `coverage`, `tracking_success`, …).
    pub metric: Metric,
    /// The paper's value.
    pub paper: f64,
    /// *Composed*: `[low, high]` by profile, from `experiments/profiles/bands/<profile>.yaml`; a profile
    /// without a band does not check the cell.
    #[serde(skip_deserializing)]
    pub bands: BTreeMap<String, [f64; 2]>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fault {
    /// What the paper says, and why it cannot be right.
    pub fault: String,
    /// What this project does about it.
    pub choice: String,
}

/// The profiles that run on every item; `experiments/profiles/profiles.yaml` declares them and any
/// optional ones.
pub const PROFILES: [&str; 3] = ["paper", "reference", "smoke"];

/// Whether `item` is a paper item such as "Table 6" or "Figure 10": a kind and a number, which
/// becomes a folder name of the store (`derived/table7/`) and nothing that could leave it.
pub(crate) fn check_item(item: &str) -> Result<(), String> {
    let ok = item.split_once(' ').is_some_and(|(kind, number)| {
        matches!(kind, "Table" | "Figure")
            && !number.is_empty()
            && number.len() <= 4
            && number.bytes().all(|b| b.is_ascii_digit())
    });
    if ok {
        Ok(())
    } else {
        Err(format!(
            "{item:?} is not a paper item such as \"Table 6\" or \"Figure 10\""
        ))
    }
}

/// What kind of paper item a manifest reproduces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum ItemKind {
    Table,
    Figure,
}

impl Reproduces {
    /// The item's kind and number ("Table 6": a table, 6); validation guarantees the form.
    pub fn item(&self) -> (ItemKind, u32) {
        let (kind, number) = self.paper.split_once(' ').unwrap_or((&self.paper, ""));
        let kind = if kind == "Table" {
            ItemKind::Table
        } else {
            ItemKind::Figure
        };
        (kind, number.parse().unwrap_or(u32::MAX))
    }

    /// The item as one lower-case word ("Table 7" → `table7`): the folder of what is derived
    /// for it (`store::layout::derived_dir`).
    pub fn stem(&self) -> String {
        self.paper.to_lowercase().replace(' ', "")
    }
}

impl ScriptedRow {
    /// The tag of the world this row runs in, as its task reads it: none in SPEC's world, else
    /// the first 8 hex of the sha256 of that world's YAML, so that a profile whose world
    /// changes makes its yardsticks again instead of keeping those of the world before.
    pub fn world_tag(&self, world: &EnvConfig) -> Option<String> {
        use sha2::{Digest, Sha256};
        let world = world.for_task(self.task);
        (world != EnvConfig::default()).then(|| {
            let yaml = serde_yaml::to_string(&world).expect("a world serializes");
            format!("{:x}", Sha256::digest(yaml.as_bytes()))[..8].to_string()
        })
    }
}

/// A manifest that cannot be read, parsed or validated.
pub type ManifestError = super::InputError;

impl Manifest {
    /// Whether `profile` runs on this item (the required ones always do).
    pub fn defines(&self, profile: &str) -> bool {
        self.profiles.contains_key(profile)
    }

    /// Loads the manifest at `path` to run under `profile`, an error when that profile does not
    /// run on its item: without its overlay the runs would be the paper profile's (millions of
    /// steps).
    pub fn load_for(path: &Path, profile: &str) -> Result<Self, ManifestError> {
        let m = Self::load(path)?;
        if m.defines(profile) {
            return Ok(m);
        }
        let profiles = Profiles::load(path.parent().unwrap_or(Path::new("")))?;
        if profiles.get(profile).is_none() {
            let names: Vec<&str> = profiles.names().collect();
            return Err(ManifestError::Invalid {
                file: profiles.file.clone(),
                field: profile.into(),
                message: format!("no such profile (it declares {})", names.join(", ")),
            });
        }
        Err(ManifestError::Invalid {
            file: path.to_path_buf(),
            field: "reproduces.paper".into(),
            message: format!(
                "profile `{profile}` does not run on {} ({} declares the profiles and the items \
                 each optional one runs on)",
                m.reproduces.paper,
                profiles.file.display()
            ),
        })
    }

    /// Loads the manifest at `path` with the profiles beside it (`profiles.yaml`, `bands/`).
    pub fn load(path: &Path) -> Result<Self, ManifestError> {
        let text = crate::io::read_regular_text(path, crate::io::MAX_YAML_BYTES as u64).map_err(
            |source| ManifestError::Read {
                file: path.to_path_buf(),
                what: "manifest",
                source,
            },
        )?;
        let profiles = Profiles::load(path.parent().unwrap_or(Path::new("")))?;
        Self::parse(&text, path, &profiles)
    }

    /// Parses `text`, composes it with `profiles` and validates it; `file` names it in errors,
    /// and scenario paths are relative to its directory.
    pub fn parse(text: &str, file: &Path, profiles: &Profiles) -> Result<Self, ManifestError> {
        crate::io::check_yaml_text(text).map_err(|message| ManifestError::Parse {
            file: file.to_path_buf(),
            message,
        })?;
        let written: Manifest = serde_yaml::from_str(text).map_err(|e| ManifestError::Parse {
            file: file.to_path_buf(),
            message: compose::with_hint(e.to_string()),
        })?;
        let m = written.compose(file, profiles)?;
        m.validate().map_err(|(field, message)| {
            // A field of a profile is the profiles file's to fix.
            match field.strip_prefix("profiles.") {
                Some(field) => ManifestError::Invalid {
                    file: profiles.file.clone(),
                    field: field.to_string(),
                    message: format!("{message} (composed with {})", file.display()),
                },
                None => ManifestError::Invalid {
                    file: file.to_path_buf(),
                    field,
                    message,
                },
            }
        })?;
        for (i, s) in m.scenarios.iter().enumerate() {
            let path = file.parent().unwrap_or(Path::new("")).join(s);
            Scenario::load(&path, &EnvConfig::default()).map_err(|e| ManifestError::Invalid {
                file: file.to_path_buf(),
                field: format!("scenarios[{i}]"),
                message: crate::io::error_chain(&e),
            })?;
        }
        Ok(m)
    }
}

mod compose;
mod per_task;
mod validate;
mod vocabulary;
pub use per_task::{Budget, PerTask, Seeds};
pub use validate::MAX_SEEDS;
pub use vocabulary::{Facets, Kind, Metric, Row};

#[cfg(test)]
mod tests;
