//! The result store: `results/<profile>/runs/<name>/` per run and `results/<profile>/repro.lock`,
//! which lists each manifest's runs and the sha256 and size of every artifact (DVC's `dvc.lock`
//! is the model). `run` makes what a manifest is missing, reusing what is done; `verify`
//! re-hashes everything against the lock.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::env::{Env, EnvConfig, Task};
use crate::eval::{evaluate, EvalSpec, Metrics};
use crate::manifest::{Manifest, Method, RunSpec, ScriptedRow, Status};
use crate::policy::{ActorPolicy, Policy, TwoStage};
use crate::rollout::{rollout, trace_csv};
use crate::runner::{self, RunError, RunOptions};
use crate::scenario::Scenario;

/// The lock file of a profile.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lock {
    /// Manifest path (as given) → the runs it needs.
    pub manifests: BTreeMap<String, Vec<String>>,
    /// Run name → its artifacts.
    pub runs: BTreeMap<String, LockedRun>,
    /// Artifacts derived from several runs (Table 7's whole-period metrics), by path under the
    /// profile's folder.
    #[serde(default)]
    pub derived: BTreeMap<String, Artifact>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LockedRun {
    /// sha256 of the canonical training spec (the name ends with its first 12 hex).
    pub spec_sha256: String,
    /// File name → hash and size. `provenance.yaml` is left out: its wall time differs from one
    /// making of the run to the next (verify does not count it as an extra file).
    pub artifacts: BTreeMap<String, Artifact>,
}

#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Artifact {
    pub sha256: String,
    pub size: u64,
}

/// The artifacts a finished run is made of, all hashed.
pub const ARTIFACTS: [&str; 6] = [
    runner::ACTOR_FILE,
    runner::CRITICS_FILE,
    runner::EPISODES_FILE,
    runner::Q_FILE,
    "metrics.yaml",
    "spec.yaml",
];

#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error(transparent)]
    Run(#[from] RunError),
    #[error("{}: {message}", file.display())]
    File { file: PathBuf, message: String },
}

fn file_error(file: &Path, message: impl std::fmt::Display) -> StoreError {
    StoreError::File {
        file: file.to_path_buf(),
        message: message.to_string(),
    }
}

/// sha256 and size of a file.
pub fn hash_file(path: &Path) -> Result<Artifact, StoreError> {
    let bytes = std::fs::read(path).map_err(|e| file_error(path, e))?;
    Ok(Artifact {
        sha256: format!("{:x}", Sha256::digest(&bytes)),
        size: bytes.len() as u64,
    })
}

/// The advisory lock file of a profile: `repro run` holds it while it makes and records runs.
pub const STORE_LOCK: &str = ".store-lock";

pub fn lock_path(results: &Path, profile: &str) -> PathBuf {
    results.join(profile).join("repro.lock")
}

/// A lock that must exist: a missing one is an error (nothing locked is nothing to compare).
pub fn load_lock(path: &Path) -> Result<Lock, StoreError> {
    if !path.is_file() {
        return Err(file_error(path, "no such lock"));
    }
    read_lock(path)
}

/// The lock at `path`, or an empty one where none was written yet.
pub fn read_lock(path: &Path) -> Result<Lock, StoreError> {
    match std::fs::read_to_string(path) {
        Ok(text) => serde_yaml::from_str(&text).map_err(|e| file_error(path, e)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(Lock::default()),
        Err(e) => Err(file_error(path, e)),
    }
}

/// A profile's advisory lock, held while the value lives (the OS drops it if the process dies).
pub struct ProfileLock {
    _file: std::fs::File,
}

/// Takes the advisory lock of `profile_dir`, waiting (and saying for whom) while another
/// process holds it, so that two `repro run`s on one store never train the same run twice or
/// lose each other's entries in `repro.lock`.
pub fn lock_profile(profile_dir: &Path) -> Result<ProfileLock, StoreError> {
    use std::io::Write as _;
    std::fs::create_dir_all(profile_dir).map_err(|e| file_error(profile_dir, e))?;
    let path = profile_dir.join(STORE_LOCK);
    let mut file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(|e| file_error(&path, e))?;
    match file.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            let holder = std::fs::read_to_string(&path).unwrap_or_default();
            eprintln!(
                "{}: another repro holds this profile ({}); waiting for it to finish",
                profile_dir.display(),
                holder.trim()
            );
            file.lock().map_err(|e| file_error(&path, e))?;
        }
        Err(std::fs::TryLockError::Error(e)) => return Err(file_error(&path, e)),
    }
    let holder = format!(
        "pid {}: {}\n",
        std::process::id(),
        std::env::args_os()
            .map(|a| a.to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join(" ")
    );
    file.set_len(0)
        .and_then(|()| file.write_all(holder.as_bytes()))
        .map_err(|e| file_error(&path, e))?;
    Ok(ProfileLock { _file: file })
}

