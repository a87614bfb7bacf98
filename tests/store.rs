//! A profile's store: `repro run` makes it (a queue over jobs, progress, a yes for long work),
//! reuses what matches its lock, resumes after a kill, waits for a second writer; `verify`
//! finds what changed (a flipped byte, a swapped actor); adoption of runs made elsewhere.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use common::{
    argv, edit_lock, edited, first_run, fresh_smoke, ok, profiles_in, refused, repro, repro_line,
    run_smoke, says, smoke_store, table6, text,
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

#[test]
fn run_reuses_locks_and_verify_catches_a_flipped_byte() {
    let dir = repro_io::TempDir::new();
    let exp = |name: &str| -> String {
        let p: PathBuf = [env!("CARGO_MANIFEST_DIR"), "experiments", name]
            .iter()
            .collect();
        p.to_string_lossy().into_owned()
    };
    let (table6, fig8) = (exp("table6.yaml"), exp("fig8.yaml"));
    let run = |m: &str, results: &str, jobs: &str| {
        let out = ok(&repro_line(
            dir.path(),
            "run {} --profile smoke --results {} --jobs {}",
            &[m, results, jobs],
        ))
        .stderr
        .clone();
        String::from_utf8(out).unwrap()
    };
    assert!(run(&table6, "a", "2").contains("3 runs, 3 to make, 0 reused"));
    assert!(
        run(&fig8, "a", "2").contains("3 runs, 0 to make, 3 reused"),
        "Figure 8 reuses Table 6's runs"
    );
    // The same manifest in another results folder, one job at a time: the same lock.
    run(&table6, "b", "1");
    run(&fig8, "b", "1");
    let lock =
        |r: &str| std::fs::read_to_string(dir.path().join(r).join("smoke/repro.lock")).unwrap();
    assert_eq!(lock("a"), lock("b"));
    assert!(lock("a").contains("sha256:"));
    ok(&repro_line(dir.path(), "verify --results a", &[]));
    // A run whose binary was built from a dirty tree is noted (the lock leaves provenance out,
    // so the bytes still verify), with the way to remake it cleanly.
    let b_runs = dir.path().join("b/smoke/runs");
    let first = std::fs::read_dir(&b_runs)
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let provenance = first.join("provenance.yaml");
    let text = std::fs::read_to_string(&provenance).unwrap();
    let commit = text.lines().find(|l| l.starts_with("git_commit:")).unwrap();
    std::fs::write(
        &provenance,
        text.replace(commit, "git_commit: abc1234-dirty"),
    )
    .unwrap();
    let noted = ok(&repro_line(dir.path(), "verify --results b", &[]))
        .stderr
        .clone();
    let noted = String::from_utf8_lossy(&noted);
    assert!(
        noted.contains("of a binary built from a tree with uncommitted changes")
            && noted.contains("`scripts/remake_clean.sh smoke`"),
        "{noted}"
    );
    // Flip one byte of one artifact.
    let runs = dir.path().join("a/smoke/runs");
    let run_dir = std::fs::read_dir(&runs)
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let actor = run_dir.join("actor.safetensors");
    let mut bytes = std::fs::read(&actor).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 1;
    std::fs::write(&actor, bytes).unwrap();
    let out = repro_line(dir.path(), "verify --results a", &[]);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("mismatch: ") && text.contains("actor.safetensors"),
        "{text}"
    );
}

