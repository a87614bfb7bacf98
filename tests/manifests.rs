//! Manifests, profiles and bands as a user writes them: every committed manifest plans and runs
//! its smoke profile; `repro plan`'s commands make the runs it names; a manifest, a profile or
//! a bands file that is wrong is refused naming its file and field; bands are blessed by name.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{
    argv, edited, fresh_smoke, ok, profiles_in, refused, repro, repro_line, says, table6, text,
};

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

/// The second hostile pass (issue 24), item 15: `plan --commands` refuses a results path it cannot
/// write into a command line losslessly (a newline, a leading '-', bytes that are not UTF-8).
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
    for (results, want) in [
        (&b"r\nx"[..], "control character"),
        (b"-rf", "starts with '-'"),
        (b"r\xff", "not UTF-8"),
    ] {
        let out = plan(std::ffi::OsStr::from_bytes(results));
        assert_eq!(out.status.code(), Some(2), "{}", text(&out));
        says(&out, want);
    }
    let out = plan(std::ffi::OsStr::new("./-rf"));
    ok(&out);
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 3);
}

/// The second hostile pass (issue 24), items 6, 11, 12 and 13: settings outside their physical or
/// practical range are refused by name before any work, and nothing vacuous passes.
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
        args.extend(argv(
            "--algorithm td3 --steps 1000 --warmup 100 --batch 8 --hidden 4,4 --eval-episodes 2 \
             --out t",
            &[],
        ));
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
    says(&out, "lists no");
}

/// The fourth hostile pass (issue 47), finding 3: a bands file's misspelt item or repeated key is
/// refused by name (a misspelt `tabel6:` or a second `table6:` block dropped checked cells from
/// `repro check`).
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

/// The fourth hostile pass (issue 47), finding 10: blessing takes a profile's name, never a path; a
/// misspelt one writes nothing and exits 2 (found in `scripts/bless_bands.py`, which `repro bands
/// --bless` replaced, issue 51). A bless writes the bands the profile then reads, the same bytes
/// when blessed again, and `--metric` blesses only those metrics, keeping the rest.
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
    says(&out, "bands blessed");
    let once = std::fs::read_to_string(&file).unwrap();
    assert!(once.starts_with("# head 1\n# head 2\ntable6:\n"), "{once}");
    assert!(
        once.contains("ddpg: {collision_rate: [0.0, 0.5], tracking_success: ["),
        "{once}"
    );
    let out = bless("smoke", &[]);
    says(&out, "by prediction interval");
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

/// The fourth hostile pass (issue 47), finding 12: the texts that were unclear. `verify
/// --reevaluate` on a store whose manifest does not load names the file once, with the reason (it
/// printed the path twice and no reason), as bad input.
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