/// A finished run is reused only if its artifacts are the ones the lock recorded: a mismatch is
/// an error naming the file, or, with `remake`, the run is removed to be made again. A finished
/// run the lock does not know (copied in from a cluster) is taken as it is.
fn check_reused(
    runs: &[RunSpec],
    root: &Path,
    lock: &Lock,
    remake: bool,
) -> Result<(), StoreError> {
    for r in runs {
        let dir = root.join(&r.name);
        let Some(locked) = lock.runs.get(&r.name) else {
            continue;
        };
        if Status::of(&dir) != Status::Done {
            continue;
        }
        for (file, want) in &locked.artifacts {
            let Some(problem) = check_artifact(&dir.join(file), want)? else {
                continue;
            };
            if !remake {
                return Err(file_error(
                    &dir.join(file),
                    format!(
                        "not reused: {problem}; restore it, or pass --remake to make run {} again",
                        r.name
                    ),
                ));
            }
            eprintln!("remaking {}: {problem}", r.name);
            std::fs::remove_dir_all(&dir).map_err(|e| file_error(&dir, e))?;
            break;
        }
    }
    Ok(())
}

/// What `run` did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunReport {
    pub made: Vec<String>,
    pub reused: Vec<String>,
}

/// Makes every run `manifest` needs under `profile` that is not done, `jobs` at a time (one
/// thread each; results do not depend on `jobs`), then records the manifest's runs in the lock.
pub fn run(
    manifest_path: &Path,
    manifest: &Manifest,
    profile: &str,
    results: &Path,
    jobs: usize,
    remake: bool,
) -> Result<RunReport, StoreError> {
    let _held = lock_profile(&results.join(profile))?;
    // Temporary files of a killed `repro run` (the lock, derived files) go before anything.
    let profile_dir = results.join(profile);
    crate::io::remove_stale_temps(&profile_dir);
    for rel in names_in(&profile_dir.join("derived")) {
        crate::io::remove_stale_temps(&profile_dir.join("derived").join(rel));
    }
    let runs = manifest.resolve(profile);
    let root = results.join(profile).join("runs");
    check_reused(
        &runs,
        &root,
        &read_lock(&lock_path(results, profile))?,
        remake,
    )?;
    let (todo, reused): (Vec<&RunSpec>, Vec<&RunSpec>) = runs
        .iter()
        .partition(|r| Status::of(&root.join(&r.name)) != Status::Done);
    eprintln!(
        "{}: profile {profile}: {} runs, {} to make, {} reused; estimate {} on {} jobs",
        manifest_path.display(),
        runs.len(),
        todo.len(),
        reused.len(),
        fmt_duration(estimate_all(&todo) / jobs.clamp(1, todo.len().max(1)) as f64),
        jobs.max(1)
    );
    let queue = Mutex::new(todo.clone());
    // Overall progress: runs finished, and the estimate of what is left (queued and running).
    let started = std::time::Instant::now();
    let finished = Mutex::new(0usize);
    let failure: Mutex<Option<StoreError>> = Mutex::new(None);
    std::thread::scope(|s| {
        for _ in 0..jobs.max(1).min(todo.len().max(1)) {
            s.spawn(|| loop {
                let Some(r) = queue.lock().expect("queue").pop() else {
                    break;
                };
                if failure.lock().expect("failure").is_some() {
                    break;
                }
                let opts = RunOptions {
                    threads: 1,
                    checkpoint_every: 10_000,
                    progress: jobs <= 1,
                    ..RunOptions::default()
                };
                let dir = root.join(&r.name);
                match runner::train_and_evaluate(
                    &r.train,
                    &dir,
                    &opts,
                    r.eval_episodes,
                    r.eval_seed,
                ) {
                    Ok(_) => {
                        let mut done = finished.lock().expect("finished");
                        *done += 1;
                        let left = estimate_all(&todo[..todo.len() - *done]) / jobs.max(1) as f64;
                        eprintln!(
                            "made {} ({} of {}, {} so far, {} left)",
                            r.name,
                            *done,
                            todo.len(),
                            fmt_duration(started.elapsed().as_secs_f64()),
                            fmt_duration(left)
                        );
                    }
                    Err(e) => {
                        failure.lock().expect("failure").get_or_insert(e.into());
                    }
                }
            });
        }
    });
    if let Some(e) = failure.into_inner().expect("failure") {
        return Err(e);
    }
    let lock_file = lock_path(results, profile);
    let mut lock = read_lock(&lock_file)?;
    let names: Vec<String> = runs.iter().map(|r| r.name.clone()).collect();
    for r in &runs {
        let dir = root.join(&r.name);
        let mut artifacts = BTreeMap::new();
        for name in ARTIFACTS {
            artifacts.insert(name.to_string(), hash_file(&dir.join(name))?);
        }
        lock.runs.insert(
            r.name.clone(),
            LockedRun {
                spec_sha256: r.id.clone(),
                artifacts,
            },
        );
    }
    let world = manifest.world_config(profile);
    for rel in derive(
        manifest_path,
        manifest,
        &runs,
        &world,
        &results.join(profile),
    )? {
        let hash = hash_file(&results.join(profile).join(&rel))?;
        lock.derived.insert(rel, hash);
    }
    lock.manifests
        .insert(manifest_path.display().to_string(), names);
    crate::io::write_yaml(&lock_file, &lock).map_err(|e| file_error(&lock_file, e))?;
    Ok(RunReport {
        made: todo.iter().map(|r| r.name.clone()).collect(),
        reused: reused.iter().map(|r| r.name.clone()).collect(),
    })
}

