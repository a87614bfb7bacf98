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

use crate::profiles::{Profile, Profiles};
use repro_learn::learn::agent::Algorithm;
use repro_sim::env::{EnvConfig, Task, WorldOverlay};
use repro_sim::scenario::Scenario;

/// A manifest composed for everything downstream: the file as written ([`ManifestFile`]) with
/// the profiles that run on its item (`experiments/profiles/profiles.yaml`) and their bands
/// (`experiments/profiles/bands/`), made once by `Manifest::load` and validated as a whole. The
/// fields marked *composed* come from the profiles, never from the manifest's file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Manifest {
    /// What of the paper this reproduces.
    pub reproduces: Reproduces,
    /// The training runs it needs: per task, the algorithms (times the seeds).
    pub needs: Vec<Need>,
    /// *Composed*: the paper profile's training settings; other profiles overlay them.
    pub training: Training,
    /// The item's own evaluation (Table 7's 20,000 episodes) over the paper profile's; a
    /// profile's own overlays it.
    pub evaluation: Evaluation,
    /// *Composed*: the paper profile's departures from SPEC's world (none); other profiles
    /// overlay them, field by field. They are part of every run's spec (and so its name), and
    /// the derived evaluations (Table 7, Figures 9–10, scripted rows) run in the same world;
    /// docs/CHOICES.md says which profile takes which, and why.
    pub world: WorldOverlay,
    /// *Composed*: the paper profile's training seeds (the item's own where it has them).
    pub seeds: Vec<u64>,
    /// *Composed*: the profiles that run on this item, by name (`paper`, `reference`, `smoke`
    /// and the optional ones whose `items` name it), each as it overlays the paper profile
    /// (with the item's own seeds, where it has them).
    pub profiles: BTreeMap<String, Profile>,
    /// The cells this manifest checks against the paper, with their bands.
    pub checks: Vec<Check>,
    /// Faults of the paper that bear on this table or figure, and what the project does.
    pub faults: Vec<Fault>,
    /// Fixed-start scenario files the figure runs, relative to the manifest.
    pub scenarios: Vec<PathBuf>,
    /// Whole-period evaluations of controllers built from the trained actors (Table 7).
    pub whole_period: Option<WholePeriod>,
    /// The paper's qualitative claims this item bears on, each decided on our runs.
    pub claims: Vec<Claim>,
    /// Scripted controllers evaluated on the same episodes, a yardstick row of the table.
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

/// Table 7's comparison: each method evaluated on the same whole-period episodes, per seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WholePeriod {
    /// The algorithm whose actors the methods use.
    pub algorithm: Algorithm,
    pub methods: Vec<Method>,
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

/// One checked cell: the paper's value and the band ours must fall in, per profile.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    /// The row: an algorithm (`ddpg`, `td3`, `ddpg3c`) or a method (`two_stage`, `single_stage`).
    pub row: Row,
    /// The metric of the column (`collision_rate`, `coverage`, `tracking_success`, …).
    pub metric: Metric,
    /// The paper's value.
    pub paper: f64,
    /// *Composed*: `[low, high]` by profile, from `experiments/profiles/bands/<profile>.yaml`; a
    /// profile without a band does not check the cell.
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
        let text = crate::read_yaml(path, "manifest")?;
        let profiles = Profiles::load(path.parent().unwrap_or(Path::new("")))?;
        Self::parse(&text, path, &profiles)
    }

    /// Parses `text`, composes it with `profiles` and validates it; `file` names it in errors,
    /// and scenario paths are relative to its directory.
    pub fn parse(text: &str, file: &Path, profiles: &Profiles) -> Result<Self, ManifestError> {
        repro_io::check_yaml_text(text).map_err(|message| ManifestError::Parse {
            file: file.to_path_buf(),
            message,
        })?;
        let written: ManifestFile =
            serde_yaml::from_str(text).map_err(|e| ManifestError::Parse {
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
                message: repro_io::error_chain(&e),
            })?;
        }
        Ok(m)
    }
}

mod compose;
mod validate;
mod written;
pub use written::{CheckFile, ManifestFile};
// The vocabulary and the settings a manifest is written in, under the manifest's name too.
pub use crate::settings::{Budget, Evaluation, PerTask, Seeds, Training};
pub use crate::vocabulary::{check_item, Facets, Kind, Method, Metric, Row, Scripted};
pub use validate::MAX_SEEDS;

#[cfg(test)]
mod tests;
