//! The manifest's parsing and validation, on the committed manifests and on broken copies.

use super::*;
use crate::experiment::runs::{run_id, sh_quote, RunSpec};
use crate::learn::train::TrainSpec;

const GOOD: &str = "reproduces: {paper: Table 6, section: '5.2', what: tracking evaluation}
needs: [{task: tracking, algorithms: [ddpg, td3, ddpg3c]}]
training: {steps: 7000000, batch: 1024, hidden: [400, 300]}
evaluation: {episodes: 10000, seed: 0}
seeds: [0, 1, 2]
profiles:
  paper: {}
  reference: {training: {steps: 200000, batch: 256, hidden: [64, 64]}, evaluation: {episodes: 1000}}
  smoke: {training: {steps: 2000, batch: 32, hidden: [16, 16], warmup: 500}, evaluation: {episodes: 50}, seeds: [0]}
checks:
  - {row: ddpg3c, metric: collision_rate, paper: 0.0189, bands: {paper: [0.0089, 0.0289]}}
";

/// GOOD with a search run of TD3 before its tracking runs.
fn search_and_tracking() -> String {
    GOOD.replace(
        "needs: [{task: tracking,",
        "needs: [{task: search, algorithms: [td3]}, {task: tracking,",
    )
}

fn check(text: &str) -> String {
    match Manifest::parse(text, Path::new("m.yaml")) {
        Ok(_) => "ok".into(),
        Err(e) => e.to_string(),
    }
}

#[test]
fn profiles_overlay_and_runs_are_named_by_their_spec() {
    let m = Manifest::parse(GOOD, Path::new("m.yaml")).unwrap();
    let paper = m.resolve("paper");
    assert_eq!(paper.len(), 9);
    assert_eq!(
        (paper[0].train.steps, paper[0].train.batch),
        (7_000_000, 1024)
    );
    let smoke = m.resolve("smoke");
    assert_eq!(smoke.len(), 3);
    assert_eq!(smoke[0].train.agent.hidden, vec![16, 16]);
    assert_eq!((smoke[0].train.warmup, smoke[0].eval_episodes), (500, 50));
    assert!(smoke[2].name.starts_with("tracking-ddpg3c-s0-"));
    assert_eq!(smoke[2].name.len(), "tracking-ddpg3c-s0-".len() + 12);
    // The same training in another manifest is the same run.
    assert_eq!(run_id(&smoke[0].train), smoke[0].id);
    assert_ne!(smoke[0].id, smoke[1].id);
}

#[test]
fn shell_words_are_quoted_only_where_needed() {
    for (word, want) in [
        ("results/smoke/runs/x-1", "results/smoke/runs/x-1"),
        ("my results", "'my results'"),
        ("out;touch PWNED #", "'out;touch PWNED #'"),
        ("it's", "'it'\\''s'"),
        ("", "''"),
    ] {
        assert_eq!(sh_quote(word), want, "{word}");
    }
}

#[test]
fn a_world_overlay_reaches_every_run_and_its_name() {
    let text = GOOD.replace(
        "seeds: [0]}",
        "seeds: [0], world: {proximity_unit: 200, obstacle_offset_range: 50, dt: 0.125}}",
    );
    let m = Manifest::parse(&text, Path::new("m.yaml")).unwrap();
    let base = Manifest::parse(GOOD, Path::new("m.yaml")).unwrap();
    let (runs, before) = (m.resolve("smoke"), base.resolve("smoke"));
    assert!(runs.iter().all(|r| r.train.env.proximity_unit == 200.0
        && r.train.env.obstacle_offset_range == Some(50.0)
        && r.train.env.dt == 0.125));
    assert!(runs.iter().zip(&before).all(|(a, b)| a.name != b.name));
    assert_eq!(
        m.resolve("reference"),
        base.resolve("reference"),
        "only smoke departs"
    );
    let command = runs[0].command(Path::new("d"));
    for flag in [
        " --proximity-unit 200 ",
        " --obstacle-offset-range 50 ",
        " --dt 0.125 ",
    ] {
        assert!(command.contains(flag), "{flag} not in {command}");
    }
}