/// Table 7: every whole-period method of `manifest`, per seed, on the same episodes (the
/// evaluation seed), written as `derived/<paper item>/<method>-s<seed>.metrics.yaml` under
/// `profile_dir`; Figures 9–10: a trace of each of the manifest's scenarios per method and seed,
/// `derived/<paper item>/<scenario>-<method>-s<seed>.csv`. Returns the paths relative to
/// `profile_dir`. Everything runs in the profile's world `cfg`.
fn derive(
    manifest_path: &Path,
    manifest: &Manifest,
    runs: &[RunSpec],
    cfg: &EnvConfig,
    profile_dir: &Path,
) -> Result<Vec<String>, StoreError> {
    let mut written = derive_scripted(manifest, runs, cfg, profile_dir)?;
    written.extend(derive_whole_period(
        manifest_path,
        manifest,
        runs,
        cfg,
        profile_dir,
    )?);
    Ok(written)
}

/// The path under a profile's folder of what is derived for `manifest`: `derived/table7/…`.
pub fn derived_dir(manifest: &Manifest) -> String {
    format!(
        "derived/{}",
        manifest.reproduces.paper.to_lowercase().replace(' ', "")
    )
}

/// The metrics file of a scripted row, relative to the profile's folder.
pub fn scripted_metrics_path(manifest: &Manifest, row: &ScriptedRow) -> String {
    format!(
        "{}/scripted-{}.metrics.yaml",
        derived_dir(manifest),
        row.policy.name()
    )
}

/// The metrics file of a whole-period method for one seed, relative to the profile's folder.
pub fn method_metrics_path(manifest: &Manifest, method: Method, seed: u64) -> String {
    format!(
        "{}/{}-s{seed}.metrics.yaml",
        derived_dir(manifest),
        method.name()
    )
}

/// The trace of a whole-period method from a fixed start, relative to the profile's folder.
pub fn trace_path(manifest: &Manifest, scenario: &Path, method: Method, seed: u64) -> String {
    let name = scenario.file_stem().unwrap_or_default().to_string_lossy();
    format!(
        "{}/{name}-{}-s{seed}.csv",
        derived_dir(manifest),
        method.name()
    )
}

