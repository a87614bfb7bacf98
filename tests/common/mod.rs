//! What the binary-driving tests share: run `repro` in a folder, read what it said, require
//! success. (Each test file uses only some of it.)
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// `repro ARGS` run in `dir`.
pub fn repro(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_repro"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run repro")
}

/// The words of `line`, each `{}` of which takes the next of `values` whole (a path, a value
/// that may hold a space): an argument list reads as one line, its fixed flags written once
/// (`"run {} --profile smoke --results r"`).
pub fn argv<'a>(line: &'a str, values: &[&'a str]) -> Vec<&'a str> {
    let mut values = values.iter();
    let args: Vec<&str> = line
        .split_whitespace()
        .map(|w| match w {
            "{}" => *values.next().expect("a value for each {}"),
            w => w,
        })
        .collect();
    assert!(values.next().is_none(), "more values than {{}} in {line:?}");
    args
}

/// `argv(line, values)`, owned.
pub fn owned_argv(line: &str, values: &[&str]) -> Vec<String> {
    argv(line, values).into_iter().map(String::from).collect()
}

/// `repro` run in `dir` with the arguments `argv(line, values)` gives.
pub fn repro_line(dir: &Path, line: &str, values: &[&str]) -> Output {
    repro(&argv(line, values), dir)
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

/// Requires that what `out`'s command said holds `needle` (else a panic with what it said).
pub fn says(out: &Output, needle: &str) {
    assert!(
        text(out).contains(needle),
        "expected {needle:?} in: {}",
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

/// Table 6's manifest without its scripted row (seconds under the smoke profile), at
/// `dir/t6.yaml`, with the committed profiles beside it.
pub fn table6(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(experiments().join("table6.yaml")).unwrap();
    let text = text.split("\nscripted:").next().unwrap().to_string();
    let file = dir.join("t6.yaml");
    std::fs::write(&file, text).unwrap();
    profiles_in(dir, str::to_string);
    file
}

/// `repro run` of Table 6's manifest under the smoke profile, into `dir/r`.
pub fn run_smoke(dir: &Path) -> Output {
    repro_line(dir, "run t6.yaml --profile smoke --results r", &[])
}

/// `run_smoke` with `--adopt`.
pub fn run_smoke_adopting(dir: &Path) -> Output {
    repro_line(dir, "run t6.yaml --profile smoke --results r --adopt", &[])
}

/// The smoke store's lock under `dir`, edited by `edit` as YAML.
pub fn edit_lock(dir: &Path, edit: impl FnOnce(&mut serde_yaml::Value)) {
    let lock = dir.join("r/smoke/repro.lock");
    let mut parsed: serde_yaml::Value =
        serde_yaml::from_str(&std::fs::read_to_string(&lock).unwrap()).unwrap();
    edit(&mut parsed);
    std::fs::write(&lock, serde_yaml::to_string(&parsed).unwrap()).unwrap();
}

/// A fresh folder holding Table 6's manifest (`t6.yaml`) and its smoke store made (`r/`).
pub fn fresh_smoke() -> repro_io::TempDir {
    let dir = repro_io::TempDir::new();
    table6(dir.path());
    ok(&run_smoke(dir.path()));
    dir
}

/// `fresh_smoke`, and its first run's folder.
pub fn smoke_store() -> (repro_io::TempDir, PathBuf) {
    let dir = fresh_smoke();
    let run = first_run(dir.path());
    (dir, run)
}

pub fn first_run(dir: &Path) -> PathBuf {
    let mut runs: Vec<PathBuf> = std::fs::read_dir(dir.join("r/smoke/runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    runs.sort();
    runs.remove(0)
}

/// A committed fixed-start scenario file, by name, as a path argument.
pub fn scenario(name: &str) -> String {
    let p: PathBuf = [env!("CARGO_MANIFEST_DIR"), "experiments", "scenarios", name]
        .iter()
        .collect();
    p.to_string_lossy().into_owned()
}

/// `repro train` of a tiny search run (8-8 networks, a few seconds) into `out`.
pub fn tiny_train(steps: &str, out: &str) -> Vec<String> {
    owned_argv(
        "train --task search --algorithm td3 --steps {} --warmup 500 --batch 32 \
         --hidden 8,8 --out {} --eval-episodes 10",
        &[steps, out],
    )
}

/// `repro` with owned arguments.
pub fn repro_args(args: &[String], dir: &Path) -> Output {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    repro(&args, dir)
}

/// The files under `dir` with their bytes, to show that a refused command changed nothing.
pub fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let bytes = std::fs::read(&p).unwrap();
                out.push((p, bytes));
            }
        }
    }
    out.sort();
    out
}
