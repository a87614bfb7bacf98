//! The import rules of ARCHITECTURE.md, checked on the source. Every library path a file names
//! outside its tests is read (`crate::…` in the library, `repro::…` in the binary, `use` groups
//! `{a, b::{c, d}}` expanded), and an edge its folder's rule does not allow, or a cycle between
//! folders, fails the test, naming file and line. Test items (`#[cfg(test)]` and what follows
//! it, a test module's file) may reach anything. The sources are rustfmt's: an item that starts
//! at some indentation ends at the first `}` or `;` line of the same indentation.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The crates whose parts have rules among themselves, with their parts: what a crate may use
/// of another is its `Cargo.toml` (Cargo refuses the rest, and `the_crates_depend_on_what_the_architecture_says`
/// holds each to ARCHITECTURE.md); inside a crate only this check can say it. A module of a
/// crate that is no part of its own belongs to the crate's `rest` part (the report's every
/// module but `stats`).
const CRATES: [(&str, &[&str], Option<&str>); 4] = [
    ("crates/sim/src", &["env", "rng", "scenario"], None),
    ("crates/learn/src", &["learn", "policy", "eval"], None),
    (
        "crates/experiment/src",
        &[
            "vocabulary",
            "settings",
            "profiles",
            "manifest",
            "runs",
            "peers",
        ],
        None,
    ),
    ("crates/report/src", &["stats"], Some("report")),
];

