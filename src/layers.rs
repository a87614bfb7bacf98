//! The import rules of ARCHITECTURE.md, checked on the source. Every library path a file names
//! outside its tests is read (`crate::…` in the library, `repro::…` in the binary, `use` groups
//! `{a, b::{c, d}}` expanded), and an edge its folder's rule does not allow, or a cycle between
//! folders, fails the test, naming file and line. Test items (`#[cfg(test)]` and what follows
//! it, a test module's file) may reach anything. The sources are rustfmt's: an item that starts
//! at some indentation ends at the first `}` or `;` line of the same indentation.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// What each folder (or top-level file) may import besides itself. A folder without a rule
/// fails the check: a new part states its place.
fn allowed(part: &str) -> &'static [&'static str] {
    match part {
        // The simulator knows nothing above it (crates/sim: Cargo holds it to this too).
        "env" => &["rng"],
        // Fixed starts read from files: the world they start and the file primitives.
        "scenario" => &["env", "io"],
        // Learning knows the simulator, never a policy, an evaluation or a file layout.
        "learn" => &["env", "rng", "io"],
        "policy" => &["env", "learn", "rng", "io"],
        "eval" => &["env", "policy", "rng", "io"],
        "experiment" => &["env", "eval", "learn", "policy", "io"],
        // What is on disk knows nothing of what makes it or what it holds.
        "store" => &["io", "progress", "provenance"],
        // The pipeline makes the store: the only part above training and the store at once.
        // The per-episode outcomes file: its bytes and what it says (the failure anatomy).
        "outcomes" => &["eval", "io"],
        "make" => &[
            "outcomes",
            "store",
            "experiment",
            "eval",
            "policy",
            "learn",
            "env",
            "io",
            "progress",
            "provenance",
        ],
        // The report reads the store; it never trains, and never makes what it reads.
        "report" => &[
            "outcomes",
            "store",
            "experiment",
            "eval",
            "env",
            "stats",
            "io",
            "provenance",
        ],
        "stats" => &["rng"],
        "rng" | "io" | "provenance" | "progress" => &[],
        // The binary parses, calls the library and prints.
        "cli" => &[
            "make",
            "report",
            "store",
            "experiment",
            "eval",
            "policy",
            "learn",
            "env",
            "io",
            "progress",
        ],
        other => panic!("src/layers.rs: no rule for `{other}`: say what it may import"),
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

/// The module path of a source file (`src/store/lock.rs` → `store::lock`, `src/env/mod.rs` →
/// `env`); the binary's files are `cli` (`src/main.rs` → `cli`).
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .filter(|c| c != "mod")
        .collect();
    match parts.join("::").as_str() {
        "main" => "cli".to_string(),
        other => other.to_string(),
    }
}

/// The folder (or top-level file) a module belongs to.
fn part(module: &str) -> &str {
    module.split("::").next().unwrap_or(module)
}

/// The lines of `text` that are code outside tests, numbered from 1: comments go, and so does
/// every item a `#[cfg(test)]` marks, up to its end.
fn code_lines(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut skipping: Option<usize> = None; // the indentation of the test item being skipped
    for (n, raw) in text.lines().enumerate() {
        let indent = raw.len() - raw.trim_start().len();
        let line = raw.trim_start();
        if let Some(at) = skipping {
            let ends = indent == at && (line.starts_with('}') || line.ends_with(';'));
            if ends {
                skipping = None;
            }
            continue;
        }
        if line.starts_with("#[cfg(test)]") {
            skipping = Some(indent);
            continue;
        }
        if line.starts_with("//") {
            continue;
        }
        let code = match line.find("//") {
            Some(i) => &raw[..indent + i],
            None => raw,
        };
        out.push((n + 1, code.to_string()));
    }
    out
}

/// `text` up to the `;` that closes the `use` at its start (a `use` may span lines).
fn use_statement(text: &str) -> &str {
    &text[..text.find(';').unwrap_or(text.len())]
}

/// The paths a `use` tree names: `a::{b, c::{d, e}}` → `a::b`, `a::c::d`, `a::c::e`.
fn expand(tree: &str) -> Vec<String> {
    let tree: String = tree.chars().filter(|c| !c.is_whitespace()).collect();
    let Some(open) = tree.find('{') else {
        return vec![tree];
    };
    let prefix = tree[..open].trim_end_matches("::");
    let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
    let (mut depth, mut start, mut items) = (0, 0, Vec::new());
    for (i, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    items.push(&inner[start..]);
    items
        .into_iter()
        .filter(|i| !i.is_empty())
        .flat_map(expand)
        .map(|p| match (p.as_str(), prefix) {
            ("self", _) => prefix.to_string(),
            (_, "") => p,
            _ => format!("{prefix}::{p}"),
        })
        .collect()
}

/// A path's module part: its lower-case segments up to the first that is not one (a type, a
/// function call's parenthesis, `self`).
fn module_part(path: &str) -> String {
    let mut segments = Vec::new();
    for seg in path.split("::") {
        let name: String = seg
            .chars()
            .take_while(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || *c == '_')
            .collect();
        let whole = name.len() == seg.len();
        if !name.is_empty() && name != "self" {
            segments.push(name);
        }
        if !whole {
            break;
        }
    }
    segments.join("::")
}

/// The library modules a piece of code names through `root` (`crate` or `repro`), `use`
/// groups expanded.
fn named(code: &str, root: &str) -> Vec<String> {
    let head = format!("{root}::");
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(i) = code[from..].find(&head).map(|i| i + from) {
        from = i + head.len();
        // A name that merely ends in the root (`microcrate::`) is not the root.
        let before = code[..i].chars().last();
        if before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_') {
            continue;
        }
        let tail = &code[from..];
        let token = tail
            .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
            .unwrap_or(tail.len());
        let tree = if tail[token..].starts_with('{') {
            use_statement(tail)
        } else {
            &tail[..token]
        };
        out.extend(
            expand(tree)
                .iter()
                .map(|p| module_part(p))
                .filter(|m| !m.is_empty()),
        );
    }
    // `a::{self, X}` names `a` twice.
    out.dedup();
    out
}

/// Every import edge outside tests, as (file, line, importing module, imported module).
fn edges() -> Vec<(String, usize, String, String)> {
    let root_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    // Every crate's sources: a crate's `lib.rs` only declares and re-exports (`io`'s is the
    // module itself, which imports nothing of the project).
    for tree in SOURCE_TREES {
        out.extend(edges_in(&root_dir.join(tree), tree));
    }
    out
}

/// The folders whose `.rs` files hold the parts: this crate's and the workspace's other crates'.
const SOURCE_TREES: [&str; 3] = ["src", "crates/learn/src", "crates/sim/src"];

fn edges_in(src: &Path, tree: &str) -> Vec<(String, usize, String, String)> {
    let src = src.to_path_buf();
    let mut out = Vec::new();
    for file in sources(&src) {
        let module = module_of(&src, &file);
        let test_file = module.ends_with("::tests") || module == "learn::dfdx_oracle";
        if module == "layers" || module == "lib" || test_file {
            continue;
        }
        let root = if part(&module) == "cli" {
            "repro"
        } else {
            "crate"
        };
        let text = std::fs::read_to_string(&file).unwrap();
        let rel = file.strip_prefix(&src).unwrap().display().to_string();
        let lines = code_lines(&text);
        let mut k = 0;
        while k < lines.len() {
            let (n, mut code) = lines[k].clone();
            k += 1;
            // A `use` may span lines: it is read to its `;`.
            let is_use = ["use ", "pub use ", "pub(crate) use "]
                .iter()
                .any(|u| code.trim_start().starts_with(u));
            while is_use && !code.contains(';') && k < lines.len() {
                code.push_str(&lines[k].1);
                k += 1;
            }
            for to in named(&code, root) {
                out.push((format!("{tree}/{rel}"), n, module.clone(), to));
            }
        }
    }
    out
}

/// Every edge that breaks a rule, as `file:line: module -> module`.
fn violations(edges: &[(String, usize, String, String)]) -> Vec<String> {
    edges
        .iter()
        .filter(|(_, _, from, to)| {
            part(from) != part(to) && !allowed(part(from)).contains(&part(to))
        })
        .map(|(file, line, from, to)| format!("{file}:{line}: {from} -> {to}"))
        .collect()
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
    assert!(edges.len() > 100, "the check reads the sources");
    let from_cli = edges.iter().filter(|e| part(&e.2) == "cli").count();
    assert!(
        from_cli > 20,
        "the check reads the binary: {from_cli} edges"
    );
    assert_eq!(violations(&edges), Vec::<String>::new());
    assert_eq!(folder_cycles(&edges), Vec::<String>::new());
}

#[test]
fn the_check_reads_groups_skips_tests_and_sees_a_forbidden_edge_and_a_cycle() {
    assert_eq!(
        named(
            "use crate::{env::Task, make::runner::{self, X}}; crate::learn::nn::Mlp::new",
            "crate"
        ),
        ["env", "make::runner", "learn::nn"]
    );
    assert_eq!(
        named("use repro::store::lock::Lock;", "repro"),
        ["store::lock"]
    );
    assert!(named("microcrate::env::x()", "crate").is_empty());
    let text = "use crate::env::Task;\n// crate::learn in a comment\n#[cfg(test)]\nfn helper() {\n    crate::make::x();\n}\nfn code() {\n    crate::io::y(); // crate::stats\n}\n#[cfg(test)]\nmod tests {\n    use crate::report;\n}\n";
    let kept: Vec<String> = code_lines(text)
        .into_iter()
        .flat_map(|(_, l)| named(&l, "crate"))
        .collect();
    // A function's name may end a path (`io::y`): no rule minds, rules are per folder.
    assert_eq!(kept, ["env", "io::y"]);
    let src = Path::new("/p/src");
    assert_eq!(
        module_of(src, Path::new("/p/src/report/data.rs")),
        "report::data"
    );
    assert_eq!(module_of(src, Path::new("/p/src/env/mod.rs")), "env");
    assert_eq!(module_of(src, Path::new("/p/src/main.rs")), "cli");
    let edge = |from: &str, to: &str| ("f.rs".to_string(), 1, from.to_string(), to.to_string());
    let bad = [
        edge("env", "policy"),
        edge("report::data", "make::queue"),
        edge("report::data", "learn::train"),
        edge("store::layout", "experiment::manifest"),
        edge("store::lock", "learn::weights"),
    ];
    assert_eq!(violations(&bad).len(), bad.len(), "{:?}", violations(&bad));
    assert!(violations(&[edge("make::queue", "learn::train")]).is_empty());
    let cycle = [edge("eval", "policy"), edge("policy::scripted", "eval")];
    assert_eq!(
        folder_cycles(&cycle).len(),
        2,
        "{:?}",
        folder_cycles(&cycle)
    );
}

/// ARCHITECTURE.md's table of what each part may import is this file's rules, row for row.
#[test]
fn the_architecture_table_is_these_rules() {
    let doc =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("ARCHITECTURE.md"))
            .unwrap();
    let mut rows = 0;
    for line in doc.lines().filter(|l| l.starts_with("| `")) {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let names = |cell: &str| -> Vec<String> {
            cell.split(',')
                .filter_map(|w| w.split('`').nth(1).map(str::to_string))
                .collect()
        };
        let (parts, allowed_here) = (names(cells[1]), names(cells[2]));
        for part in parts {
            let mut want: Vec<&str> = allowed(&part).to_vec();
            let mut have: Vec<&str> = allowed_here.iter().map(String::as_str).collect();
            want.sort_unstable();
            have.sort_unstable();
            assert_eq!(have, want, "ARCHITECTURE.md's row for `{part}`");
            rows += 1;
        }
    }
    assert_eq!(rows, 16, "every part has its row");
}

