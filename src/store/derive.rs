//! What a manifest derives from its runs: Table 7's whole-period metrics, Figures 9–10's
//! traces and the scripted yardsticks, all in the profile's world.

use std::path::Path;

use super::{file_error, StoreError};
use crate::env::{Env, EnvConfig, Task};
use crate::eval::rollout::{rollout, trace_csv};
use crate::eval::{evaluate, EvalSpec, Metrics};
use crate::experiment::manifest::{Manifest, Method};
use crate::experiment::runs::RunSpec;
use crate::experiment::scenario::Scenario;
use crate::policy::{ActorPolicy, Policy, TwoStage};
use crate::progress::{Event, Sink};
use crate::store::layout::{method_metrics_path, scripted_metrics_path, trace_path, ACTOR_FILE};
use crate::store::runner::RunError;

/// Table 7: every whole-period method of `manifest`, per seed, on the same episodes (the
/// evaluation seed), written as `derived/<paper item>/<method>-s<seed>.metrics.yaml` under
/// `profile_dir`; Figures 9–10: a trace of each of the manifest's scenarios per method and seed,
/// `derived/<paper item>/<scenario>-<method>-s<seed>.csv`. Returns the paths relative to
/// `profile_dir`. Everything runs in the profile's world `cfg`.
pub(super) fn derive(
    manifest_path: &Path,
    manifest: &Manifest,
    runs: &[RunSpec],
    cfg: &EnvConfig,
    profile_dir: &Path,
    progress: &Sink,
) -> Result<Vec<String>, StoreError> {
    let mut written = derive_scripted(manifest, runs, cfg, profile_dir, progress)?;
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
/// profile's world (as the row's task reads it). Made once per world; a file already there is
/// kept (it depends on no training run, and its name holds the world).
fn derive_scripted(
    manifest: &Manifest,
    runs: &[RunSpec],
    cfg: &EnvConfig,
    profile_dir: &Path,
    progress: &Sink,
) -> Result<Vec<String>, StoreError> {
    let eval_seed = runs.first().map_or(0, |r| r.eval_seed);
    let mut written = Vec::new();
    for row in &manifest.scripted {
        let rel = scripted_metrics_path(manifest, row, cfg);
        let file = profile_dir.join(&rel);
        if !file.exists() {
            let cfg = cfg.for_task(row.task);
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
            progress(&Event::Note(format!("made {rel}")));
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
            .join(crate::store::layout::RUNS_DIR)
            .join(&run.name)
            .join(ACTOR_FILE);
        let policy = ActorPolicy::load(&file).map_err(RunError::from)?;
        policy
            .check_world(cfg)
            .map_err(|message| file_error(&file, message))?;
        Ok(policy)
    };
    let mut written = Vec::new();
    for seed in crate::experiment::runs::seeds(runs) {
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
