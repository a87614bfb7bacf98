//! What the paper's tables and figures need: manifests (`manifest`: runs, checks, claims,
//! composed with the profiles declared once in `profiles` and validated before anything runs),
//! their runs for one profile (`runs`: resolved `RunSpec`s named by the hash of their training
//! spec) and the fixed starts of Figures 9–10 (`scenario`).

pub mod manifest;
pub mod peers;
pub mod profiles;
pub mod runs;
pub mod settings;
pub mod vocabulary;

pub use repro_io::InputError;

/// A manifest's, a profiles file's or a bands file's text, read as a regular file and bounded;
/// an error names the file and `what` it is.
fn read_yaml(path: &std::path::Path, what: &'static str) -> Result<String, InputError> {
    repro_io::read_regular_text(path, repro_io::MAX_YAML_BYTES as u64).map_err(|source| {
        InputError::Read {
            file: path.to_path_buf(),
            what,
            source,
        }
    })
}

/// The repository's root, where the tests read the committed manifests and profiles.
#[cfg(test)]
fn repo() -> &'static std::path::Path {
    std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}
