//! The store on disk: every path and file name of a results folder (`layout`), the lock that
//! records each artifact's hash and how it is checked (`lock`), and a made lock against a golden
//! one under the kernel policy (`golden`). It makes nothing: `make` writes the store through it,
//! and the report reads it.

pub mod golden;
pub mod layout;
pub mod lock;
