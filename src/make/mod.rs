//! The pipeline that makes a results store: one run into its folder (`runner`), a manifest's
//! runs under a profile as a queue over jobs, then recorded in the profile's lock (`queue`),
//! what is derived from the runs (`derive`), one run trained in measured snapshots (`lane`),
//! how long what is left takes (`estimate`) and the
//! re-evaluation of committed actors (`reevaluate`); every evaluation writes its per-episode
//! outcomes through `outcomes`. What the store is on disk (its paths, its
//! lock) is `store`'s; this part writes it.

use std::path::Path;

use repro_store::lock::FileError;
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
