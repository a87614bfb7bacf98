//! One run, as a user drives it: `repro train`, `evaluate` and `rollout`, the actor files
//! they write and read (checked before they act, in the world they record), resumed runs and
//! kills, and output that a closed pipe cuts short.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::{
    argv, first_run, fresh_smoke, ok, owned_argv, refused, repro, repro_args, repro_line, scenario,
    snapshot, text, tiny_train,
};

/// The trace's rows as fields, header first.
fn read_trace(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn rollout_writes_the_trace_format() {
    let dir = repro_io::TempDir::new();
    let trace = dir.path().join("fig9a.csv");
    ok(&repro_line(
        dir.path(),
        "rollout --scenario {} --policy two_stage_scripted --trace {}",
        &[&scenario("fig9a.yaml"), trace.to_str().unwrap()],
    ));
    let rows = read_trace(&trace);
    assert_eq!(
        rows[0].join(","),
        "step,uav_x,uav_y,uav_vx,uav_vy,target_x,target_y,target_vx,target_vy,force_x,force_y,reward,coverage,target_sensed,collided,done"
    );
    let col = |name: &str| rows[0].iter().position(|h| h == name).unwrap();
    let start = &rows[1];
    assert_eq!(start[col("step")], "0");
    assert_eq!(
        (start[col("uav_x")].as_str(), start[col("uav_y")].as_str()),
        ("700", "700")
    );
    assert_eq!(
        (
            start[col("force_x")].as_str(),
            start[col("reward")].as_str()
        ),
        ("0", "0")
    );
    assert!(
        start[col("coverage")].parse::<f64>().unwrap() > 0.1,
        "reset coverage counted"
    );
    let last = rows.last().unwrap();
    assert_eq!(last[col("done")], "1");
    assert_eq!(last[col("step")].parse::<usize>().unwrap(), rows.len() - 2);
    assert!(rows[1..rows.len() - 1]
        .iter()
        .all(|r| r[col("done")] == "0"));
    assert!(
        rows[1..].iter().all(|r| r[col("reward")] == "0"),
        "whole_period has no reward"
    );
    for (i, r) in rows[1..].iter().enumerate() {
        assert_eq!(r[col("step")], i.to_string());
    }
}

#[test]
fn thrust_file_rows_repeat_and_are_clipped() {
    let dir = repro_io::TempDir::new();
    std::fs::write(
        dir.path().join("f.csv"),
        "force_x,force_y\n1000,-1000\n0,50\n",
    )
    .unwrap();
    ok(&repro_line(
        dir.path(),
        "rollout --scenario {} --policy f.csv --trace t.csv",
        &[&scenario("fig9b.yaml")],
    ));
    let rows = read_trace(&dir.path().join("t.csv"));
    let forces: Vec<(&str, &str)> = rows[2..6]
        .iter()
        .map(|r| (r[9].as_str(), r[10].as_str()))
        .collect();
    assert_eq!(
        forces,
        [("400", "-400"), ("0", "50"), ("400", "-400"), ("0", "50")]
    );
}

#[test]
fn same_command_same_bytes() {
    let dir = repro_io::TempDir::new();
    for name in ["a.csv", "b.csv"] {
        ok(&repro_line(
            dir.path(),
            "rollout --task single_stage --episode 17 --seed 3 --policy random --trace {}",
            &[name],
        ));
    }
    let a = std::fs::read(dir.path().join("a.csv")).unwrap();
    assert_eq!(a, std::fs::read(dir.path().join("b.csv")).unwrap());
    assert!(a.len() > 1000);
}

#[test]
fn figure_10_as_printed_is_refused_by_field() {
    let dir = repro_io::TempDir::new();
    let out = repro_line(
        dir.path(),
        "rollout --scenario {} --policy zero --trace t.csv",
        &[&scenario("fig10a-paper-start.yaml")],
    );
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(
            "fig10a-paper-start.yaml: field `uav.position`: (700, 700) is inside obstacles[3]"
        ),
        "{err}"
    );
    assert!(!dir.path().join("t.csv").exists(), "nothing written");
}

#[test]
fn every_committed_scenario_but_the_faulty_one_runs() {
    let dir = repro_io::TempDir::new();
    for name in [
        "fig9a.yaml",
        "fig9b.yaml",
        "fig10a.yaml",
        "fig10b.yaml",
        "fig10c.yaml",
    ] {
        ok(&repro_line(
            dir.path(),
            "rollout --scenario {} --policy two_stage_scripted --trace t.csv",
            &[&scenario(name)],
        ));
    }
}