/// The scripted rows: each controller on episodes `0..episodes` of the evaluation seed in the
/// profile's world. Made once; a file already there is kept (it depends on no training run).
fn derive_scripted(
    manifest: &Manifest,
    runs: &[RunSpec],
    cfg: &EnvConfig,
    profile_dir: &Path,
) -> Result<Vec<String>, StoreError> {
    let eval_seed = runs.first().map_or(0, |r| r.eval_seed);
    let mut written = Vec::new();
    for row in &manifest.scripted {
        let rel = scripted_metrics_path(manifest, row);
        let file = profile_dir.join(&rel);
        if !file.exists() {
            let cfg = *cfg;
            let spec = EvalSpec {
                task: row.task,
                cfg,
                max_steps: row.task.default_max_steps(),
                seed: eval_seed,
                episodes: row.episodes,
                threads: 2,
                batch: 256,
            };
            let policy = row.policy.spec();
            let records =
                evaluate(&spec, &|| policy.build(&cfg, eval_seed)).map_err(RunError::from)?;
            crate::io::write_yaml(&file, &Metrics::of(&records))
                .map_err(|e| file_error(&file, e))?;
            eprintln!("made {rel}");
        }
        written.push(rel);
    }
    Ok(written)
}

fn derive_whole_period(
    manifest_path: &Path,
    manifest: &Manifest,
    runs: &[RunSpec],
    cfg: &EnvConfig,
    profile_dir: &Path,
) -> Result<Vec<String>, StoreError> {
    let Some(wp) = &manifest.whole_period else {
        return Ok(Vec::new());
    };
    let actor = |task: Task, seed: u64| -> Result<ActorPolicy, StoreError> {
        let run = runs
            .iter()
            .find(|r| {
                r.train.task == task && r.train.algorithm == wp.algorithm && r.train.seed == seed
            })
            .expect("validation guarantees the runs");
        let file = profile_dir
            .join("runs")
            .join(&run.name)
            .join(runner::ACTOR_FILE);
        let policy = ActorPolicy::load(&file).map_err(RunError::from)?;
        policy
            .check_world(cfg)
            .map_err(|message| file_error(&file, message))?;
        Ok(policy)
    };
    let mut written = Vec::new();
    for seed in crate::manifest::seeds(runs) {
        let (episodes, eval_seed) = runs
            .iter()
            .find(|r| r.train.seed == seed)
            .map(|r| (r.eval_episodes, r.eval_seed))
            .expect("a run per seed");
        for &method in &wp.methods {
            let policy: Box<dyn Fn() -> Box<dyn Policy> + Sync> = match method {
                Method::TwoStage => {
                    let (search, tracking) =
                        (actor(Task::Search, seed)?, actor(Task::Tracking, seed)?);
                    Box::new(move || {
                        Box::new(TwoStage::new(
                            Box::new(search.clone()),
                            Box::new(tracking.clone()),
                        ))
                    })
                }
                Method::SingleStage => {
                    let single = actor(Task::SingleStage, seed)?;
                    Box::new(move || Box::new(single.clone()))
                }
            };
            let spec = EvalSpec {
                task: Task::WholePeriod,
                cfg: *cfg,
                max_steps: Task::WholePeriod.default_max_steps(),
                seed: eval_seed,
                episodes,
                threads: 2,
                batch: 256,
            };
            let metrics = Metrics::of(&evaluate(&spec, policy.as_ref()).map_err(RunError::from)?);
            let rel = method_metrics_path(manifest, method, seed);
            let file = profile_dir.join(&rel);
            crate::io::write_yaml(&file, &metrics).map_err(|e| file_error(&file, e))?;
            written.push(rel);
            // Figures 9–10: one trace per fixed start (the format of `repro rollout`).
            for scenario in &manifest.scenarios {
                let path = manifest_path
                    .parent()
                    .unwrap_or(Path::new(""))
                    .join(scenario);
                let s = Scenario::load(&path, cfg).map_err(|e| file_error(&path, e))?;
                let mut env = Env::new(s.task, *cfg, s.max_steps);
                env.reset_to(&s.start);
                let rows = rollout(&mut env, 0, policy().as_mut());
                let rel = trace_path(manifest, scenario, method, seed);
                let file = profile_dir.join(&rel);
                crate::io::write_atomic(&file, trace_csv(&rows).as_bytes())
                    .map_err(|e| file_error(&file, e))?;
                written.push(rel);
            }
        }
    }
    Ok(written)
}

