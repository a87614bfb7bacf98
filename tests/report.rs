//! `repro report` and `repro check` over what a store holds: the tables and figures the same
//! bytes each time, what is missing shown as missing, links that work from where the report is,
//! optional profiles beside the required ones, and refusals that say what to do next.

mod common;

use std::path::Path;
use std::process::Command;

use common::{
    argv, edited, first_run, fresh_smoke, ok, profiles_in, refused, repro, repro_args, repro_line,
    says, table6, text,
};

/// Nothing vacuous passes: verify on an empty folder, compare-lock on missing folders,
/// re-evaluating a profile with no lock.
#[test]
fn nothing_to_check_is_an_error() {
    let dir = repro_io::TempDir::new();
    std::fs::create_dir(dir.path().join("empty")).unwrap();
    for args in [
        vec!["verify", "--results", "empty"],
        vec!["compare-lock", "nowhere", "neither"],
        vec!["verify", "--results", "empty", "--reevaluate", "smoke"],
    ] {
        let out = repro(&args, dir.path());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("lock"), "{args:?}: {err}");
    }
}

/// A profile reports on a store that holds only part of it: what is missing shows as missing,
/// and `check` counts it apart from what is outside its band. (A store with nothing of the
/// profile is refused: `a_report_of_nothing_names_what_the_store_holds`.)
#[test]
fn a_partial_store_reports_what_is_missing() {
    let dir = repro_io::TempDir::new();
    let exp = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let t6 = exp.join("table6.yaml").to_string_lossy().into_owned();
    let exp = exp.to_string_lossy();
    ok(&repro_line(
        dir.path(),
        "run {} --profile smoke --results partial",
        &[&t6],
    ));
    let args = argv(
        "--profile smoke --results partial --experiments {}",
        &[&exp],
    );
    ok(&repro(&[&["report"][..], &args].concat(), dir.path()));
    let md = std::fs::read_to_string(dir.path().join("partial/smoke/REPORT.md")).unwrap();
    assert!(md.contains("**Missing runs**"), "{md}");
    let out = repro(&[&["check"][..], &args].concat(), dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("0 checked cells outside their bands"), "{err}");
    assert!(err.contains("without a result (missing)"), "{err}");
    assert!(!stdout.contains("is outside"), "{stdout}");
    // One line per table with missing runs, each run named once.
    assert_eq!(
        stdout.matches("checked cells have no result").count(),
        3,
        "{stdout}"
    );
}

/// A report written under another results folder links to files that exist from there, and
/// says where it was read from.
#[test]
fn a_report_elsewhere_links_to_what_exists() {
    let dir = repro_io::TempDir::new();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let exp = root.join("experiments").to_string_lossy().into_owned();
    ok(&repro_line(
        dir.path(),
        "run {} --profile smoke --results work/first-run",
        &[&format!("{exp}/table6.yaml")],
    ));
    ok(&repro_line(
        dir.path(),
        "report --profile smoke --results work/first-run --experiments {}",
        &[&exp],
    ));
    let profile = dir.path().join("work/first-run/smoke");
    let md = std::fs::read_to_string(profile.join("REPORT.md")).unwrap();
    assert!(md.contains("from `work/first-run/smoke/`"), "{md}");
    let mut links = 0;
    for piece in md.split("](").skip(1) {
        let target = piece.split(')').next().unwrap();
        if target.starts_with("http") {
            continue;
        }
        assert!(
            profile.join(target).exists(),
            "{target} does not resolve from {profile:?}"
        );
        links += 1;
    }
    assert!(links > 10, "{links} links checked");
}

