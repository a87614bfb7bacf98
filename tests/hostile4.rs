//! The fourth hostile pass (issue 47): what it found on the CLI, one test per finding, each
//! failing before its fix. (The Python package's findings are held by `python/tests`.)

mod common;

use std::os::unix::fs::FileTypeExt as _;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use common::{
    argv, edited, first_run, fresh_smoke, profiles_in, refused, repro, repro_line, table6, text,
};

/// Makes a FIFO at `path` (mkfifo is in every Debian base image).
fn mkfifo(path: &Path) {
    assert!(Command::new("mkfifo").arg(path).status().unwrap().success());
}

/// Finding 1: an output path that exists and is not a regular file (a FIFO, a character
/// device, a link) is refused before any work, and left as it was; as root a device node made
/// with mknod is tried too (`--out /dev/null` as root made the system's `/dev/null` a regular
/// file).
#[test]
fn outputs_that_are_not_regular_files_are_refused_and_left_as_they_were() {
    let dir = repro_io::TempDir::new();
    let fifo = dir.path().join("fifo");
    mkfifo(&fifo);
    let link = dir.path().join("link");
    std::os::unix::fs::symlink(dir.path().join("elsewhere"), &link).unwrap();
    let mut targets = vec![fifo.clone(), link.clone()];
    let node = dir.path().join("null");
    let made_node = Command::new("mknod")
        .args([node.to_str().unwrap(), "c", "1", "3"])
        .status()
        .is_ok_and(|s| s.success());
    if made_node {
        targets.push(node.clone());
    } else {
        eprintln!("not root: the character-device case is not run here");
    }
    for target in &targets {
        let t = target.to_str().unwrap();
        let commands: [&[&str]; 2] = [
            &argv(
                "evaluate --task tracking --policy pursuit --episodes 3 --out {}",
                &[t],
            ),
            &argv(
                "rollout --task tracking --seed 0 --episode 0 --policy pursuit --trace {}",
                &[t],
            ),
        ];
        for args in commands {
            let started = Instant::now();
            let out = repro(args, dir.path());
            assert!(started.elapsed() < Duration::from_secs(20), "{args:?}");
            refused(&out, 2, "is not a regular file");
        }
    }
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(
        !dir.path().join("elsewhere").exists(),
        "nothing written through the link"
    );
    if made_node {
        assert!(std::fs::symlink_metadata(&node)
            .unwrap()
            .file_type()
            .is_char_device());
    }
    // The one writer refuses them too, whoever calls it.
    for target in &targets {
        let e = repro_io::write_atomic(target, b"x").unwrap_err();
        assert!(e.to_string().contains("not a regular file"), "{e}");
    }
}

/// Finding 3: a bands file's misspelt item or repeated key is refused by name (a misspelt
/// `tabel6:` or a second `table6:` block dropped checked cells from `repro check`).
#[test]
fn a_bands_file_with_a_misspelt_or_repeated_key_is_refused() {
    let bands =
        std::fs::read_to_string(common::experiments().join("profiles/bands/smoke.yaml")).unwrap();
    let second_block = format!("{bands}table6:\n  ddpg: {{collision_rate: [0.0, 1.0]}}\n");
    for (text, says) in [
        (edited(&bands, "\ntable6:", "\ntabel6:"), "tabel6"),
        (second_block, "`table6` is given twice"),
        (
            edited(
                &bands,
                "ddpg: {collision_rate: [0.843, 1.0], tracking_success",
                "ddpg: {collision_rate: [0.843, 1.0], collision_rate: [0.0, 1.0], tracking_success",
            ),
            "`collision_rate` is given twice",
        ),
    ] {
        let dir = repro_io::TempDir::new();
        table6(dir.path());
        std::fs::write(dir.path().join("profiles/bands/smoke.yaml"), text).unwrap();
        let out = repro_line(dir.path(), "plan t6.yaml --profile smoke", &[]);
        refused(&out, 2, "smoke.yaml");
        assert!(
            common::text(&out).contains(says),
            "{says}: {}",
            common::text(&out)
        );
    }
}

