//! Making a manifest's results: the runs it needs under a profile (a queue over `jobs`
//! threads, reusing what is done and matches the lock), what is derived from them (Table 7's
//! whole-period metrics, Figures 9–10's traces, the scripted yardsticks), the lock recorded
//! under the profile's advisory lock, run-time estimates, and the re-evaluation of committed
//! actors. The lock itself is `lock`; every path is `layout`'s.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::env::{Env, EnvConfig, Task};
use crate::eval::{evaluate, EvalSpec, Metrics};
use crate::layout::{
    self, lock_path, method_metrics_path, scripted_metrics_path, trace_path, Status, ACTOR_FILE,
    ARTIFACTS, METRICS_FILE,
};
use crate::lock::{
    check_artifact, hash_file, lock_profile, names_in, read_lock, Lock, LockError, LockedRun,
};
use crate::manifest::{Manifest, Method, RunSpec};
use crate::policy::{ActorPolicy, Policy, TwoStage};
use crate::rollout::{rollout, trace_csv};
use crate::runner::{self, RunError, RunOptions};
use crate::scenario::Scenario;

#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Lock(#[from] LockError),
    #[error("{}: {message}", file.display())]
    File { file: PathBuf, message: String },
}

fn file_error(file: &Path, message: impl std::fmt::Display) -> StoreError {
    StoreError::File {
        file: file.to_path_buf(),
        message: message.to_string(),
    }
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
    let profile_dir = results.join(profile);
    let _held = lock_profile(&profile_dir)?;
    // Temporary files of a killed `repro run` (the lock, derived files) go before anything.
    crate::io::remove_stale_temps(&profile_dir);
    for rel in names_in(&profile_dir.join("derived")) {
        crate::io::remove_stale_temps(&profile_dir.join("derived").join(rel));
    }
    let runs = manifest.resolve(profile);
    let root = layout::runs_dir(results, profile);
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
    for rel in derive(manifest_path, manifest, &runs, &world, &profile_dir)? {
        let hash = hash_file(&profile_dir.join(&rel))?;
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
        let file = profile_dir.join("runs").join(&run.name).join(ACTOR_FILE);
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
        let actor = ActorPolicy::load(&dir.join(ACTOR_FILE)).map_err(RunError::from)?;
        let file = dir.join(METRICS_FILE);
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
}