#[test]
fn run_killed_and_restarted_gives_the_same_lock() {
    let dir = repro_io::TempDir::new();
    let exp: PathBuf = [env!("CARGO_MANIFEST_DIR"), "experiments", "table6.yaml"]
        .iter()
        .collect();
    // Table 6 with a smoke budget long enough to pass a checkpoint (every 10k steps), and no
    // scripted row (not what this test is about).
    let text = std::fs::read_to_string(exp).unwrap();
    let text = text.split("\nscripted:").next().unwrap().to_string();
    std::fs::write(dir.path().join("t6.yaml"), text).unwrap();
    profiles_in(dir.path(), |p| {
        edited(p, "training: {steps: 2000,", "training: {steps: 24000,")
    });
    let args = |results: &'static str| {
        argv(
            "run t6.yaml --profile smoke --results {} --jobs 2",
            &[results],
        )
    };
    ok(&repro(&args("whole"), dir.path()));
    // Kill it once a run has written its first checkpoint and before it finished: a partial
    // run is left, which the restart must resume to the same bytes.
    let mut child = Command::new(env!("CARGO_BIN_EXE_repro"))
        .args(args("killed"))
        .current_dir(dir.path())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let runs = dir.path().join("killed/smoke/runs");
    let checkpointed = || {
        std::fs::read_dir(&runs).into_iter().flatten().any(|e| {
            let d = e.unwrap().path();
            d.join("scratch/checkpoint.safetensors").exists() && !d.join("metrics.yaml").exists()
        })
    };
    let started = std::time::Instant::now();
    while !checkpointed() {
        assert!(
            started.elapsed().as_secs() < 120,
            "no checkpoint was written"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let partial = std::fs::read_dir(&runs)
        .unwrap()
        .filter(|e| !e.as_ref().unwrap().path().join("metrics.yaml").exists())
        .count();
    assert!(partial >= 1, "the kill left no partial run");
    ok(&repro(&args("killed"), dir.path()));
    let lock =
        |r: &str| std::fs::read_to_string(dir.path().join(r).join("smoke/repro.lock")).unwrap();
    assert_eq!(
        lock("whole"),
        lock("killed"),
        "{partial} runs were left partial by the kill"
    );
    ok(&repro_line(dir.path(), "verify --results killed", &[]));
}

/// A profile on the native kernel, on a CPU without AVX-512F, is refused before any job starts,
/// naming the manifest, the profile and the field; nothing is written.
#[test]
fn a_kernel_the_cpu_lacks_is_refused_before_any_work() {
    if repro_learn::learn::nn::Kernel::Native
        .unavailable()
        .is_none()
    {
        return; // this CPU runs the native kernel: nothing to refuse
    }
    let dir = repro_io::TempDir::new();
    let table6 = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/table6.yaml"),
    )
    .unwrap();
    std::fs::write(dir.path().join("m.yaml"), table6).unwrap();
    profiles_in(dir.path(), |p| {
        edited(
            p,
            "training: {steps: 2000, batch: 32, hidden: [16, 16], warmup: 500}",
            "training: {steps: 2000, batch: 32, hidden: [16, 16], warmup: 500, kernel: native}",
        )
    });
    let out = repro_line(
        dir.path(),
        "run m.yaml --profile smoke --results r --yes",
        &[],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("m.yaml: profile smoke: training.kernel native: ") && err.contains("AVX-512F"),
        "{err}"
    );
    assert!(!dir.path().join("r").exists(), "nothing is written");
}

