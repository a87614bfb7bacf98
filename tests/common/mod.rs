//! What the binary-driving tests share: run `repro` in a folder, read what it said, require
//! success. (Each test file uses only some of it.)
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// `repro ARGS` run in `dir`.
pub fn repro(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_repro"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run repro")
}

/// What a command printed, stdout then stderr.
pub fn text(out: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// `out`, after requiring that its command succeeded (else a panic with what it said).
pub fn ok(out: &Output) -> &Output {
    assert!(out.status.success(), "repro failed: {}", text(out));
    out
}

/// Requires that `out`'s command exited with `code` and said `says` (else a panic with what it
/// said).
pub fn refused(out: &Output, code: i32, says: &str) {
    assert_eq!(out.status.code(), Some(code), "{}", text(out));
    assert!(
        text(out).contains(says),
        "expected {says:?} in: {}",
        text(out)
    );
}

/// The committed manifests' folder.
pub fn experiments() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments")
}

/// Writes the committed profiles (`profiles/profiles.yaml`, through `edit`) and bands
/// (`profiles/bands/`) into `dir`, so that a manifest written there composes as a committed one
/// does, with the edit.
pub fn profiles_in(dir: &Path, edit: impl FnOnce(&str) -> String) {
    let (from, to) = (experiments().join("profiles"), dir.join("profiles"));
    let committed = std::fs::read_to_string(from.join("profiles.yaml")).unwrap();
    std::fs::create_dir_all(to.join("bands")).unwrap();
    std::fs::write(to.join("profiles.yaml"), edit(&committed)).unwrap();
    for entry in std::fs::read_dir(from.join("bands")).unwrap() {
        let p = entry.unwrap().path();
        std::fs::copy(&p, to.join("bands").join(p.file_name().unwrap())).unwrap();
    }
}

/// `text` with `from` replaced by `to`, which must be there (a moved line would test nothing).
pub fn edited(text: &str, from: &str, to: &str) -> String {
    assert!(
        text.contains(from),
        "{from:?} is not where the test expects it"
    );
    text.replace(from, to)
}
