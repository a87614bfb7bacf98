//! The store: every path and file name of a results folder (`layout`), its lock (`lock`), one
//! run made into its folder (`runner`), a manifest's runs made as a queue and recorded
//! (`make`), what is derived from them (`derive`), time estimates (`estimate`) and the
//! re-evaluation of committed actors (`verify`). Only `make` and `runner` reach training.

use std::path::Path;

use lock::FileError;
use runner::RunError;

pub mod derive;
pub mod estimate;
pub mod layout;
pub mod lock;
pub mod make;
pub mod runner;
pub mod verify;

#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error(transparent)]
    Run(#[from] RunError),
    /// A file of the store, named with what is wrong with it.
    #[error(transparent)]
    File(#[from] FileError),
}

/// A file of the store that cannot be read, written, parsed or trusted, as a `StoreError`.
pub(crate) fn file_error(file: &Path, message: impl std::fmt::Display) -> StoreError {
    FileError::at(file, message).into()
}
