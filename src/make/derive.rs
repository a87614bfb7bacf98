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

/// What every derived stage of one manifest's make shares: the manifest and its runs, the
/// profile's world, the profile's folder and what its lock recorded, where progress goes.
pub(super) struct Stage<'a> {
    pub manifest_path: &'a Path,
    pub manifest: &'a Manifest,
    pub runs: &'a [RunSpec],
    /// The profile's world: everything derived runs in it.
    pub cfg: &'a EnvConfig,
    pub profile_dir: &'a Path,
    /// The derived files the profile's lock recorded.
    pub locked: &'a BTreeMap<String, Artifact>,
    pub progress: &'a Sink,
}

impl Stage<'_> {
    /// Table 7: every whole-period method of the manifest, per seed, on the same episodes (the
    /// evaluation seed), written as `derived/<paper item>/<method>-s<seed>.metrics.yaml` under
    /// the profile's folder; Figures 9–10: a trace of each of the manifest's scenarios per
    /// method and seed, `derived/<paper item>/<scenario>-<method>-s<seed>.csv`; the scripted
    /// rows. Returns the paths relative to the profile's folder.
    ///
    /// What is already there is kept by the one reuse rule (`make::kept`): a scripted row's
    /// inputs are its name (which holds the world) and its metrics' protocol, a whole-period
    /// method's its inputs file (the sha256 of every actor it ran, the episodes, the seed, the
    /// world and the scenarios).
    pub(super) fn derive(&self) -> Result<Vec<String>, MakeError> {
        let mut written = self.scripted()?;
        written.extend(self.whole_period()?);
        Ok(written)
    }

    /// Whether what `outputs` (paths under the profile's folder) hold is kept: `make::kept`.
    fn kept(&self, inputs_match: bool, outputs: &[String]) -> Result<bool, MakeError> {
        let outputs: Vec<&str> = outputs.iter().map(String::as_str).collect();
        super::kept(self.profile_dir, self.locked, inputs_match, &outputs)
    }
}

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
impl Stage<'_> {
    fn scripted(&self) -> Result<Vec<String>, MakeError> {
        let (manifest, cfg, profile_dir, progress) =
            (self.manifest, self.cfg, self.profile_dir, self.progress);
        let eval_seed = self.runs.first().map_or(0, |r| r.eval_seed);
        let mut written = Vec::new();
        for row in &manifest.scripted {
            let rel = scripted_metrics_path(
                &manifest.reproduces.stem(),
                row.policy.name(),
                row.world_tag(cfg).as_deref(),
            );
            let file = profile_dir.join(&rel);
            let outcomes_rel = outcomes_beside(&rel);
            let same_protocol = metrics_of(&file, row.episodes, eval_seed).is_some();
            if !self.kept(same_protocol, &[rel.clone(), outcomes_rel.clone()])? {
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

/// What deriving one manifest's whole period reads beyond its stage: the algorithm whose
/// actors its controllers run.
struct WholePeriod<'a> {
    stage: &'a Stage<'a>,
    algorithm: repro_learn::learn::agent::Algorithm,
}

/// A whole-period controller's policy maker.
type MakePolicy = Box<dyn Fn() -> Box<dyn Policy> + Sync>;

impl WholePeriod<'_> {
    fn run_of(&self, task: Task, seed: u64) -> &RunSpec {
        self.stage
            .runs
            .iter()
            .find(|r| {
                (r.train.task, r.train.algorithm, r.train.seed) == (task, self.algorithm, seed)
            })
            .expect("validation guarantees the runs")
    }

    fn actor_file(&self, task: Task, seed: u64) -> std::path::PathBuf {
        self.stage
            .profile_dir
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
            .check_world(self.stage.cfg)
            .map_err(|message| file_error(&file, message))?;
        Ok(policy.on(kernel))
    }

    fn scenario_path(&self, scenario: &Path) -> std::path::PathBuf {
        self.stage
            .manifest_path
            .parent()
            .unwrap_or(Path::new(""))
            .join(scenario)
    }

    /// sha256 of each fixed-start scenario file, by the path the manifest gives.
    fn scenario_hashes(&self) -> Result<BTreeMap<String, String>, MakeError> {
        let mut out = BTreeMap::new();
        for scenario in &self.stage.manifest.scenarios {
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
    ) -> Result<bool, MakeError> {
        let dir = self.stage.profile_dir;
        let same_inputs =
            repro_io::read_regular_text(&dir.join(inputs_rel), repro_io::MAX_INPUT_BYTES)
                .ok()
                .and_then(|t| serde_yaml::from_str::<WholePeriodInputs>(&t).ok())
                .is_some_and(|made| made == *inputs)
                && metrics_of(&dir.join(metrics_rel), inputs.episodes, inputs.eval_seed).is_some();
        self.stage.kept(same_inputs, outputs)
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
            cfg: *self.stage.cfg,
            max_steps: Task::WholePeriod.default_max_steps(),
            seed: inputs.eval_seed,
            episodes: inputs.episodes,
            threads: EVAL_THREADS,
            batch: EVAL_BATCH,
        };
        let records = evaluate(&spec, policy.as_ref()).map_err(RunError::from)?;
        let outcomes = self.stage.profile_dir.join(outcomes_beside(metrics_rel));
        let metrics = repro_outcomes::record(&outcomes, &records, inputs.eval_seed)
            .map_err(|e| file_error(&outcomes, e))?;
        let file = self.stage.profile_dir.join(metrics_rel);
        repro_io::write_yaml(&file, &metrics).map_err(|e| file_error(&file, e))?;
        for (scenario, rel) in self.stage.manifest.scenarios.iter().zip(traces) {
            let path = self.scenario_path(scenario);
            let s = Scenario::load(&path, self.stage.cfg).map_err(|e| file_error(&path, e))?;
            let mut env = Env::new(s.task, *self.stage.cfg, s.max_steps);
            env.reset_to(&s.start);
            let rows = rollout(&mut env, 0, policy().as_mut());
            let file = self.stage.profile_dir.join(rel);
            repro_io::write_atomic(&file, trace_csv(&rows).as_bytes())
                .map_err(|e| file_error(&file, e))?;
        }
        let file = self.stage.profile_dir.join(inputs_rel);
        repro_io::write_yaml(&file, inputs).map_err(|e| file_error(&file, e))
    }
}

impl Stage<'_> {
    fn whole_period(&self) -> Result<Vec<String>, MakeError> {
        let (manifest, runs, cfg, progress) = (self.manifest, self.runs, self.cfg, self.progress);
        let Some(wp) = &manifest.whole_period else {
            return Ok(Vec::new());
        };
        let whole = WholePeriod {
            stage: self,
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
                if !whole.made(&inputs, &metrics_rel, &inputs_rel, &outputs)? {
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
