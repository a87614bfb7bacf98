//! Drives the `repro` binary in a temporary directory, as a user would.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{argv, edited, ok, owned_argv, profiles_in, refused, repro, repro_line, text};

fn scenario(name: &str) -> String {
    let p: PathBuf = [env!("CARGO_MANIFEST_DIR"), "experiments", "scenarios", name]
        .iter()
        .collect();
    p.to_string_lossy().into_owned()
}

/// `repro train` of a tiny search run (8-8 networks, a few seconds) into `out`.
fn tiny_train(steps: &str, out: &str) -> Vec<String> {
    owned_argv("train --task search --algorithm td3 --steps {} --warmup 500 --batch 32 --hidden 8,8 --out {} --eval-episodes 10", &[steps, out])
}

/// `repro` with owned arguments.
fn repro_args(args: &[String], dir: &Path) -> Output {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    repro(&args, dir)
}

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
        owned_argv("train --task tracking --algorithm td3 --steps 1500 --warmup 300 --hidden 16,16 --batch 32 --eval-episodes 20 --checkpoint-every 400 --out {}", &[out])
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

#[test]
fn plan_commands_make_the_runs_the_manifest_names() {
    let dir = repro_io::TempDir::new();
    let manifest: PathBuf = [env!("CARGO_MANIFEST_DIR"), "experiments", "table7.yaml"]
        .iter()
        .collect();
    let manifest = manifest.to_string_lossy().into_owned();
    let plan = |extra: &[&str]| -> String {
        let mut args = argv(
            "plan {} --profile smoke --results res",
            &[manifest.as_str()],
        );
        args.extend(extra);
        String::from_utf8(ok(&repro(&args, dir.path())).stdout.clone()).unwrap()
    };
    assert_eq!(plan(&[]).matches("missing").count(), 3);
    let commands = plan(&["--commands"]);
    let lines: Vec<&str> = commands.lines().collect();
    assert_eq!(lines.len(), 3);
    // Run one of them as a scheduler would: a shell, in the results' parent folder.
    let first = lines[0].replacen("repro", env!("CARGO_BIN_EXE_repro"), 1);
    // Its log captured, not printed into the test harness's output (issue 48).
    let out = Command::new("sh")
        .arg("-c")
        .arg(&first)
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out));
    let listing = plan(&[]);
    assert_eq!(
        (
            listing.matches("done").count(),
            listing.matches("missing").count()
        ),
        (1, 2),
        "{listing}"
    );
    assert_eq!(plan(&["--commands"]).lines().count(), 2);
    // The run directory's spec hashes to the id in its name.
    let name = first.rsplit('/').next().unwrap();
    let spec_text = std::fs::read_to_string(
        dir.path()
            .join("res/smoke/runs")
            .join(name)
            .join("spec.yaml"),
    )
    .unwrap();
    let spec: repro_learn::learn::train::TrainSpec = serde_yaml::from_str(&spec_text).unwrap();
    assert!(
        name.ends_with(&repro_experiment::runs::run_id(&spec)[..12]),
        "{name}"
    );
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
fn every_manifest_plans_and_runs_its_smoke_profile() {
    let dir = repro_io::TempDir::new();
    let exp: PathBuf = [env!("CARGO_MANIFEST_DIR"), "experiments"].iter().collect();
    let mut manifests: Vec<PathBuf> = std::fs::read_dir(&exp)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    manifests.sort();
    assert_eq!(manifests.len(), 9, "Tables 3-7 and Figures 7-10");
    for m in &manifests {
        let m = m.to_string_lossy();
        ok(&repro_line(
            dir.path(),
            "run {} --profile smoke --results r",
            &[&m],
        ));
        let plan = String::from_utf8(
            ok(&repro_line(
                dir.path(),
                "plan {} --profile smoke --results r",
                &[&m],
            ))
            .stdout
            .clone(),
        )
        .unwrap();
        assert!(!plan.contains("missing"), "{plan}");
        // The paper and reference profiles resolve too.
        for profile in ["paper", "reference"] {
            ok(&repro_line(
                dir.path(),
                "plan {} --profile {} --results r",
                &[&m, profile],
            ));
        }
    }
    let lock = std::fs::read_to_string(dir.path().join("r/smoke/repro.lock")).unwrap();
    // 3 search + 3 tracking + 1 single-stage run, shared by the 9 manifests.
    assert_eq!(lock.matches("spec_sha256:").count(), 7, "{lock}");
    // Table 7: two-stage and single-stage on the same whole-period episodes.
    for method in ["two_stage", "single_stage"] {
        let rel = format!("derived/table7/{method}-s0.metrics.yaml");
        assert!(lock.contains(&rel), "{lock}");
        let m = std::fs::read_to_string(dir.path().join("r/smoke").join(&rel)).unwrap();
        assert!(
            m.contains("episodes: 50") && m.contains("mean_steps_to_find"),
            "{m}"
        );
    }
    ok(&repro_line(dir.path(), "verify --results r", &[]));
    // The scripted yardsticks of Tables 4, 6, 7 at the paper's episode counts.
    for (rel, episodes) in [
        ("derived/table4/scripted-lawnmower.metrics.yaml", 10000),
        ("derived/table6/scripted-pursuit.metrics.yaml", 10000),
        (
            "derived/table7/scripted-two_stage_scripted.metrics.yaml",
            20000,
        ),
    ] {
        let m = std::fs::read_to_string(dir.path().join("r/smoke").join(rel)).unwrap();
        assert!(m.contains(&format!("episodes: {episodes}")), "{rel}: {m}");
    }
    report_from_the_smoke_store(dir.path(), &exp);
}