/// Every world setting a flag takes, a manifest's `world:` takes too: the learning study's
/// rewards and the target's spawn reach the run, its name and its command.
#[test]
fn a_manifest_world_takes_every_world_setting() {
    let text = GOOD.replace(
        "seeds: [0]}",
        "seeds: [0], world: {collision_reward: -1000, target_spawn_within: 200}}",
    );
    let m = Manifest::parse(&text, Path::new("m.yaml")).unwrap();
    let runs = m.resolve("smoke");
    assert!(runs.iter().all(|r| r.train.env.collision_reward == -1000.0
        && r.train.env.target_spawn_within == Some(200.0)));
    let command = runs[0].command(Path::new("d"));
    assert!(
        command.contains(" --target-within 200 --collision-reward -1000 "),
        "{command}"
    );
    let near = text.replace("target_spawn_within: 200", "target_spawn_within: 1");
    let e = check(&near);
    assert!(
        e.contains("field `profiles.smoke.world.target_spawn_within`"),
        "{e}"
    );
}

#[test]
fn a_budget_per_task_gives_each_task_its_steps_and_search_ignores_tracking_settings() {
    let two_tasks = search_and_tracking();
    let by_task = two_tasks.replace(
        "seeds: [0]}",
        "seeds: [0], world: {proximity_unit: 200, target_offset_range: 50}}",
    );
    let by_task = by_task.replace(
        "training: {steps: 2000,",
        "training: {steps: {search: 2000, tracking: 3000},",
    );
    let m = Manifest::parse(&by_task, Path::new("m.yaml")).unwrap();
    let base = Manifest::parse(&two_tasks, Path::new("m.yaml")).unwrap();
    let (runs, before) = (m.resolve("smoke"), base.resolve("smoke"));
    let steps: Vec<(Task, u64)> = runs.iter().map(|r| (r.train.task, r.train.steps)).collect();
    assert_eq!(steps[0], (Task::Search, 2000));
    assert!(steps[1..].iter().all(|s| *s == (Task::Tracking, 3000)));
    // Search reads neither departure: its run is the one of SPEC's world, name and all.
    assert_eq!(runs[0], before[0]);
    assert_eq!(runs[1].train.env.target_offset_range, Some(50.0));
    assert_ne!(runs[1].name, before[1].name);
    let missing = by_task.replace("{search: 2000, tracking: 3000}", "{search: 2000}");
    assert!(check(&missing).contains(
        "m.yaml: field `profiles.smoke.training.steps`: names no budget for task tracking"
    ));
    let extra = by_task.replace("tracking: 3000}", "tracking: 3000, single_stage: 9}");
    assert!(check(&extra).contains(
        "m.yaml: field `profiles.smoke.training.steps`: task single_stage is not in `needs`"
    ));
}

#[test]
fn an_optional_profile_runs_only_where_a_manifest_defines_it() {
    let dir = crate::io::TempDir::new();
    let (with, without) = (
        dir.path().join("with.yaml"),
        dir.path().join("without.yaml"),
    );
    std::fs::write(&without, GOOD).unwrap();
    let literal =
        "  literal: {training: {steps: 3000, batch: 32, hidden: [16, 16], warmup: 500}}\n";
    std::fs::write(
        &with,
        GOOD.replace("  smoke:", &format!("{literal}  smoke:")),
    )
    .unwrap();
    let m = Manifest::load_for(&with, "literal").unwrap();
    assert!(m.defines("literal") && m.resolve("literal")[0].train.steps == 3000);
    let e = Manifest::load_for(&without, "literal")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("without.yaml: field `profiles`: defines no `literal` profile"),
        "{e}"
    );
    assert!(is_known_profile("literal") && !is_known_profile("literl"));
}

#[test]
fn a_discount_per_task_reaches_each_run_its_name_and_its_command() {
    let two_tasks = search_and_tracking();
    let by_task = two_tasks.replace(
        "training: {steps: 2000,",
        "training: {gamma: {search: 0.99, tracking: 0.95}, steps: 2000,",
    );
    let m = Manifest::parse(&by_task, Path::new("m.yaml")).unwrap();
    let base = Manifest::parse(&two_tasks, Path::new("m.yaml")).unwrap();
    let (runs, before) = (m.resolve("smoke"), base.resolve("smoke"));
    assert_eq!(runs[0], before[0], "search keeps SPEC's 0.99: the same run");
    assert!(runs[1..].iter().all(|r| r.train.agent.gamma == 0.95));
    assert_ne!(runs[1].name, before[1].name);
    assert!(runs[1].command(Path::new("d")).contains(" --gamma 0.95 "));
    assert!(!runs[0].command(Path::new("d")).contains("--gamma"));
    let all = two_tasks.replace(
        "training: {steps: 2000,",
        "training: {gamma: 0.9, steps: 2000,",
    );
    let m = Manifest::parse(&all, Path::new("m.yaml")).unwrap();
    assert!(m
        .resolve("smoke")
        .iter()
        .all(|r| r.train.agent.gamma == 0.9));
    let missing = by_task.replace("{search: 0.99, tracking: 0.95}", "{tracking: 0.95}");
    assert!(check(&missing)
        .contains("m.yaml: field `profiles.smoke.training.gamma`: names no γ for task search"));
    let bad = two_tasks.replace(
        "training: {steps: 2000,",
        "training: {gamma: 1.5, steps: 2000,",
    );
    assert!(
        check(&bad).contains("m.yaml: field `profiles.smoke.training.gamma`"),
        "{}",
        check(&bad)
    );
}

