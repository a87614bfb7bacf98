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