/// An optional profile (`literal`) runs only on the manifests that define it, has its own
/// report, and shows its tables beside a required profile's, with links that resolve.
#[test]
fn an_optional_profile_is_reported_beside_the_required_ones() {
    let dir = repro_io::TempDir::new();
    let exp = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let read = |name: &str| std::fs::read_to_string(exp.join(name)).unwrap();
    std::fs::create_dir(dir.path().join("exp")).unwrap();
    let t6 = read("table6.yaml");
    let t6 = t6.split("\nscripted:").next().unwrap().to_string();
    std::fs::write(dir.path().join("exp/table6.yaml"), t6).unwrap();
    profiles_in(&dir.path().join("exp"), |p| {
        edited(
            p,
            "  training: {steps: 200000, batch: 256, hidden: [64, 64]}\n",
            "  training: {steps: 2000, batch: 32, hidden: [16, 16], warmup: 500}\n  \
             evaluation: {episodes: 30}\n  seeds: [0]\n",
        )
    });
    std::fs::write(dir.path().join("exp/table3.yaml"), read("table3.yaml")).unwrap();
    // The report links the project's docs/SPEC.md and docs/CHOICES.md beside its experiments
    // folder.
    std::fs::create_dir(dir.path().join("docs")).unwrap();
    std::fs::write(dir.path().join("docs/CHOICES.md"), "").unwrap();
    std::fs::write(dir.path().join("docs/SPEC.md"), "").unwrap();
    let run = |manifest: &str, profile: &str| {
        repro_line(
            dir.path(),
            "run {} --profile {} --results r",
            &[manifest, profile],
        )
    };
    let refused = run("exp/table3.yaml", "literal");
    assert_eq!(refused.status.code(), Some(2));
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(
        err.contains(
            "exp/table3.yaml: field `reproduces.paper`: profile `literal` does not run on Table 3"
        ),
        "{err}"
    );
    assert!(!dir.path().join("r/literal").exists(), "nothing made");
    ok(&run("exp/table6.yaml", "literal"));
    ok(&run("exp/table6.yaml", "smoke"));
    let report = |profile: &str| {
        ok(&repro_line(
            dir.path(),
            "report --profile {} --results r --experiments exp",
            &[profile],
        ));
        let folder = dir.path().join("r").join(profile);
        (
            std::fs::read_to_string(folder.join("REPORT.md")).unwrap(),
            folder,
        )
    };
    let (literal, _) = report("literal");
    assert!(literal.contains("## Table 6 (§5.2)") && !literal.contains("Table 3"));
    let (smoke, folder) = report("smoke");
    let mine = smoke.find("## Table 6 (§5.2)").expect("Table 6");
    let beside = smoke
        .find("### Table 6 under profile `literal`")
        .expect("beside");
    assert!(mine < beside, "the literal table follows the smoke one");
    assert!(smoke.contains("the same tables under the optional profile `literal`"));
    for piece in smoke.split("](").skip(1) {
        let target = piece.split(')').next().unwrap();
        assert!(folder.join(target).exists(), "{target} does not resolve");
    }
}

/// Issue 35: the store is found from the manifest's canonical path, whatever the working
/// directory: `plan`, `run`, `report` and `check` from the repository's root, from its
/// `experiments/` and from outside it use one store, say which, and write the same report bytes.
#[test]
fn one_store_and_one_report_from_any_folder() {
    let dir = repro_io::TempDir::new();
    let repo = dir.path().join("repo");
    let exp = repo.join("experiments");
    std::fs::create_dir_all(&exp).unwrap();
    std::fs::create_dir_all(repo.join("results")).unwrap();
    let t6 = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/table6.yaml"),
    )
    .unwrap();
    let t6 = t6.split("\nscripted:").next().unwrap().to_string();
    std::fs::write(exp.join("table6.yaml"), t6).unwrap();
    profiles_in(&exp, str::to_string);
    let made = ok(&repro_line(&exp, "run table6.yaml --profile smoke", &[])).clone();
    let said = String::from_utf8_lossy(&made.stderr);
    assert!(said.contains("results: "), "{said}");
    assert!(repo.join("results/smoke/repro.lock").is_file(), "{said}");
    let report = repo.join("results/smoke/REPORT.md");
    let mut reports = Vec::new();
    for (at, manifest) in [
        (repo.clone(), "experiments/table6.yaml".to_string()),
        (exp.clone(), "table6.yaml".to_string()),
        (
            dir.path().to_path_buf(),
            "repo/experiments/table6.yaml".to_string(),
        ),
    ] {
        let plan = ok(&repro_line(&at, "plan {} --profile smoke", &[&manifest])).clone();
        let listed = String::from_utf8_lossy(&plan.stdout);
        assert_eq!(
            listed.matches("  done     ").count(),
            3,
            "{}: {listed}",
            at.display()
        );
        assert!(String::from_utf8_lossy(&plan.stderr).contains("results: "));
        if at.starts_with(&repo) {
            ok(&repro_line(&at, "report --profile smoke", &[]));
            let check = ok(&repro_line(&at, "check --profile smoke", &[])).clone();
            let said = String::from_utf8_lossy(&check.stderr);
            assert_eq!(said.matches("results: ").count(), 1, "said once: {said}");
            reports.push(std::fs::read(&report).unwrap());
        }
    }
    assert_eq!(
        reports[0], reports[1],
        "the report depends on the working directory"
    );
    assert!(!String::from_utf8_lossy(&reports[0]).contains(&*dir.path().to_string_lossy()));
}