#[test]
fn bad_manifests_name_the_field() {
    let cases = [
        (GOOD.replace("seeds: [0, 1, 2]", "seeds: [0, 1, 2]\nseed: 3"), "m.yaml: unknown field `seed`"),
        (GOOD.replace("episodes: 10000", "episodes: many"), "m.yaml: evaluation.episodes: invalid type: string \"many\", expected u64 at line 4"),
        (GOOD.replace("ddpg, td3, ddpg3c", "ddpg, sac"), "m.yaml: needs[0].algorithms[1]: unknown variant `sac`"),
        (GOOD.replace("  smoke:", "  quick:"), "m.yaml: field `profiles.quick`: unknown profile"),
        (GOOD.replace("metric: collision_rate", "metric: colision_rate"), "m.yaml: checks[0].metric: unknown variant `colision_rate`, expected one of `collision_rate`"),
        (GOOD.replace("[0.0089, 0.0289]", "[0.3, 0.1]"), "m.yaml: field `checks[0].bands.paper`: [0.3, 0.1] is not a band"),
        (GOOD.replace("warmup: 500", "warmup: 5000"), "m.yaml: field `profiles.smoke.training.warmup`: 5000 warm-up steps leave none of the 2000 to learn in"),
        (GOOD.replace("hidden: [16, 16]", "hidden: []"), "m.yaml: field `profiles.smoke.training.hidden`"),
        (GOOD.replace("task: tracking", "task: whole_period"), "m.yaml: field `needs[0].task`: whole_period is evaluation only"),
        (format!("{GOOD}whole_period: {{algorithm: ddpg3c, methods: [two_stage]}}\n"), "m.yaml: field `whole_period.methods[0]`: two_stage needs a search run of ddpg3c"),
        (format!("{GOOD}claims: [{{says: x, metric: speed, descending: [ddpg, td3]}}]\n"), "m.yaml: claims[0].metric: unknown variant `speed`"),
        (format!("{GOOD}claims: [{{says: x, metric: final_q, descending: [ddpg]}}]\n"), "m.yaml: field `claims[0].descending`: an order needs at least two rows"),
        (format!("{GOOD}claims: [{{says: x, metric: final_q, descending: [ddpg, sac]}}]\n"), "m.yaml: claims[0].descending: unknown row `sac`; expected one of [\"ddpg\", \"td3\", \"ddpg3c\", \"two_stage\", \"single_stage\"]"),
        (format!("{GOOD}claims: [{{says: x, metric: final_q, descending: [ddpg, pursuit]}}]\n"), "m.yaml: field `claims[0].descending`: pursuit: a scripted row is a yardstick, never part of a claim"),
        (format!("{GOOD}scripted: [{{policy: lawnmower, task: search, episodes: 0}}]\n"), "m.yaml: field `scripted[0].episodes`: 0 episodes: must be 1 to 10000000"),
        (GOOD.replace("seeds: [0, 1, 2]", "seeds: [0, 1, 0]"), "m.yaml: field `profiles.paper`: run tracking-ddpg-s0-"),
        (GOOD.replace("seeds: [0]}", "seeds: [0], world: {proximity_unit: 0}}"), "m.yaml: field `profiles.smoke.world.proximity_unit`: must be a finite number > 0"),
        (format!("{GOOD}scripted: [{{policy: spiral, task: search, episodes: 10}}]\n"), "m.yaml: scripted[0].policy: unknown variant `spiral`"),
        (format!("{GOOD}scripted: [{{policy: pursuit, task: tracking, episodes: 10}}, {{policy: pursuit, task: tracking, episodes: 20}}]\n"), "m.yaml: field `scripted[1]`: pursuit again (first in scripted[0]): one row a controller"),
        (format!("{GOOD}scenarios: [a/s.yaml, b/s.yaml]\n"), "m.yaml: field `scenarios[1]`: b/s.yaml has the file name of scenarios[0] (a/s.yaml): their traces would be one file"),
        (GOOD.replace("  reference:", "  literal: {}\n  referense:"), "m.yaml: field `profiles.referense`: unknown profile; expected one of [\"paper\", \"reference\", \"smoke\"] or the optional [\"literal\", \"wide128\", \"wide400\", \"long-reference\", \"long-literal\", \"long-b1024\"]"),
        (GOOD.replace("  smoke: {", "  literal: {seeds: []}\n  smoke: {"), "m.yaml: field `profiles.literal.seeds`: no seeds"),
        (GOOD.replace("bands: {paper:", "bands: {literal: [0.0, 1.0], paper:"), "m.yaml: field `checks[0].bands.literal`: a band of a profile the manifest does not define"),
        (GOOD.replace("  smoke: {", "  wide128: {seeds: {ddpg3c: [0, 1], td3: [0]}}\n  smoke: {"), "m.yaml: field `profiles.wide128.seeds`: names no seeds for algorithm ddpg"),
        (GOOD.replace("ddpg, td3, ddpg3c", "td3, ddpg3c").replace("  smoke: {", "  wide128: {seeds: {ddpg3c: [0], td3: [0], ddpg: [1]}}\n  smoke: {"), "m.yaml: field `profiles.wide128.seeds.ddpg`: an algorithm the manifest does not need"),
        (GOOD.replace("seeds: [0, 1, 2]", &format!("seeds: {:?}", (0..101).collect::<Vec<u64>>())), "m.yaml: field `seeds`: 101 seeds; at most 100"),
        (GOOD.replace("steps: 2000, batch: 32", "steps: {tracking: -5}, batch: 32"), "m.yaml: profiles.smoke.training: tracking: invalid value: integer `-5`, expected u64"),
        (GOOD.replace("steps: 2000, batch: 32", "steps: {Tracking: 2000}, batch: 32"), "m.yaml: profiles.smoke.training: unknown task `Tracking`; expected search, tracking or single_stage"),
        (GOOD.replace("steps: 2000, batch: 32", "steps: {}, batch: 32"), "m.yaml: profiles.smoke.training: names no task"),
        (GOOD.replace("steps: 2000, batch: 32", "steps: {tracking: 2000, tracking: 3000}, batch: 32"), "m.yaml: profiles.smoke.training.steps: duplicate entry with key \"tracking\""),
        (GOOD.replace("paper: Table 6,", "paper: '../../x',"), "m.yaml: field `reproduces.paper`: \"../../x\" is not a paper item"),
    ];
    for (text, expected) in cases {
        let got = check(&text);
        assert!(got.contains(expected), "expected {expected:?} in {got:?}");
    }
    assert_eq!(check(GOOD), "ok");
}

