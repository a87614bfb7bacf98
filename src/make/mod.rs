//! The pipeline that makes a results store: one run into its folder (`runner`), a manifest's
//! runs under a profile as a queue over jobs, then recorded in the profile's lock (`queue`),
//! what is derived from the runs (`derive`), one run trained in measured snapshots (`lane`),
//! how long what is left takes (`estimate`) and the
//! re-evaluation of committed actors (`reevaluate`); every evaluation writes its per-episode
//! outcomes through `outcomes`. What the store is on disk (its paths, its
//! lock) is `store`'s; this part writes it.

use std::collections::BTreeMap;
use std::path::Path;

use repro_store::lock::{check_artifact, Artifact, FileError};
use runner::RunError;

pub mod derive;
pub mod estimate;
pub mod lane;
pub mod peers;
pub mod queue;
pub mod reevaluate;
pub mod runner;

/// This binary's build, as every result it makes records it (build.rs sets the variables).
pub const BUILD: repro_store::provenance::Build = repro_store::provenance::Build {
    crate_version: env!("CARGO_PKG_VERSION"),
    git_describe: option_env!("REPRO_GIT_DESCRIBE"),
    rustc: env!("REPRO_RUSTC_VERSION"),
};

/// What went wrong making a store: a run (its training or evaluation), or a file of the store.
#[derive(Debug, thiserror::Error)]
pub enum MakeError {
    #[error(transparent)]
    Run(#[from] RunError),
    /// A file of the store, named with what is wrong with it.
    #[error(transparent)]
    File(#[from] FileError),
    /// A manifest the store's lock names, which does not load (its own error names the file
    /// and the field).
    #[error(transparent)]
    Input(#[from] repro_experiment::InputError),
}

/// A file of the store that cannot be read, written, parsed or trusted, as a `MakeError`.
pub(crate) fn file_error(file: &Path, message: impl std::fmt::Display) -> MakeError {
    FileError::at(file, message).into()
}

/// The one reuse rule of every stage of a make (a run's training and evaluation, a scripted row,
/// Table 7's whole period and the figures' traces): what is there is kept when the inputs it was
/// made from are those it would be made from now (`inputs_match`: a run's name and evaluation
/// protocol, a derived file's protocol or inputs file) and each of its `outputs`, a path under
/// `dir`, holds the bytes `locked` recorded (a plain file, no link). What fails the rule is made
/// again; a run whose locked artifacts changed is refused first (`queue::check_reused`: hours of
/// training are not redone unasked).
pub(crate) fn kept(
    dir: &Path,
    locked: &BTreeMap<String, Artifact>,
    inputs_match: bool,
    outputs: &[&str],
) -> Result<bool, MakeError> {
    if !inputs_match {
        return Ok(false);
    }
    for rel in outputs {
        let Some(want) = locked.get(*rel) else {
            return Ok(false);
        };
        if check_artifact(&dir.join(rel), want)?.is_some() {
            return Ok(false);
        }
    }
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use repro_store::lock::hash_file;

    /// The reuse rule: kept only with the inputs it was made from and every output as locked.
    #[test]
    fn what_is_there_is_kept_only_with_its_inputs_and_its_locked_bytes() {
        let dir = repro_io::TempDir::new();
        let d = dir.path();
        std::fs::write(d.join("a.yaml"), "a: 1\n").unwrap();
        std::fs::write(d.join("b.csv"), "x\n1\n").unwrap();
        let locked: BTreeMap<String, Artifact> = ["a.yaml", "b.csv"]
            .into_iter()
            .map(|f| (f.to_string(), hash_file(&d.join(f)).unwrap()))
            .collect();
        let both = ["a.yaml", "b.csv"];
        assert!(kept(d, &locked, true, &both).unwrap());
        assert!(!kept(d, &locked, false, &both).unwrap(), "other inputs");
        assert!(
            !kept(d, &locked, true, &["a.yaml", "c.csv"]).unwrap(),
            "not locked"
        );
        std::fs::write(d.join("b.csv"), "x\n2\n").unwrap();
        assert!(!kept(d, &locked, true, &both).unwrap(), "other bytes");
        assert!(kept(d, &locked, true, &["a.yaml"]).unwrap());
        std::fs::remove_file(d.join("a.yaml")).unwrap();
        assert!(!kept(d, &locked, true, &["a.yaml"]).unwrap(), "missing");
    }
}