/// A committed store edited by hand: `verify`, `run`, `report` and `check` each refuse, naming
/// the file; `run --remake` makes the edited run again.
#[test]
fn a_tampered_store_is_refused_by_every_reader() {
    let dir = repro_io::TempDir::new();
    let exp = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let table6 = exp.join("table6.yaml").to_string_lossy().into_owned();
    let exp = exp.to_string_lossy().into_owned();
    let run = |extra: &[&str]| {
        let mut a = argv("run {} --profile smoke --results r", &[table6.as_str()]);
        a.extend(extra);
        repro(&a, dir.path())
    };
    ok(&run(&[]));
    let smoke = dir.path().join("r/smoke");
    let runs = smoke.join("runs");
    let first = std::fs::read_dir(&runs)
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let metrics = first.join("metrics.yaml");
    let original = std::fs::read_to_string(&metrics).unwrap();
    std::fs::write(&metrics, original.replacen("rate: ", "rate: 0.0", 1)).unwrap();
    let name = metrics.to_string_lossy().into_owned();
    let report_args = argv(
        "report --profile smoke --results r --experiments {}",
        &[&exp],
    );
    let check_args = argv(
        "check --profile smoke --results r --experiments {}",
        &[&exp],
    );
    for (what, out) in [
        ("verify", repro_line(dir.path(), "verify --results r", &[])),
        ("run", run(&[])),
        ("report", repro(&report_args, dir.path())),
        ("check", repro(&check_args, dir.path())),
    ] {
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            !out.status.success(),
            "{what} passed a tampered store: {text}"
        );
        assert!(
            text.contains(&name) || text.contains("metrics.yaml"),
            "{what}: {text}"
        );
    }
    assert!(
        !smoke.join("REPORT.md").exists(),
        "a refused report wrote nothing"
    );
    // An added file and a deleted one are named too.
    std::fs::write(smoke.join("derived/extra.csv"), "x").unwrap();
    std::fs::write(smoke.join("notes.txt"), "x").unwrap();
    std::fs::create_dir_all(first.join("scratch")).unwrap();
    std::fs::write(first.join("scratch/left.bin"), "x").unwrap();
    std::fs::create_dir_all(runs.join("search-ddpg-s9-000000000000")).unwrap();
    std::fs::remove_file(first.join("q.csv")).unwrap();
    let lock_file = smoke.join("repro.lock");
    let lock = std::fs::read_to_string(&lock_file).unwrap();
    let id = lock.split("spec_sha256: ").nth(1).unwrap()[..64].to_string();
    std::fs::write(&lock_file, lock.replacen(&id, &"0".repeat(64), 1)).unwrap();
    let out = repro_line(dir.path(), "verify --results r", &[]);
    let text = String::from_utf8_lossy(&out.stdout);
    for (kind, file) in [
        ("extra: ", "extra.csv"),
        ("extra: ", "notes.txt"),
        ("extra: ", "scratch/left.bin"),
        ("extra: ", "search-ddpg-s9-000000000000"),
        ("missing: ", "q.csv"),
        ("mismatch: ", "spec.yaml hashes to spec id"),
    ] {
        assert!(
            text.lines()
                .any(|l| l.starts_with(kind) && l.contains(file)),
            "{kind}{file}: {text}"
        );
    }
    std::fs::write(&lock_file, lock).unwrap();
    std::fs::remove_file(smoke.join("derived/extra.csv")).unwrap();
    std::fs::remove_file(smoke.join("notes.txt")).unwrap();
    std::fs::remove_dir_all(first.join("scratch")).unwrap();
    std::fs::remove_dir_all(runs.join("search-ddpg-s9-000000000000")).unwrap();
    // --remake makes the run again, with the bytes it had.
    ok(&run(&["--remake"]));
    assert_eq!(std::fs::read_to_string(&metrics).unwrap(), original);
    ok(&repro_line(dir.path(), "verify --results r", &[]));
}

