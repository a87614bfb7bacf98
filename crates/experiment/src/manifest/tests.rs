//! The manifest's parsing, composition with the profiles and validation, on the committed
//! manifests and on broken copies.

use super::*;
use crate::profiles;
use crate::runs::{run_id, sh_quote, RunSpec};
use repro_learn::learn::nn::Kernel;
use repro_learn::learn::train::TrainSpec;

/// A manifest as written: what it reproduces, needs and checks.
const GOOD: &str = "reproduces: {paper: Table 6, section: '5.2', what: tracking evaluation}
needs: [{task: tracking, algorithms: [ddpg, td3, ddpg3c]}]
checks:
  - {row: ddpg3c, metric: collision_rate, paper: 0.0189}
";

/// The profiles it is composed with.
const PROFILES: &str = "paper: {training: {steps: 7000000, batch: 1024, hidden: [400, 300]}, evaluation: {episodes: 10000, seed: 0}, seeds: [0, 1, 2]}
reference: {training: {steps: 200000, batch: 256, hidden: [64, 64]}, evaluation: {episodes: 1000}}
smoke: {training: {steps: 2000, batch: 32, hidden: [16, 16], warmup: 500}, evaluation: {episodes: 50}, seeds: [0]}
";

/// The paper profile's band of GOOD's one checked cell.
const PAPER_BANDS: &str = "table6: {ddpg3c: {collision_rate: [0.0089, 0.0289]}}\n";

/// `manifest` composed with `profiles` and the paper bands, as `Manifest::load` composes the
/// files of a folder.
fn compose(manifest: &str, profiles: &str) -> Result<Manifest, ManifestError> {
    let mut p = Profiles::parse(profiles, Path::new("profiles.yaml"))?;
    p.add_bands("paper".into(), PAPER_BANDS, Path::new("bands/paper.yaml"))?;
    Manifest::parse(manifest, Path::new("m.yaml"), &p)
}

fn parse(manifest: &str) -> Manifest {
    compose(manifest, PROFILES).unwrap()
}

fn with_profiles(profiles: &str) -> Manifest {
    compose(GOOD, profiles).unwrap()
}

/// "ok", or the error composing `manifest` with `profiles` gives.
fn check(manifest: &str, profiles: &str) -> String {
    match compose(manifest, profiles) {
        Ok(_) => "ok".into(),
        Err(e) => e.to_string(),
    }
}

/// GOOD with a search run of TD3 before its tracking runs.
fn search_and_tracking() -> String {
    GOOD.replace(
        "needs: [{task: tracking,",
        "needs: [{task: search, algorithms: [td3]}, {task: tracking,",
    )
}

#[test]
fn profiles_overlay_and_runs_are_named_by_their_spec() {
    let m = parse(GOOD);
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
    // The reference overlays the paper's seeds; the bands come from their file.
    assert_eq!(m.resolve("reference").len(), 9);
    assert_eq!(
        m.checks[0].bands,
        BTreeMap::from([("paper".to_string(), [0.0089, 0.0289])])
    );
}