/// Finding 5: a FIFO where a run's file should be never blocks a command: `run`, `verify
/// --reevaluate` and `convergence` return at once (verify failing on it; a command that does
/// not read that file may pass).
#[test]
fn a_fifo_inside_a_run_folder_never_blocks() {
    for file in ["metrics.yaml", "spec.yaml", "episodes.csv"] {
        let dir = fresh_smoke();
        let run = first_run(dir.path());
        std::fs::remove_file(run.join(file)).unwrap();
        mkfifo(&run.join(file));
        let run_dir = run.to_str().unwrap().to_string();
        let commands: [Vec<&str>; 3] = [
            vec!["run", "t6.yaml", "--profile", "smoke", "--results", "r"],
            vec!["verify", "--results", "r", "--reevaluate", "smoke"],
            vec!["convergence", &run_dir],
        ];
        for args in &commands {
            let started = Instant::now();
            let out = repro(args, dir.path());
            assert!(
                started.elapsed() < Duration::from_secs(30),
                "{file}: {args:?} blocked"
            );
            // Reading the file is refused; a command that does not read it may pass.
            if args[0] == "verify" {
                assert!(!out.status.success(), "{file}: {args:?}: {}", text(&out));
            }
        }
    }
}

/// Finding 6: `--seeds` is counted before its ranges are expanded: a long list of ranges is
/// refused at once.
#[test]
fn seeds_are_counted_before_they_are_expanded() {
    let dir = repro_io::TempDir::new();
    table6(dir.path());
    let ranges: Vec<String> = (0..8000)
        .map(|i| format!("{}-{}", i * 100, i * 100 + 99))
        .collect();
    let seeds = ranges.join(",");
    let started = Instant::now();
    let out = repro_line(
        dir.path(),
        "plan t6.yaml --profile smoke --seeds {}",
        &[&seeds],
    );
    assert!(started.elapsed() < Duration::from_secs(5));
    refused(&out, 2, "at most 100 seeds");
}

/// Finding 10: blessing takes a profile's name, never a path; a misspelt one writes nothing and
/// exits 2 (found in `scripts/bless_bands.py`, which `repro bands --bless` replaced, issue 51).
/// A bless writes the bands the profile then reads, the same bytes when blessed again, and
/// `--metric` blesses only those metrics, keeping the rest.
#[test]
fn bless_bands_takes_a_declared_profile_by_name() {
    let dir = fresh_smoke();
    let d = dir.path();
    let bands = d.join("profiles/bands");
    let listing = || -> Vec<(String, Vec<u8>)> {
        let mut files: Vec<_> = std::fs::read_dir(&bands)
            .unwrap()
            .map(|e| e.unwrap().path())
            .map(|p| (p.display().to_string(), std::fs::read(&p).unwrap()))
            .collect();
        files.sort();
        files
    };
    let before = listing();
    let bless = |profile: &str, more: &[&str]| {
        let mut args = argv("bands --profile {} --bless --results r", &[profile]);
        args.extend(["--experiments", "."]);
        args.extend(more);
        repro(&args, d)
    };
    for (arg, says) in [
        ("../../../tmp/x", "a profile's name is lower-case letters"),
        (
            "refernce",
            "declares no such profile (it declares paper, reference",
        ),
        ("Reference", "a profile's name is lower-case letters"),
    ] {
        refused(&bless(arg, &[]), 2, says);
    }
    refused(&repro_line(d, "bands --metric coverage", &[]), 2, "--bless");
    assert_eq!(listing(), before, "no bands file written");
    // Blessed afresh: the smoke store's one seed widens each cell's interval.
    let file = bands.join("smoke.yaml");
    std::fs::write(
        &file,
        "# head 1\n# head 2\ntable6:\n  ddpg: {collision_rate: [0.0, 0.5]}\n",
    )
    .unwrap();
    let out = bless("smoke", &["--metric", "tracking_success"]);
    assert!(text(&out).contains("bands blessed"), "{}", text(&out));
    let once = std::fs::read_to_string(&file).unwrap();
    assert!(once.starts_with("# head 1\n# head 2\ntable6:\n"), "{once}");
    assert!(
        once.contains("ddpg: {collision_rate: [0.0, 0.5], tracking_success: ["),
        "{once}"
    );
    let out = bless("smoke", &[]);
    assert!(
        text(&out).contains("by prediction interval"),
        "{}",
        text(&out)
    );
    let all = std::fs::read_to_string(&file).unwrap();
    assert!(
        !all.contains("[0.0, 0.5]"),
        "every band blessed afresh: {all}"
    );
    bless("smoke", &[]);
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        all,
        "a bless is a function of the store"
    );
    // What it wrote is what the profiles read, and the store it was blessed on is inside it.
    common::ok(&repro_line(
        d,
        "check --profile smoke --results r --experiments .",
        &[],
    ));
}

