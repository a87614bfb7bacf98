//! `repro peers` (issue 50) on a peers manifest of the smoke profile: a trained run (its layers,
//! curve and `made.yaml` as `python/peers/sb3_peers.py` writes them) is checked, evaluated,
//! adopted and locked; the store verifies and re-evaluates; a second call reuses it; a run
//! trained otherwise than the manifest says, or an actor moved from another run, is refused.

mod common;

use std::path::{Path, PathBuf};

use common::{argv, ok, refused, repro, repro_line, says, text};
use repro_learn::learn::nn::{Arch, Mlp, Output};
use repro_learn::learn::weights::TensorFile;
use repro_sim::rng::Streams;

const MANIFEST: &str = "\
profile: smoke
beside: table6
task: tracking
steps: 3000
seeds: [0, 1]
margins: {tracking_success: 0.05, collision_rate: 0.02}
learners:
  td3:
    library: stable-baselines3
    class: TD3
    settings: {gamma: 0.95, net_arch: [8, 8]}
";

/// A folder with the committed Table 6 and profiles, and `experiments/peers/mini.yaml`.
fn setup() -> repro_io::TempDir {
    let dir = repro_io::TempDir::new();
    let ex = dir.path().join("experiments");
    std::fs::create_dir_all(ex.join("peers")).unwrap();
    std::fs::copy(
        common::experiments().join("table6.yaml"),
        ex.join("table6.yaml"),
    )
    .unwrap();
    common::profiles_in(&ex, str::to_string);
    std::fs::write(ex.join("peers/mini.yaml"), MANIFEST).unwrap();
    std::fs::create_dir_all(dir.path().join("results")).unwrap();
    dir
}

/// A trained run of td3 at `seed` as the trainer leaves it, its layers drawn from `draw`.
fn trained(dir: &Path, seed: u64, draw: u64, made: &str) -> PathBuf {
    let run = dir.join(format!("work/peers/mini/td3-s{seed}"));
    std::fs::create_dir_all(&run).unwrap();
    let arch = Arch {
        inputs: vec![10],
        hidden: vec![8, 8],
        output: 2,
    };
    let net = Mlp::new(arch, Output::Tanh, &mut Streams::new(draw, "test").get(0));
    let mut file = TensorFile::default();
    file.network("", &net);
    std::fs::write(run.join("weights.safetensors"), file.to_bytes("")).unwrap();
    std::fs::write(
        run.join("episodes.csv"),
        "step,return,length,collided,coverage,final_distance\n500,12.5,500,0,0.2,30.5\n900,-3,400,1,0.1,80\n",
    )
    .unwrap();
    std::fs::write(run.join("made.yaml"), made).unwrap();
    run
}

fn made(seed: u64, steps: u64) -> String {
    format!(
        "learner: td3\nseed: {seed}\nsteps: {steps}\nlibrary: stable-baselines3\nversion: 2.9.2\n\
         world: {{}}\nversions: {{torch: 2.16.0}}\ncpu_model: test\nthreads: 1\n\
         wall_seconds: 1.5\nresumed_at: []\n"
    )
}

fn peers(dir: &Path) -> std::process::Output {
    repro_line(
        dir,
        "peers experiments/peers/mini.yaml --results results",
        &[],
    )
}

