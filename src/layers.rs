//! The import rules of ARCHITECTURE.md, checked on the source: every `crate::…` path a file
//! names outside its tests is read, and an edge a rule forbids, or a cycle between folders,
//! fails the test, naming file and line. Tests (from a file's `#[cfg(test)]` on) may reach
//! anything.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// What each folder (or top-level file) may import besides itself; `None`: anything.
fn allowed(part: &str) -> Option<&'static [&'static str]> {
    match part {
        // The simulator knows nothing above it.
        "env" => Some(&["rng", "io"]),
        // Learning knows the simulator, never a policy, an evaluation or a file layout.
        "learn" => Some(&["env", "rng", "io"]),
        "policy" => Some(&["env", "learn", "rng", "io"]),
        "eval" => Some(&["env", "policy", "rng", "io"]),
        "experiment" => Some(&["env", "eval", "learn", "policy", "io"]),
        "rng" | "io" | "provenance" | "progress" => Some(&[]),
        "stats" => Some(&["rng"]),
        _ => None,
    }
}

/// Edges forbidden at a finer grain, as (importing module prefix, imported module prefix):
/// the report reads the store (its paths and lock) and never trains; in the store, only `make`
/// and `runner` reach training; the store's paths and lock know no training.
const FORBIDDEN: [(&str, &str); 9] = [
    ("report", "learn"),
    ("report", "store::make"),
    ("report", "store::runner"),
    ("report", "store::derive"),
    ("report", "store::verify"),
    ("report", "store::estimate"),
    ("store::layout", "learn"),
    ("store::lock", "learn"),
    ("store::derive", "learn::train"),
];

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

/// The module path of a source file (`src/store/lock.rs` → `store::lock`, `src/env/mod.rs` →
/// `env`).
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .filter(|c| c != "mod")
        .collect();
    parts.join("::")
}

/// The folder (or top-level file) a module belongs to.
fn part(module: &str) -> &str {
    module.split("::").next().unwrap_or(module)
}

/// The module paths a line names as `crate::a::b` (lower-case segments: a type ends the path;
/// a function's name may end it, which no rule minds).
fn named(line: &str) -> Vec<String> {
    line.match_indices("crate::")
        .map(|(i, m)| {
            let mut segments = Vec::new();
            for seg in line[i + m.len()..].split("::") {
                let name: String = seg
                    .chars()
                    .take_while(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || *c == '_')
                    .collect();
                let whole = name.len() == seg.len();
                if !name.is_empty() {
                    segments.push(name);
                }
                if !whole {
                    break;
                }
            }
            segments.join("::")
        })
        .collect()
}

/// Whether module `m` is `prefix` or inside it.
fn within(m: &str, prefix: &str) -> bool {
    m == prefix || m.starts_with(&format!("{prefix}::"))
}

/// Every import edge outside tests, as (file, line, importing module, imported module).
fn edges() -> Vec<(String, usize, String, String)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out = Vec::new();
    for file in sources(&src) {
        let module = module_of(&src, &file);
        if module == "layers" || module == "main" || part(&module) == "cli" {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        let rel = file.strip_prefix(&src).unwrap().display().to_string();
        for (n, line) in text.lines().enumerate() {
            if line.starts_with("#[cfg(test)]") {
                break;
            }
            for to in named(line).into_iter().filter(|t| !t.is_empty()) {
                out.push((format!("src/{rel}"), n + 1, module.clone(), to));
            }
        }
    }
    out
}

/// Every edge that breaks a rule, as `file:line: module -> module`.
fn violations(edges: &[(String, usize, String, String)]) -> Vec<String> {
    let mut out = Vec::new();
    for (file, line, from, to) in edges {
        if part(from) == part(to)
            && !FORBIDDEN
                .iter()
                .any(|(a, b)| within(from, a) && within(to, b))
        {
            continue;
        }
        let by_part = allowed(part(from)).is_some_and(|ok| !ok.contains(&part(to)));
        let by_rule = FORBIDDEN
            .iter()
            .any(|(a, b)| within(from, a) && within(to, b));
        if by_part || by_rule {
            out.push(format!("{file}:{line}: {from} -> {to}"));
        }
    }
    out
}

/// The cycles between folders, each as `a -> b -> … -> a`.
fn folder_cycles(edges: &[(String, usize, String, String)]) -> Vec<String> {
    let mut graph: BTreeMap<&str, BTreeSet<&str>> = BTreeMap::new();
    for (_, _, from, to) in edges {
        if part(from) != part(to) {
            graph.entry(part(from)).or_default().insert(part(to));
        }
    }
    let mut cycles = Vec::new();
    // A path from `to` back to `from` closes a cycle through the edge from → to.
    for (&from, tos) in &graph {
        for &to in tos {
            let mut stack = vec![vec![to]];
            let mut seen = BTreeSet::new();
            while let Some(path) = stack.pop() {
                let last = *path.last().unwrap();
                if last == from {
                    cycles.push(format!("{from} -> {}", path.join(" -> ")));
                    break;
                }
                if seen.insert(last) {
                    for &next in graph.get(last).into_iter().flatten() {
                        let mut longer = path.clone();
                        longer.push(next);
                        stack.push(longer);
                    }
                }
            }
        }
    }
    cycles
}

#[test]
fn imports_follow_the_architecture() {
    let edges = edges();
    assert!(edges.len() > 50, "the check reads the sources");
    assert_eq!(violations(&edges), Vec::<String>::new());
    assert_eq!(folder_cycles(&edges), Vec::<String>::new());
}

#[test]
fn the_check_sees_an_edge_a_rule_and_a_cycle() {
    assert_eq!(
        named("use crate::store::runner::{self, X}; crate::env::Task; crate::learn::nn::Mlp::new"),
        ["store::runner", "env", "learn::nn"]
    );
    let src = Path::new("/p/src");
    assert_eq!(
        module_of(src, Path::new("/p/src/report/data.rs")),
        "report::data"
    );
    assert_eq!(module_of(src, Path::new("/p/src/env/mod.rs")), "env");
    let edge = |from: &str, to: &str| ("f.rs".to_string(), 1, from.to_string(), to.to_string());
    let bad = [
        edge("env", "policy"),
        edge("report::data", "learn::train"),
        edge("store::lock", "learn::weights"),
    ];
    assert_eq!(violations(&bad).len(), 3);
    assert!(violations(&[edge("store::make", "learn::train")]).is_empty());
    let cycle = [edge("eval", "policy"), edge("policy::scripted", "eval")];
    assert_eq!(
        folder_cycles(&cycle).len(),
        2,
        "{:?}",
        folder_cycles(&cycle)
    );
}