/// What is the item's own (Figures 9–10's one run, Table 7's 20,000 episodes) holds under every
/// profile, below a profile's own evaluation.
#[test]
fn an_items_own_seeds_and_evaluation_hold_under_every_profile() {
    let m = parse(&format!(
        "{GOOD}seeds: [2]\nevaluation: {{episodes: 20000}}\n"
    ));
    for p in ["paper", "reference", "smoke"] {
        assert!(m.resolve(p).iter().all(|r| r.train.seed == 2), "{p}");
    }
    let episodes = |p| m.resolve(p)[0].eval_episodes;
    assert_eq!(
        (episodes("paper"), episodes("reference"), episodes("smoke")),
        (20000, 1000, 50)
    );
    // `repro run --seeds` replaces them for one command.
    let more = m
        .with_seeds("reference", &[4, 5], Path::new("m.yaml"))
        .unwrap();
    assert_eq!(more.resolve("reference").len(), 6);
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
    let m = with_profiles(&PROFILES.replace(
        "seeds: [0]}",
        "seeds: [0], world: {proximity_unit: 200, obstacle_offset_range: 50, dt: 0.125}}",
    ));
    let base = parse(GOOD);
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

/// Every world setting a flag takes, a profile's `world:` takes too: the learning study's
/// rewards and the target's spawn reach the run, its name and its command.
#[test]
fn a_profile_world_takes_every_world_setting() {
    let profiles = PROFILES.replace(
        "seeds: [0]}",
        "seeds: [0], world: {collision_reward: -1000, target_spawn_within: 200}}",
    );
    let runs = with_profiles(&profiles).resolve("smoke");
    assert!(runs.iter().all(|r| r.train.env.collision_reward == -1000.0
        && r.train.env.target_spawn_within == Some(200.0)));
    let command = runs[0].command(Path::new("d"));
    assert!(
        command.contains(" --target-spawn-within 200 --collision-reward -1000 "),
        "{command}"
    );
    let near = profiles.replace("target_spawn_within: 200", "target_spawn_within: 1");
    let e = check(GOOD, &near);
    assert!(
        e.contains("profiles.yaml: field `smoke.world.target_spawn_within`"),
        "{e}"
    );
}

#[test]
fn a_budget_per_task_gives_each_task_its_steps_and_search_ignores_tracking_settings() {
    let two_tasks = search_and_tracking();
    let by_task = PROFILES
        .replace(
            "seeds: [0]}",
            "seeds: [0], world: {proximity_unit: 200, target_offset_range: 50}}",
        )
        .replace(
            "training: {steps: 2000,",
            "training: {steps: {search: 2000, tracking: 3000},",
        );
    let m = compose(&two_tasks, &by_task).unwrap();
    let base = parse(&two_tasks);
    let (runs, before) = (m.resolve("smoke"), base.resolve("smoke"));
    let steps: Vec<(Task, u64)> = runs.iter().map(|r| (r.train.task, r.train.steps)).collect();
    assert_eq!(steps[0], (Task::Search, 2000));
    assert!(steps[1..].iter().all(|s| *s == (Task::Tracking, 3000)));
    // Search reads neither departure: its run is the one of SPEC's world, name and all.
    assert_eq!(runs[0], before[0]);
    assert_eq!(runs[1].train.env.target_offset_range, Some(50.0));
    assert_ne!(runs[1].name, before[1].name);
    let missing = by_task.replace("{search: 2000, tracking: 3000}", "{search: 2000}");
    let e = check(&two_tasks, &missing);
    assert!(
        e.contains(
            "profiles.yaml: field `smoke.training.steps`: names no budget for task tracking \
             (composed with m.yaml)"
        ),
        "{e}"
    );
    // A profile serves every item: a task this one does not need is another item's.
    let extra = by_task.replace("tracking: 3000}", "tracking: 3000, single_stage: 9}");
    assert_eq!(check(&two_tasks, &extra), "ok");
}

#[test]
fn an_optional_profile_runs_only_on_the_items_it_names() {
    let dir = repro_io::TempDir::new();
    let literal = "literal: {items: [Table 6], training: {steps: 3000, batch: 32, hidden: [16, 16], warmup: 500}}\n";
    std::fs::create_dir_all(dir.path().join("profiles/bands")).unwrap();
    std::fs::write(
        dir.path().join(profiles::FILE),
        format!("{PROFILES}{literal}"),
    )
    .unwrap();
    let (table6, table5) = (dir.path().join("t6.yaml"), dir.path().join("t5.yaml"));
    std::fs::write(&table6, GOOD).unwrap();
    std::fs::write(&table5, GOOD.replace("Table 6", "Table 5")).unwrap();
    let m = Manifest::load_for(&table6, "literal").unwrap();
    assert!(m.defines("literal") && m.resolve("literal")[0].train.steps == 3000);
    let e = Manifest::load_for(&table5, "literal")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("t5.yaml: field `reproduces.paper`: profile `literal` does not run on Table 5"),
        "{e}"
    );
    let profiles = Profiles::load(dir.path()).unwrap();
    assert_eq!(profiles.optional().collect::<Vec<_>>(), ["literal"]);
    // Its bands of an item it does not run on are refused by the bands file and the field.
    let bands = dir.path().join("profiles/bands/literal.yaml");
    std::fs::write(&bands, "table5: {ddpg3c: {collision_rate: [0, 1]}}\n").unwrap();
    let e = Manifest::load(&table5).unwrap_err().to_string();
    assert!(
        e.contains("literal.yaml: field `table5`: profile `literal` does not run on Table 5"),
        "{e}"
    );
    std::fs::write(&bands, "table6: {ddpg3c: {coverage: [0, 1]}}\n").unwrap();
    let e = Manifest::load(&table6).unwrap_err().to_string();
    assert!(
        e.contains("literal.yaml: field `table6.ddpg3c.coverage`:")
            && e.contains("checks no such cell"),
        "{e}"
    );
    // A misspelt bands file would check nothing: refused by name.
    std::fs::remove_file(&bands).unwrap();
    std::fs::write(dir.path().join("profiles/bands/literl.yaml"), "{}\n").unwrap();
    let e = Manifest::load(&table6).unwrap_err().to_string();
    assert!(
        e.contains("literl.yaml: field `(file name)`: not the bands of a profile"),
        "{e}"
    );
    // A manifest with no profiles file beside it says which file it lacks.
    let alone = repro_io::TempDir::new();
    std::fs::write(alone.path().join("t6.yaml"), GOOD).unwrap();
    let e = Manifest::load(&alone.path().join("t6.yaml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("profiles.yaml: cannot read the profiles file"),
        "{e}"
    );
}

#[test]
fn a_discount_per_task_reaches_each_run_its_name_and_its_command() {
    let two_tasks = search_and_tracking();
    let by_task = PROFILES.replace(
        "training: {steps: 2000,",
        "training: {gamma: {search: 0.99, tracking: 0.95}, steps: 2000,",
    );
    let m = compose(&two_tasks, &by_task).unwrap();
    let base = parse(&two_tasks);
    let (runs, before) = (m.resolve("smoke"), base.resolve("smoke"));
    assert_eq!(runs[0], before[0], "search keeps SPEC's 0.99: the same run");
    assert!(runs[1..].iter().all(|r| r.train.agent.gamma == 0.95));
    assert_ne!(runs[1].name, before[1].name);
    assert!(runs[1].command(Path::new("d")).contains(" --gamma 0.95 "));
    assert!(!runs[0].command(Path::new("d")).contains("--gamma"));
    let all = PROFILES.replace(
        "training: {steps: 2000,",
        "training: {gamma: 0.9, steps: 2000,",
    );
    let m = compose(&two_tasks, &all).unwrap();
    assert!(m
        .resolve("smoke")
        .iter()
        .all(|r| r.train.agent.gamma == 0.9));
    let missing = by_task.replace("{search: 0.99, tracking: 0.95}", "{tracking: 0.95}");
    let e = check(&two_tasks, &missing);
    assert!(
        e.contains("profiles.yaml: field `smoke.training.gamma`: names no γ for task search"),
        "{e}"
    );
    let bad = PROFILES.replace(
        "training: {steps: 2000,",
        "training: {gamma: 1.5, steps: 2000,",
    );
    let e = check(&two_tasks, &bad);
    assert!(
        e.contains("profiles.yaml: field `smoke.training.gamma`"),
        "{e}"
    );
}

#[test]
fn bad_manifests_name_the_field() {
    let cases = [
        (format!("{GOOD}seed: 3\n"), "m.yaml: unknown field `seed`"),
        (format!("{GOOD}evaluation: {{episodes: many}}\n"), "m.yaml: evaluation.episodes: invalid type: string \"many\", expected u64 at line 5"),
        (GOOD.replace("ddpg, td3, ddpg3c", "ddpg, sac"), "m.yaml: needs[0].algorithms[1]: unknown variant `sac`"),
        (GOOD.replace("metric: collision_rate", "metric: colision_rate"), "m.yaml: checks[0].metric: unknown variant `colision_rate`, expected one of `collision_rate`"),
        (GOOD.replace("task: tracking", "task: whole_period"), "m.yaml: field `needs[0].task`: whole_period is evaluation only"),
        (format!("{GOOD}whole_period: {{algorithm: ddpg3c, methods: [two_stage]}}\n"), "m.yaml: field `whole_period.methods[0]`: two_stage needs a search run of ddpg3c"),
        (format!("{GOOD}claims: [{{says: x, metric: speed, descending: [ddpg, td3]}}]\n"), "m.yaml: claims[0].metric: unknown variant `speed`"),
        (format!("{GOOD}claims: [{{says: x, metric: final_q, descending: [ddpg]}}]\n"), "m.yaml: field `claims[0].descending`: an order needs at least two rows"),
        (format!("{GOOD}claims: [{{says: x, metric: final_q, descending: [ddpg, sac]}}]\n"), "m.yaml: claims[0].descending: unknown row `sac`; expected one of [\"ddpg\", \"td3\", \"ddpg3c\", \"two_stage\", \"single_stage\"]"),
        (format!("{GOOD}claims: [{{says: x, metric: final_q, descending: [ddpg, pursuit]}}]\n"), "m.yaml: field `claims[0].descending`: pursuit: a scripted row is a yardstick, never part of a claim"),
        (format!("{GOOD}scripted: [{{policy: lawnmower, task: search, episodes: 0}}]\n"), "m.yaml: field `scripted[0].episodes`: 0 episodes: must be 1 to 10000000"),
        (format!("{GOOD}seeds: [0, 1, 0]\n"), "profiles.yaml: field `paper`: run tracking-ddpg-s0-"),
        (format!("{GOOD}seeds: []\n"), "profiles.yaml: field `paper.seeds`: no seeds: nothing to run"),
        (format!("{GOOD}scripted: [{{policy: spiral, task: search, episodes: 10}}]\n"), "m.yaml: scripted[0].policy: unknown variant `spiral`"),
        (format!("{GOOD}scripted: [{{policy: pursuit, task: tracking, episodes: 10}}, {{policy: pursuit, task: tracking, episodes: 20}}]\n"), "m.yaml: field `scripted[1]`: pursuit again (first in scripted[0]): one row a controller"),
        (format!("{GOOD}scenarios: [a/s.yaml, b/s.yaml]\n"), "m.yaml: field `scenarios[1]`: b/s.yaml has the file name of scenarios[0] (a/s.yaml): their traces would be one file"),
        (format!("{GOOD}seeds: {:?}\n", (0..101).collect::<Vec<u64>>()), "profiles.yaml: field `paper.seeds`: 101 seeds; at most 100"),
        (format!("{GOOD}  - {{row: ddpg3c, metric: collision_rate, paper: 0.02}}\n"), "m.yaml: field `checks[1]`: ddpg3c collision_rate again (first in checks[0])"),
        (GOOD.replace("paper: 0.0189}", "paper: 0.0189, bands: {paper: [0, 1]}}"), "m.yaml: checks[0]: unknown field `bands`"),
        (format!("{GOOD}training: {{steps: 10}}\n"), "unknown field `training`, expected one of `reproduces`"),
        (format!("{GOOD}profiles: {{smoke: {{}}}}\n"), "(profiles and their training, world and seeds are declared once in profiles/profiles.yaml"),
        (GOOD.replace("paper: Table 6,", "paper: '../../x',"), "m.yaml: field `reproduces.paper`: \"../../x\" is not a paper item"),
    ];
    for (text, expected) in cases {
        let got = check(&text, PROFILES);
        assert!(got.contains(expected), "expected {expected:?} in {got:?}");
    }
    assert_eq!(check(GOOD, PROFILES), "ok");
}

#[test]
fn bad_profiles_name_the_field() {
    let cases = [
        (PROFILES.replace("warmup: 500", "warmup: 5000"), "profiles.yaml: field `smoke.training.warmup`: 5000 warm-up steps leave none of the 2000 to learn in"),
        (PROFILES.replace("hidden: [16, 16]", "hidden: []"), "profiles.yaml: field `smoke.training.hidden`"),
        (PROFILES.replace("seeds: [0]}", "seeds: [0], world: {proximity_unit: 0}}"), "profiles.yaml: field `smoke.world.proximity_unit`: must be a finite number > 0"),
        (PROFILES.replace("smoke: {", "quick: {items: [Table 6], "), "profiles.yaml: field `smoke`: declares no `smoke` profile"),
        (format!("{PROFILES}smoke: {{}}\n"), "profiles.yaml: field `smoke`: declared twice"),
        (format!("{PROFILES}Wide: {{items: [Table 6]}}\n"), "profiles.yaml: field `Wide`: \"Wide\": a profile's name is lower-case letters"),
        (format!("{PROFILES}../x: {{items: [Table 6]}}\n"), "profiles.yaml: field `../x`"),
        (format!("{PROFILES}wide: {{}}\n"), "profiles.yaml: field `wide.items`: an optional profile names the paper items it runs on"),
        (format!("{PROFILES}wide: {{items: []}}\n"), "profiles.yaml: field `wide.items`: names no item"),
        (format!("{PROFILES}wide: {{items: [Tabel 6]}}\n"), "profiles.yaml: field `wide.items[0]`: \"Tabel 6\" is not a paper item"),
        (PROFILES.replace("smoke: {", "smoke: {items: [Table 6], "), "profiles.yaml: field `smoke.items`: runs on every item"),
        (PROFILES.replace("paper: {", "paper: {why: because, "), "profiles.yaml: field `paper.why`: the paper profile departs from nothing"),
        (PROFILES.replace("seeds: [0]}", "seeds: [0], colour: red}"), "profiles.yaml: smoke: unknown field `colour`"),
        (format!("{PROFILES}wide: {{items: [Table 6], seeds: []}}\n"), "profiles.yaml: field `wide.seeds`: no seeds: nothing to run (composed with m.yaml)"),
        (format!("{PROFILES}wide: {{items: [Table 6], seeds: {{ddpg3c: [0, 1], td3: [0]}}}}\n"), "profiles.yaml: field `wide.seeds`: names no seeds for algorithm ddpg"),
        (PROFILES.replace("steps: 2000, batch: 32", "steps: {tracking: -5}, batch: 32"), "profiles.yaml: smoke.training: steps: tracking: invalid value: integer `-5`, expected u64"),
        (PROFILES.replace("steps: 2000, batch: 32", "steps: {Tracking: 2000}, batch: 32"), "profiles.yaml: smoke.training: steps: unknown task `Tracking`; expected search, tracking or single_stage"),
        (PROFILES.replace("steps: 2000, batch: 32", "steps: {}, batch: 32"), "profiles.yaml: smoke.training: steps: names no task"),
        (PROFILES.replace("steps: 2000, batch: 32", "steps: {tracking: 2000, tracking: 3000}, batch: 32"), "profiles.yaml: smoke.training.steps: duplicate entry with key \"tracking\""),
        (PROFILES.replace("warmup: 500", "warmup: 500, colour: red"), "profiles.yaml: smoke.training: unknown field `colour`, expected one of `steps`, `batch`"),
        (PROFILES.replace("warmup: 500", "warmup: 500, batch: 64"), "profiles.yaml: smoke.training: duplicate entry with key \"batch\""),
        (PROFILES.replace("warmup: 500", "warmup: 500, kernel: fast"), "profiles.yaml: smoke.training: kernel: unknown variant `fast`, expected `portable` or `native`"),
        (PROFILES.replace("warmup: 500", "warmup: {search: 100}"), "profiles.yaml: field `smoke.training.warmup`: names no warm-up for task tracking"),
        (format!("{PROFILES}wide: {{items: [Table 6], extends: narrow}}\n"), "profiles.yaml: field `wide.extends`: no profile `narrow` is declared"),
        (format!("{PROFILES}wide: {{items: [Table 6], extends: wide2}}\nwide2: {{items: [Table 6]}}\n"), "profiles.yaml: field `wide.extends`: `wide2` is declared below `wide`: a profile extends one above it"),
        (format!("{PROFILES}wide: {{items: [Table 6], extends: wide}}\n"), "profiles.yaml: field `wide.extends`: a profile extends another, not itself"),
    ];
    for (text, expected) in cases {
        let got = check(GOOD, &text);
        assert!(got.contains(expected), "expected {expected:?} in {got:?}");
    }
    let bands = |text: &str| {
        let mut p = Profiles::parse(PROFILES, Path::new("profiles.yaml")).unwrap();
        match p.add_bands("smoke".into(), text, Path::new("bands/smoke.yaml")) {
            Err(e) => e.to_string(),
            Ok(()) => match Manifest::parse(GOOD, Path::new("m.yaml"), &p) {
                Ok(_) => "ok".into(),
                Err(e) => e.to_string(),
            },
        }
    };
    assert_eq!(
        bands("table6: {ddpg3c: {collision_rate: [0.1, 0.3]}}"),
        "ok"
    );
    for (text, expected) in [
        (
            "table6: {ddpg3c: {collision_rate: [0.3, 0.1]}}",
            "smoke.yaml: field `table6.ddpg3c.collision_rate`: [0.3, 0.1] is not a band",
        ),
        (
            "table6: {ddpg3c: {collision_rate: [.nan, 0.1]}}",
            "is not a band",
        ),
        (
            "table6: {ddpg3c: {colision_rate: [0, 1]}}",
            "smoke.yaml: table6.ddpg3c: unknown variant `colision_rate`",
        ),
        (
            "table6: {ddpg: {collision_rate: [0, 1]}}",
            "smoke.yaml: field `table6.ddpg.collision_rate`: m.yaml checks no such cell",
        ),
        (
            "table6: {ddpg3c: {collision_rate: [0, 1, 2]}}",
            "smoke.yaml: table6.ddpg3c.collision_rate: invalid length 3",
        ),
    ] {
        let got = bands(text);
        assert!(got.contains(expected), "expected {expected:?} in {got:?}");
    }
}

/// A profile's seeds per algorithm: each algorithm's runs over its own seeds, in manifest order.
#[test]
fn seeds_may_differ_by_algorithm() {
    let m = with_profiles(&format!(
        "{PROFILES}wide128: {{items: [Table 6], seeds: {{ddpg3c: [0, 1], td3: [0], ddpg: [2]}}}}\n"
    ));
    let names: Vec<String> = m
        .resolve("wide128")
        .iter()
        .map(|r| format!("{}-s{}", r.train.algorithm.name(), r.train.seed))
        .collect();
    assert_eq!(names, ["ddpg-s2", "td3-s0", "ddpg3c-s0", "ddpg3c-s1"]);
    // An algorithm this item does not need is another item's.
    let td3_only = GOOD.replace("ddpg, td3, ddpg3c", "td3, ddpg3c");
    let m = compose(
        &td3_only,
        &format!("{PROFILES}wide128: {{items: [Table 6], seeds: {{ddpg3c: [0], td3: [0], ddpg: [1]}}}}\n"),
    )
    .unwrap();
    assert_eq!(m.resolve("wide128").len(), 2);
}

#[test]
fn an_impossible_scenario_is_refused_with_its_field() {
    let dir = repro_io::TempDir::new();
    std::fs::write(
        dir.path().join("bad.yaml"),
        "task: whole_period\nuav: {position: [700, 700]}\ntarget: {position: [1, 1], heading: 0}\nobstacles: [[700, 700]]\n",
    )
    .unwrap();
    std::fs::create_dir(dir.path().join("profiles")).unwrap();
    std::fs::write(dir.path().join(profiles::FILE), PROFILES).unwrap();
    let file = dir.path().join("fig.yaml");
    std::fs::write(&file, format!("{GOOD}scenarios: [bad.yaml]\n")).unwrap();
    let err = Manifest::load(&file).unwrap_err().to_string();
    assert!(
        err.contains("field `scenarios[0]`") && err.contains("field `uav.position`"),
        "{err}"
    );
}

/// Mangled manifests and profiles never panic the parser and always say where.
#[test]
fn mangled_manifests_and_profiles_are_errors_not_panics() {
    let mangled = |good: &str| {
        let mut cases: Vec<String> = (0..good.len())
            .step_by(7)
            .filter(|n| good.is_char_boundary(*n))
            .map(|n| good[..n].to_string())
            .collect();
        cases.push(format!("{}{}", "[".repeat(200), "]".repeat(200)));
        cases.push("{a: {b: {c: {d: {e: {f: [[[[1]]]]}}}}}}".into());
        cases
    };
    let mut manifests = mangled(GOOD);
    manifests.push(GOOD.replace("0.0189", ".nan"));
    let mut profiles = mangled(PROFILES);
    profiles.push(PROFILES.replace("7000000", "1e400"));
    profiles.push(PROFILES.replace("7000000", "99999999999999999999999"));
    let (mut refused, mut cases) = (0, 0);
    let mut try_one = |manifest: &str, profiles: &str, whole: bool| {
        cases += 1;
        match compose(manifest, profiles) {
            Err(e) => {
                // Beyond the file: a field, a position, or what is wrong with the whole text.
                let e = e.to_string();
                assert!(repro_io::names_a_place(&e), "{e}");
                refused += 1;
            }
            // Only a whole text parses (the checks may be cut after their last complete line).
            Ok(_) => assert!(whole, "accepted: {manifest} with {profiles}"),
        }
    };
    for m in &manifests {
        try_one(
            m,
            PROFILES,
            m.contains("ddpg3c]}]\nchecks:\n") && m.ends_with('\n'),
        );
    }
    for p in &profiles {
        try_one(GOOD, p, p.contains("seeds: [0]}"));
    }
    assert!(refused > cases * 8 / 10, "{refused} of {cases} refused");
}

/// The committed profiles compose with the committed manifests into exactly the runs each
/// committed lock lists (a profile declared once changes no run's name), and every committed
/// band is a band of a committed item's check.
#[test]
fn the_committed_manifests_compose_into_the_runs_their_locks_list() {
    let root = crate::repo();
    let profiles = Profiles::load(&root.join("experiments")).unwrap();
    let mut items = Vec::new();
    let mut locks = 0;
    for name in profiles.names() {
        let lock = root.join("results").join(name).join("repro.lock");
        let Ok(text) = std::fs::read_to_string(&lock) else {
            continue;
        };
        let lock: serde_yaml::Value = serde_yaml::from_str(&text).unwrap();
        for (key, runs) in lock["manifests"].as_mapping().unwrap() {
            let m = Manifest::load(&root.join(key.as_str().unwrap())).unwrap();
            let mut want: Vec<String> = serde_yaml::from_value(runs.clone()).unwrap();
            let mut got: Vec<String> = m.resolve(name).into_iter().map(|r| r.name).collect();
            want.sort();
            got.sort();
            assert_eq!(got, want, "{name}: {key:?}");
        }
        locks += 1;
    }
    assert!(locks >= 5, "{locks} locks");
    for entry in std::fs::read_dir(root.join("experiments")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "yaml") {
            items.push(Manifest::load(&path).unwrap().reproduces.stem());
        }
    }
    for (profile, bands) in &profiles.bands {
        for item in bands.keys() {
            assert!(
                items.contains(item),
                "bands/{profile}.yaml: {item} is no manifest's item"
            );
        }
    }
}