/// Finding 11: one exit-code rule for every command: 2 for bad input (a manifest with an
/// unknown field, malformed YAML, a picture that is no .png, a study CSV that is none), 1 for a
/// check that failed.
#[test]
fn every_command_exits_2_on_bad_input_and_1_on_a_failed_check() {
    let dir = fresh_smoke();
    let d = dir.path();
    let good = std::fs::read_to_string(d.join("t6.yaml")).unwrap();
    std::fs::write(d.join("bad.yaml"), format!("{good}\ncolour: blue\n")).unwrap();
    std::fs::write(d.join("broken.yaml"), "reproduces: [\n").unwrap();
    std::fs::write(d.join("study.csv"), "not,a,study\n1,2,3\n").unwrap();
    let experiments = d.to_str().unwrap();
    for manifest in ["bad.yaml", "broken.yaml"] {
        for args in [
            vec!["plan", manifest, "--profile", "smoke"],
            vec!["run", manifest, "--profile", "smoke", "--results", "r"],
        ] {
            let out = repro(&args, d);
            assert_eq!(out.status.code(), Some(2), "{args:?}: {}", text(&out));
        }
    }
    for manifest in ["bad.yaml", "broken.yaml"] {
        std::fs::remove_file(d.join(manifest)).unwrap();
    }
    // The report and the check read the store's manifests: a bad one is bad input too.
    for bad in [
        format!("{good}\ncolour: blue\n"),
        "reproduces: [\n".to_string(),
    ] {
        std::fs::write(d.join("t6.yaml"), bad).unwrap();
        for command in ["report", "check"] {
            let out = repro_line(
                d,
                "{} --profile smoke --results r --experiments {}",
                &[command, experiments],
            );
            assert_eq!(out.status.code(), Some(2), "{command}: {}", text(&out));
        }
    }
    std::fs::write(d.join("t6.yaml"), &good).unwrap();
    for args in [
        argv("plot-study study.csv --task tracking --out s.png", &[]),
        argv("plot-study study.csv --task tracking --out s.jpg", &[]),
        argv("rollout --task tracking --seed 0 --episode 0 --policy pursuit --trace t.csv --png picture", &[]),
    ] {
        let out = repro(&args, d);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", text(&out));
    }
    // A band the smoke store leaves: a failed check, 1.
    profiles_in(d, str::to_string);
    let bands = d.join("profiles/bands/smoke.yaml");
    let text_of = std::fs::read_to_string(&bands).unwrap();
    std::fs::write(
        &bands,
        edited(
            &text_of,
            "ddpg: {collision_rate: [0.843, 1.0], tracking_success",
            "ddpg: {collision_rate: [0.0, 0.001], tracking_success",
        ),
    )
    .unwrap();
    let out = repro_line(
        d,
        "check --profile smoke --results r --experiments {}",
        &[experiments],
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
}

/// Finding 12: a lock whose manifest list names a run it does not hold fails `verify`.
#[test]
fn a_lock_listing_a_run_it_lacks_fails_verify() {
    let dir = fresh_smoke();
    common::edit_lock(dir.path(), |lock| {
        let list = lock["manifests"]
            .as_mapping_mut()
            .unwrap()
            .values_mut()
            .next()
            .unwrap();
        list.as_sequence_mut()
            .unwrap()
            .push("tracking-ddpg-s7-000000000000".into());
    });
    let out = repro_line(dir.path(), "verify --results r", &[]);
    refused(&out, 1, "not among its runs");
}

/// Finding 9: a plain `repro run` after `run --seeds 0,1` keeps the extra seed's runs listed,
/// so that the report still reads both seeds.
#[test]
fn a_plain_run_after_more_seeds_keeps_them_listed() {
    let dir = repro_io::TempDir::new();
    let d = dir.path();
    table6(d);
    let run = |extra: &[&str]| {
        let mut args = argv("run t6.yaml --profile smoke --results r", &[]);
        args.extend_from_slice(extra);
        common::ok(&repro(&args, d)).clone()
    };
    run(&["--seeds", "0,1"]);
    let listed = |d: &Path| -> usize {
        let lock: serde_yaml::Value =
            serde_yaml::from_str(&std::fs::read_to_string(d.join("r/smoke/repro.lock")).unwrap())
                .unwrap();
        lock["manifests"]
            .as_mapping()
            .unwrap()
            .values()
            .next()
            .unwrap()
            .as_sequence()
            .unwrap()
            .len()
    };
    assert_eq!(listed(d), 6);
    let out = run(&[]);
    assert!(
        text(&out).contains("kept 3 runs of other seeds"),
        "{}",
        text(&out)
    );
    assert_eq!(listed(d), 6, "the seed-1 runs stay listed");
    common::ok(&repro_line(d, "verify --results r", &[]));
    let report = repro_line(
        d,
        "report --profile smoke --results r --experiments {}",
        &[d.to_str().unwrap()],
    );
    common::ok(&report);
    let md = std::fs::read_to_string(d.join("r/smoke/REPORT.md")).unwrap();
    assert!(md.contains("training seeds [0, 1]"), "{}", &md[..300]);
}

/// Finding 7: an actor records the run that made it, so that TD3's actor (with its metrics,
/// outcomes and curves) moved into the DDPG run's folder is refused by adoption, by
/// re-evaluation and by `evaluate`, where it was adopted, verified and reported as DDPG.
#[test]
fn an_actor_moved_into_another_runs_folder_is_refused() {
    let dir = fresh_smoke();
    let d = dir.path();
    let runs = d.join("r/smoke/runs");
    let find = |prefix: &str| {
        std::fs::read_dir(&runs)
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.file_name().unwrap().to_str().unwrap().starts_with(prefix))
            .unwrap()
    };
    let (td3, ddpg) = (find("tracking-td3-s0-"), find("tracking-ddpg-s0-"));
    for f in [
        "actor.safetensors",
        "metrics.yaml",
        "outcomes.parquet",
        "episodes.csv",
        "q.csv",
    ] {
        std::fs::copy(td3.join(f), ddpg.join(f)).unwrap();
    }
    let actor = ddpg.join("actor.safetensors");
    let out = repro_line(
        d,
        "evaluate --policy {} --task tracking --episodes 5",
        &[actor.to_str().unwrap()],
    );
    refused(&out, 2, "the actor of another run");
    // The lock made to match the copied files: verify passes, re-evaluation does not.
    let name = ddpg.file_name().unwrap().to_str().unwrap().to_string();
    let td3_name = td3.file_name().unwrap().to_str().unwrap().to_string();
    common::edit_lock(d, |lock| {
        for f in [
            "actor.safetensors",
            "metrics.yaml",
            "outcomes.parquet",
            "episodes.csv",
            "q.csv",
        ] {
            let hash = lock["runs"][td3_name.as_str()]["artifacts"][f].clone();
            lock["runs"][name.as_str()]["artifacts"][f] = hash;
        }
    });
    common::ok(&repro_line(d, "verify --results r", &[]));
    let out = repro_line(d, "verify --results r --reevaluate smoke --first 5", &[]);
    refused(&out, 1, "the actor of another run");
    // Unlisted, the run is adopted only if its actor is its own.
    common::edit_lock(d, |lock| {
        lock["runs"].as_mapping_mut().unwrap().remove(name.as_str());
    });
    let out = common::run_smoke_adopting(d);
    refused(&out, 1, "not adopted: the actor of another run");
}