/// `repro report` on a complete smoke store: every table, claim and figure, the same bytes
/// twice; `repro check` passes, and fails naming the cell once a band excludes it.
fn report_from_the_smoke_store(dir: &Path, exp: &Path) {
    let exp = exp.to_string_lossy();
    let base = "--results r --profile smoke --experiments {}";
    ok(&repro_line(dir, &format!("report {base}"), &[&exp]));
    let smoke = dir.join("r/smoke");
    let md = std::fs::read_to_string(smoke.join("REPORT.md")).unwrap();
    for needle in [
        "## Table 3",
        "## Table 4",
        "## Table 5",
        "## Table 6",
        "## Table 7",
        "*lawnmower* (scripted)",
        "*pursuit* (scripted)",
        "*two_stage_scripted* (scripted)",
        "DDPG-3C",
        "paper 95.12 %",
        "The paper's claims",
        "Figure 10 starts the UAV",
        "## Provenance",
        "figures/figure7.png",
        "figures/fig9a.png",
        "figures/whole-period.gif",
    ] {
        assert!(md.contains(needle), "REPORT.md lacks {needle:?}:\n{md}");
    }
    let png = std::fs::read(smoke.join("figures/figure8.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let gif = std::fs::read(smoke.join("figures/whole-period.gif")).unwrap();
    assert_eq!(&gif[..3], b"GIF");
    let csv = std::fs::read_to_string(smoke.join("tables/table6.csv")).unwrap();
    assert!(
        csv.starts_with("row,metric,scripted,paper,mean,low,high"),
        "{csv}"
    );
    assert!(
        csv.contains("ddpg3c,tracking_success,false,0.9512"),
        "{csv}"
    );
    let seeds = std::fs::read_to_string(smoke.join("tables/table6.seeds.csv")).unwrap();
    assert!(seeds.contains("ddpg,collision_rate,0,"), "{seeds}");
    // The same store gives the same bytes.
    let bytes = |p: &str| std::fs::read(smoke.join(p)).unwrap();
    let before = (
        bytes("REPORT.md"),
        bytes("figures/fig10b.png"),
        bytes("tables/table7.csv"),
    );
    ok(&repro_line(dir, &format!("report {base}"), &[&exp]));
    assert_eq!(
        before,
        (
            bytes("REPORT.md"),
            bytes("figures/fig10b.png"),
            bytes("tables/table7.csv")
        )
    );
    ok(&repro_line(dir, &format!("check {base}"), &[&exp]));
    // A band that excludes our value: `repro check` names table, cell, value and band.
    let strict = dir.join("strict");
    std::fs::create_dir_all(strict.join("scenarios")).unwrap();
    for entry in std::fs::read_dir(&*exp).unwrap() {
        let p = entry.unwrap().path();
        if p.is_file() {
            std::fs::copy(&p, strict.join(p.file_name().unwrap())).unwrap();
        }
    }
    profiles_in(&strict, str::to_string);
    let bands = std::fs::read_to_string(strict.join("profiles/bands/smoke.yaml")).unwrap();
    let bands = edited(
        &bands,
        "table6:\n  ddpg: {collision_rate: [0.843, 1.0],",
        "table6:\n  ddpg: {collision_rate: [2.0, 3.0],",
    );
    std::fs::write(strict.join("profiles/bands/smoke.yaml"), bands).unwrap();
    for entry in std::fs::read_dir(Path::new(&*exp).join("scenarios")).unwrap() {
        let p = entry.unwrap().path();
        std::fs::copy(&p, strict.join("scenarios").join(p.file_name().unwrap())).unwrap();
    }
    let out = repro_line(
        dir,
        "check --results r --profile smoke --experiments strict",
        &[],
    );
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("Table 6") && text.contains("ddpg collision_rate") && text.contains("[2, 3]"),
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

/// The files under `dir` with their bytes, to show that a refused command changed nothing.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let bytes = std::fs::read(&p).unwrap();
                out.push((p, bytes));
            }
        }
    }
    out.sort();
    out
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
    let unknown_profile = |command: &str| -> Vec<String> {
        [
            command,
            "--profile",
            "nonexistent",
            "--experiments",
            &experiments,
        ]
        .map(String::from)
        .to_vec()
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

/// Manifests a user could get wrong: refused with exit status 2 naming the file and field.
#[test]
fn bad_manifests_are_refused_by_field() {
    let dir = repro_io::TempDir::new();
    let table6 = std::fs::read_to_string(common::experiments().join("table6.yaml")).unwrap();
    let profiles =
        std::fs::read_to_string(common::experiments().join("profiles/profiles.yaml")).unwrap();
    let table6_profiles = profiles.clone();
    let deep = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
    let smoke_training = "training: {steps: 2000, batch: 32, hidden: [16, 16], warmup: 500}";
    let cases = [
        (
            table6.clone(),
            edited(&profiles, "  seeds: [0]\n", "  seeds: [0, 0]\n"),
            "listed twice",
        ),
        (
            edited(
                &table6,
                "algorithms: [ddpg, td3, ddpg3c]",
                "algorithms: [ddpg, ddpg]",
            ),
            profiles.clone(),
            "listed twice",
        ),
        (
            format!("{table6}evaluation: {{episodes: 18446744073709551615}}\n"),
            profiles.clone(),
            "evaluation.episodes",
        ),
        (
            table6.clone(),
            edited(&profiles, "hidden: [16, 16]", "hidden: [100000, 100000]"),
            "training.hidden",
        ),
        (
            format!("{table6}seeds: {deep}\n"),
            profiles.clone(),
            "nested deeper",
        ),
        (
            table6.clone(),
            edited(
                &profiles,
                smoke_training,
                &smoke_training.replace("500}", "500, kernel: fast}"),
            ),
            "training: kernel: unknown variant `fast`",
        ),
    ];
    for (i, (manifest, profiles, names)) in cases.iter().enumerate() {
        let case = dir.path().join(format!("c{i}"));
        std::fs::create_dir(&case).unwrap();
        let file = format!("m{i}.yaml");
        std::fs::write(case.join(&file), manifest).unwrap();
        std::fs::create_dir(case.join("profiles")).unwrap();
        std::fs::write(case.join("profiles/profiles.yaml"), profiles).unwrap();
        let started = std::time::Instant::now();
        let out = repro_line(&case, "plan {} --profile smoke", &[&file]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "case {i}: {err}");
        // A profile's field is the profiles file's to fix.
        let at = if profiles == &table6_profiles {
            file.as_str()
        } else {
            "profiles.yaml"
        };
        assert!(err.contains(at) && err.contains(names), "case {i}: {err}");
        assert!(
            started.elapsed().as_secs() < 5,
            "case {i} took {:?}",
            started.elapsed()
        );
    }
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

/// `repro plan --commands` quotes what a shell would read otherwise: a results folder named to
/// inject a command makes the command's folder that name, and runs nothing else.
#[test]
fn plan_commands_are_quoted_for_the_shell() {
    let dir = repro_io::TempDir::new();
    let exp = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/table6.yaml");
    let out = ok(&repro_line(
        dir.path(),
        "plan {} --profile smoke --results {} --commands",
        &[&exp.to_string_lossy(), "out;touch PWNED #'x"],
    ))
    .stdout
    .clone();
    let text = String::from_utf8(out).unwrap();
    assert!(
        text.contains("--out 'out;touch PWNED #'\\''x/smoke/runs/"),
        "{text}"
    );
    // The shell reads the quoted word back as the folder.
    let first = text.lines().next().unwrap();
    let word = first.split(" --out ").nth(1).unwrap();
    let echoed = Command::new("sh")
        .args(["-c", &format!("printf %s {word}")])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&echoed.stdout).starts_with("out;touch PWNED #'x/smoke/runs/"));
    assert!(!dir.path().join("PWNED").exists());
}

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

