//! The second hostile pass (issue 24): inputs a hostile or careless user gives, each refused by
//! name with nothing written, or made to work correctly. One test per family of causes.

mod common;

use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use common::{
    argv, edit_lock, edited, first_run, fresh_smoke, ok, profiles_in, refused, repro, repro_line,
    run_smoke, smoke_store, table6, text,
};

/// The smoke profile beside `dir/t6.yaml` with its evaluation `evaluation` (`{episodes: 50}`
/// committed).
fn smoke_evaluation(dir: &Path, evaluation: &str) {
    profiles_in(dir, |p| {
        edited(
            p,
            "evaluation: {episodes: 50}",
            &format!("evaluation: {evaluation}"),
        )
    });
}

/// The smoke store's lock under `dir` without run `name`, as a store that never made it.
fn unlock_run(dir: &Path, name: &str) {
    edit_lock(dir, |lock| {
        lock["runs"].as_mapping_mut().unwrap().remove(name);
    });
}

/// Items 1 and 2: no field of a variants file is evaluated by the shell or becomes a path out of
/// the study's folder; a manifest's paper item never becomes a path out of the store.
#[test]
fn data_is_never_code_nor_a_path_out() {
    let dir = repro_io::TempDir::new();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/learning_study.sh");
    for (line, says) in [
        (
            "x tracking td3 64,64 0 BASH_VERSINFO[$(touch${IFS}PWNED)0]",
            "bad steps",
        ),
        ("../../../x tracking td3 64,64 0 400000", "bad variant name"),
        (
            "x tracking td3 64,64 0 400000 $(touch PWNED)",
            "bad flag word",
        ),
    ] {
        let variants = dir.path().join("v.txt");
        std::fs::write(&variants, format!("{line}\n")).unwrap();
        let out = Command::new("bash")
            .arg(&script)
            .arg(&variants)
            .env("REPRO", "/bin/true")
            .env("STUDY_OUT", dir.path().join("study"))
            .env("STUDY_WORKERS", "1")
            .current_dir(dir.path())
            .output()
            .unwrap();
        let said = text(&out);
        assert!(
            !out.status.success() && said.contains(says),
            "{line}: {said}"
        );
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        for place in [dir.path(), root] {
            assert!(!place.join("PWNED").exists(), "{line} ran a command");
        }
        assert!(!dir.path().join("x").exists() && !root.join("../x").exists());
    }

    let t6 = std::fs::read_to_string(table6(dir.path())).unwrap();
    for paper in ["../../../../x", "Table 6/../..", "Table", "Table 6\0"] {
        let bad = t6.replacen("paper: Table 6,", &format!("paper: {paper:?},"), 1);
        std::fs::write(dir.path().join("bad.yaml"), bad).unwrap();
        let out = repro_line(dir.path(), "run bad.yaml --profile smoke --results r", &[]);
        assert_eq!(out.status.code(), Some(2), "{paper}: {}", text(&out));
        assert!(
            text(&out).contains("bad.yaml: field `reproduces.paper`"),
            "{}",
            text(&out)
        );
        assert!(!dir.path().join("r").exists(), "{paper}: something written");
    }
}