/// A profile's seeds per algorithm: each algorithm's runs over its own seeds, in manifest order.
#[test]
fn seeds_may_differ_by_algorithm() {
    let text = GOOD.replace(
        "  smoke: {",
        "  wide128: {seeds: {ddpg3c: [0, 1], td3: [0], ddpg: [2]}}\n  smoke: {",
    );
    let m = Manifest::parse(&text, Path::new("m.yaml")).unwrap();
    let names: Vec<String> = m
        .resolve("wide128")
        .iter()
        .map(|r| format!("{}-s{}", r.train.algorithm.name(), r.train.seed))
        .collect();
    assert_eq!(names, ["ddpg-s2", "td3-s0", "ddpg3c-s0", "ddpg3c-s1"]);
}

#[test]
fn an_impossible_scenario_is_refused_with_its_field() {
    let dir = crate::io::TempDir::new();
    std::fs::write(
        dir.path().join("bad.yaml"),
        "task: whole_period\nuav: {position: [700, 700]}\ntarget: {position: [1, 1], heading: 0}\nobstacles: [[700, 700]]\n",
    )
    .unwrap();
    let file = dir.path().join("fig.yaml");
    let text = format!("{GOOD}scenarios: [bad.yaml]\n");
    let err = Manifest::parse(&text, &file).unwrap_err().to_string();
    assert!(
        err.contains("field `scenarios[0]`") && err.contains("field `uav.position`"),
        "{err}"
    );
}