/// From another folder, `repro plan` on a manifest by its full path reads the results of the
/// manifest's repository, and says so (issue 25 item 4).
#[test]
fn plan_from_elsewhere_reads_the_manifests_results() {
    let dir = repro_io::TempDir::new();
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/table6.yaml");
    let out = ok(&repro_line(
        dir.path(),
        "plan {} --profile reference",
        &[&manifest.to_string_lossy()],
    ))
    .clone();
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(said.contains("beside the manifests' folder"), "{said}");
    let listed = String::from_utf8_lossy(&out.stdout);
    let runs = repro_experiment::manifest::Manifest::load(&manifest)
        .unwrap()
        .resolve("reference")
        .len();
    assert_eq!(listed.matches("  done     ").count(), runs, "{listed}");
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
        assert!(
            text(&out).contains("no runs of profile smoke (it holds no profile)")
                && text(&out).contains("repro run experiments/*.yaml --profile smoke"),
            "{}",
            text(&out)
        );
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
    assert!(
        text(&out).contains(&format!(
            "no runs of profile paper (it holds {} (--profile))",
            held.join(", ")
        )),
        "{}",
        text(&out)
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
    let flags = common::repro_line(dir.path(), "evaluate --task tracking --policy pursuit --episodes 20 --proximity-unit 200 --target-offset-range 25 --obstacle-offset-range 50 --out f.yaml", &[]);
    common::ok(&flags);
    assert_eq!(
        std::fs::read(dir.path().join("w.yaml")).unwrap(),
        std::fs::read(dir.path().join("f.yaml")).unwrap()
    );
}