/// Issue 33: every evaluation writes its per-episode outcomes, locked; a store made before them
/// (a run without `outcomes.parquet`, its lock without the entry) gains them by evaluating its
/// actor again, never by training again, with the same metrics bytes and the outcomes a fresh
/// run writes.
#[test]
fn a_store_made_before_outcomes_gains_them_by_evaluation() {
    let (dir, run) = smoke_store();
    let outcomes = run.join("outcomes.parquet");
    let (made, metrics) = (
        std::fs::read(&outcomes).unwrap(),
        std::fs::read(run.join("metrics.yaml")).unwrap(),
    );
    let actor = std::fs::metadata(run.join("actor.safetensors"))
        .unwrap()
        .modified()
        .unwrap();
    // As a store of before: no outcomes file, no lock entry for it.
    std::fs::remove_file(&outcomes).unwrap();
    let name = run.file_name().unwrap().to_string_lossy().into_owned();
    edit_lock(dir.path(), |lock| {
        lock["runs"][name.as_str()]["artifacts"]
            .as_mapping_mut()
            .unwrap()
            .remove("outcomes.parquet");
    });
    let out = ok(&run_smoke(dir.path())).clone();
    assert!(text(&out).contains("1 to make"), "{}", text(&out));
    assert_eq!(std::fs::read(&outcomes).unwrap(), made);
    assert_eq!(std::fs::read(run.join("metrics.yaml")).unwrap(), metrics);
    let after = std::fs::metadata(run.join("actor.safetensors"))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(actor, after, "evaluated again, not trained again");
    ok(&repro_line(dir.path(), "verify --results r", &[]));
}

/// Issue 38, item 5: a kill while `repro run` evaluates locked runs again, for a manifest that
/// asks more episodes, resumes by evaluation, not training. The lock recorded the new metrics
/// only at the manifest's end, so every later `repro run` refused the run as a mismatch and
/// only --remake (training again) got past it.
#[test]
fn a_kill_while_runs_are_evaluated_again_resumes_by_evaluation() {
    let dir = repro_io::TempDir::new();
    let t6 = std::fs::read_to_string(table6(dir.path())).unwrap();
    ok(&run_smoke(dir.path()));
    smoke_evaluation(dir.path(), "{episodes: 4000}");
    std::fs::write(dir.path().join("more.yaml"), t6).unwrap();
    let run = first_run(dir.path());
    let metrics = || std::fs::read(run.join("metrics.yaml")).unwrap();
    let actor = || {
        std::fs::metadata(run.join("actor.safetensors"))
            .unwrap()
            .modified()
            .unwrap()
    };
    let (before, trained) = (metrics(), actor());
    let args = argv("run more.yaml --profile smoke --results r", &[]);
    let mut child = Command::new(env!("CARGO_BIN_EXE_repro"))
        .args(&args)
        .current_dir(dir.path())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(120);
    while metrics() == before && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert_ne!(
        metrics(),
        before,
        "killed once the first run had been evaluated again"
    );
    ok(&repro(&args, dir.path()));
    assert_eq!(actor(), trained, "evaluated again, not trained again");
    assert!(String::from_utf8(metrics())
        .unwrap()
        .starts_with("episodes: 4000"));
    ok(&repro_line(dir.path(), "verify --results r", &[]));
}

/// `verify --reevaluate` plays every committed actor again: an unchanged store passes on all of
/// its episodes and on the first of them (an episode's outcome depends on its index alone), and
/// an actor swapped for another run's is found both ways, by its outcomes and its metrics.
#[test]
fn a_swapped_actor_is_found_by_reevaluating_all_or_the_first_episodes() {
    let dir = fresh_smoke();
    let verify = |more: &[&str]| {
        let args = argv("verify --results r --reevaluate smoke", &[]);
        repro(&[&args[..], more].concat(), dir.path())
    };
    ok(&verify(&[]));
    ok(&verify(&["--first", "20"]));
    let runs = dir.path().join("r/smoke/runs");
    let named = |prefix: &str| {
        std::fs::read_dir(&runs)
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.file_name().unwrap().to_string_lossy().starts_with(prefix))
            .unwrap()
    };
    let (ddpg, td3) = (named("tracking-ddpg-s0-"), named("tracking-td3-s0-"));
    std::fs::copy(
        td3.join("actor.safetensors"),
        ddpg.join("actor.safetensors"),
    )
    .unwrap();
    // The actor records the run that made it (issue 47): named as another run's at once.
    refused(&verify(&["--first", "20"]), 1, "the actor of another run");
    // An actor written before actors recorded their run is found by what it does.
    let (net, info) =
        repro_learn::learn::weights::load_actor(&td3.join("actor.safetensors")).unwrap();
    let older = repro_learn::learn::weights::ActorInfo {
        made_by: None,
        ..info
    };
    repro_learn::learn::weights::save_actor(&ddpg.join("actor.safetensors"), &net, &older).unwrap();
    let out = verify(&["--first", "20"]);
    refused(
        &out,
        1,
        "the actor re-evaluated on the first 20 of its 50 episodes gives other outcomes than these",
    );
    assert!(!text(&out).contains("other metrics"), "{}", text(&out));
    let out = verify(&[]);
    refused(
        &out,
        1,
        "the actor re-evaluated gives other metrics than these",
    );
    assert!(
        text(&out).contains("the actor re-evaluated on 50 episodes gives other outcomes"),
        "{}",
        text(&out)
    );
}