/// Two `repro run`s on one store at once, with manifests that share runs: the second waits for
/// the first (saying so), reuses what it made, and the lock lists both manifests.
#[test]
fn concurrent_runs_on_one_store_lose_nothing() {
    let dir = repro_io::TempDir::new();
    let exp = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let spawn = |manifest: &str| {
        Command::new(env!("CARGO_BIN_EXE_repro"))
            .args(argv(
                "run {} --profile smoke --results r",
                &[&exp.join(manifest).to_string_lossy()],
            ))
            .current_dir(dir.path())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let first = spawn("table6.yaml");
    std::thread::sleep(std::time::Duration::from_millis(300));
    let second = spawn("fig8.yaml");
    let outs: Vec<Output> = [first, second]
        .into_iter()
        .map(|c| c.wait_with_output().unwrap())
        .collect();
    let errs: Vec<String> = outs
        .iter()
        .map(|o| String::from_utf8_lossy(&o.stderr).into_owned())
        .collect();
    assert!(outs.iter().all(|o| o.status.success()), "{errs:?}");
    assert!(
        errs.iter().any(|e| e.contains("3 to make")) && errs.iter().any(|e| e.contains("3 reused")),
        "one made the shared runs, the other reused them: {errs:?}"
    );
    let lock = std::fs::read_to_string(dir.path().join("r/smoke/repro.lock")).unwrap();
    assert!(
        lock.contains("table6.yaml") && lock.contains("fig8.yaml"),
        "{lock}"
    );
    ok(&repro_line(dir.path(), "verify --results r", &[]));
}

/// More than two hours of work (15 minutes into a store that holds nothing of the profile)
/// does not start unasked: without a terminal, an error telling the estimate and `--yes`.
#[test]
fn long_work_needs_a_yes() {
    let dir = repro_io::TempDir::new();
    let exp = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/table6.yaml");
    let out = repro_line(
        dir.path(),
        "run {} --profile paper --results r",
        &[&exp.to_string_lossy()],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("days") && err.contains("--yes"), "{err}");
    assert!(!dir.path().join("r").exists(), "nothing started");
    // Issue 35: into a store that holds nothing of the profile, past 15 minutes (the
    // reference's Table 6: about an hour) is asked too, naming the empty store.
    let out = repro_line(
        dir.path(),
        "run {} --profile reference --results r",
        &[&exp.to_string_lossy()],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("holds nothing of profile reference to reuse") && err.contains("--yes"),
        "{err}"
    );
    assert!(
        !dir.path().join("r/reference/runs").exists(),
        "nothing started"
    );
}

/// A done run is evaluated again, never retrained, when a manifest asks for more evaluation
/// episodes than its metrics hold, and reused as it is when a manifest asks for fewer.
#[test]
fn more_evaluation_episodes_re_evaluate_and_fewer_reuse() {
    let dir = repro_io::TempDir::new();
    let exp = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/table6.yaml");
    let text = std::fs::read_to_string(exp).unwrap();
    let text = text.split("\nscripted:").next().unwrap().to_string();
    std::fs::write(dir.path().join("t6.yaml"), text).unwrap();
    let with = |episodes: u32| {
        profiles_in(dir.path(), |p| {
            edited(
                p,
                "evaluation: {episodes: 50}",
                &format!("evaluation: {{episodes: {episodes}}}"),
            )
        });
        ok(&repro_line(
            dir.path(),
            "run t6.yaml --profile smoke --results r",
            &[],
        ));
    };
    let runs = dir.path().join("r/smoke/runs");
    let files = |name: &str| -> Vec<Vec<u8>> {
        let mut dirs: Vec<PathBuf> = std::fs::read_dir(&runs)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        dirs.sort();
        dirs.iter()
            .map(|d| std::fs::read(d.join(name)).unwrap())
            .collect()
    };
    with(50);
    let actors = files("actor.safetensors");
    with(80);
    assert_eq!(files("actor.safetensors"), actors, "not retrained");
    let metrics = files("metrics.yaml");
    assert!(metrics.iter().all(|m| m.starts_with(b"episodes: 80\n")));
    with(60);
    assert_eq!(
        files("metrics.yaml"),
        metrics,
        "fewer episodes reuse the 80"
    );
    ok(&repro_line(dir.path(), "verify --results r", &[]));
}

/// `repro run --jobs 2` draws a bar per running job on a terminal (here a pseudo-terminal made by
/// `script`) and prints plain lines in a log, each run's start, evaluation and end.
#[test]
fn run_shows_progress_per_job_on_a_terminal_and_lines_in_a_log() {
    let dir = repro_io::TempDir::new();
    let exp = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/table6.yaml");
    // Table 6's smoke profile, long enough that every run reports a few times.
    let text = std::fs::read_to_string(exp).unwrap();
    let text = text.split("\nscripted:").next().unwrap().to_string();
    std::fs::write(dir.path().join("t6.yaml"), text).unwrap();
    profiles_in(dir.path(), |p| {
        edited(p, "training: {steps: 2000,", "training: {steps: 6000,")
    });
    let command = |results: &str| {
        format!(
            "{} run t6.yaml --profile smoke --results {results} --jobs 2",
            env!("CARGO_BIN_EXE_repro")
        )
    };
    let tty = Command::new("script")
        .args(["-q", "-e", "-c", &command("tty"), "/dev/null"])
        .current_dir(dir.path())
        .output()
        .expect("script (util-linux) makes a pseudo-terminal");
    let shown = String::from_utf8_lossy(&tty.stdout);
    assert!(tty.status.success(), "{shown}");
    for part in [
        "\u{1b}[",
        "tracking-td3-s0-",
        "/6000 steps",
        "ETA 0:00:",
        "made tracking-",
    ] {
        assert!(shown.contains(part), "{part:?} not in {shown:?}");
    }
    let log = ok(&repro_line(
        dir.path(),
        "run t6.yaml --profile smoke --results log --jobs 2",
        &[],
    ))
    .stderr
    .clone();
    let log = String::from_utf8_lossy(&log);
    assert!(!log.contains('\u{1b}'), "no escapes in a log: {log}");
    for run in ["ddpg", "td3", "ddpg3c"] {
        let name = format!("tracking-{run}-s0-");
        for line in [": training, 6000 steps", ": evaluating on 50 episodes"] {
            assert!(
                log.lines()
                    .any(|l| l.starts_with(&name) && l.ends_with(line)),
                "{name}…{line} not in {log}"
            );
        }
        // A line per tenth of the run (10 % to 90 %), however quickly it trains (issue 25).
        let tenths = log
            .lines()
            .filter(|l| l.starts_with(&name) && l.contains(" of 6000 ("))
            .count();
        assert_eq!(tenths, 9, "{name}: {log}");
    }
    assert_eq!(log.matches(" of 3; left: ").count(), 3, "{log}");
}

/// A complete store: `repro run` again trains nothing and evaluates nothing, derived artifacts
/// included (issue 25); a derived artifact whose inputs changed is made again.
#[test]
fn a_complete_store_is_run_again_without_work() {
    let dir = repro_io::TempDir::new();
    let exp = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    std::fs::create_dir(dir.path().join("exp")).unwrap();
    std::fs::create_dir(dir.path().join("exp/scenarios")).unwrap();
    for s in ["fig9a.yaml", "fig9b.yaml"] {
        std::fs::copy(
            exp.join("scenarios").join(s),
            dir.path().join("exp/scenarios").join(s),
        )
        .unwrap();
    }
    std::fs::copy(exp.join("fig9.yaml"), dir.path().join("exp/fig9.yaml")).unwrap();
    profiles_in(&dir.path().join("exp"), str::to_string);
    let run = || {
        let out = repro_line(
            dir.path(),
            "run exp/fig9.yaml --profile smoke --results r",
            &[],
        );
        String::from_utf8_lossy(&ok(&out).stderr).into_owned()
    };
    let first = run();
    assert!(
        first.contains("deriving derived/figure9/two_stage-s0"),
        "{first}"
    );
    let again = run();
    assert!(again.contains("0 to make, 2 reused"), "{again}");
    for work in ["deriving", "evaluating", "training"] {
        assert!(!again.contains(work), "{work} in {again}");
    }
    // A changed scenario file changes the inputs of the traces: they are made again.
    let scenario = dir.path().join("exp/scenarios/fig9a.yaml");
    let text = std::fs::read_to_string(&scenario).unwrap();
    std::fs::write(&scenario, format!("{text}\n# edited\n")).unwrap();
    let third = run();
    assert!(
        third.contains("deriving derived/figure9/two_stage-s0"),
        "{third}"
    );
}

/// Issue 35: `--seeds` replaces a profile's seeds for one command: `repro run --seeds 0-4` makes
/// five seeds per algorithm, the lock lists them, `plan --seeds` sees them done, and the report
/// shows all five although the manifest names one; a bad list is refused by flag.
#[test]
fn more_seeds_in_one_flag() {
    let dir = repro_io::TempDir::new();
    let exp = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let t6 = exp.join("table6.yaml").to_string_lossy().into_owned();
    let exp = exp.to_string_lossy().into_owned();
    let run = |seeds: &str| {
        let args = argv(
            "run {} --profile smoke --results x --seeds {}",
            &[&t6, seeds],
        );
        repro(&args, dir.path())
    };
    ok(&run("0-4"));
    let runs = std::fs::read_dir(dir.path().join("x/smoke/runs"))
        .unwrap()
        .count();
    assert_eq!(runs, 15, "five seeds of three algorithms");
    let plan = ok(&repro_line(
        dir.path(),
        "plan {} --profile smoke --results x --seeds 0-4",
        &[&t6],
    ))
    .clone();
    let listed = String::from_utf8_lossy(&plan.stdout);
    assert_eq!(listed.matches("  done     ").count(), 15, "{listed}");
    ok(&repro_line(
        dir.path(),
        "report --profile smoke --results x --experiments {}",
        &[&exp],
    ));
    let md = std::fs::read_to_string(dir.path().join("x/smoke/REPORT.md")).unwrap();
    assert!(md.contains("training seeds [0, 1, 2, 3, 4]"), "{md}");
    for (bad, says) in [
        ("4-2", "a range runs upwards"),
        ("0,x", "`x` is not a seed"),
        ("1,1", "seed 1 twice"),
        ("0-100000000", "at most 100 seeds"),
    ] {
        let out = run(bad);
        assert_eq!(out.status.code(), Some(2), "{bad}: {}", text(&out));
        assert!(text(&out).contains(says), "{bad}: {}", text(&out));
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
    says(&out, "1 to make");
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
    says(
        &out,
        "the actor re-evaluated on 50 episodes gives other outcomes",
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
    says(&out, "although the kernel is the recorded one");
}

/// The second hostile pass (issue 24), items 8 and 10: reuse compares the evaluation protocol, not
/// only the episode count; a run folder the lock does not list is adopted only if its actor makes
/// its metrics.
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
    says(&out, "3 to make");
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
    says(&out, "not adopted");
    says(&out, "metrics.yaml");
    assert_eq!(std::fs::read_to_string(&metrics).unwrap(), edited);
}

/// The second hostile pass (issue 24), item 3: a run copied in with laundered curves (every return
/// 999.0 in `episodes.csv`, which nothing short of training again can check) and dropped from the
/// lock was adopted silently, and Table 5 printed 999.0. It is now refused by name; `--adopt` takes
/// it only as adopted, which the lock and the report say.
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

/// The second hostile pass (issue 24), item 9: `train --out` into a locked run folder and `evaluate
/// --out` onto a locked artifact are refused, and the locked bytes stay.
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
    let out = repro_line(
        dir.path(),
        "train --task {} --algorithm {} --steps {} --batch {} --warmup {} --hidden 16,16 \
         --eval-episodes 51 --out {}",
        &[
            &field("task"),
            &field("algorithm"),
            &field("steps"),
            &field("batch"),
            &field("warmup"),
            &folder,
        ],
    );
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

/// The fourth hostile pass (issue 47), finding 12: a lock whose manifest list names a run it does
/// not hold fails `verify`.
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

/// The fourth hostile pass (issue 47), finding 9: a plain `repro run` after `run --seeds 0,1` keeps
/// the extra seed's runs listed, so that the report still reads both seeds.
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
    says(&out, "kept 3 runs of other seeds");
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

/// The fourth hostile pass (issue 47), finding 7: an actor records the run that made it, so that
/// TD3's actor (with its metrics, outcomes and curves) moved into the DDPG run's folder is refused
/// by adoption, by re-evaluation and by `evaluate`, where it was adopted, verified and reported as
/// DDPG.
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

/// The fourth hostile pass (issue 47), finding 6: `--seeds` is counted before its ranges are
/// expanded: a long list of ranges is refused at once.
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
