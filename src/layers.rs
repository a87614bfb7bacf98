//! The import rules of ARCHITECTURE.md, checked on the source: every `crate::…` a module names
//! is read from its files, and an edge a rule forbids fails the test, naming file and line.

use std::path::{Path, PathBuf};

/// Modules of learning: what the report must never reach.
const LEARN: [&str; 8] = [
    "agent", "nn", "adam", "replay", "train", "runner", "weights", "store",
];

/// What each part may import (besides itself); `None`: anything.
fn allowed(part: &str) -> Option<&'static [&'static str]> {
    match part {
        // The simulator knows nothing above it.
        "env" => Some(&["rng", "io"]),
        // Paths, the lock and the shared helpers know no training.
        "layout" => Some(&["manifest"]),
        "lock" => Some(&["layout", "io", "provenance"]),
        "rng" | "io" => Some(&[]),
        "stats" => Some(&["rng"]),
        _ => None,
    }
}

/// Every `.rs` file under `dir`.
fn sources(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(sources(&p));
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
    out.sort();
    out
}

/// The top-level module a source file belongs to (`src/env/task.rs` → `env`).
fn part_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap();
    let first = rel
        .components()
        .next()
        .unwrap()
        .as_os_str()
        .to_string_lossy();
    first.trim_end_matches(".rs").to_string()
}

/// The modules a line names as `crate::name`.
fn named(line: &str) -> Vec<String> {
    line.match_indices("crate::")
        .map(|(i, m)| {
            line[i + m.len()..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect()
        })
        .collect()
}

/// Every import edge that breaks a rule, as `file:line: part -> module`.
fn violations() -> Vec<String> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out = Vec::new();
    for file in sources(&src) {
        let part = part_of(&src, &file);
        if part == "layers" {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        for (n, line) in text.lines().enumerate() {
            for module in named(line) {
                if module == part || module.is_empty() {
                    continue;
                }
                let forbidden = match allowed(&part) {
                    Some(ok) => !ok.contains(&module.as_str()),
                    None => part == "report" && LEARN.contains(&module.as_str()),
                };
                if forbidden {
                    let rel = file.strip_prefix(&src).unwrap().display();
                    out.push(format!("src/{rel}:{}: {part} -> {module}", n + 1));
                }
            }
        }
    }
    out
}

#[test]
fn imports_follow_the_architecture() {
    assert_eq!(violations(), Vec::<String>::new());
}

#[test]
fn the_check_sees_an_edge() {
    assert_eq!(
        named("use crate::runner::{self, X}; crate::env::Task"),
        ["runner", "env"]
    );
    let src = Path::new("/p/src");
    assert_eq!(part_of(src, Path::new("/p/src/report/data.rs")), "report");
    assert_eq!(part_of(src, Path::new("/p/src/store.rs")), "store");
    assert!(allowed("env").is_some_and(|ok| !ok.contains(&"policy")));
}