/// Each crate of the workspace depends on exactly what ARCHITECTURE.md's table of crates says,
/// and the simulator on nothing that parses a command line, reads tables, draws or trains.
#[test]
fn the_crates_depend_on_what_the_architecture_says() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let mut checked = 0;
    for (name, folder) in [
        ("repro-sim", "crates/sim"),
        ("repro-io", "crates/io"),
        ("repro-learn", "crates/learn"),
        ("repro-py", "python"),
    ] {
        let cargo = std::fs::read_to_string(root.join(folder).join("Cargo.toml")).unwrap();
        let mut deps: Vec<String> = cargo
            .split("\n[dependencies]\n")
            .nth(1)
            .expect("a [dependencies] table")
            .lines()
            .take_while(|l| !l.starts_with('['))
            .filter(|l| !l.trim_start().starts_with('#'))
            .filter_map(|l| l.split_once('=').map(|(k, _)| k.trim().to_string()))
            .filter(|k| !k.is_empty())
            .collect();
        deps.sort();
        let row = doc
            .lines()
            .find(|l| l.starts_with(&format!("| {name} ")))
            .unwrap_or_else(|| panic!("ARCHITECTURE.md has no row for {name}"));
        let mut documented: Vec<String> = row
            .split('|')
            .nth(3)
            .unwrap()
            .split(',')
            .filter_map(|w| w.split('`').nth(1).map(str::to_string))
            .collect();
        documented.sort();
        assert_eq!(
            deps, documented,
            "{folder}/Cargo.toml against ARCHITECTURE.md"
        );
        if name == "repro-sim" {
            for banned in ["clap", "polars", "plotters", "dfdx", "gemm", "repro-learn"] {
                assert!(
                    !deps.iter().any(|d| d == banned),
                    "the simulator depends on {banned}"
                );
            }
        }
        checked += 1;
    }
    assert_eq!(checked, 4);
}
