//! What the paper's tables and figures need: manifests (`manifest`: runs, profiles, checks,
//! claims, validated before anything runs), their runs for one profile (`runs`: resolved
//! `RunSpec`s named by the hash of their training spec) and the fixed starts of Figures 9–10
//! (`scenario`).

pub mod manifest;
pub mod runs;
pub mod scenario;

use std::path::PathBuf;

/// What can be wrong with a YAML input file (a manifest, a scenario): unreadable, unparsable,
/// or a field that fails validation. Each names the file; `Invalid` the field too.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    #[error("{}: cannot read the {what}", file.display())]
    Read {
        file: PathBuf,
        /// "manifest", "scenario".
        what: &'static str,
        source: std::io::Error,
    },
    /// serde_yaml's message names the field, line and column.
    #[error("{}: {message}", file.display())]
    Parse { file: PathBuf, message: String },
    #[error("{}: field `{field}`: {message}", file.display())]
    Invalid {
        file: PathBuf,
        field: String,
        message: String,
    },
}

/// Whether a parse error says where in its file it lies (a field, a line), for the tests of
/// manifests and scenarios.
#[cfg(test)]
pub(crate) fn names_a_place(message: &str) -> bool {
    [
        "field `",
        "line ",
        "nested deeper",
        "missing field",
        "invalid type",
        "EOF",
    ]
    .iter()
    .any(|w| message.contains(w))
}