/// Mangled manifests never panic the parser and always say where.
#[test]
fn mangled_manifests_are_errors_not_panics() {
    let mut cases: Vec<String> = (0..GOOD.len())
        .step_by(7)
        .map(|n| GOOD[..n].to_string())
        .collect();
    cases.push(GOOD.replace("7000000", "1e400"));
    cases.push(GOOD.replace("0.0189", ".nan"));
    cases.push(GOOD.replace("7000000", "99999999999999999999999"));
    cases.push(format!("{}{}", "[".repeat(200), "]".repeat(200)));
    cases.push("{a: {b: {c: {d: {e: {f: [[[[1]]]]}}}}}}".into());
    let mut refused = 0;
    for text in &cases {
        if let Err(e) = Manifest::parse(text, Path::new("m.yaml")) {
            // Beyond the file: a field, a position, or what is wrong with the whole text.
            let e = e.to_string();
            let says_where = repro_io::names_a_place(&e);
            assert!(says_where, "{e}");
            refused += 1;
        } else {
            // Only a text that still names every profile parses (`smoke:` with nothing after
            // it is an empty overlay, as `smoke: {}`).
            assert!(text.contains("  smoke:"), "accepted: {text}");
        }
    }
    assert!(
        refused > cases.len() * 9 / 10,
        "{refused} of {} refused",
        cases.len()
    );
}

#[test]
fn a_scripted_row_is_named_by_the_world_its_task_reads() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/table6.yaml"),
    )
    .unwrap();
    let m = Manifest::parse(&text, Path::new("table6.yaml")).unwrap();
    assert_eq!(m.reproduces.stem(), "table6");
    let row = |policy, task| ScriptedRow {
        policy,
        task,
        episodes: 10,
    };
    let (pursuit, lawnmower) = (
        row(Scripted::Pursuit, Task::Tracking),
        row(Scripted::Lawnmower, Task::Search),
    );
    let spec = EnvConfig::default();
    let departed = EnvConfig {
        proximity_unit: 200.0,
        ..spec
    };
    assert_eq!(pursuit.world_tag(&spec), None);
    let tag = pursuit.world_tag(&departed).unwrap();
    assert!(
        tag.len() == 8 && tag.chars().all(|c| c.is_ascii_hexdigit()),
        "{tag}"
    );
    // Search reads neither the proximity unit nor the offset range.
    assert_eq!(lawnmower.world_tag(&departed), None);
}

/// A profile's `kernel: native` reaches its runs, their command and their names (another spec,
/// so another run: the kernels' bytes never share a lock entry), while the portable runs'
/// specs leave the field out (the names of runs made before it existed); an unknown kernel is
/// refused naming the field.
#[test]
fn a_profile_kernel_names_its_runs_apart() {
    let text = GOOD.replace(
        "  paper: {}",
        "  paper: {}\n  wide400: {training: {steps: 2000, batch: 32, hidden: [16, 16], warmup: 500, kernel: native}, evaluation: {episodes: 50}, seeds: [0]}",
    );
    let m = Manifest::parse(&text, Path::new("m.yaml")).unwrap();
    let (native, smoke) = (m.resolve("wide400"), m.resolve("smoke"));
    assert!(native.iter().all(|r| r.train.kernel == Kernel::Native));
    assert!(smoke.iter().all(|r| r.train.kernel == Kernel::Portable));
    for (n, s) in native.iter().zip(&smoke) {
        assert_ne!(n.name, s.name);
        assert_eq!(
            TrainSpec {
                kernel: Kernel::Portable,
                ..n.train.clone()
            },
            s.train,
            "the kernel is all that differs"
        );
        let yaml = |r: &RunSpec| serde_yaml::to_string(&r.train).unwrap();
        assert!(yaml(n).contains("\nkernel: native\n"), "{}", yaml(n));
        assert!(!yaml(s).contains("kernel"), "{}", yaml(s));
        assert!(n.command(Path::new("d")).contains(" --kernel native "));
        assert!(!s.command(Path::new("d")).contains("--kernel"));
    }
    let e = check(&text.replace("kernel: native", "kernel: fast"));
    assert!(
        e.contains("profiles.wide400.training.kernel") && e.contains("portable"),
        "{e}"
    );
}