/// Issue 35: `report` and `check` on a store where nothing of the profile was made exit non-zero,
/// naming the profiles the store holds and the command that makes one (report said "wrote 13
/// files" and exited 0).
#[test]
fn a_report_of_nothing_names_what_the_store_holds() {
    let dir = repro_io::TempDir::new();
    let exp = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let exp = exp.to_string_lossy();
    std::fs::create_dir_all(dir.path().join("empty")).unwrap();
    for command in ["report", "check"] {
        let args = argv(
            "{} --profile smoke --results empty --experiments {}",
            &[command, &exp],
        );
        let out = repro(&args, dir.path());
        assert_eq!(out.status.code(), Some(1), "{}", text(&out));
        says(&out, "no runs of profile smoke (it holds no profile)");
        says(&out, "repro run experiments/*.yaml --profile smoke");
    }
    // The repository's store, whatever profiles it holds by now, and the one profile never
    // made here (the paper's budget).
    let results = Path::new(env!("CARGO_MANIFEST_DIR")).join("results");
    let mut held: Vec<String> = std::fs::read_dir(&results)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("repro.lock").is_file())
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    held.sort();
    assert!(held.len() > 1 && !held.contains(&"paper".to_string()));
    let results = results.to_string_lossy();
    let args = argv(
        "check --profile paper --results {} --experiments {}",
        &[&results, &exp],
    );
    let out = repro(&args, dir.path());
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    says(
        &out,
        &format!(
            "no runs of profile paper (it holds {} (--profile))",
            held.join(", ")
        ),
    );
}

/// From a folder inside the repository, `repro check` reads the repository's manifests and
/// results, and says so; from a folder outside any, it names the flag to give (issue 25 item 4).
#[test]
fn check_from_a_subfolder_reads_the_repository_and_from_outside_names_the_flag() {
    let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs");
    let out = ok(&repro_line(&docs, "check --profile smoke", &[])).clone();
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(
        said.contains("(the repository above; --experiments sets another)"),
        "{said}"
    );
    assert!(
        said.contains("every checked cell of profile smoke is within its band"),
        "{said}"
    );
    let elsewhere = repro_io::TempDir::new();
    let out = repro_line(elsewhere.path(), "check --profile smoke", &[]);
    refused(
        &out,
        2,
        "--experiments: no folder experiments/ here or in a repository above",
    );
}

/// `repro convergence` states the rule's parts from the code the report uses: on the committed
/// smoke runs, Table 5's convergence reward and verdict; a folder that is not a run is refused
/// by the file it lacks.
#[test]
fn convergence_says_what_table_5_says() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let runs: Vec<String> = std::fs::read_dir(root.join("results/smoke/runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("tracking-")
        })
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    assert_eq!(runs.len(), 3, "the smoke profile's tracking runs: {runs:?}");
    let mut args = vec!["convergence".to_string()];
    args.extend(runs);
    let out = ok(&repro_args(&args, root)).stdout.clone();
    let out = String::from_utf8(out).unwrap();
    let table5 = std::fs::read_to_string(root.join("results/smoke/tables/table5.csv")).unwrap();
    for algorithm in ["ddpg", "td3", "ddpg3c"] {
        let line = out
            .lines()
            .find(|l| l.contains(&format!("/tracking-{algorithm}-s0-")))
            .unwrap_or_else(|| panic!("no line for {algorithm} in {out}"));
        let fields: Vec<&str> = line.split('\t').collect();
        let row = |metric: &str| -> Vec<String> {
            let prefix = format!("{algorithm},{metric},");
            let row = table5.lines().find(|l| l.starts_with(&prefix)).unwrap();
            row.split(',').map(str::to_string).collect()
        };
        let reward: f64 = row("convergence_reward")[4].parse().unwrap();
        assert_eq!(fields[1], format!("{reward:.2}"), "{line}");
        let converged = row("convergence_step")[12] != "not converged";
        assert_eq!(fields[9] == "converged", converged, "{line}");
    }
    let empty = repro_io::TempDir::new();
    let not_a_run = empty.path().to_string_lossy().into_owned();
    refused(
        &repro_line(empty.path(), "convergence {}", &[&not_a_run]),
        2,
        "spec.yaml",
    );
}

/// The third hostile pass (issue 38), item 9: the study's scripts say what they cannot do and
/// read what they wrote. A missing variants file is an error (it exited 0), and the study's table
/// reads the committed study.csv (it failed on a column renamed by issue 22).
#[test]
fn the_study_scripts_refuse_a_missing_file_and_read_their_csv() {
    let dir = repro_io::TempDir::new();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = Command::new("bash")
        .arg(root.join("scripts/learning_study.sh"))
        .arg(dir.path().join("no-such.variants"))
        .env("REPRO", "/bin/true")
        .env("STUDY_OUT", dir.path().join("study"))
        .current_dir(dir.path())
        .output()
        .unwrap();
    refused(&out, 2, "no such variants file");
    let out = Command::new("python3")
        .arg(root.join("scripts/study_table.py"))
        .arg(root.join("results/study/study.csv"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out));
    assert!(String::from_utf8_lossy(&out.stdout).contains("| trk-td3-u20-s0 |"));
}

