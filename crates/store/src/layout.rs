//! Where everything lives: the file names of a run's folder, the folders and files of a
//! profile (`results/<profile>/`), and the derived files' paths. Every path of the store is
//! written here once; training, the store and the report read them from here, so the report
//! needs nothing of training to find what it reads.

use std::path::{Path, PathBuf};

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
/// The final actor's evaluation, episode by episode (`make::outcomes`): what `metrics.yaml` is
/// computed from.
pub const OUTCOMES_FILE: &str = "outcomes.parquet";
/// Commit, rustc, CPU, kernel and wall time: not hashed (the wall time varies).
pub const PROVENANCE_FILE: &str = "provenance.yaml";

/// The artifacts a finished run is made of, all hashed.
pub const ARTIFACTS: [&str; 7] = [
    ACTOR_FILE,
    CRITICS_FILE,
    EPISODES_FILE,
    Q_FILE,
    OUTCOMES_FILE,
    METRICS_FILE,
    SPEC_FILE,
];

/// The columns of a run's `episodes.csv` (a peer's too): one row per finished training episode.
pub const EPISODE_COLUMNS: &str = "step,return,length,collided,coverage,final_distance";

/// How a peer run was trained (`python/peers/`: the library's versions, the CPU, the wall time,
/// the steps it resumed at), as its trainer wrote it.
pub const MADE_FILE: &str = "made.yaml";

/// The artifacts of a peer run (`make::peers`), all hashed: no critics and no Q curve (the
/// library's learner is not ours), and how it was trained.
pub const PEER_ARTIFACTS: [&str; 6] = [
    ACTOR_FILE,
    EPISODES_FILE,
    MADE_FILE,
    OUTCOMES_FILE,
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

/// A manifest's key in the lock of a store under `results`: its path from the repository (the
/// folder that holds `results/`: `experiments/table6.yaml`, `x/experiments/table6.yaml`), the
/// same wherever it was given from (`experiments/table6.yaml`, `/abs/repo/experiments/…`,
/// `../repo/experiments/…`), so that one manifest is one entry and two manifests are two. A
/// manifest outside the repository is keyed by its folder's name and its file's.
pub fn manifest_key(manifest: &Path, results: &Path) -> String {
    let whole = std::fs::canonicalize(manifest).unwrap_or_else(|_| manifest.to_path_buf());
    let repo = std::path::absolute(results)
        .ok()
        .and_then(|r| r.parent().map(Path::to_path_buf))
        .map(|r| std::fs::canonicalize(&r).unwrap_or(r));
    let inside = repo.and_then(|r| whole.strip_prefix(r).ok().map(Path::to_path_buf));
    if let Some(rel) = inside.filter(|r| r.components().count() > 0) {
        return rel.to_string_lossy().into_owned();
    }
    let file = whole.file_name().unwrap_or_default().to_string_lossy();
    match whole
        .parent()
        .and_then(Path::file_name)
        .map(|d| d.to_string_lossy())
    {
        Some(dir) => format!("{dir}/{file}"),
        None => file.into_owned(),
    }
}

/// The manifest a lock's key names, in the repository whose `results/` folder is `results`
/// (the folder beside it): the inverse of `manifest_key` for a store made from that repository.
pub fn manifest_of_key(results: &Path, key: &str) -> PathBuf {
    results.parent().unwrap_or(Path::new("")).join(key)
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

/// The folder under a profile's folder of what is derived for a paper item (its stem,
/// `table7`): `derived/table7`.
pub fn derived_dir(item: &str) -> String {
    format!("{DERIVED_DIR}/{item}")
}

/// A snapshot of a run's actor after `step` env steps (`repro train --snapshots`), beside the
/// final actor.
pub fn snapshot_file(step: u64) -> String {
    format!("actor-{step}.safetensors")
}

/// The metrics file of a scripted row (`policy`, in the world `world_tag` names, none for
/// SPEC's), relative to the profile's folder.
pub fn scripted_metrics_path(item: &str, policy: &str, world_tag: Option<&str>) -> String {
    let suffix = world_tag.map(|t| format!("-{t}")).unwrap_or_default();
    format!(
        "{}/scripted-{policy}{suffix}.metrics.yaml",
        derived_dir(item)
    )
}

/// The outcomes file beside a derived metrics file (`two_stage-s0.metrics.yaml` →
/// `two_stage-s0.outcomes.parquet`), relative to the profile's folder.
pub fn outcomes_beside(metrics_rel: &str) -> String {
    let stem = metrics_rel
        .strip_suffix(".metrics.yaml")
        .unwrap_or(metrics_rel);
    format!("{stem}.outcomes.parquet")
}

/// The metrics file of a whole-period method for one seed, relative to the profile's folder.
pub fn method_metrics_path(item: &str, method: &str, seed: u64) -> String {
    format!("{}/{method}-s{seed}.metrics.yaml", derived_dir(item))
}

/// What made a whole-period method's metrics and traces of one seed (the actors' hashes, the
/// protocol, the world, the scenarios), relative to the profile's folder.
pub fn method_inputs_path(item: &str, method: &str, seed: u64) -> String {
    format!("{}/{method}-s{seed}.inputs.yaml", derived_dir(item))
}

/// The trace of a whole-period method from a fixed start, relative to the profile's folder.
pub fn trace_path(item: &str, scenario: &Path, method: &str, seed: u64) -> String {
    let name = scenario.file_stem().unwrap_or_default().to_string_lossy();
    format!("{}/{name}-{method}-s{seed}.csv", derived_dir(item))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_manifest_has_one_key_wherever_it_is_given_from() {
        let repo = repro_io::TempDir::new();
        let experiments = repo.path().join("experiments");
        std::fs::create_dir(&experiments).unwrap();
        let file = experiments.join("table6.yaml");
        std::fs::write(&file, "").unwrap();
        let results = repo.path().join("results");
        assert_eq!(manifest_key(&file, &results), "experiments/table6.yaml");
        assert_eq!(
            manifest_key(
                &experiments.join("..").join("experiments/table6.yaml"),
                &repo.path().join("results/../results")
            ),
            "experiments/table6.yaml"
        );
        // Another manifest of the same names elsewhere in the repository is another key.
        let copy = repo.path().join("x/experiments");
        std::fs::create_dir_all(&copy).unwrap();
        std::fs::write(copy.join("table6.yaml"), "").unwrap();
        assert_eq!(
            manifest_key(&copy.join("table6.yaml"), &results),
            "x/experiments/table6.yaml"
        );
        // Outside the repository: its folder's name and its file's.
        let elsewhere = repro_io::TempDir::new();
        assert_eq!(
            manifest_key(&file, &elsewhere.path().join("results")),
            "experiments/table6.yaml"
        );
        assert_eq!(manifest_of_key(&results, "experiments/table6.yaml"), file);
        assert_eq!(
            manifest_of_key(Path::new("results"), "experiments/table6.yaml"),
            Path::new("experiments/table6.yaml")
        );
    }

    #[test]
    fn derived_files_lie_in_their_items_folder() {
        assert_eq!(
            scripted_metrics_path("table6", "pursuit", None),
            "derived/table6/scripted-pursuit.metrics.yaml"
        );
        assert_eq!(
            scripted_metrics_path("table6", "pursuit", Some("0a1b2c3d")),
            "derived/table6/scripted-pursuit-0a1b2c3d.metrics.yaml"
        );
        assert_eq!(
            trace_path(
                "fig9",
                Path::new("experiments/scenarios/fig9a.yaml"),
                "two_stage",
                1
            ),
            "derived/fig9/fig9a-two_stage-s1.csv"
        );
    }
}