/// What each part may import of its own crate besides itself. A part without a rule fails the
/// check: a new part states its place.
fn allowed(part: &str) -> &'static [&'static str] {
    match part {
        // The simulator: the world knows only its streams; fixed starts know the world.
        "env" => &["rng"],
        "scenario" => &["env"],
        "rng" => &[],
        // Learning knows no policy or evaluation; evaluation plays policies.
        "learn" => &[],
        "policy" => &["learn"],
        "eval" => &["policy"],
        // The words a manifest is written in and the settings it gives know nothing above
        // them; the profiles know no manifest (a manifest is composed with them).
        "vocabulary" | "settings" => &[],
        "profiles" => &["settings", "vocabulary"],
        "manifest" => &["profiles", "settings", "vocabulary"],
        "runs" => &["manifest"],
        "peers" => &["manifest", "profiles", "runs"],
        // The report's statistics know no report.
        "stats" => &[],
        "report" => &["stats"],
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

/// The module path of a source file (`src/policy/actor.rs` → `policy::actor`, `src/env/mod.rs`
/// → `env`).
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

/// Every import edge inside a crate outside tests, as (file, line, importing module, imported
/// module).
fn edges() -> Vec<(String, usize, String, String)> {
    let root_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for (tree, parts, rest) in CRATES {
        out.extend(edges_in(&root_dir.join(tree), tree, parts, rest));
    }
    out
}

fn edges_in(
    src: &Path,
    tree: &str,
    parts: &[&str],
    rest: Option<&str>,
) -> Vec<(String, usize, String, String)> {
    let src = src.to_path_buf();
    // A module's part: its first segment where that is a part, else the crate's rest.
    let part_of = |module: &str| -> Option<String> {
        let first = part(module);
        if parts.contains(&first) {
            Some(module.to_string())
        } else {
            rest.map(|r| format!("{r}::{module}"))
        }
    };
    let mut out = Vec::new();
    for file in sources(&src) {
        let module = module_of(&src, &file);
        let test_file = module.ends_with("::tests") || module == "learn::dfdx_oracle";
        if module == "lib" || test_file {
            continue;
        }
        let Some(from) = part_of(&module) else {
            continue;
        };
        // A top-level module's `super::` is the crate's root.
        let top = !module.contains("::");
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
            if top {
                code = code.replace("super::", "crate::");
            }
            for to in named(&code, "crate").iter().filter_map(|m| part_of(m)) {
                out.push((format!("{tree}/{rel}"), n, from.clone(), to));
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
    assert!(
        edges.len() > 30,
        "the check reads the sources: {} edges",
        edges.len()
    );
    for (tree, ..) in CRATES {
        assert!(
            edges.iter().any(|e| e.0.starts_with(tree)),
            "the check reads {tree}"
        );
    }
    assert_eq!(violations(&edges), Vec::<String>::new());
    assert_eq!(folder_cycles(&edges), Vec::<String>::new());
}

#[test]
fn the_check_reads_groups_skips_tests_and_sees_a_forbidden_edge_and_a_cycle() {
    assert_eq!(
        named(
            "use crate::{env::Task, scenario::{self, X}}; crate::learn::nn::Mlp::new",
            "crate"
        ),
        ["env", "scenario", "learn::nn"]
    );
    assert!(named("microcrate::env::x()", "crate").is_empty());
    let text = "use crate::env::Task;\n// crate::learn in a comment\n#[cfg(test)]\nfn helper() {\n    crate::policy::x();\n}\nfn code() {\n    crate::rng::y(); // crate::eval\n}\n#[cfg(test)]\nmod tests {\n    use crate::eval;\n}\n";
    let kept: Vec<String> = code_lines(text)
        .into_iter()
        .flat_map(|(_, l)| named(&l, "crate"))
        .collect();
    // A function's name may end a path (`rng::y`): no rule minds, rules are per part.
    assert_eq!(kept, ["env", "rng::y"]);
    let src = Path::new("/p/src");
    assert_eq!(
        module_of(src, Path::new("/p/src/policy/actor.rs")),
        "policy::actor"
    );
    assert_eq!(module_of(src, Path::new("/p/src/env/mod.rs")), "env");
    let edge = |from: &str, to: &str| ("f.rs".to_string(), 1, from.to_string(), to.to_string());
    let bad = [
        edge("env", "policy"),
        edge("learn::train", "eval"),
        edge("profiles", "manifest::compose"),
        edge("stats::seeds", "report::cells"),
    ];
    assert_eq!(violations(&bad).len(), bad.len(), "{:?}", violations(&bad));
    assert!(violations(&[edge("report::cells", "stats::seeds")]).is_empty());
    let cycle = [edge("eval", "policy"), edge("policy::scripted", "eval")];
    assert_eq!(
        folder_cycles(&cycle).len(),
        2,
        "{:?}",
        folder_cycles(&cycle)
    );
    // In the report's crate every module but `stats` is the report.
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/report/src");
    let report = edges_in(&src, "crates/report/src", &["stats"], Some("report"));
    assert!(report
        .iter()
        .any(|e| e.2.starts_with("report::") && e.3.starts_with("stats")));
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
    assert_eq!(rows, 14, "every part has its row");
}

/// What a crate must never depend on, and why (the rule a layer's `Cargo.toml` keeps).
const NEVER: [(&str, &[&str]); 6] = [
    // The world the Python environments build on parses no command line, reads no table,
    // draws nothing and trains nothing.
    (
        "repro-sim",
        &["clap", "polars", "plotters", "dfdx", "gemm", "repro-learn"],
    ),
    (
        "repro-learn",
        &[
            "clap",
            "polars",
            "plotters",
            "repro-experiment",
            "repro-store",
        ],
    ),
    // Files in, specs out: a manifest or profile test waits for no polars.
    (
        "repro-experiment",
        &["clap", "polars", "plotters", "repro-store", "repro-report"],
    ),
    // What is on disk knows nothing of what makes it or what it holds.
    (
        "repro-store",
        &["polars", "repro-learn", "repro-experiment", "repro-sim"],
    ),
    (
        "repro-outcomes",
        &[
            "repro-experiment",
            "repro-store",
            "repro-report",
            "plotters",
        ],
    ),
    // The report reads the store and never trains.
    ("repro-report", &["clap", "gemm", "repro"]),
];

/// Each crate of the workspace depends on exactly what ARCHITECTURE.md's table of crates says,
/// and on nothing `NEVER` names for it.
#[test]
fn the_crates_depend_on_what_the_architecture_says() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let mut checked = 0;
    for (name, folder) in WORKSPACE {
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
        for (_, banned) in NEVER.iter().filter(|(n, _)| *n == name) {
            for b in *banned {
                assert!(!deps.iter().any(|d| d == b), "{name} depends on {b}");
            }
        }
        checked += 1;
    }
    assert_eq!(checked, 9);
}

/// Every library and binary source of the workspace outside tests, as (path from the
/// repository, text): `src/` and each crate's (the Python module's too), without test files,
/// the dfdx oracle or this file.
fn library_files() -> Vec<(String, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let trees = WORKSPACE.iter().map(|(_, folder)| format!("{folder}/src"));
    let mut out = Vec::new();
    for tree in trees {
        for file in sources(&root.join(&tree)) {
            let rel = file.strip_prefix(root).unwrap().display().to_string();
            let test = rel.ends_with("tests.rs") || rel.ends_with("dfdx_oracle.rs");
            if !test && rel != "src/layers.rs" {
                out.push((rel, std::fs::read_to_string(&file).unwrap()));
            }
        }
    }
    out
}

/// The non-test sources whose code names `word`, as paths from the repository.
fn files_naming(word: &str) -> Vec<String> {
    let mut out: Vec<String> = library_files()
        .into_iter()
        .filter(|(_, text)| {
            // A file's test module is its last item (its strings may start a line, which the
            // indentation rule of `code_lines` cannot follow).
            let text = text.split("\n#[cfg(test)]\nmod tests").next().unwrap();
            code_lines(text).iter().any(|(_, l)| l.contains(word))
        })
        .map(|(rel, _)| rel)
        .collect();
    out.sort();
    out
}

/// Every package of the workspace and its folder.
const WORKSPACE: [(&str, &str); 9] = [
    ("repro-sim", "crates/sim"),
    ("repro-io", "crates/io"),
    ("repro-learn", "crates/learn"),
    ("repro-experiment", "crates/experiment"),
    ("repro-store", "crates/store"),
    ("repro-outcomes", "crates/outcomes"),
    ("repro-report", "crates/report"),
    ("repro", "."),
    ("repro-py", "python"),
];

/// ARCHITECTURE.md's "Adding a setting" and "Adding an algorithm", counted in files against
/// the code: a training setting is named in its declaration and the learner that uses it,
/// nowhere else; a world setting in its declaration, the config's field and the world that
/// reads it; an algorithm in the learner's enum and the vocabulary's rows.
#[test]
fn a_setting_is_named_where_architecture_md_says() {
    for setting in ["ou_theta", "reward_scale"] {
        assert_eq!(
            files_naming(setting),
            [
                "crates/learn/src/learn/train.rs",
                "crates/learn/src/learn/train/settings.rs"
            ],
            "{setting}"
        );
    }
    assert_eq!(
        files_naming("braking_reward"),
        [
            "crates/sim/src/env/config.rs",
            "crates/sim/src/env/overlay.rs",
            "crates/sim/src/env/task.rs"
        ]
    );
    // "Adding an algorithm": a variant of the one update is named in the learner's `Algorithm`
    // and the vocabulary's order of rows, nowhere else.
    assert_eq!(
        files_naming("Ddpg3c"),
        [
            "crates/experiment/src/vocabulary.rs",
            "crates/learn/src/learn/agent.rs"
        ]
    );
}

/// ARCHITECTURE.md's "Adding a metric" and "Adding a table", counted in files against the
/// code: a metric's variant is named in the vocabulary and the report's cells, its `Metrics`
/// field where evaluation computes it, the cells read it and the two places that show every
/// metric (`repro evaluate`, the Python package); a paper item is named in no code at all (a
/// table or figure is its manifest and its bands: data).
#[test]
fn a_metric_and_a_table_are_named_where_architecture_md_says() {
    assert_eq!(
        files_naming("Metric::StepsToFind"),
        [
            "crates/experiment/src/vocabulary.rs",
            "crates/report/src/cells.rs"
        ]
    );
    assert_eq!(
        files_naming("mean_steps_to_find"),
        [
            "crates/learn/src/eval/metrics.rs",
            "crates/report/src/cells.rs",
            "python/src/lib.rs",
            "src/cli/evaluate.rs"
        ]
    );
    for n in 1..=12 {
        for item in [
            format!("\"Table {n}\""),
            format!("\"Figure {n}\""),
            format!("\"table{n}\""),
            format!("\"fig{n}\""),
        ] {
            assert!(
                files_naming(&item).is_empty(),
                "{item}: {:?}",
                files_naming(&item)
            );
        }
    }
}

/// The functions of `text` over `limit` lines outside its trailing test module, as (first line,
/// name, lines), with no comment holding "over 80 lines" (the reason) within the six lines above
/// them. rustfmt's layout: a `fn` ends at the first `}` line of its indentation.
fn long_functions(text: &str, limit: usize) -> Vec<(usize, String, usize)> {
    let lines: Vec<&str> = text.lines().collect();
    let end = (0..lines.len().saturating_sub(1))
        .find(|&i| lines[i].starts_with("#[cfg(test)]") && lines[i + 1].starts_with("mod tests"))
        .unwrap_or(lines.len());
    let mut out = Vec::new();
    let mut i = 0;
    while i < end {
        let line = lines[i];
        let code = line.trim_start();
        let code = ["pub(crate) ", "pub(super) ", "pub "]
            .iter()
            .find_map(|p| code.strip_prefix(p))
            .unwrap_or(code);
        let code = code.strip_prefix("const ").unwrap_or(code);
        if let Some(rest) = code
            .strip_prefix("fn ")
            .filter(|_| !line.trim_end().ends_with(';'))
        {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            let close = format!("{}}}", &line[..line.len() - line.trim_start().len()]);
            let j = (i + 1..end).find(|&j| lines[j] == close).unwrap_or(end);
            let reason = lines[i.saturating_sub(6)..i]
                .iter()
                .any(|l| l.contains("over 80 lines"));
            if j - i + 1 > limit && !reason {
                out.push((i + 1, name, j - i + 1));
            }
            i = j;
        }
        i += 1;
    }
    out
}

/// Issue 51: no library or binary function over 80 lines without a reason stated beside it
/// (a comment holding "over 80 lines" just above it).
#[test]
fn no_function_is_over_80_lines_without_a_reason() {
    let mut long = Vec::new();
    // The Python module keeps its own rules (PyO3's: one function a class's methods).
    for (rel, text) in library_files()
        .into_iter()
        .filter(|(rel, _)| !rel.starts_with("python/"))
    {
        for (line, name, n) in long_functions(&text, 80) {
            long.push(format!("{rel}:{line}: {name} is {n} lines"));
        }
    }
    assert_eq!(long, Vec::<String>::new());
    // The check finds one, and takes a reason.
    let body = "    x();\n".repeat(81);
    let text = format!(
        "fn big() {{\n{body}}}\n// over 80 lines: a table of cases\nfn kept() {{\n{body}}}\n"
    );
    assert_eq!(long_functions(&text, 80), [(1, "big".to_string(), 83)]);
}