/// The fourth hostile pass (issue 47), finding 12: a CSV polars cannot read is described in repro's
/// words, without the advice polars gives its own API's users.
#[test]
fn a_ragged_csv_is_described_without_polars_advice() {
    let dir = repro_io::TempDir::new();
    let d = dir.path();
    std::fs::write(d.join("s.csv"), "variant,task\na,b,c\n").unwrap();
    let out = repro_line(d, "plot-study s.csv --task tracking --out o.png", &[]);
    refused(&out, 2, "more fields than the header");
    assert!(
        !text(&out).contains("truncate_ragged_lines"),
        "{}",
        text(&out)
    );
}

/// The fourth hostile pass (issue 47), finding 13: a training curve holding a return no episode can
/// give (1e308) is refused, not called converged.
#[test]
fn an_impossible_return_is_refused_not_converged() {
    let dir = fresh_smoke();
    let d = dir.path();
    let run = first_run(d);
    let scratch = d.join("copy");
    std::fs::create_dir_all(&scratch).unwrap();
    for f in ["spec.yaml", "episodes.csv"] {
        std::fs::copy(run.join(f), scratch.join(f)).unwrap();
    }
    let csv = std::fs::read_to_string(scratch.join("episodes.csv")).unwrap();
    let mut lines: Vec<String> = csv.lines().map(String::from).collect();
    let mut cells: Vec<String> = lines[1].split(',').map(String::from).collect();
    cells[1] = "1e308".into();
    lines[1] = cells.join(",");
    std::fs::write(scratch.join("episodes.csv"), lines.join("\n") + "\n").unwrap();
    let out = repro_line(d, "convergence copy", &[]);
    refused(&out, 2, "is no value an episode can give");
}

/// The fourth hostile pass (issue 47), finding 13: a profile whose settings were chosen on a seed
/// the report has no run of says so (it said that seed's runs were among its runs); a profile may
/// not be named `study`, the learning study's folder of `results/`; a run folder with a file that
/// is no artifact is not adopted (verify refused it once adopted).
#[test]
fn lesser_findings_of_the_fourth_pass_hold() {
    let dir = repro_io::TempDir::new();
    let d = dir.path();
    table6(d);
    profiles_in(d, |t| {
        edited(
            t,
            "smoke:\n  training:",
            "smoke:\n  chosen_on_seeds: [99]\n  training:",
        )
    });
    common::ok(&repro_line(
        d,
        "run t6.yaml --profile smoke --results r",
        &[],
    ));
    let report = argv(
        "report --profile smoke --results r --experiments {}",
        &[d.to_str().unwrap()],
    );
    common::ok(&repro(&report, d));
    let md = std::fs::read_to_string(d.join("r/smoke/REPORT.md")).unwrap();
    assert!(
        md.contains("none of which has a run in this report"),
        "{md}"
    );
    assert!(!md.contains("those seeds' runs are among this report's"));

    profiles_in(d, |t| format!("{t}study:\n  items: [Table 6]\n"));
    let out = repro_line(d, "plan t6.yaml --profile smoke", &[]);
    refused(&out, 2, "the learning study's folder");

    profiles_in(d, str::to_string);
    let run = first_run(d);
    let name = run.file_name().unwrap().to_str().unwrap().to_string();
    std::fs::write(run.join("notes.txt"), "mine").unwrap();
    common::edit_lock(d, |lock| {
        lock["runs"].as_mapping_mut().unwrap().remove(name.as_str());
    });
    let out = common::run_smoke_adopting(d);
    refused(&out, 1, "not adopted: a file that is no artifact of a run");
}

/// Issue 48, item 9: a report of a store whose lock lists no finished run (a `repro run`
/// stopped before it locked one) says how to finish, naming the lock once.
#[test]
fn an_interrupted_store_says_how_to_finish() {
    let dir = fresh_smoke();
    let d = dir.path();
    common::edit_lock(d, |lock| {
        lock["runs"] = serde_yaml::Value::Mapping(Default::default());
        lock["manifests"] = serde_yaml::Value::Mapping(Default::default());
    });
    let out = repro_line(
        d,
        "report --profile smoke --results r --experiments {}",
        &[d.to_str().unwrap()],
    );
    refused(&out, 1, "run the same `repro run` again to finish");
    assert_eq!(
        text(&out).matches("repro.lock").count(),
        1,
        "{}",
        text(&out)
    );
}
