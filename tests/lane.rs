//! `repro lane` (issue 51): one of a manifest's runs trained in snapshots, each measured on the
//! study's episodes into the study's table, resumed without measuring twice, and adopted into
//! its profile's store, where `repro run --adopt` locks it: the same run `repro run` makes.

mod common;

use std::path::Path;
use std::process::Command;

use common::{argv, fresh_smoke, ok, refused, repro, repro_line, says, table6, text};

/// The lane every test here drives: Table 6's TD3 tracking run of seed 0 under the smoke
/// profile, measured every 500 steps on 20 episodes, in `w/`.
const LANE: &str =
    "lane t6.yaml --profile smoke --algorithm td3 --seed 0 --every 500 --episodes 20 --work w";

#[test]
fn a_lane_measures_its_snapshots_and_is_adopted_as_the_manifests_run() {
    let dir = repro_io::TempDir::new();
    let d = dir.path();
    table6(d);
    // Stopped with a checkpoint, then resumed: the same bytes as a run made in one go.
    let stopped = repro_line(d, &format!("{LANE} --stop-after 1000"), &[]);
    ok(&stopped);
    says(&stopped, "the same command resumes it");
    let out = repro_line(d, &format!("{LANE} --adopt --results r"), &[]);
    ok(&out);
    let rows = std::fs::read_to_string(d.join("work/lanes/study-rows.csv")).unwrap();
    let lines: Vec<&str> = rows.lines().collect();
    assert_eq!(lines[0], repro::make::lane::STUDY_COLUMNS);
    // Snapshots after 500, 1000 and 1500 steps, and the final actor at 2000.
    let steps: Vec<&str> = lines[1..]
        .iter()
        .map(|l| l.split(',').nth(6).unwrap())
        .collect();
    assert_eq!(steps, ["500", "1000", "1500", "2000"], "{rows}");
    assert!(
        lines[1].starts_with("tracking-td3-smoke-s0,tracking,td3,16-16,0,"),
        "{rows}"
    );
    let runs: Vec<_> = std::fs::read_dir(d.join("r/smoke/runs")).unwrap().collect();
    assert_eq!(runs.len(), 1, "{}", text(&out));
    let adopted = runs[0].as_ref().unwrap().path();
    assert!(
        !adopted.join("actor-500.safetensors").exists(),
        "no snapshot in the store"
    );
    // Again: trained already, nothing measured twice, adopted already.
    let again = repro_line(d, &format!("{LANE} --adopt --results r"), &[]);
    ok(&again);
    says(&again, "holds");
    assert_eq!(
        std::fs::read_to_string(d.join("work/lanes/study-rows.csv")).unwrap(),
        rows
    );
    // `repro run --adopt` locks it, and it is the run `repro run` makes, byte for byte.
    ok(&common::run_smoke_adopting(d));
    let made = fresh_smoke();
    let name = adopted.file_name().unwrap();
    for f in [
        "actor.safetensors",
        "critics.safetensors",
        "episodes.csv",
        "q.csv",
        "metrics.yaml",
    ] {
        assert_eq!(
            std::fs::read(adopted.join(f)).unwrap(),
            std::fs::read(made.path().join("r/smoke/runs").join(name).join(f)).unwrap(),
            "{f}"
        );
    }
}

#[test]
fn a_lane_refuses_what_is_no_run_of_the_manifest_or_no_name() {
    let dir = repro_io::TempDir::new();
    let d = dir.path();
    table6(d);
    // Each bad input: the flags it adds to (or changes in) LANE, and what the refusal says.
    let with = |extra: &[&'static str]| -> Vec<&'static str> { [&argv(LANE, &[]), extra].concat() };
    let changed = |at: usize, to: &'static str| {
        let mut args = argv(LANE, &[]);
        args[at] = to;
        args
    };
    let arm = with(&["--set", "batch=16", "--set", "dt=0.125", "--variant", "arm"]);
    for (args, says) in [
        (
            changed(7, "7"),
            "has no tracking run of td3 seed 7 under profile smoke (it has tracking-ddpg-s0-",
        ),
        (changed(3, "refernce"), "declares no such profile"),
        (with(&["--variant", "a,b"]), "no comma, quote or line break"),
        (with(&["--episodes", "0"]), "--episodes"),
        ([&arm[..], &["--adopt"]].concat(), "never adopted"),
        (
            with(&["--set", "colour=red"]),
            "no training or world setting `colour`",
        ),
        (with(&["--set", "batch"]), "FIELD=VALUE"),
        (with(&["--set", "obstacle_reading=sideways"]), "--set"),
    ] {
        refused(&repro(&args, d), 2, says);
    }
    std::fs::create_dir_all(d.join("work/lanes")).unwrap();
    std::fs::write(d.join("work/lanes/study-rows.csv"), "not,the,study\n").unwrap();
    let out = repro_line(d, LANE, &[]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    says(&out, "its header is not the study's");
    // A study's arm: another run, named by its own spec.
    std::fs::remove_file(d.join("work/lanes/study-rows.csv")).unwrap();
    ok(&repro(&arm, d));
    // The folder the bad table stopped before training holds nothing trained; the arm's does.
    let trained: Vec<String> = std::fs::read_dir(d.join("w/smoke"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter_map(|p| std::fs::read_to_string(p.join("spec.yaml")).ok())
        .collect();
    assert_eq!(trained.len(), 1, "{trained:?}");
    assert!(
        trained[0].contains("batch: 16") && trained[0].contains("dt: 0.125"),
        "{}",
        trained[0]
    );
    let rows = std::fs::read_to_string(d.join("work/lanes/study-rows.csv")).unwrap();
    assert!(
        rows.lines()
            .skip(1)
            .all(|l| l.starts_with("arm,tracking,td3,16-16,0,--dt_0.125_--warmup_500,")),
        "{rows}"
    );
}

/// The fourth hostile pass (issue 47), finding 13: `scripts/lanes.sh` keeps no trainer copy of a
/// `REPRO` that is not repro.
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
