//! What a manifest derives from its runs: Table 7's whole-period metrics, Figures 9–10's
//! traces and the scripted yardsticks, all in the profile's world.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{file_error, MakeError};
use crate::make::runner::{self, RunError, EVAL_BATCH, EVAL_THREADS};
use repro_experiment::manifest::{Manifest, Method};
use repro_experiment::runs::RunSpec;
use repro_learn::eval::rollout::{rollout, trace_csv};
use repro_learn::eval::{evaluate, EvalSpec, Metrics};
use repro_learn::policy::{ActorPolicy, Policy, TwoStage};
use repro_sim::env::{Env, EnvConfig, Task};
use repro_sim::scenario::Scenario;
use repro_store::layout::{
    method_inputs_path, method_metrics_path, outcomes_beside, scripted_metrics_path, trace_path,
    ACTOR_FILE,
};
use repro_store::lock::{hash_file, Artifact};
use repro_store::progress::{Event, Sink};

/// Table 7: every whole-period method of `manifest`, per seed, on the same episodes (the
/// evaluation seed), written as `derived/<paper item>/<method>-s<seed>.metrics.yaml` under
/// `profile_dir`; Figures 9–10: a trace of each of the manifest's scenarios per method and seed,
/// `derived/<paper item>/<scenario>-<method>-s<seed>.csv`. Returns the paths relative to
/// `profile_dir`. Everything runs in the profile's world `cfg`.
///
/// What is already there is reused when its inputs are the ones that made it and its bytes are
/// the ones `locked` (the profile's lock) recorded: a scripted row by its name (which holds the
/// world) and its metrics' protocol, a whole-period method by its inputs file (the sha256 of
/// every actor it ran, the episodes, the seed, the world and the scenarios).
pub(super) fn derive(
    manifest_path: &Path,
    manifest: &Manifest,
    runs: &[RunSpec],
    cfg: &EnvConfig,
    profile_dir: &Path,
    locked: &BTreeMap<String, Artifact>,
    progress: &Sink,
) -> Result<Vec<String>, MakeError> {
    let is_locked = |rel: &str| -> Result<bool, MakeError> {
        let file = profile_dir.join(rel);
        Ok(match locked.get(rel) {
            Some(want) if file.is_file() => hash_file(&file)? == *want,
            _ => false,
        })
    };
    let mut written = derive_scripted(manifest, runs, cfg, profile_dir, &is_locked, progress)?;
    written.extend(derive_whole_period(
        manifest_path,
        manifest,
        runs,
        cfg,
        profile_dir,
        &is_locked,
        progress,
    )?);
    Ok(written)
}

/// Whether `rel` under the profile's folder holds the bytes the lock recorded.
type IsLocked<'a> = dyn Fn(&str) -> Result<bool, MakeError> + 'a;

/// The metrics in `file`, if they parse and were evaluated on `episodes` episodes of `seed`.
fn metrics_of(file: &Path, episodes: u64, seed: u64) -> Option<Metrics> {
    let text = repro_io::read_regular_text(file, repro_io::MAX_INPUT_BYTES).ok()?;
    serde_yaml::from_str::<Metrics>(&text)
        .ok()
        .filter(|m| m.episodes == episodes && m.seed == seed)
}