/// Finding 12: the texts that were unclear. `verify --reevaluate` on a store whose manifest
/// does not load names the file once, with the reason (it printed the path twice and no
/// reason), as bad input.
#[test]
fn a_manifest_that_does_not_load_is_named_once_with_its_reason() {
    let dir = fresh_smoke();
    let d = dir.path();
    let t6 = d.join("t6.yaml");
    let manifest = std::fs::read_to_string(&t6).unwrap();
    std::fs::write(&t6, format!("{manifest}\nbogus: 1\n")).unwrap();
    let out = repro_line(d, "verify --results r --reevaluate smoke --first 2", &[]);
    refused(&out, 2, "unknown field `bogus`");
    assert_eq!(text(&out).matches("t6.yaml").count(), 1, "{}", text(&out));
}

/// Finding 12: an actor outside a run folder says what its file records and what it does not,
/// without saying both "as the actor's file records" and "not recorded".
#[test]
fn an_actor_outside_a_run_says_plainly_what_its_file_lacks() {
    let dir = fresh_smoke();
    let d = dir.path();
    let run = first_run(d);
    let actor = run.join("actor.safetensors");
    let task = if run.to_str().unwrap().contains("search-") {
        "search"
    } else {
        "tracking"
    };
    let evaluate = || {
        let args = argv(
            "evaluate --policy a.safetensors --task {} --episodes 2",
            &[task],
        );
        let out = repro(&args, d);
        common::ok(&out);
        text(&out)
    };
    // A file that records its maker records its rewards' settings too (issue 48): no hint.
    std::fs::copy(&actor, d.join("a.safetensors")).unwrap();
    let said = evaluate();
    assert!(!said.contains("unit of r_pro"), "{said}");
    // An older file (no maker, no unit) says plainly what it lacks.
    let (net, info) = repro_learn::learn::weights::load_actor(&actor).unwrap();
    let older = repro_learn::learn::weights::ActorInfo {
        made_by: None,
        ..info
    };
    repro_learn::learn::weights::save_actor(&d.join("a.safetensors"), &net, &older).unwrap();
    let said = evaluate();
    if task != "search" {
        assert!(
            said.contains("an actor's file does not record the unit of r_pro"),
            "{said}"
        );
    }
    assert!(!said.contains("not recorded there"), "{said}");
}