/// A rough time for a training run on one thread of this project's machine: per update a fixed
/// 0.3 ms plus its FLOPs at 38 GFLOP/s (docs/PERFORMANCE.md), per env step a batch-1 actor
/// forward and the simulator, ~50 µs.
fn estimate_seconds(spec: &crate::train::TrainSpec) -> f64 {
    let updates = spec.steps.saturating_sub(spec.warmup) as f64;
    let flops = spec.agent.update_flops(spec.task.obs_dim(), spec.batch);
    updates * (3e-4 + flops / 38e9) + spec.steps as f64 * 5e-5
}

/// A duration as a person reads it: "under a minute", "about 12 min", "3 h 05 min", "64 days".
pub fn fmt_duration(seconds: f64) -> String {
    let minutes = (seconds.max(0.0) / 60.0).round() as u64;
    match minutes {
        0 => "under a minute".to_string(),
        1..=59 => format!("about {minutes} min"),
        60..=2879 => format!("{} h {:02} min", minutes / 60, minutes % 60),
        _ => format!("{:.0} days", minutes as f64 / 1440.0),
    }
}

/// `estimate_seconds` summed over `runs`; 0.0 for none (an empty float `sum` is −0.0, which
/// prints as "-0.0 min").
pub fn estimate_all(runs: &[&RunSpec]) -> f64 {
    runs.iter()
        .map(|r| estimate_seconds(&r.train))
        .fold(0.0, |a, b| a + b)
}

/// What may sit at a profile's top level beside what the lock lists: the report's outputs (not
/// locked: `repro report` remakes them from the locked artifacts) and the store's advisory lock.
const PROFILE_ENTRIES: [&str; 8] = [
    "repro.lock",
    ".report-staging",
    "runs",
    "derived",
    "REPORT.md",
    "tables",
    "figures",
    STORE_LOCK,
];

/// Every file under `dir`, relative to it, sorted; none if it does not exist.
fn files_under(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(listing) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in listing.filter_map(|e| e.ok()) {
            let path = e.path();
            if path.is_dir() {
                stack.push(path);
            } else if let Ok(rel) = path.strip_prefix(dir) {
                out.push(rel.to_string_lossy().into_owned());
            }
        }
    }
    out.sort();
    out
}

