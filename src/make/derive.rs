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

/// What deriving one manifest's whole period reads: its runs' actors, its world, its scenarios.
struct WholePeriod<'a> {
    manifest_path: &'a Path,
    manifest: &'a Manifest,
    runs: &'a [RunSpec],
    cfg: &'a EnvConfig,
    profile_dir: &'a Path,
    algorithm: repro_learn::learn::agent::Algorithm,
}

/// A whole-period controller's policy maker.
type MakePolicy = Box<dyn Fn() -> Box<dyn Policy> + Sync>;

impl WholePeriod<'_> {
    fn run_of(&self, task: Task, seed: u64) -> &RunSpec {
        self.runs
            .iter()
            .find(|r| {
                (r.train.task, r.train.algorithm, r.train.seed) == (task, self.algorithm, seed)
            })
            .expect("validation guarantees the runs")
    }

    fn actor_file(&self, task: Task, seed: u64) -> std::path::PathBuf {
        self.profile_dir
            .join(repro_store::layout::RUNS_DIR)
            .join(&self.run_of(task, seed).name)
            .join(ACTOR_FILE)
    }

    /// The actor of `task`'s run of `seed`, on the kernel the run trained on.
    fn actor(&self, task: Task, seed: u64) -> Result<ActorPolicy, MakeError> {
        let file = self.actor_file(task, seed);
        let kernel = self.run_of(task, seed).train.kernel;
        runner::check_kernel(kernel)?;
        let policy = ActorPolicy::load(&file).map_err(RunError::from)?;
        policy
            .check_world(self.cfg)
            .map_err(|message| file_error(&file, message))?;
        Ok(policy.on(kernel))
    }

    fn scenario_path(&self, scenario: &Path) -> std::path::PathBuf {
        self.manifest_path
            .parent()
            .unwrap_or(Path::new(""))
            .join(scenario)
    }

    /// sha256 of each fixed-start scenario file, by the path the manifest gives.
    fn scenario_hashes(&self) -> Result<BTreeMap<String, String>, MakeError> {
        let mut out = BTreeMap::new();
        for scenario in &self.manifest.scenarios {
            let path = self.scenario_path(scenario);
            let hash = hash_file(&path).map_err(|e| file_error(&path, e.message))?;
            out.insert(scenario.display().to_string(), hash.sha256);
        }
        Ok(out)
    }

    /// Whether a method's outputs were made from `inputs` and are locked (then reused).
    fn made(
        &self,
        inputs: &WholePeriodInputs,
        metrics_rel: &str,
        inputs_rel: &str,
        outputs: &[String],
        is_locked: &IsLocked,
    ) -> Result<bool, MakeError> {
        let same_inputs = repro_io::read_regular_text(
            &self.profile_dir.join(inputs_rel),
            repro_io::MAX_INPUT_BYTES,
        )
        .ok()
        .and_then(|t| serde_yaml::from_str::<WholePeriodInputs>(&t).ok())
        .is_some_and(|made| made == *inputs);
        let metrics = self.profile_dir.join(metrics_rel);
        let mut kept =
            same_inputs && metrics_of(&metrics, inputs.episodes, inputs.eval_seed).is_some();
        for rel in outputs {
            kept = kept && is_locked(rel)?;
        }
        Ok(kept)
    }

    /// `method`'s controller on `seed`'s actors.
    fn policy(&self, method: Method, seed: u64) -> Result<MakePolicy, MakeError> {
        Ok(match method {
            Method::TwoStage => {
                let (search, tracking) = (
                    self.actor(Task::Search, seed)?,
                    self.actor(Task::Tracking, seed)?,
                );
                Box::new(move || {
                    Box::new(TwoStage::new(
                        Box::new(search.clone()),
                        Box::new(tracking.clone()),
                    ))
                })
            }
            Method::SingleStage => {
                let single = self.actor(Task::SingleStage, seed)?;
                Box::new(move || Box::new(single.clone()))
            }
        })
    }

    /// Evaluates `policy` on the whole-period episodes of `inputs` and writes its outcomes and
    /// metrics, one trace per fixed start (the format of `repro rollout`; Figures 9–10), and
    /// the inputs last: inputs without their outputs are never there.
    fn make(
        &self,
        policy: &MakePolicy,
        inputs: &WholePeriodInputs,
        metrics_rel: &str,
        inputs_rel: &str,
        traces: &[String],
    ) -> Result<(), MakeError> {
        let spec = EvalSpec {
            task: Task::WholePeriod,
            cfg: *self.cfg,
            max_steps: Task::WholePeriod.default_max_steps(),
            seed: inputs.eval_seed,
            episodes: inputs.episodes,
            threads: EVAL_THREADS,
            batch: EVAL_BATCH,
        };
        let records = evaluate(&spec, policy.as_ref()).map_err(RunError::from)?;
        let outcomes = self.profile_dir.join(outcomes_beside(metrics_rel));
        let metrics = repro_outcomes::record(&outcomes, &records, inputs.eval_seed)
            .map_err(|e| file_error(&outcomes, e))?;
        let file = self.profile_dir.join(metrics_rel);
        repro_io::write_yaml(&file, &metrics).map_err(|e| file_error(&file, e))?;
        for (scenario, rel) in self.manifest.scenarios.iter().zip(traces) {
            let path = self.scenario_path(scenario);
            let s = Scenario::load(&path, self.cfg).map_err(|e| file_error(&path, e))?;
            let mut env = Env::new(s.task, *self.cfg, s.max_steps);
            env.reset_to(&s.start);
            let rows = rollout(&mut env, 0, policy().as_mut());
            let file = self.profile_dir.join(rel);
            repro_io::write_atomic(&file, trace_csv(&rows).as_bytes())
                .map_err(|e| file_error(&file, e))?;
        }
        let file = self.profile_dir.join(inputs_rel);
        repro_io::write_yaml(&file, inputs).map_err(|e| file_error(&file, e))
    }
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
    let whole = WholePeriod {
        manifest_path,
        manifest,
        runs,
        cfg,
        profile_dir,
        algorithm: wp.algorithm,
    };
    let scenarios = whole.scenario_hashes()?;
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
                let file = whole.actor_file(task, seed);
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
            let outputs: Vec<String> = [
                outcomes_beside(&metrics_rel),
                metrics_rel.clone(),
                inputs_rel.clone(),
            ]
            .into_iter()
            .chain(traces.iter().cloned())
            .collect();
            if !whole.made(&inputs, &metrics_rel, &inputs_rel, &outputs, is_locked)? {
                progress(&Event::Note(format!(
                    "deriving {metrics_rel}: {} on {episodes} whole-period episodes{}",
                    method.name(),
                    if traces.is_empty() {
                        String::new()
                    } else {
                        format!(" and {}", repro_io::count_of(traces.len(), "trace"))
                    }
                )));
                let policy = whole.policy(method, seed)?;
                whole.make(&policy, &inputs, &metrics_rel, &inputs_rel, &traces)?;
            }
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