/// Finding 12: a CSV polars cannot read is described in repro's words, without the advice
/// polars gives its own API's users.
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

/// Finding 12: a file that is not a YAML mapping (a link to a system file, say) is refused
/// without quoting it back.
#[test]
fn a_file_that_is_no_mapping_is_refused_without_being_quoted() {
    let dir = repro_io::TempDir::new();
    let d = dir.path();
    std::fs::write(
        d.join("secret"),
        "root:x:0:0:SECRET-CONTENT:/root:/bin/bash\n",
    )
    .unwrap();
    std::os::unix::fs::symlink(d.join("secret"), d.join("s.yaml")).unwrap();
    let out = repro_line(
        d,
        "rollout --scenario s.yaml --policy pursuit --trace t.csv",
        &[],
    );
    refused(&out, 2, "not a YAML mapping of fields");
    assert!(!text(&out).contains("SECRET-CONTENT"), "{}", text(&out));
}

/// Finding 13: a training curve holding a return no episode can give (1e308) is refused, not
/// called converged.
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

/// Finding 13: a profile whose settings were chosen on a seed the report has no run of says
/// so (it said that seed's runs were among its runs); a profile may not be named `study`, the
/// learning study's folder of `results/`; a run folder with a file that is no artifact is not
/// adopted (verify refused it once adopted).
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

/// Finding 13: `scripts/lanes.sh` keeps no trainer copy of a `REPRO` that is not repro.
#[test]
fn lanes_keep_no_copy_of_a_bad_trainer() {
    let dir = repro_io::TempDir::new();
    let d = dir.path();
    std::fs::create_dir_all(d.join("scripts")).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(root.join("scripts/lanes.sh"), d.join("scripts/lanes.sh")).unwrap();
    let out = Command::new("bash")
        .arg(d.join("scripts/lanes.sh"))
        .arg("wide128:ddpg3c:0")
        .env("REPRO", "/bin/true")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a repro binary"));
    assert!(!d.join("work/lanes/repro-train").exists());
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
