//! Hostile and careless input to every command: refused by name with exit status 2 and nothing
//! written; data never run as code nor taken as a path out; links, FIFOs and devices never
//! read, walked or written through; outputs that collide or are not regular files refused.

mod common;

use std::os::unix::fs::FileTypeExt as _;
use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use common::{
    argv, edited, first_run, fresh_smoke, ok, owned_argv, profiles_in, refused, repro, repro_args,
    repro_line, run_smoke, says, snapshot, table6, text, tiny_train,
};

/// Makes a FIFO at `path` (mkfifo is in every Debian base image).
fn mkfifo(path: &Path) {
    assert!(Command::new("mkfifo").arg(path).status().unwrap().success());
}

/// Bad input, each as a user could type it: refused with exit status 2 and a message naming
/// the flag or field, and nothing in the folder changed. Every case is counted, so the table
/// cannot pass by running nothing.
#[test]
fn bad_input_is_refused_by_name_and_changes_nothing() {
    let dir = repro_io::TempDir::new();
    let d = dir.path();
    let train = |extra: &[&str]| -> Vec<String> {
        let mut a = tiny_train("3000", "t");
        for pair in extra.chunks(2) {
            match a.iter().position(|x| x == pair[0]) {
                Some(i) => a[i + 1] = pair[1].to_string(),
                None => a.extend(pair.iter().map(|s| s.to_string())),
            }
        }
        a
    };
    let evaluate = |extra: &[&str]| -> Vec<String> {
        let mut a: Vec<String> = ["evaluate", "--task", "tracking", "--policy", "pursuit"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    // A profile the committed profiles file does not declare.
    let experiments = common::experiments().to_string_lossy().into_owned();
    let unknown_profile = |command: &str| {
        owned_argv(
            "{} --profile nonexistent --experiments {}",
            &[command, &experiments],
        )
    };
    let mut cases: Vec<(Vec<String>, &str)> = vec![
        (train(&["--kernel", "fast"]), "--kernel"),
        (
            evaluate(&["--episodes", "18446744073709551615"]),
            "--episodes",
        ),
        (evaluate(&["--episodes", "0"]), "--episodes"),
        (train(&["--replay-capacity", "0"]), "--replay-capacity"),
        (train(&["--batch", "0"]), "--batch"),
        (train(&["--batch", "100000000000"]), "--batch"),
        (train(&["--batch", "5000"]), "--batch"),
        (train(&["--steps", "0"]), "--steps"),
        (train(&["--warmup", "3000"]), "--warmup"),
        (train(&["--hidden", "100000,100000"]), "--hidden"),
        (
            train(&["--exploration-sigma", "NaN"]),
            "--exploration-sigma",
        ),
        (train(&["--gamma", "NaN"]), "--gamma"),
        (
            train(&["--target-spawn-within", "1"]),
            "--target-spawn-within",
        ),
        (train(&["--eval-episodes", "0"]), "--eval-episodes"),
        (train(&["--proximity-unit", "0"]), "--proximity-unit"),
        (train(&["--reward-scale", "0"]), "--reward-scale"),
        (train(&["--collision-reward", "NaN"]), "--collision-reward"),
        (
            [train(&[]), vec!["--hidden".into(), "32".into()]].concat(),
            "--hidden",
        ),
        (unknown_profile("check"), "--profile nonexistent: "),
        (unknown_profile("report"), "--profile nonexistent: "),
    ];
    // The native kernel where the CPU cannot run it.
    let native_runs_here = repro_learn::learn::nn::Kernel::Native
        .unavailable()
        .is_none();
    if !native_runs_here {
        cases.push((train(&["--kernel", "native"]), "--kernel native: "));
        cases.push((evaluate(&["--kernel", "native"]), "--kernel native: "));
    }
    let before = snapshot(d);
    for (args, names) in &cases {
        let out = repro_args(args, d);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(names), "{args:?} should name {names}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(snapshot(d), before, "{args:?} changed files");
    }
    assert_eq!(cases.len(), if native_runs_here { 20 } else { 22 });
}

/// The second hostile pass (issue 24), items 1 and 2: no field of a variants file is evaluated by
/// the shell or becomes a path out of the study's folder; a manifest's paper item never becomes a
/// path out of the store.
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
        says(&out, "bad.yaml: field `reproduces.paper`");
        assert!(!dir.path().join("r").exists(), "{paper}: something written");
    }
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
    says(&out, "one manifest an item");
}

/// The second hostile pass (issue 24), items 3 and 4: a link in the store (an artifact, a run
/// folder, a loop of links) is named by `verify`, refused by `run`, `report` and `check`, and never
/// walked.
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

/// The second hostile pass (issue 24), item 5: a FIFO or a device as an input file is refused at
/// once, never read.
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

/// The fourth hostile pass (issue 47), finding 1: an output path that exists and is not a regular
/// file (a FIFO, a character device, a link) is refused before any work, and left as it was; as
/// root a device node made with mknod is tried too (`--out /dev/null` as root made the system's
/// `/dev/null` a regular file).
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

/// The fourth hostile pass (issue 47), finding 5: a FIFO where a run's file should be never blocks
/// a command: `run`, `verify --reevaluate` and `convergence` return at once (verify failing on it;
/// a command that does not read that file may pass).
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

/// The fourth hostile pass (issue 47), finding 11: one exit-code rule for every command: 2 for bad
/// input (a manifest with an unknown field, malformed YAML, a picture that is no .png, a study CSV
/// that is none), 1 for a check that failed.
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
        argv(
            "rollout --task tracking --seed 0 --episode 0 --policy pursuit --trace t.csv \
             --png picture",
            &[],
        ),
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

/// The fourth hostile pass (issue 47), finding 12: a file that is not a YAML mapping (a link to a
/// system file, say) is refused without quoting it back.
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