#[test]
fn evaluate_writes_metrics() {
    let dir = repro_io::TempDir::new();
    let out = ok(&repro_line(
        dir.path(),
        "evaluate --task tracking --policy pursuit --episodes 50 --out m.yaml",
        &[],
    ))
    .stdout
    .clone();
    let yaml = std::fs::read_to_string(dir.path().join("m.yaml")).unwrap();
    assert!(
        yaml.contains("episodes: 50") && yaml.contains("tracking_success:"),
        "{yaml}"
    );
    // What it prints is what it wrote: the collision and success counts of the YAML.
    let count = |key: &str| {
        let after = yaml.split(&format!("{key}:\n  count: ")).nth(1).unwrap();
        after.lines().next().unwrap().to_string()
    };
    let text = String::from_utf8_lossy(&out);
    for (line, key) in [
        ("collisions", "collisions"),
        ("tracking", "tracking_success"),
    ] {
        let want = format!("{} of 50 =", count(key));
        let shown = text.lines().find(|l| l.starts_with(line)).unwrap();
        assert!(shown.contains(&want), "{shown} should say {want}");
    }
}

#[test]
fn train_stopped_and_resumed_gives_the_same_bytes() {
    let dir = repro_io::TempDir::new();
    let args = |out: &str| -> Vec<String> {
        owned_argv(
            "train --task tracking --algorithm td3 --steps 1500 --warmup 300 --hidden 16,16 \
             --batch 32 --eval-episodes 20 --checkpoint-every 400 --out {}",
            &[out],
        )
    };
    let run = |extra: &[&str], out: &str| {
        let mut a = args(out);
        a.extend(extra.iter().map(|s| s.to_string()));
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        ok(&repro(&a, dir.path()));
    };
    run(&[], "whole");
    run(&["--stop-after", "700"], "parts");
    assert!(dir
        .path()
        .join("parts/scratch/checkpoint.safetensors")
        .exists());
    assert!(
        !dir.path().join("parts/actor.safetensors").exists(),
        "no result before the end"
    );
    run(&[], "parts");
    for file in [
        "actor.safetensors",
        "critics.safetensors",
        "episodes.csv",
        "q.csv",
        "metrics.yaml",
        "spec.yaml",
    ] {
        let a = std::fs::read(dir.path().join("whole").join(file)).unwrap();
        assert_eq!(
            a,
            std::fs::read(dir.path().join("parts").join(file)).unwrap(),
            "{file}"
        );
    }
    assert!(
        !dir.path()
            .join("parts/scratch/checkpoint.safetensors")
            .exists(),
        "dropped at the end"
    );
    let provenance = std::fs::read_to_string(dir.path().join("whole/provenance.yaml")).unwrap();
    assert!(provenance.contains("kernel:") && provenance.contains("cpu_features:"));
}

/// Issue 38: a kill during the final evaluation keeps the training. The checkpoint outlives the
/// evaluation, and the same command again evaluates the written actor without training again
/// (before, the checkpoint was gone by then and the rerun trained from step 0).
#[test]
fn a_kill_during_the_final_evaluation_keeps_the_training() {
    let dir = repro_io::TempDir::new();
    let run = dir.path().join("t");
    let mut long = tiny_train("1500", "t");
    let at = long.iter().position(|a| a == "--eval-episodes").unwrap() + 1;
    long[at] = "2000000".into();
    long.extend(["--checkpoint-every".into(), "500".into()]);
    let mut child = Command::new(env!("CARGO_BIN_EXE_repro"))
        .args(&long)
        .current_dir(dir.path())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // provenance.yaml is the last file written before the final evaluation starts.
    let started = std::time::Instant::now();
    while !run.join("provenance.yaml").is_file() {
        assert!(started.elapsed().as_secs() < 120, "training never finished");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !run.join("metrics.yaml").exists(),
        "killed before its metrics"
    );
    assert!(run.join("scratch/checkpoint.safetensors").is_file());
    let actor = std::fs::metadata(run.join("actor.safetensors"))
        .unwrap()
        .modified()
        .unwrap();
    let again = repro_args(&tiny_train("1500", "t"), dir.path());
    let err = String::from_utf8_lossy(&ok(&again).stderr).into_owned();
    assert!(!err.contains("steps/s"), "trained again: {err}");
    let after = std::fs::metadata(run.join("actor.safetensors"))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(actor, after, "the actor is the one trained before the kill");
    assert!(run.join("metrics.yaml").is_file());
    assert!(
        !run.join("scratch/checkpoint.safetensors").exists(),
        "dropped once evaluated"
    );
}