#[test]
fn a_scripted_row_is_named_by_the_world_its_task_reads() {
    let m = Manifest::load(&crate::repo().join("experiments/table6.yaml")).unwrap();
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
    let profiles = format!(
        "{PROFILES}wide400: {{items: [Table 6], training: {{steps: 2000, batch: 32, hidden: [16, 16], warmup: 500, kernel: native}}, evaluation: {{episodes: 50}}, seeds: [0]}}\n"
    );
    let m = with_profiles(&profiles);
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
    let e = check(GOOD, &profiles.replace("kernel: native", "kernel: fast"));
    assert!(
        e.contains("profiles.yaml: wide400.training: kernel: unknown variant")
            && e.contains("portable"),
        "{e}"
    );
}

/// A profile that `extends` another is that one's training, evaluation, world and seeds with its
/// own over them, field by field, and its own items, why and chosen_on_seeds; the committed
/// profiles that extend the reference compose to what they wrote out in full before (issue 51).
#[test]
fn a_profile_extends_one_above_it_field_by_field() {
    let text = format!(
        "{PROFILES}base: {{items: [Table 6], training: {{batch: 64, warmup: 100}}, \
         evaluation: {{episodes: 20}}, world: {{proximity_unit: 200}}, seeds: [3], \
         chosen_on_seeds: [3], why: base}}\n\
         child: {{items: [Table 5], extends: base, training: {{batch: 128}}, \
         world: {{target_offset_range: 25}}}}\n"
    );
    let p = Profiles::parse(&text, Path::new("profiles.yaml")).unwrap();
    let child = p.get("child").unwrap();
    let written = Profiles::parse(
        &format!(
            "{PROFILES}child: {{items: [Table 5], training: {{batch: 128, warmup: 100}}, \
             evaluation: {{episodes: 20}}, world: {{proximity_unit: 200, target_offset_range: 25}}, \
             seeds: [3]}}\n"
        ),
        Path::new("profiles.yaml"),
    )
    .unwrap();
    assert_eq!(child, written.get("child").unwrap());
    // The committed file: the reference world written once, and each profile that extends
    // composes to the settings it wrote out in full before.
    let file = crate::repo().join("experiments/profiles/profiles.yaml");
    let committed = std::fs::read_to_string(&file).unwrap();
    assert_eq!(committed.matches("proximity_unit: 200").count(), 1);
    let p = Profiles::parse(&committed, &file).unwrap();
    let reference_world =
        "{proximity_unit: 200, target_offset_range: 25, obstacle_offset_range: 50}";
    for (name, training, world) in [
        (
            "wide128",
            "{steps: 400000, batch: 256, hidden: [128, 128], gamma: 0.95}",
            reference_world,
        ),
        (
            "wide400",
            "{steps: 400000, batch: 256, hidden: [400, 300], gamma: 0.95}",
            reference_world,
        ),
        (
            "long-reference",
            "{steps: 3200000, batch: 256, hidden: [64, 64], gamma: 0.95}",
            reference_world,
        ),
        (
            "long-literal",
            "{steps: 3200000, batch: 256, hidden: [64, 64]}",
            "{}",
        ),
        (
            "long-b1024",
            "{steps: 3200000, batch: 1024, hidden: [64, 64], gamma: 0.95}",
            reference_world,
        ),
    ] {
        let got = p.get(name).unwrap();
        assert_eq!(got.extends, None, "{name}");
        assert_eq!(
            got.training,
            serde_yaml::from_str(training).unwrap(),
            "{name}"
        );
        assert_eq!(got.world, serde_yaml::from_str(world).unwrap(), "{name}");
    }
}
