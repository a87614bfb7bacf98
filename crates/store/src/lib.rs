//! The store on disk: every path and file name of a results folder (`layout`), the lock that
//! records each artifact's hash and how it is checked (`lock`), the check of a store against it
//! (`verify`), and a made lock against a golden
//! one under the kernel policy (`golden`). It makes nothing: `make` writes the store through it,
//! and the report reads it.

pub mod golden;
pub mod layout;
pub mod lock;
pub mod progress;
pub mod provenance;
pub mod verify;