/// `repro train --out` never overwrites a finished run of another spec, refuses a folder it
/// cannot write before it trains, and on its own finished run does no work again.
#[test]
fn train_keeps_what_a_folder_holds() {
    let dir = repro_io::TempDir::new();
    let train = |steps: &str, out: &str| repro_args(&tiny_train(steps, out), dir.path());
    ok(&train("1500", "t"));
    let before = snapshot(&dir.path().join("t"));
    let again = ok(&train("1500", "t")).stdout.clone();
    assert!(String::from_utf8_lossy(&again).contains("collisions"));
    assert_eq!(
        snapshot(&dir.path().join("t")),
        before,
        "done already: nothing remade"
    );
    let other = train("1600", "t");
    let err = String::from_utf8_lossy(&other.stderr);
    assert_eq!(other.status.code(), Some(1), "{err}");
    assert!(err.contains("another spec"), "{err}");
    assert_eq!(snapshot(&dir.path().join("t")), before);
    std::fs::write(dir.path().join("file"), "x").unwrap();
    let unwritable = train("1500", "file/run");
    let err = String::from_utf8_lossy(&unwritable.stderr);
    assert_eq!(unwritable.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--out") && err.contains("cannot write"),
        "{err}"
    );
}

/// The world flags of `repro train` reach the run's spec (and so its name in a store), a
/// negative value included.
#[test]
fn world_flags_are_in_the_runs_spec() {
    let dir = repro_io::TempDir::new();
    let mut args = tiny_train("1000", "t");
    args.extend(owned_argv(
        "--collision-reward -1000 --obstacle-offset-range 50",
        &[],
    ));
    ok(&repro_args(&args, dir.path()));
    let spec = std::fs::read_to_string(dir.path().join("t/spec.yaml")).unwrap();
    assert!(spec.contains("collision_reward: -1000.0"), "{spec}");
    assert!(spec.contains("obstacle_offset_range: 50.0"), "{spec}");
}

