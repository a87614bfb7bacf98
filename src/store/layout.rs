//! Where everything lives: the file names of a run's folder, the folders and files of a
//! profile (`results/<profile>/`), and the derived files' paths. Every path of the store is
//! written here once; training, the store and the report read them from here, so the report
//! needs nothing of training to find what it reads.

use std::path::{Path, PathBuf};

use crate::env::EnvConfig;
use crate::experiment::manifest::{Manifest, Method, ScriptedRow};

/// A run's final actor.
pub const ACTOR_FILE: &str = "actor.safetensors";
/// A run's final critics.
pub const CRITICS_FILE: &str = "critics.safetensors";
/// One row per finished training episode.
pub const EPISODES_FILE: &str = "episodes.csv";
/// The mean target y per block of updates.
pub const Q_FILE: &str = "q.csv";
/// The final actor's evaluation.
pub const METRICS_FILE: &str = "metrics.yaml";
/// The resolved training spec; its sha256 is the run's id.
pub const SPEC_FILE: &str = "spec.yaml";
/// Commit, rustc, CPU, kernel and wall time: not hashed (the wall time varies).
pub const PROVENANCE_FILE: &str = "provenance.yaml";

/// The artifacts a finished run is made of, all hashed.
pub const ARTIFACTS: [&str; 6] = [
    ACTOR_FILE,
    CRITICS_FILE,
    EPISODES_FILE,
    Q_FILE,
    METRICS_FILE,
    SPEC_FILE,
];

/// The checkpoint of a run being made (networks, optimizers, replay), in its `scratch/`.
pub fn checkpoint_path(dir: &Path) -> PathBuf {
    dir.join("scratch").join("checkpoint.safetensors")
}

/// Whether a run directory holds a finished run, a checkpoint, or nothing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Done,
    Partial,
    Missing,
}

impl Status {
    pub fn of(dir: &Path) -> Self {
        let done = [ACTOR_FILE, SPEC_FILE, METRICS_FILE]
            .iter()
            .all(|f| dir.join(f).is_file());
        if done {
            Status::Done
        } else if checkpoint_path(dir).is_file() {
            Status::Partial
        } else {
            Status::Missing
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Status::Done => "done",
            Status::Partial => "partial (resumes from its checkpoint)",
            Status::Missing => "missing",
        }
    }
}

/// The folder of a profile's runs, one folder per run inside.
pub const RUNS_DIR: &str = "runs";

/// The folder of a profile's runs.
pub fn runs_dir(results: &Path, profile: &str) -> PathBuf {
    results.join(profile).join(RUNS_DIR)
}

/// The advisory lock file of a profile: `repro run` holds it while it makes and records runs.
pub const STORE_LOCK: &str = ".store-lock";

/// The lock of a profile: every run and derived file with the hashes of its artifacts.
pub const LOCK_FILE: &str = "repro.lock";

pub fn lock_path(results: &Path, profile: &str) -> PathBuf {
    results.join(profile).join(LOCK_FILE)
}

/// The folder of what is derived from a profile's runs (Table 7, Figures 9–10, scripted rows).
pub const DERIVED_DIR: &str = "derived";
/// The report's outputs in a profile's folder.
pub const REPORT_FILE: &str = "REPORT.md";
pub const TABLES_DIR: &str = "tables";
pub const FIGURES_DIR: &str = "figures";

/// What may sit at a profile's top level beside what the lock lists: the report's outputs (not
/// locked: `repro report` remakes them from the locked artifacts) and the store's advisory lock.
pub const PROFILE_ENTRIES: [&str; 8] = [
    LOCK_FILE,
    REPORT_STAGING,
    RUNS_DIR,
    DERIVED_DIR,
    REPORT_FILE,
    TABLES_DIR,
    FIGURES_DIR,
    STORE_LOCK,
];

/// Where `repro report` makes its outputs before it moves them into place.
pub const REPORT_STAGING: &str = ".report-staging";

/// The path under a profile's folder of what is derived for `manifest`: `derived/table7/…`.
pub fn derived_dir(manifest: &Manifest) -> String {
    format!(
        "{DERIVED_DIR}/{}",
        manifest.reproduces.paper.to_lowercase().replace(' ', "")
    )
}

/// The metrics file of a scripted row, relative to the profile's folder.
/// In SPEC's world (as the row's task reads it) the name is `scripted-<policy>`; in another it
/// ends with the first 8 hex of the sha256 of that world, so that a profile whose world changes
/// makes its yardsticks again instead of keeping those of the world before.
pub fn scripted_metrics_path(manifest: &Manifest, row: &ScriptedRow, world: &EnvConfig) -> String {
    use sha2::{Digest, Sha256};
    let world = world.for_task(row.task);
    let suffix = if world == EnvConfig::default() {
        String::new()
    } else {
        let yaml = serde_yaml::to_string(&world).expect("a world serializes");
        format!(
            "-{}",
            &format!("{:x}", Sha256::digest(yaml.as_bytes()))[..8]
        )
    };
    format!(
        "{}/scripted-{}{suffix}.metrics.yaml",
        derived_dir(manifest),
        row.policy.name()
    )
}

/// The metrics file of a whole-period method for one seed, relative to the profile's folder.
pub fn method_metrics_path(manifest: &Manifest, method: Method, seed: u64) -> String {
    format!(
        "{}/{}-s{seed}.metrics.yaml",
        derived_dir(manifest),
        method.name()
    )
}

/// What made a whole-period method's metrics and traces of one seed (the actors' hashes, the
/// protocol, the world, the scenarios), relative to the profile's folder.
pub fn method_inputs_path(manifest: &Manifest, method: Method, seed: u64) -> String {
    format!(
        "{}/{}-s{seed}.inputs.yaml",
        derived_dir(manifest),
        method.name()
    )
}

/// The trace of a whole-period method from a fixed start, relative to the profile's folder.
pub fn trace_path(manifest: &Manifest, scenario: &Path, method: Method, seed: u64) -> String {
    let name = scenario.file_stem().unwrap_or_default().to_string_lossy();
    format!(
        "{}/{name}-{}-s{seed}.csv",
        derived_dir(manifest),
        method.name()
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::Task;
    use crate::experiment::manifest::Scripted;

    #[test]
    fn a_scripted_row_is_named_by_the_world_its_task_reads() {
        let text = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/table6.yaml"),
        )
        .unwrap();
        let m = Manifest::parse(&text, Path::new("table6.yaml")).unwrap();
        let row = |policy, task| ScriptedRow {
            policy,
            task,
            episodes: 10,
        };
        let (pursuit, lawnmower) = (
            row(Scripted::Pursuit, Task::Tracking),
            row(Scripted::Lawnmower, Task::Search),
        );
        let spec = EnvConfig::default();
        let departed = EnvConfig {
            proximity_unit: 200.0,
            ..spec
        };
        let plain = "derived/table6/scripted-pursuit.metrics.yaml";
        assert_eq!(scripted_metrics_path(&m, &pursuit, &spec), plain);
        let named = scripted_metrics_path(&m, &pursuit, &departed);
        assert!(named.starts_with("derived/table6/scripted-pursuit-") && named != plain);
        assert_eq!(named.len(), plain.len() + 9, "{named}");
        // Search reads neither the proximity unit nor the offset range.
        assert_eq!(
            scripted_metrics_path(&m, &lawnmower, &departed),
            "derived/table6/scripted-lawnmower.metrics.yaml"
        );
    }
}
