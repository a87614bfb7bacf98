//! The store: every path and file name of a results folder (`layout`), its lock (`lock`), one
//! run made into its folder (`runner`), a manifest's runs made as a queue and recorded
//! (`make`), what is derived from them (`derive`), time estimates (`estimate`) and the
//! re-evaluation of committed actors (`verify`). Only `make` and `runner` reach training.

use std::path::{Path, PathBuf};

use lock::LockError;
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
    #[error(transparent)]
    Lock(#[from] LockError),
    #[error("{}: {message}", file.display())]
    File { file: PathBuf, message: String },
}

pub(crate) fn file_error(file: &Path, message: impl std::fmt::Display) -> StoreError {
    StoreError::File {
        file: file.to_path_buf(),
        message: message.to_string(),
    }
}