/// The scripted rows: each controller on episodes `0..episodes` of the evaluation seed in the
/// profile's world (as the row's task reads it). Made once per world and protocol: a locked
/// file of the same episodes and seed is kept (it depends on no training run, and its name
/// holds the world).
fn derive_scripted(
    manifest: &Manifest,
    runs: &[RunSpec],
    cfg: &EnvConfig,
    profile_dir: &Path,
    is_locked: &IsLocked,
    progress: &Sink,
) -> Result<Vec<String>, MakeError> {
    let eval_seed = runs.first().map_or(0, |r| r.eval_seed);
    let mut written = Vec::new();
    for row in &manifest.scripted {
        let rel = scripted_metrics_path(
            &manifest.reproduces.stem(),
            row.policy.name(),
            row.world_tag(cfg).as_deref(),
        );
        let file = profile_dir.join(&rel);
        let outcomes_rel = outcomes_beside(&rel);
        let kept = is_locked(&rel)?
            && is_locked(&outcomes_rel)?
            && metrics_of(&file, row.episodes, eval_seed).is_some();
        if !kept {
            progress(&Event::Note(format!(
                "deriving {rel}: {} on {} episodes",
                row.policy.name(),
                row.episodes
            )));
            let cfg = cfg.for_task(row.task);
            let spec = EvalSpec {
                task: row.task,
                cfg,
                max_steps: row.task.default_max_steps(),
                seed: eval_seed,
                episodes: row.episodes,
                threads: EVAL_THREADS,
                batch: EVAL_BATCH,
            };
            let policy = row.policy.spec();
            let records =
                evaluate(&spec, &|| policy.build(&cfg, eval_seed)).map_err(RunError::from)?;
            let outcomes = profile_dir.join(&outcomes_rel);
            let metrics = repro_outcomes::record(&outcomes, &records, eval_seed)
                .map_err(|e| file_error(&outcomes, e))?;
            repro_io::write_yaml(&file, &metrics).map_err(|e| file_error(&file, e))?;
            progress(&Event::Note(format!("made {rel}")));
        }
        written.push(outcomes_rel);
        written.push(rel);
    }
    Ok(written)
}

/// What made a whole-period method's artifacts of one seed: reused only while it is the same.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct WholePeriodInputs {
    /// sha256 of each actor the controller runs, by task.
    actors: BTreeMap<String, String>,
    episodes: u64,
    eval_seed: u64,
    world: EnvConfig,
    /// sha256 of each fixed-start scenario file traced, by the path the manifest gives.
    scenarios: BTreeMap<String, String>,
}