/// Issue 38: a dead writer's temporary file left in a finished, locked run (a kill during an
/// atomic write) is removed when the run is reused, so verify passes again; a live writer's is
/// kept.
#[test]
fn a_dead_writers_temp_file_goes_when_the_run_is_reused() {
    let (dir, run) = smoke_store();
    let mut dead = Command::new("true").spawn().unwrap();
    let pid = dead.id();
    dead.wait().unwrap();
    let stale = run.join(format!(".metrics.yaml.{pid}.tmp"));
    std::fs::write(&stale, "half").unwrap();
    let out = repro_line(dir.path(), "verify --results r", &[]);
    assert!(
        !out.status.success() && text(&out).contains("extra: "),
        "{}",
        text(&out)
    );
    ok(&run_smoke(dir.path()));
    assert!(!stale.exists(), "removed on reuse");
    ok(&repro_line(dir.path(), "verify --results r", &[]));
}

/// The third hostile pass (issue 38), item 4: what decides the golden comparison is locked. The
/// lock records each run's kernel; an edited `provenance.yaml` (`kernel: fma` → `avx512`) fails
/// verify, and compare-lock still compares bytes by the locked kernel, so a changed artifact is
/// a difference, never downgraded to a band comparison.
#[test]
fn the_kernel_that_decides_the_comparison_is_locked() {
    let dir = fresh_smoke();
    ok(&repro_line(
        dir.path(),
        "run t6.yaml --profile smoke --results made",
        &[],
    ));
    let lock = std::fs::read_to_string(dir.path().join("r/smoke/repro.lock")).unwrap();
    let run = first_run(dir.path());
    let provenance = run.join("provenance.yaml");
    let written = std::fs::read_to_string(&provenance).unwrap();
    let kernel = written
        .lines()
        .find_map(|l| l.strip_prefix("kernel: "))
        .unwrap()
        .to_string();
    assert!(lock.contains(&format!("kernel: {kernel}")), "{lock}");
    std::fs::write(
        &provenance,
        written.replace(&format!("kernel: {kernel}"), "kernel: avx512"),
    )
    .unwrap();
    let out = repro_line(dir.path(), "verify --results r", &[]);
    assert!(!out.status.success(), "{}", text(&out));
    assert!(
        text(&out).contains("records kernel avx512; the lock says"),
        "{}",
        text(&out)
    );
    // One value of a made artifact changed: a byte difference on the locked kernel.
    let made = dir.path().join("made/smoke/repro.lock");
    let edited = std::fs::read_to_string(&made).unwrap();
    let hash = edited
        .lines()
        .find_map(|l| l.trim().strip_prefix("sha256: "))
        .unwrap()
        .to_string();
    std::fs::write(&made, edited.replacen(&hash, &"0".repeat(64), 1)).unwrap();
    let out = repro_line(dir.path(), "compare-lock r/smoke made/smoke", &[]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(
        text(&out).contains("although the kernel is the recorded one"),
        "{}",
        text(&out)
    );
}

/// The third hostile pass (issue 38), item 7: outputs that would collide are refused by name.
/// Two manifests of one paper item in one `repro run` (they would overwrite each other's derived
/// files), and a copy beside the original in the report's folder of manifests (reported twice);
/// a manifest's duplicated scripted row and same-stem scenarios are `manifest::tests` cases.
#[test]
fn outputs_that_collide_are_refused_by_name() {
    let dir = repro_io::TempDir::new();
    let t6 = std::fs::read_to_string(table6(dir.path())).unwrap();
    let exp = dir.path().join("exp");
    std::fs::create_dir(&exp).unwrap();
    std::fs::write(exp.join("a.yaml"), &t6).unwrap();
    std::fs::write(exp.join("b.yaml"), &t6).unwrap();
    profiles_in(&exp, str::to_string);
    let out = repro_line(
        dir.path(),
        "run exp/a.yaml exp/b.yaml --profile smoke --results r",
        &[],
    );
    refused(&out, 2, "both reproduce Table 6");
    assert!(!dir.path().join("r").exists(), "nothing written");
    ok(&repro_line(
        dir.path(),
        "run exp/a.yaml --profile smoke --results r",
        &[],
    ));
    let out = repro_line(
        dir.path(),
        "report --profile smoke --results r --experiments exp",
        &[],
    );
    assert!(!out.status.success(), "{}", text(&out));
    assert!(
        text(&out).contains("one manifest an item"),
        "{}",
        text(&out)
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

/// Items 3 and 4: a link in the store (an artifact, a run folder, a loop of links) is named by
/// `verify`, refused by `run`, `report` and `check`, and never walked.
#[test]
fn links_in_the_store_are_refused_and_never_walked() {
    let dir = fresh_smoke();
    let exp = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("experiments")
        .to_string_lossy()
        .into_owned();
    let readers = |dir: &Path| {
        vec![
            ("verify", repro_line(dir, "verify --results r", &[])),
            ("run", run_smoke(dir)),
            (
                "check",
                repro_line(
                    dir,
                    "check --profile smoke --results r --experiments {}",
                    &[&exp],
                ),
            ),
        ]
    };
    let run = first_run(dir.path());
    // An artifact replaced by a link to a copy outside the store.
    let metrics = run.join("metrics.yaml");
    let outside = dir.path().join("outside.yaml");
    std::fs::copy(&metrics, &outside).unwrap();
    std::fs::remove_file(&metrics).unwrap();
    std::os::unix::fs::symlink(&outside, &metrics).unwrap();
    for (what, out) in readers(dir.path()) {
        assert!(!out.status.success(), "{what} passed a link");
        assert!(text(&out).contains("link: "), "{what}: {}", text(&out));
    }
    std::fs::remove_file(&metrics).unwrap();
    std::fs::copy(&outside, &metrics).unwrap();
    ok(&repro_line(dir.path(), "verify --results r", &[]));
    // A loop of links: verify ends at once, naming them.
    std::os::unix::fs::symlink(".", run.join("a")).unwrap();
    std::os::unix::fs::symlink(".", run.join("b")).unwrap();
    let started = Instant::now();
    let out = repro_line(dir.path(), "verify --results r", &[]);
    assert!(started.elapsed() < Duration::from_secs(20));
    assert!(!out.status.success() && text(&out).contains("link: "));
    std::fs::remove_file(run.join("a")).unwrap();
    std::fs::remove_file(run.join("b")).unwrap();
    // A whole run folder replaced by a link to its copy elsewhere.
    let moved = dir.path().join("moved");
    std::fs::rename(&run, &moved).unwrap();
    std::os::unix::fs::symlink(&moved, &run).unwrap();
    for (what, out) in readers(dir.path()) {
        assert!(!out.status.success(), "{what} passed a linked run folder");
        assert!(text(&out).contains("link: "), "{what}: {}", text(&out));
    }
}

/// Item 5: a FIFO or a device as an input file is refused at once, never read.
#[test]
fn a_fifo_or_a_device_is_never_read() {
    let dir = repro_io::TempDir::new();
    let fifo = dir.path().join("fifo.yaml");
    let weights = dir.path().join("fifo.safetensors");
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .arg(&weights)
        .status()
        .unwrap();
    assert!(made.success());
    let f = fifo.to_string_lossy().into_owned();
    let w = weights.to_string_lossy().into_owned();
    for args in [
        vec!["plan", f.as_str()],
        vec!["plan", "/dev/urandom"],
        argv(
            "rollout --scenario {} --policy zero --trace t.csv",
            &[f.as_str()],
        ),
        argv(
            "evaluate --task tracking --policy {} --episodes 1",
            &[w.as_str()],
        ),
    ] {
        let started = Instant::now();
        let out = repro(&args, dir.path());
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "{args:?} blocked"
        );
        assert!(!out.status.success(), "{args:?}");
        assert!(
            text(&out).contains("not a regular file"),
            "{args:?}: {}",
            text(&out)
        );
    }
}

/// Items 8 and 10: reuse compares the evaluation protocol, not only the episode count; a run
/// folder the lock does not list is adopted only if its actor makes its metrics.
#[test]
fn reuse_checks_the_protocol_and_adoption_checks_the_metrics() {
    let dir = repro_io::TempDir::new();
    table6(dir.path());
    ok(&run_smoke(dir.path()));
    let run = first_run(dir.path());
    let metrics = run.join("metrics.yaml");
    assert!(std::fs::read_to_string(&metrics)
        .unwrap()
        .starts_with("episodes: 50\nseed: 0\n"));
    // Another evaluation seed re-evaluates (never retrains).
    let actor = std::fs::read(run.join("actor.safetensors")).unwrap();
    smoke_evaluation(dir.path(), "{episodes: 50, seed: 5}");
    let out = ok(&run_smoke(dir.path())).clone();
    assert!(text(&out).contains("3 to make"), "{}", text(&out));
    assert!(std::fs::read_to_string(&metrics)
        .unwrap()
        .starts_with("episodes: 50\nseed: 5\n"));
    assert_eq!(std::fs::read(run.join("actor.safetensors")).unwrap(), actor);
    // Edit the metrics and drop the run from the lock: not adopted.
    let edited: String = std::fs::read_to_string(&metrics)
        .unwrap()
        .lines()
        .map(|l| match l.starts_with("mean_return: ") {
            true => "mean_return: 12345.0\n".to_string(),
            false => format!("{l}\n"),
        })
        .collect();
    std::fs::write(&metrics, &edited).unwrap();
    let name = run.file_name().unwrap().to_string_lossy().into_owned();
    unlock_run(dir.path(), &name);
    refused(
        &run_smoke(dir.path()),
        1,
        &format!("not adopted: run {name} is finished but not in the lock"),
    );
    let out = common::run_smoke_adopting(dir.path());
    assert!(!out.status.success());
    assert!(
        text(&out).contains("not adopted") && text(&out).contains("metrics.yaml"),
        "{}",
        text(&out)
    );
    assert_eq!(std::fs::read_to_string(&metrics).unwrap(), edited);
}

/// Item 3: a run copied in with laundered curves (every return 999.0 in `episodes.csv`, which
/// nothing short of training again can check) and dropped from the lock was adopted silently,
/// and Table 5 printed 999.0. It is now refused by name; `--adopt` takes it only as adopted,
/// which the lock and the report say.
#[test]
fn a_run_the_lock_does_not_list_is_refused_or_adopted_as_adopted() {
    let (dir, run) = smoke_store();
    let name = run.file_name().unwrap().to_string_lossy().into_owned();
    let episodes = run.join("episodes.csv");
    let laundered: String = std::fs::read_to_string(&episodes)
        .unwrap()
        .lines()
        .enumerate()
        .map(|(i, l)| match (i, l.rsplit_once(',')) {
            (0, _) | (_, None) => format!("{l}\n"),
            (_, Some((head, _))) => format!("{head},999.0\n"),
        })
        .collect();
    std::fs::write(&episodes, &laundered).unwrap();
    unlock_run(dir.path(), &name);
    refused(&run_smoke(dir.path()), 1, "--adopt to take it as it is");
    assert_eq!(std::fs::read_to_string(&episodes).unwrap(), laundered);
    ok(&common::run_smoke_adopting(dir.path()));
    let locked: serde_yaml::Value = serde_yaml::from_str(
        &std::fs::read_to_string(dir.path().join("r/smoke/repro.lock")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        locked["runs"][name.as_str()]["adopted"],
        serde_yaml::Value::Bool(true)
    );
    ok(&repro_line(dir.path(), "verify --results r", &[]));
    ok(&repro_line(
        dir.path(),
        "report --profile smoke --results r --experiments .",
        &[],
    ));
    let report = std::fs::read_to_string(dir.path().join("r/smoke/REPORT.md")).unwrap();
    assert!(
        report.contains("1 run adopted") && report.contains(&name),
        "{report}"
    );
}

/// Items 6, 11, 12 and 13: settings outside their physical or practical range are refused by
/// name before any work, and nothing vacuous passes.
#[test]
fn impossible_settings_and_empty_locks_are_refused() {
    let dir = repro_io::TempDir::new();
    let train = |extra: &[&str]| {
        let task = if extra.contains(&"whole_period") {
            vec![]
        } else {
            vec!["--task", "tracking"]
        };
        let mut args = vec!["train"];
        args.extend(task);
        args.extend(argv("--algorithm td3 --steps 1000 --warmup 100 --batch 8 --hidden 4,4 --eval-episodes 2 --out t", &[]));
        args.extend(extra);
        repro(&args, dir.path())
    };
    for (extra, says) in [
        (&["--dt", "10"][..], "--dt"),
        (&["--dt", "25"], "--dt"),
        (&["--dt", "1e100"], "--dt"),
        (&["--dt", "-1"], "--dt: must be"),
        (&["--reward-scale", "3e38"], "--reward-scale"),
        (&["--collision-reward", "1e308"], "--collision-reward"),
        (&["--braking-reward", "-1e308"], "--braking-reward"),
        (&["--threads", "1000"], "--threads"),
        (&["--threads", "18446744073709551615"], "--threads"),
        (
            &["--task", "whole_period"],
            "whole_period is evaluation only",
        ),
    ] {
        let out = train(extra);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {}", text(&out));
        assert!(text(&out).contains(says), "{extra:?}: {}", text(&out));
        assert!(!dir.path().join("t").exists(), "{extra:?} wrote");
    }
    let out = repro_line(
        dir.path(),
        "evaluate --task tracking --policy zero --episodes 2 --collision-reward 1e308",
        &[],
    );
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));

    // Empty locks verify and compare to nothing, which is no pass.
    for (i, lock) in [
        "manifests: {}\nruns: {}\n",
        "schema: 0\nmanifests: {}\nruns: {}\n",
    ]
    .iter()
    .enumerate()
    {
        let profile = dir.path().join(format!("r{i}/p"));
        std::fs::create_dir_all(&profile).unwrap();
        std::fs::write(profile.join("repro.lock"), lock).unwrap();
        let results = format!("r{i}");
        let out = repro_line(dir.path(), "verify --results {}", &[&results]);
        assert!(!out.status.success(), "{lock}: {}", text(&out));
    }
    let out = repro_line(dir.path(), "compare-lock r0/p r0/p", &[]);
    assert!(!out.status.success(), "{}", text(&out));
    assert!(text(&out).contains("lists no"), "{}", text(&out));
}

/// Item 9: `train --out` into a locked run folder and `evaluate --out` onto a locked artifact
/// are refused, and the locked bytes stay.
#[test]
fn locked_artifacts_change_only_through_run() {
    let (dir, run) = smoke_store();
    let spec = std::fs::read_to_string(run.join("spec.yaml")).unwrap();
    let metrics = run.join("metrics.yaml");
    let before = std::fs::read(&metrics).unwrap();
    let field = |key: &str| {
        spec.lines()
            .find_map(|l| l.strip_prefix(&format!("{key}: ")))
            .unwrap()
            .to_string()
    };
    let folder = run.to_string_lossy().into_owned();
    let out = repro_line(dir.path(), "train --task {} --algorithm {} --steps {} --batch {} --warmup {} --hidden 16,16 --eval-episodes 51 --out {}", &[&field("task"), &field("algorithm"), &field("steps"), &field("batch"), &field("warmup"), &folder]);
    refused(&out, 2, "locked by");
    let file = metrics.to_string_lossy().into_owned();
    let out = repro_line(
        dir.path(),
        "evaluate --task tracking --policy zero --episodes 3 --out {}",
        &[&file],
    );
    refused(&out, 2, "locked by");
    assert_eq!(std::fs::read(&metrics).unwrap(), before);
    ok(&repro_line(dir.path(), "verify --results r", &[]));
}

/// The third hostile pass (issue 38), item 2: a store is never written through a link (its
/// `.store-lock`, its profile folder, its `runs/`), a lock's keys are names inside the store
/// (an absolute path, a `..` or a run name with a slash is refused by key), and a lock that lists
/// a run that is not there fails verify.
#[test]
fn stores_are_never_written_through_links_and_lock_keys_stay_inside() {
    let dir = fresh_smoke();
    let profile = dir.path().join("r/smoke");
    let fails = |out: Output, says: &str| {
        assert!(!out.status.success(), "passed: {}", text(&out));
        assert!(text(&out).contains(says), "{says}: {}", text(&out));
    };
    // `.store-lock` a link to a file outside: refused, the file untouched.
    let target = dir.path().join("target.txt");
    std::fs::write(&target, "keep").unwrap();
    std::fs::remove_file(profile.join(".store-lock")).unwrap();
    std::os::unix::fs::symlink(&target, profile.join(".store-lock")).unwrap();
    fails(run_smoke(dir.path()), "a link");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep");
    std::fs::remove_file(profile.join(".store-lock")).unwrap();
    // The profile folder a link to a store elsewhere: refused, nothing written there.
    let elsewhere = dir.path().join("elsewhere");
    std::fs::rename(&profile, &elsewhere).unwrap();
    std::os::unix::fs::symlink(&elsewhere, &profile).unwrap();
    fails(run_smoke(dir.path()), "a link");
    assert!(!elsewhere.join(".store-lock").exists());
    std::fs::remove_file(&profile).unwrap();
    std::fs::rename(&elsewhere, &profile).unwrap();
    ok(&repro_line(dir.path(), "verify --results r", &[]));
    // Lock keys that would lead out of the store.
    let lock = profile.join("repro.lock");
    let good = std::fs::read_to_string(&lock).unwrap();
    let entry = "    sha256: 0000000000000000000000000000000000000000000000000000000000000000\n    size: 1\n";
    for (bad, says) in [
        (
            format!("derived:\n  /etc/passwd:\n{entry}"),
            "`/etc/passwd` is not a file under derived/",
        ),
        (
            format!("derived:\n  derived/../../x:\n{entry}"),
            "is not a file under derived/",
        ),
    ] {
        let text = good.replacen("derived: {}\n", &bad, 1);
        assert_ne!(text, good);
        std::fs::write(&lock, text).unwrap();
        fails(repro_line(dir.path(), "verify --results r", &[]), says);
    }
    let run = first_run(dir.path());
    let name = run.file_name().unwrap().to_string_lossy().into_owned();
    let outside = good.replace(&format!("  {name}:\n"), &format!("  ../{name}:\n"));
    std::fs::write(&lock, outside).unwrap();
    fails(
        repro_line(dir.path(), "verify --results r", &[]),
        "is not a run's name",
    );
    // A ghost: the lock lists a run whose folder is gone.
    std::fs::write(&lock, &good).unwrap();
    std::fs::rename(&run, dir.path().join("gone")).unwrap();
    fails(
        repro_line(dir.path(), "verify --results r", &[]),
        "missing: ",
    );
}

/// The third hostile pass (issue 38), item 1: every writer is behind the lock. `evaluate --out`
/// onto the lock itself or into a store whose lock does not parse (the guard fails closed),
/// `rollout --trace` onto a locked trace or curve, `evaluate --out` a folder and `train --out`
/// the root are refused before any work, by flag, and nothing changes.
#[test]
fn every_writer_is_behind_the_lock() {
    let (dir, run) = smoke_store();
    let lock = dir.path().join("r/smoke/repro.lock");
    let before = std::fs::read(&lock).unwrap();
    let evaluate = |out: &Path| {
        let out = out.to_string_lossy().into_owned();
        let args = argv("evaluate --task tracking --policy zero --episodes 3", &[]);
        let mut args: Vec<&str> = args.to_vec();
        args.extend(["--out", &out]);
        repro(&args, dir.path())
    };
    refused(&evaluate(&lock), 2, "locked by");
    let store_lock = dir.path().join("r/smoke/.store-lock");
    refused(&evaluate(&store_lock), 2, "locked by");
    let folder = dir.path().join("a-folder");
    std::fs::create_dir(&folder).unwrap();
    refused(&evaluate(&folder), 2, "a folder; name a file");
    let trace = run.join("episodes.csv").to_string_lossy().into_owned();
    let rollout = argv(
        "rollout --task tracking --seed 0 --policy zero --trace {}",
        &[&trace],
    );
    refused(&repro(&rollout, dir.path()), 2, "--trace");
    let train = argv("train --task search --algorithm td3 --steps 600", &[]);
    let mut train: Vec<&str> = train.to_vec();
    train.extend(argv("--warmup 500 --batch 8 --hidden 4,4 --out /", &[]));
    refused(&repro(&train, dir.path()), 2, "top-level system folder");
    assert_eq!(std::fs::read(&lock).unwrap(), before);
    ok(&repro_line(dir.path(), "verify --results r", &[]));
    // A lock that does not parse vouches for everything beside it.
    std::fs::write(&lock, "not: [a lock").unwrap();
    let metrics = run.join("metrics.yaml");
    let kept = std::fs::read(&metrics).unwrap();
    refused(&evaluate(&metrics), 2, "locked by");
    assert_eq!(std::fs::read(&metrics).unwrap(), kept);
}

/// Item 15: `plan --commands` refuses a results path it cannot write into a command line
/// losslessly (a newline, a leading '-', bytes that are not UTF-8).
#[test]
fn plan_commands_refuse_paths_that_break_a_command_line() {
    use std::os::unix::ffi::OsStrExt;
    let dir = repro_io::TempDir::new();
    table6(dir.path());
    let plan = |results: &std::ffi::OsStr| {
        let mut arg = std::ffi::OsString::from("--results=");
        arg.push(results);
        Command::new(env!("CARGO_BIN_EXE_repro"))
            .args(["plan", "t6.yaml", "--profile", "smoke", "--commands"])
            .arg(arg)
            .current_dir(dir.path())
            .output()
            .unwrap()
    };
    for (results, says) in [
        (&b"r\nx"[..], "control character"),
        (b"-rf", "starts with '-'"),
        (b"r\xff", "not UTF-8"),
    ] {
        let out = plan(std::ffi::OsStr::from_bytes(results));
        assert_eq!(out.status.code(), Some(2), "{}", text(&out));
        assert!(text(&out).contains(says), "{}", text(&out));
    }
    let out = plan(std::ffi::OsStr::new("./-rf"));
    ok(&out);
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 3);
}