/// Paths that are not UTF-8 work end to end (they panicked after training before).
#[cfg(unix)]
#[test]
fn paths_need_not_be_utf8() {
    use std::os::unix::ffi::OsStrExt;
    let dir = repro_io::TempDir::new();
    let results = std::ffi::OsStr::from_bytes(b"r\xff");
    let exp = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/table6.yaml");
    for args in [
        vec![
            "run".as_ref(),
            exp.as_os_str(),
            "--profile".as_ref(),
            "smoke".as_ref(),
        ],
        vec!["verify".as_ref()],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_repro"))
            .args(args)
            .arg("--results")
            .arg(results)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    assert!(dir.path().join(results).join("smoke/repro.lock").is_file());
}

/// Actor files are checked before they act: on another task, with non-finite weights, or with
/// metadata asking for a network too large to allocate.
#[test]
fn actor_files_are_checked_before_they_act() {
    let dir = repro_io::TempDir::new();
    ok(&repro_args(&tiny_train("1500", "t"), dir.path()));
    let evaluate = |task: &str, actor: &str| {
        repro_line(
            dir.path(),
            "evaluate --task {} --policy {} --episodes 10",
            &[task, actor],
        )
    };
    let expect = |out: Output, code: i32, says: &str| {
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        assert_eq!(out.status.code(), Some(code), "{err}");
        assert!(
            err.contains(says) && !err.contains("panicked"),
            "{says}: {err}"
        );
    };
    expect(
        evaluate("tracking", "t/actor.safetensors"),
        2,
        "trained on search",
    );
    // safetensors: an 8-byte header length, the JSON header, then the tensors' bytes.
    let bytes = std::fs::read(dir.path().join("t/actor.safetensors")).unwrap();
    let n = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
    let mut nan = bytes.clone();
    nan[8 + n..].fill(0xff);
    std::fs::write(dir.path().join("nan.safetensors"), nan).unwrap();
    // A weight that is not finite is bad input, refused on load by tensor (issue 24, item 7).
    expect(evaluate("search", "nan.safetensors"), 2, "holds NaN");
    let header = std::str::from_utf8(&bytes[8..8 + n]).unwrap();
    let huge = header.replace("- 8\\n- 8", "- 100000\\n- 100000");
    assert_ne!(huge, header, "the metadata names the hidden widths");
    let mut file = (huge.len() as u64).to_le_bytes().to_vec();
    file.extend_from_slice(huge.as_bytes());
    file.extend_from_slice(&bytes[8 + n..]);
    std::fs::write(dir.path().join("huge.safetensors"), file).unwrap();
    expect(evaluate("search", "huge.safetensors"), 2, "hidden");
    // An actor whose file says it was trained on the whole period (issue 38: "evaluate it on
    // whole_period or whole_period"): no actor is, refused on load.
    let whole = header.replace("task: search", "task: whole_period");
    assert_ne!(whole, header);
    let mut file = (whole.len() as u64).to_le_bytes().to_vec();
    file.extend_from_slice(whole.as_bytes());
    file.extend_from_slice(&bytes[8 + n..]);
    std::fs::write(dir.path().join("whole.safetensors"), file).unwrap();
    expect(
        evaluate("whole_period", "whole.safetensors"),
        2,
        "task whole_period is evaluation only",
    );
}

/// `repro evaluate` adopts the world an actor's file records (its input ranges, its Δt) where
/// no flag sets it, says so, refuses a flag that contradicts the file (issue 25), and its
/// metrics file records the world (issue 38).
#[test]
fn evaluate_adopts_the_actors_world() {
    let dir = repro_io::TempDir::new();
    let mut train = tiny_train("1500", "t");
    train.extend(["--obstacle-offset-range".to_string(), "50".to_string()]);
    ok(&repro_args(&train, dir.path()));
    let evaluate = |extra: &[&str]| {
        let mut args = argv(
            "evaluate --task search --policy t/actor.safetensors --episodes 5",
            &[],
        );
        args.extend(extra);
        repro(&args, dir.path())
    };
    let out = ok(&evaluate(&[])).stderr.clone();
    let said = String::from_utf8_lossy(&out);
    assert!(
        said.contains(
            "world: --obstacle-offset-range 50, as the run's spec.yaml beside the actor records"
        ),
        "{said}"
    );
    let out = evaluate(&["--obstacle-offset-range", "100"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--obstacle-offset-range"));
    // Issue 38: the metrics file records the task and the world it was made in, the actor's
    // recorded settings and the flags' alike.
    ok(&evaluate(&argv(
        "--target-spawn-within 30 --out m.yaml",
        &[],
    )));
    let m = std::fs::read_to_string(dir.path().join("m.yaml")).unwrap();
    assert!(m.contains("task: search\nworld:\n"), "{m}");
    assert!(m.contains("  obstacle_offset_range: 50.0\n"), "{m}");
    assert!(m.contains("  target_spawn_within: 30.0\n"), "{m}");
}

/// Issue 35: `repro rollout --png` draws the episode with the report's arena code, and the trace
/// stands alone: its obstacles are written beside it (`.obstacles.csv`), the same discs the
/// command prints.
#[test]
fn an_episode_as_a_picture_and_a_trace_that_stands_alone() {
    let dir = repro_io::TempDir::new();
    let args = argv(
        "rollout --task tracking --seed 0 --episode 0 --policy pursuit --trace e.csv --png e.png",
        &[],
    );
    let out = ok(&repro(&args, dir.path())).clone();
    let png = std::fs::read(dir.path().join("e.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG"), "a PNG");
    let sidecar = std::fs::read_to_string(dir.path().join("e.obstacles.csv")).unwrap();
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(sidecar.starts_with("x,y,radius\n"), "{sidecar}");
    for line in sidecar.lines().skip(1) {
        let xy: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert!(
            said.contains(&format!("({:.1}, {:.1})", xy[0], xy[1])),
            "{said}"
        );
        assert_eq!(xy[2], 50.0);
    }
    assert!(said.contains("obstacles: e.obstacles.csv") && said.contains("picture: e.png"));
}

/// Issue 35's small ones: a warm-up line shows no rate (random actions without updates are far
/// faster than training); a run's folder or its critics file as `--policy` says what to give.
#[test]
fn progress_and_policy_errors_say_what_they_mean() {
    let dir = repro_io::TempDir::new();
    let out = ok(&repro_args(&tiny_train("1500", "t"), dir.path())).clone();
    let log = String::from_utf8_lossy(&out.stderr).into_owned();
    let warm: Vec<&str> = log.lines().filter(|l| l.contains("warm-up")).collect();
    assert!(!warm.is_empty(), "{log}");
    assert!(warm.iter().all(|l| !l.contains("steps/s")), "{log}");
    let policy = |p: &str| {
        let args = argv("evaluate --task search --episodes 2 --policy {}", &[p]);
        repro(&args, dir.path())
    };
    let out = policy("t");
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(text(&out).contains("is a run's folder: give its actor, t/actor.safetensors"));
    let out = policy("t/critics.safetensors");
    refused(&out, 2, "this is a critics file, not an actor");
}

/// Issue 48, item 7: an actor of the store carries its whole world (its run's spec.yaml): `repro
/// evaluate` of a committed reference actor with no world flags plays its own world, the unit
/// of r_pro included, and gives the committed outcomes' returns; `--world reference` is that
/// world by name.
#[test]
fn a_committed_actor_is_evaluated_in_its_own_world() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let run = std::fs::read_dir(root.join("results/reference/runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("tracking-ddpg3c-s0-")
        })
        .unwrap();
    let dir = repro_io::TempDir::new();
    let actor = run.join("actor.safetensors");
    let out = common::repro_line(
        dir.path(),
        "evaluate --task tracking --policy {} --episodes 100 --out m.yaml",
        &[actor.to_str().unwrap()],
    );
    common::ok(&out);
    assert!(common::text(&out).contains("as the run's spec.yaml beside the actor records"));
    assert!(!common::text(&out).contains("give --proximity-unit"));
    let made: repro_learn::eval::Metrics =
        serde_yaml::from_str(&std::fs::read_to_string(dir.path().join("m.yaml")).unwrap()).unwrap();
    let committed = repro_outcomes::read(&run.join("outcomes.parquet")).unwrap();
    let first: Vec<f64> = committed[..100].iter().map(|r| r.episode_return).collect();
    let mean = first.iter().sum::<f64>() / 100.0;
    assert!(
        (made.mean_return - mean).abs() < 1e-9,
        "{} vs {mean}",
        made.mean_return
    );
    assert!(made.mean_return > 1000.0, "returns in sensor ranges");
    // The same world by name, for any policy.
    // From the repository, where the profiles file is.
    let w = dir.path().join("w.yaml");
    let named = common::repro_line(
        root,
        "evaluate --task tracking --policy pursuit --episodes 20 --world reference --out {}",
        &[w.to_str().unwrap()],
    );
    common::ok(&named);
    let flags = common::repro_line(
        dir.path(),
        "evaluate --task tracking --policy pursuit --episodes 20 --proximity-unit 200 \
         --target-offset-range 25 --obstacle-offset-range 50 --out f.yaml",
        &[],
    );
    common::ok(&flags);
    assert_eq!(
        std::fs::read(dir.path().join("w.yaml")).unwrap(),
        std::fs::read(dir.path().join("f.yaml")).unwrap()
    );
}

/// A reader that stops early (`repro evaluate … | head -1`) is not an error: no panic, exit 0.
#[test]
fn a_closed_pipe_ends_quietly() {
    let dir = repro_io::TempDir::new();
    let mut child = Command::new(env!("CARGO_BIN_EXE_repro"))
        .args(argv(
            "evaluate --task tracking --policy pursuit --episodes 20",
            &[],
        ))
        .current_dir(dir.path())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && !err.contains("panicked"), "{err}");
}

/// Issue 38: a reader that closes stderr (`2>&1 | head -1`) ends the messages, not the command:
/// `train` (progress lines), `evaluate` and `verify` still finish and exit 0, where
/// `eprintln!` panicked with exit 101.
#[test]
fn a_closed_stderr_ends_quietly() {
    let dir = repro_io::TempDir::new();
    let owned = |line: &str| argv(line, &[]).into_iter().map(String::from).collect();
    let commands: [Vec<String>; 3] = [
        tiny_train("1500", "t"),
        owned("evaluate --task tracking --policy pursuit --episodes 20"),
        owned("verify --results nothing-here"),
    ];
    for args in commands {
        let mut child = Command::new(env!("CARGO_BIN_EXE_repro"))
            .args(&args)
            .current_dir(dir.path())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stderr.take());
        let status = child.wait().unwrap();
        let want = if args[0] == "verify" { 1 } else { 0 };
        assert_eq!(status.code(), Some(want), "{args:?}");
    }
    assert!(dir.path().join("t/metrics.yaml").is_file());
}

/// The fourth hostile pass (issue 47), finding 12: an actor outside a run folder says what its file
/// records and what it does not, without saying both "as the actor's file records" and "not
/// recorded".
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