fn derive_whole_period(
    manifest_path: &Path,
    manifest: &Manifest,
    runs: &[RunSpec],
    cfg: &EnvConfig,
    profile_dir: &Path,
    is_locked: &IsLocked,
    progress: &Sink,
) -> Result<Vec<String>, MakeError> {
    let Some(wp) = &manifest.whole_period else {
        return Ok(Vec::new());
    };
    let run_of = |task: Task, seed: u64| {
        runs.iter()
            .find(|r| {
                r.train.task == task && r.train.algorithm == wp.algorithm && r.train.seed == seed
            })
            .expect("validation guarantees the runs")
    };
    let actor_file = |task: Task, seed: u64| {
        profile_dir
            .join(repro_store::layout::RUNS_DIR)
            .join(&run_of(task, seed).name)
            .join(ACTOR_FILE)
    };
    // On the kernel the run trained on.
    let actor = |task: Task, seed: u64| -> Result<ActorPolicy, MakeError> {
        let file = actor_file(task, seed);
        let kernel = run_of(task, seed).train.kernel;
        runner::check_kernel(kernel)?;
        let policy = ActorPolicy::load(&file).map_err(RunError::from)?;
        policy
            .check_world(cfg)
            .map_err(|message| file_error(&file, message))?;
        Ok(policy.on(kernel))
    };
    let scenario_path = |scenario: &Path| {
        manifest_path
            .parent()
            .unwrap_or(Path::new(""))
            .join(scenario)
    };
    let mut scenarios = BTreeMap::new();
    for scenario in &manifest.scenarios {
        let path = scenario_path(scenario);
        scenarios.insert(
            scenario.display().to_string(),
            hash_file(&path)
                .map_err(|e| file_error(&path, e.message))?
                .sha256,
        );
    }
    let item = manifest.reproduces.stem();
    let mut written = Vec::new();
    for seed in repro_experiment::runs::seeds(runs) {
        let (episodes, eval_seed) = runs
            .iter()
            .find(|r| r.train.seed == seed)
            .map(|r| (r.eval_episodes, r.eval_seed))
            .expect("a run per seed");
        for &method in &wp.methods {
            let mut actors = BTreeMap::new();
            for &task in method.tasks() {
                let file = actor_file(task, seed);
                actors.insert(task.name().to_string(), hash_file(&file)?.sha256);
            }
            let inputs = WholePeriodInputs {
                actors,
                episodes,
                eval_seed,
                world: *cfg,
                scenarios: scenarios.clone(),
            };
            let metrics_rel = method_metrics_path(&item, method.name(), seed);
            let inputs_rel = method_inputs_path(&item, method.name(), seed);
            let traces: Vec<String> = manifest
                .scenarios
                .iter()
                .map(|scenario| trace_path(&item, scenario, method.name(), seed))
                .collect();
            let outcomes_rel = outcomes_beside(&metrics_rel);
            let outputs: Vec<String> = [
                outcomes_rel.clone(),
                metrics_rel.clone(),
                inputs_rel.clone(),
            ]
            .into_iter()
            .chain(traces.iter().cloned())
            .collect();
            let same_inputs = repro_io::read_regular_text(
                &profile_dir.join(&inputs_rel),
                repro_io::MAX_INPUT_BYTES,
            )
            .ok()
            .and_then(|t| serde_yaml::from_str::<WholePeriodInputs>(&t).ok())
            .is_some_and(|made| made == inputs);
            let mut kept = same_inputs
                && metrics_of(&profile_dir.join(&metrics_rel), episodes, eval_seed).is_some();
            for rel in &outputs {
                kept = kept && is_locked(rel)?;
            }
            if kept {
                written.extend(outputs);
                continue;
            }
            progress(&Event::Note(format!(
                "deriving {metrics_rel}: {} on {episodes} whole-period episodes{}",
                method.name(),
                if traces.is_empty() {
                    String::new()
                } else {
                    format!(" and {}", repro_io::count_of(traces.len(), "trace"))
                }
            )));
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
                threads: EVAL_THREADS,
                batch: EVAL_BATCH,
            };
            let records = evaluate(&spec, policy.as_ref()).map_err(RunError::from)?;
            let outcomes = profile_dir.join(&outcomes_rel);
            let metrics = repro_outcomes::record(&outcomes, &records, eval_seed)
                .map_err(|e| file_error(&outcomes, e))?;
            let file = profile_dir.join(&metrics_rel);
            repro_io::write_yaml(&file, &metrics).map_err(|e| file_error(&file, e))?;
            // Figures 9–10: one trace per fixed start (the format of `repro rollout`).
            for (scenario, rel) in manifest.scenarios.iter().zip(&traces) {
                let path = scenario_path(scenario);
                let s = Scenario::load(&path, cfg).map_err(|e| file_error(&path, e))?;
                let mut env = Env::new(s.task, *cfg, s.max_steps);
                env.reset_to(&s.start);
                let rows = rollout(&mut env, 0, policy().as_mut());
                let file = profile_dir.join(rel);
                repro_io::write_atomic(&file, trace_csv(&rows).as_bytes())
                    .map_err(|e| file_error(&file, e))?;
            }
            // Written last: inputs without their outputs are never there.
            let file = profile_dir.join(&inputs_rel);
            repro_io::write_yaml(&file, &inputs).map_err(|e| file_error(&file, e))?;
            written.extend(outputs);
        }
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A derived file is kept only for the protocol it was made on: the same episode count and
    /// evaluation seed.
    #[test]
    fn derived_metrics_are_reused_only_on_their_own_protocol() {
        let dir = repro_io::TempDir::new();
        let file = dir.path().join("scripted-pursuit.metrics.yaml");
        assert!(metrics_of(&file, 0, 3).is_none(), "none made yet");
        repro_io::write_yaml(&file, &Metrics::of(&[], 3)).unwrap();
        assert!(metrics_of(&file, 0, 3).is_some());
        assert!(metrics_of(&file, 10, 3).is_none(), "other episodes");
        assert!(metrics_of(&file, 0, 4).is_none(), "another seed");
        std::fs::write(&file, "not: [metrics").unwrap();
        assert!(metrics_of(&file, 0, 3).is_none(), "unreadable: made again");
    }
}
