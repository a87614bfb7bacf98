//! The fourth hostile pass (issue 47): what it found on the CLI, one test per finding, each
//! failing before its fix. (The Python package's findings are held by `python/tests`.)

mod common;

use std::os::unix::fs::FileTypeExt as _;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use common::{edited, first_run, fresh_smoke, profiles_in, refused, repro, table6, text};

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
    let dir = repro::io::TempDir::new();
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
            &[
                "evaluate",
                "--task",
                "tracking",
                "--policy",
                "pursuit",
                "--episodes",
                "3",
                "--out",
                t,
            ],
            &[
                "rollout",
                "--task",
                "tracking",
                "--seed",
                "0",
                "--episode",
                "0",
                "--policy",
                "pursuit",
                "--trace",
                t,
            ],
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
        let e = repro::io::write_atomic(target, b"x").unwrap_err();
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
        let dir = repro::io::TempDir::new();
        table6(dir.path());
        std::fs::write(dir.path().join("profiles/bands/smoke.yaml"), text).unwrap();
        let out = repro(&["plan", "t6.yaml", "--profile", "smoke"], dir.path());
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
    let dir = repro::io::TempDir::new();
    table6(dir.path());
    let ranges: Vec<String> = (0..8000)
        .map(|i| format!("{}-{}", i * 100, i * 100 + 99))
        .collect();
    let seeds = ranges.join(",");
    let started = Instant::now();
    let out = repro(
        &["plan", "t6.yaml", "--profile", "smoke", "--seeds", &seeds],
        dir.path(),
    );
    assert!(started.elapsed() < Duration::from_secs(5));
    refused(&out, 2, "at most 100 seeds");
}

/// Finding 10: `scripts/bless_bands.py` takes a profile's name, never a path; a misspelt one
/// writes nothing and exits 2. (Skipped, saying so, where python3 lacks PyYAML.)
#[test]
fn bless_bands_takes_a_declared_profile_by_name() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let has_yaml = Command::new("python3")
        .args(["-c", "import yaml"])
        .status()
        .is_ok_and(|s| s.success());
    if !has_yaml {
        eprintln!("python3 with PyYAML is not here: bless_bands.py's refusals are not run");
        return;
    }
    let bands = root.join("experiments/profiles/bands");
    let before: Vec<_> = std::fs::read_dir(&bands)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    for arg in ["../../../tmp/x", "refernce", "Reference"] {
        let out = Command::new("python3")
            .arg(root.join("scripts/bless_bands.py"))
            .arg(arg)
            .output()
            .unwrap();
        refused(&out, 2, "is not a profile");
    }
    let after: Vec<_> = std::fs::read_dir(&bands)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(before.len(), after.len(), "no bands file written");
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
            let out = repro(
                &[
                    command,
                    "--profile",
                    "smoke",
                    "--results",
                    "r",
                    "--experiments",
                    experiments,
                ],
                d,
            );
            assert_eq!(out.status.code(), Some(2), "{command}: {}", text(&out));
        }
    }
    std::fs::write(d.join("t6.yaml"), &good).unwrap();
    for args in [
        vec![
            "plot-study",
            "study.csv",
            "--task",
            "tracking",
            "--out",
            "s.png",
        ],
        vec![
            "plot-study",
            "study.csv",
            "--task",
            "tracking",
            "--out",
            "s.jpg",
        ],
        vec![
            "rollout",
            "--task",
            "tracking",
            "--seed",
            "0",
            "--episode",
            "0",
            "--policy",
            "pursuit",
            "--trace",
            "t.csv",
            "--png",
            "picture",
        ],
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
    let out = repro(
        &[
            "check",
            "--profile",
            "smoke",
            "--results",
            "r",
            "--experiments",
            experiments,
        ],
        d,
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
    let out = repro(&["verify", "--results", "r"], dir.path());
    refused(&out, 1, "not among its runs");
}

/// Finding 9: a plain `repro run` after `run --seeds 0,1` keeps the extra seed's runs listed,
/// so that the report still reads both seeds.
#[test]
fn a_plain_run_after_more_seeds_keeps_them_listed() {
    let dir = repro::io::TempDir::new();
    let d = dir.path();
    table6(d);
    let run = |extra: &[&str]| {
        let mut args = vec!["run", "t6.yaml", "--profile", "smoke", "--results", "r"];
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
    common::ok(&repro(&["verify", "--results", "r"], d));
    let report = repro(
        &[
            "report",
            "--profile",
            "smoke",
            "--results",
            "r",
            "--experiments",
            d.to_str().unwrap(),
        ],
        d,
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
    let out = repro(
        &[
            "evaluate",
            "--policy",
            actor.to_str().unwrap(),
            "--task",
            "tracking",
            "--episodes",
            "5",
        ],
        d,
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
    common::ok(&repro(&["verify", "--results", "r"], d));
    let out = repro(
        &[
            "verify",
            "--results",
            "r",
            "--reevaluate",
            "smoke",
            "--first",
            "5",
        ],
        d,
    );
    refused(&out, 1, "the actor of another run");
    // Unlisted, the run is adopted only if its actor is its own.
    common::edit_lock(d, |lock| {
        lock["runs"].as_mapping_mut().unwrap().remove(name.as_str());
    });
    let out = repro(
        &[
            "run",
            "t6.yaml",
            "--profile",
            "smoke",
            "--results",
            "r",
            "--adopt",
        ],
        d,
    );
    refused(&out, 1, "not adopted: the actor of another run");
}