/// The entries of a folder by name, sorted; none if it does not exist.
fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|l| {
            l.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// Checks one file against its locked hash: a line for a missing or mismatching file.
fn check_artifact(path: &Path, want: &Artifact) -> Result<Option<String>, StoreError> {
    if !path.is_file() {
        return Ok(Some(format!("missing: {}", path.display())));
    }
    let got = hash_file(path)?;
    Ok((&got != want).then(|| {
        format!(
            "mismatch: {} has sha256 {} ({} bytes), the lock says {} ({} bytes)",
            path.display(),
            got.sha256,
            got.size,
            want.sha256,
            want.size
        )
    }))
}

/// Re-hashes one profile's artifacts against its lock: one line per missing or mismatching
/// file, per file or folder the lock does not know (in `runs/`, `derived/`, a run's folder or
/// the profile's top level), and per run whose spec does not hash to its locked id and name.
pub fn verify_profile(profile_dir: &Path) -> Result<Vec<String>, StoreError> {
    let lock_file = profile_dir.join("repro.lock");
    if !lock_file.is_file() {
        return Err(file_error(
            &lock_file,
            "no lock: nothing here has been made by `repro run`",
        ));
    }
    let lock = read_lock(&lock_file)?;
    let mut problems = Vec::new();
    for name in names_in(profile_dir) {
        if !PROFILE_ENTRIES.contains(&name.as_str()) {
            problems.push(format!("extra: {}", profile_dir.join(name).display()));
        }
    }
    let derived = profile_dir.join("derived");
    for rel in files_under(&derived) {
        if !lock.derived.contains_key(&format!("derived/{rel}")) {
            problems.push(format!("extra: {}", derived.join(rel).display()));
        }
    }
    for (rel, want) in &lock.derived {
        problems.extend(check_artifact(&profile_dir.join(rel), want)?);
    }
    let runs = profile_dir.join("runs");
    for name in names_in(&runs) {
        if !lock.runs.contains_key(&name) {
            problems.push(format!(
                "extra: {} (a run the lock does not list)",
                runs.join(name).display()
            ));
        }
    }
    for (name, run) in &lock.runs {
        let dir = runs.join(name);
        for (file, want) in &run.artifacts {
            problems.extend(check_artifact(&dir.join(file), want)?);
        }
        for f in files_under(&dir) {
            if !run.artifacts.contains_key(&f) && f != "provenance.yaml" {
                problems.push(format!("extra: {}", dir.join(f).display()));
            }
        }
        // The run's identity: its spec hashes to the locked id, which its name ends with.
        let spec = dir.join("spec.yaml");
        if let Ok(bytes) = std::fs::read(&spec) {
            let id = format!("{:x}", Sha256::digest(&bytes));
            if id != run.spec_sha256
                || !name.ends_with(&run.spec_sha256[..12.min(run.spec_sha256.len())])
            {
                problems.push(format!(
                    "mismatch: {} hashes to spec id {id}; the lock says {} for run {name}",
                    spec.display(),
                    run.spec_sha256
                ));
            }
        }
    }
    Ok(problems)
}

/// `verify_profile` for every profile under `results` that has a lock; a profile folder with
/// runs but no lock is a problem too, and a results folder with no lock at all is an error
/// (nothing verified is not a pass).
pub fn verify(results: &Path) -> Result<Vec<String>, StoreError> {
    let mut problems = Vec::new();
    let mut verified = 0;
    for name in names_in(results) {
        let profile = results.join(&name);
        if profile.join("repro.lock").is_file() {
            problems.extend(verify_profile(&profile)?);
            verified += 1;
        } else if profile.join("runs").is_dir() {
            problems.push(format!(
                "unlocked: {} holds runs but no repro.lock",
                profile.display()
            ));
        }
    }
    if verified == 0 {
        return Err(file_error(
            results,
            "no profile here has a repro.lock: nothing to verify",
        ));
    }
    Ok(problems)
}

/// The entries in which two locks differ: each run's and derived artifact's hash, and the
/// manifests' run lists.
pub fn compare_locks(golden: &Lock, made: &Lock) -> Vec<String> {
    let mut diffs = Vec::new();
    let mut names: Vec<&String> = golden.runs.keys().chain(made.runs.keys()).collect();
    names.sort();
    names.dedup();
    for name in names {
        match (golden.runs.get(name), made.runs.get(name)) {
            (Some(g), Some(m)) => {
                for (file, want) in &g.artifacts {
                    if m.artifacts.get(file) != Some(want) {
                        diffs.push(format!("run {name}: {file} differs"));
                    }
                }
            }
            (Some(_), None) => diffs.push(format!("run {name}: only in the golden lock")),
            (None, _) => diffs.push(format!("run {name}: not in the golden lock")),
        }
    }
    let mut rels: Vec<&String> = golden.derived.keys().chain(made.derived.keys()).collect();
    rels.sort();
    rels.dedup();
    for rel in rels {
        if golden.derived.get(rel) != made.derived.get(rel) {
            diffs.push(format!("derived {rel} differs"));
        }
    }
    if golden.manifests != made.manifests {
        diffs.push("the manifests' run lists differ".to_string());
    }
    diffs
}

/// The kernels recorded in the provenance of a profile's runs (bit-exactness holds per kernel).
pub fn recorded_kernels(profile_dir: &Path) -> Result<Vec<String>, StoreError> {
    let lock = load_lock(&profile_dir.join("repro.lock"))?;
    let mut kernels = Vec::new();
    for name in lock.runs.keys() {
        let file = profile_dir.join("runs").join(name).join("provenance.yaml");
        let text = std::fs::read_to_string(&file).map_err(|e| file_error(&file, e))?;
        let p: crate::provenance::Provenance =
            serde_yaml::from_str(&text).map_err(|e| file_error(&file, e))?;
        kernels.push(p.kernel);
    }
    kernels.sort();
    kernels.dedup();
    Ok(kernels)
}

/// Re-evaluates the final actor of every run the locked manifests of `profile` need, on its
/// evaluation episodes, and returns the runs whose metrics differ from their `metrics.yaml`,
/// byte for byte. Manifest paths are the lock's, relative to the working directory.
pub fn reevaluate(results: &Path, profile: &str) -> Result<Vec<String>, StoreError> {
    let profile_dir = results.join(profile);
    let lock_file = lock_path(results, profile);
    if !lock_file.is_file() {
        return Err(file_error(&lock_file, "no lock: nothing to re-evaluate"));
    }
    let lock = read_lock(&lock_file)?;
    let mut runs: BTreeMap<String, RunSpec> = BTreeMap::new();
    for manifest in lock.manifests.keys() {
        let m =
            Manifest::load(Path::new(manifest)).map_err(|e| file_error(Path::new(manifest), e))?;
        runs.extend(m.resolve(profile).into_iter().map(|r| (r.name.clone(), r)));
    }
    if runs.is_empty() {
        return Err(file_error(
            &lock_file,
            "its manifests need no runs: nothing to re-evaluate",
        ));
    }
    let mut problems = Vec::new();
    for (name, r) in &runs {
        let dir = profile_dir.join("runs").join(name);
        let actor = ActorPolicy::load(&dir.join(runner::ACTOR_FILE)).map_err(RunError::from)?;
        let file = dir.join("metrics.yaml");
        let committed = std::fs::read_to_string(&file).map_err(|e| file_error(&file, e))?;
        // A run shared by manifests with different evaluation counts was evaluated by the one
        // that made it: take the count from its metrics.
        let episodes = serde_yaml::from_str::<Metrics>(&committed)
            .map_err(|e| file_error(&file, e))?
            .episodes;
        let metrics = runner::evaluate_actor(&r.train, &actor, episodes, r.eval_seed, 2)?;
        let made = serde_yaml::to_string(&metrics).map_err(|e| file_error(&dir, e))?;
        if made != committed {
            problems.push(format!(
                "{}: the actor re-evaluated gives other metrics than these",
                file.display()
            ));
        }
    }
    Ok(problems)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_a_person_would() {
        for (seconds, want) in [
            (-0.0, "under a minute"),
            (29.0, "under a minute"),
            (754.0, "about 13 min"),
            (3600.0 * 3.0 + 300.0, "3 h 05 min"),
            (92427.1 * 60.0, "64 days"),
        ] {
            assert_eq!(fmt_duration(seconds), want, "{seconds} s");
        }
    }

    fn artifact(sha: &str) -> Artifact {
        Artifact {
            sha256: sha.into(),
            size: 1,
        }
    }

    fn lock(actor: &str, derived: &str) -> Lock {
        let mut l = Lock::default();
        l.manifests
            .insert("experiments/table6.yaml".into(), vec!["run-a".into()]);
        l.runs.insert(
            "run-a".into(),
            LockedRun {
                spec_sha256: "s".into(),
                artifacts: [("actor.safetensors".to_string(), artifact(actor))].into(),
            },
        );
        l.derived
            .insert("derived/t/x.yaml".into(), artifact(derived));
        l
    }

    #[test]
    fn compare_locks_names_each_difference() {
        let golden = lock("aa", "dd");
        assert!(compare_locks(&golden, &golden.clone()).is_empty());
        assert_eq!(
            compare_locks(&golden, &lock("ab", "dd")),
            ["run run-a: actor.safetensors differs"]
        );
        assert_eq!(
            compare_locks(&golden, &lock("aa", "de")),
            ["derived derived/t/x.yaml differs"]
        );
        let mut extra = golden.clone();
        extra
            .runs
            .insert("run-b".into(), golden.runs["run-a"].clone());
        assert_eq!(
            compare_locks(&golden, &extra),
            ["run run-b: not in the golden lock"]
        );
        assert_eq!(
            compare_locks(&extra, &golden),
            ["run run-b: only in the golden lock"]
        );
    }
}
