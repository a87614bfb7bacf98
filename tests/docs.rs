//! The project's texts cite its own specification, `docs/SPEC.md`, and nothing outside the
//! repository: every "SPEC §N" names a section that exists (issue 25).

use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Every text file a reader or user sees: sources, docs, manifests, scripts, the committed
/// reports.
fn texts() -> Vec<PathBuf> {
    let mut out = vec![root().join("README.md"), root().join("ARCHITECTURE.md")];
    let mut stack: Vec<PathBuf> = [
        "src",
        "crates",
        "python",
        "docs",
        "experiments",
        "scripts",
        "results",
        "tests",
    ]
    .iter()
    .map(|d| root().join(d))
    .collect();
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let e = e.unwrap();
            let path = e.path();
            if e.file_type().unwrap().is_dir() {
                stack.push(path);
            } else if path
                .extension()
                .is_some_and(|x| ["rs", "md", "yaml", "sh", "py"].contains(&x.to_str().unwrap()))
            {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// The section numbers `docs/SPEC.md` defines (`## N. …`).
fn sections() -> Vec<u32> {
    std::fs::read_to_string(root().join("docs/SPEC.md"))
        .unwrap()
        .lines()
        .filter_map(|l| l.strip_prefix("## "))
        .filter_map(|l| l.split('.').next()?.parse().ok())
        .collect()
}

/// The section numbers a text cites: "SPEC §5", "SPEC §1 and §3", "SPEC §2–§3".
fn citations(text: &str) -> Vec<u32> {
    let number = |s: &str| -> Option<u32> {
        let digits: String = s.chars().take_while(char::is_ascii_digit).collect();
        digits.parse().ok()
    };
    let mut out = Vec::new();
    for (at, _) in text.match_indices("SPEC §") {
        let rest = &text[at + "SPEC §".len()..];
        out.extend(number(rest));
        let digits = rest.chars().take_while(char::is_ascii_digit).count();
        let after = &rest[digits..];
        for joint in ["–§", "-§", " and §", ", §"] {
            if let Some(more) = after.strip_prefix(joint) {
                out.extend(number(more));
            }
        }
    }
    out
}

#[test]
fn every_spec_citation_names_a_section_of_the_projects_spec() {
    let have = sections();
    assert_eq!(have, (1..=8).collect::<Vec<_>>(), "docs/SPEC.md's sections");
    let mut bad = Vec::new();
    let mut cited = 0;
    // This file spells out citations to test the reader.
    for file in texts()
        .into_iter()
        .filter(|f| !f.ends_with("tests/docs.rs"))
    {
        let Ok(text) = std::fs::read_to_string(&file) else {
            continue;
        };
        for n in citations(&text) {
            cited += 1;
            if !have.contains(&n) {
                bad.push(format!("{}: SPEC §{n}", file.display()));
            }
        }
        if ["../shared", "shared/SPEC"]
            .iter()
            .any(|o| text.contains(o))
        {
            bad.push(format!(
                "{}: cites a file outside the repository",
                file.display()
            ));
        }
    }
    assert!(
        cited > 50,
        "only {cited} citations found: the scan is broken"
    );
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn citations_are_read_as_written() {
    assert_eq!(citations("SPEC §5's metrics"), [5]);
    assert_eq!(citations("(SPEC §1 and §3)"), [1, 3]);
    assert_eq!(citations("SPEC §2–§3, SPEC §9"), [2, 3, 9]);
    assert!(citations("the spec §4").is_empty());
}

/// Issue 35: docs/MANIFESTS.md documents the manifest schema: every field the manifest types
/// have (read off manifests parsed and written back by the types, every optional field
/// included) and every world setting is named there as `field`.
#[test]
fn the_manifest_schema_is_documented() {
    use repro_experiment::manifest::Manifest;
    let doc = std::fs::read_to_string(root().join("docs/MANIFESTS.md")).unwrap();
    let mut fields = std::collections::BTreeSet::new();
    let keys = |v: &serde_yaml::Value, out: &mut std::collections::BTreeSet<String>| {
        if let Some(m) = v.as_mapping() {
            out.extend(m.keys().filter_map(|k| k.as_str().map(String::from)));
        }
    };
    for name in ["table6", "table7", "fig9"] {
        let path = root().join(format!("experiments/{name}.yaml"));
        let m = Manifest::load(&path).unwrap();
        let v = serde_yaml::to_value(&m).unwrap();
        keys(&v, &mut fields);
        for part in ["reproduces", "training", "evaluation", "whole_period"] {
            keys(&v[part], &mut fields);
        }
        for list in ["needs", "checks", "claims", "faults", "scripted"] {
            if let Some(first) = v[list].as_sequence().and_then(|s| s.first()) {
                keys(first, &mut fields);
            }
        }
        let reference = &v["profiles"]["reference"];
        keys(reference, &mut fields);
        keys(&reference["training"], &mut fields);
    }
    fields.extend(
        repro_sim::env::WorldOverlay::settings()
            .into_iter()
            .map(|s| s.field.to_string()),
    );
    assert!(fields.len() > 30, "{fields:?}");
    let missing: Vec<&String> = fields
        .iter()
        .filter(|f| !doc.contains(&format!("`{f}`")))
        .collect();
    assert!(
        missing.is_empty(),
        "docs/MANIFESTS.md does not name {missing:?}"
    );
}

/// SPEC §2's table of the observation is the one the simulator declares (`obs::COMPONENTS`):
/// the docs and the encoder cannot drift apart.
#[test]
fn spec_2s_table_is_the_declared_observation() {
    let spec = std::fs::read_to_string(root().join("docs/SPEC.md")).unwrap();
    let table = repro_sim::env::obs::spec_table();
    assert!(
        spec.contains(&table),
        "docs/SPEC.md §2 should hold\n{table}"
    );
}

/// README's Guarantees name the test that shows each: every test named there exists, an
/// integration test (`store::…`) in its file of `tests/`, a unit test (`a::b::tests::…`, a
/// Python `test_…`) by its function in the sources.
#[test]
fn every_test_the_guarantees_name_exists() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let table = readme
        .split("## Guarantees")
        .nth(1)
        .and_then(|s| s.split("\n## ").next())
        .expect("README has its Guarantees");
    let sources: String = texts()
        .iter()
        .filter(|p| p.extension().is_some_and(|x| x == "rs" || x == "py"))
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect();
    let mut named = 0;
    for row in table.lines().filter(|l| l.starts_with("| ")) {
        let Some(tests) = row.trim_end_matches('|').rsplit('|').next() else {
            continue;
        };
        for cited in tests.split('`').skip(1).step_by(2) {
            let name = cited.rsplit("::").next().unwrap();
            if !name.starts_with(|c: char| c.is_ascii_lowercase()) || name.contains([' ', '.']) {
                continue;
            }
            named += 1;
            let file = cited.split_once("::").map(|(f, _)| f);
            let found = match file.filter(|f| root().join(format!("tests/{f}.rs")).is_file()) {
                Some(f) if cited.matches("::").count() == 1 => {
                    std::fs::read_to_string(root().join(format!("tests/{f}.rs")))
                        .unwrap()
                        .contains(&format!("fn {name}("))
                }
                _ => {
                    sources.contains(&format!("fn {name}("))
                        || sources.contains(&format!("def {name}("))
                }
            };
            assert!(
                found,
                "README's Guarantees name `{cited}`, which is no test"
            );
        }
    }
    assert!(named > 40, "{named} tests named");
}