#[test]
fn a_trained_peer_is_evaluated_adopted_locked_and_verified() {
    let dir = setup();
    let d = dir.path();
    trained(d, 0, 1, &made(0, 3000));
    let out = peers(d);
    ok(&out);
    says(&out, "1 adopted, 0 reused");
    says(&out, "not trained yet (1): td3-s1");
    let lock = std::fs::read_to_string(d.join("results/mini/repro.lock")).unwrap();
    assert!(lock.contains("experiments/peers/mini.yaml"), "{lock}");
    assert!(lock.contains("adopted: true"), "{lock}");
    let runs: Vec<_> = std::fs::read_dir(d.join("results/mini/runs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(runs.len(), 1, "{runs:?}");
    assert!(runs[0].starts_with("tracking-td3-s0-"), "{runs:?}");
    let run = d.join("results/mini/runs").join(&runs[0]);
    // The actor records its world and the run that made it; the metrics are the smoke
    // profile's 50 evaluation episodes.
    let (_, info) =
        repro_learn::learn::weights::load_actor(&run.join("actor.safetensors")).unwrap();
    let made_by = info.made_by.expect("a peer's actor records its run");
    assert_eq!(&made_by[..12], &runs[0][16..], "{runs:?}");
    let metrics = std::fs::read_to_string(run.join("metrics.yaml")).unwrap();
    assert!(metrics.contains("episodes: 50"), "{metrics}");
    ok(&repro_line(d, "verify --results results", &[]));
    ok(&repro_line(
        d,
        "verify --results results --reevaluate mini",
        &[],
    ));

    // The second seed trained: adopted beside the first, which is reused.
    trained(d, 1, 2, &made(1, 3000));
    let out = peers(d);
    ok(&out);
    says(&out, "1 adopted, 1 reused");
    ok(&repro_line(
        d,
        "verify --results results --reevaluate mini",
        &[],
    ));

    // Seed 1's actor replaced by seed 0's (its metrics and outcomes too): verify sees the
    // hashes; with the lock edited to match, re-evaluation sees whose actor it is.
    let mut names: Vec<PathBuf> = std::fs::read_dir(d.join("results/mini/runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    names.sort();
    let (s0, s1) = (&names[0], &names[1]);
    for f in ["actor.safetensors", "metrics.yaml", "outcomes.parquet"] {
        std::fs::copy(s0.join(f), s1.join(f)).unwrap();
    }
    refused(
        &repro_line(d, "verify --results results", &[]),
        1,
        "mismatch",
    );
    let lock_file = d.join("results/mini/repro.lock");
    let mut lock: serde_yaml::Value =
        serde_yaml::from_str(&std::fs::read_to_string(&lock_file).unwrap()).unwrap();
    let s0_name = s0.file_name().unwrap().to_str().unwrap();
    let s1_name = s1.file_name().unwrap().to_str().unwrap();
    for f in ["actor.safetensors", "metrics.yaml", "outcomes.parquet"] {
        let hash = lock["runs"][s0_name]["artifacts"][f].clone();
        lock["runs"][s1_name]["artifacts"][f] = hash;
    }
    std::fs::write(&lock_file, serde_yaml::to_string(&lock).unwrap()).unwrap();
    ok(&repro_line(d, "verify --results results", &[]));
    refused(
        &repro_line(d, "verify --results results --reevaluate mini", &[]),
        1,
        "the actor of another run",
    );
}

#[test]
fn a_peer_trained_otherwise_than_its_manifest_is_refused() {
    let dir = setup();
    let d = dir.path();
    let cases = [
        (made(0, 1000), "trained 1000 steps"),
        (
            made(0, 3000).replace("seed: 0", "seed: 1"),
            "this folder is td3's of seed 0",
        ),
        (
            made(0, 3000).replace("world: {}", "world: {target_offset_range: 25}"),
            "not the world of table6's tracking runs under profile smoke",
        ),
        (
            made(0, 3000).replace("cpu_model", "cpu"),
            "unknown field `cpu`",
        ),
        (
            made(0, 3000).replace("stable-baselines3", "cleanrl"),
            "the manifest's td3 is stable-baselines3's",
        ),
    ];
    for (m, wanted) in cases {
        trained(d, 0, 1, &m);
        let out = peers(d);
        assert_eq!(out.status.code(), Some(1), "{m}: {}", text(&out));
        assert!(text(&out).contains(wanted), "{wanted}: {}", text(&out));
        assert!(!d.join("results/mini/repro.lock").exists());
    }
    // Layers of another shape, and a curve that is not one.
    let run = trained(d, 0, 1, &made(0, 3000));
    std::fs::write(run.join("episodes.csv"), "step,return\n1,2\n").unwrap();
    refused(&peers(d), 1, "not a training curve");
    let run = trained(d, 0, 1, &made(0, 3000));
    let arch = Arch {
        inputs: vec![10],
        hidden: vec![8, 4],
        output: 2,
    };
    let mut file = TensorFile::default();
    file.network(
        "",
        &Mlp::new(arch, Output::Tanh, &mut Streams::new(0, "test").get(0)),
    );
    std::fs::write(run.join("weights.safetensors"), file.to_bytes("")).unwrap();
    refused(&peers(d), 1, "the network needs [8, 8]");
    // A bad manifest is bad input.
    std::fs::write(
        d.join("experiments/peers/mini.yaml"),
        MANIFEST.replace("steps: 3000", "steps: -1"),
    )
    .unwrap();
    refused(&peers(d), 2, "mini.yaml");
}

#[test]
fn the_report_shows_the_peers_beside_their_item_and_decides_them() {
    let dir = setup();
    let d = dir.path();
    let run = argv(
        "run experiments/table6.yaml --profile smoke --results results --seeds 0-1",
        &[],
    );
    ok(&repro(&run, d));
    trained(d, 0, 1, &made(0, 3000));
    trained(d, 1, 2, &made(1, 3000));
    ok(&peers(d));
    let report = argv(
        "report --profile smoke --results results --experiments experiments",
        &[],
    );
    ok(&repro(&report, d));
    let text = std::fs::read_to_string(d.join("results/smoke/REPORT.md")).unwrap();
    let section = text
        .split("### The field's learners beside Table 6")
        .nth(1)
        .expect("the section after Table 6");
    for wanted in [
        "**2 of 2 runs** (3.0 k steps each)",
        "| *SB3 TD3* (the field's) | 2 |",
        "| TD3 (ours) | 2 |",
        "| TD3 (2) vs SB3 TD3 (2) | collision rate |",
        "| ±2 |",
        "| ±5 |",
        "our TD3 against SB3 TD3: **",
    ] {
        assert!(section.contains(wanted), "{wanted:?} in {section}");
    }
    // The same store gives the same report.
    ok(&repro(&report, d));
    assert_eq!(
        std::fs::read_to_string(d.join("results/smoke/REPORT.md")).unwrap(),
        text
    );
}
