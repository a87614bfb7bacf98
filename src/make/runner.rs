//! Runs a training spec into a directory: resumes from its checkpoint if there is one,
//! checkpoints as it goes, and writes the final networks and curves. The checkpoint lives in the
//! directory's `scratch/` folder, which results never include.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use repro_learn::eval::{evaluate, EpisodeRecord, EvalSpec, Metrics};
use repro_learn::learn::nn::Kernel;
use repro_learn::learn::train::{Curves, TrainSpec, Trainer};
use repro_learn::learn::weights::{save_actor, ActorInfo, TensorFile, WeightsError};
use repro_learn::policy::{ActorPolicy, Policy};
use repro_sim::env::SpawnError;
use repro_store::layout::{
    checkpoint_path, Status, ACTOR_FILE, CRITICS_FILE, EPISODES_FILE, METRICS_FILE, OUTCOMES_FILE,
    PROVENANCE_FILE, Q_FILE, SPEC_FILE,
};
use repro_store::progress::{Event, Sink};
use repro_store::provenance::Provenance;

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Weights(#[from] WeightsError),
    #[error("{}", file.display())]
    Io {
        file: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot start {threads} threads: {message}")]
    Threads { threads: usize, message: String },
    #[error(transparent)]
    Spawn(#[from] SpawnError),
    #[error(transparent)]
    Eval(#[from] repro_learn::eval::EvalError),
    #[error(
        "{}: the folder holds a finished run of another spec; choose another folder or remove it",
        file.display()
    )]
    OtherSpec { file: PathBuf },
    #[error("kernel {}: {reason}", kernel.name())]
    Kernel { kernel: Kernel, reason: String },
}

/// Refuses a kernel this CPU cannot run, before anything is trained or evaluated on it.
pub fn check_kernel(kernel: Kernel) -> Result<(), RunError> {
    match kernel.unavailable() {
        Some(reason) => Err(RunError::Kernel { kernel, reason }),
        None => Ok(()),
    }
}

pub(super) fn io_error(file: &Path) -> impl FnOnce(std::io::Error) -> RunError + '_ {
    move |source| RunError::Io {
        file: file.to_path_buf(),
        source,
    }
}

/// A run folder put into a store whole or not at all (a lane's adopted run, a peer run):
/// `fill` writes it in `<dest>.adopting` (one a stopped adoption left is removed first: nothing
/// in it was locked), which is then moved to `dest`; a failure removes the staging folder.
pub(super) fn stage_folder<E: From<RunError>>(
    dest: &Path,
    fill: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E> {
    let name = dest.file_name().expect("a run folder has a name");
    let stage = dest.with_file_name(format!("{}.adopting", name.to_string_lossy()));
    if stage.exists() {
        std::fs::remove_dir_all(&stage).map_err(io_error(&stage))?;
    }
    std::fs::create_dir_all(&stage).map_err(io_error(&stage))?;
    if let Err(e) = fill(&stage) {
        let _ = std::fs::remove_dir_all(&stage);
        return Err(e);
    }
    std::fs::rename(&stage, dest).map_err(io_error(dest))?;
    Ok(())
}

/// Worlds stepped together per thread in every evaluation the store makes (the metrics do not
/// depend on it).
pub const EVAL_BATCH: usize = 256;
/// Threads of the store's scripted, whole-period and re-evaluations (the metrics do not depend
/// on it).
pub const EVAL_THREADS: usize = 2;

/// How a run is driven.
#[derive(Clone)]
pub struct RunOptions {
    /// Threads of the networks' matmuls (a rayon pool of this size).
    pub threads: usize,
    /// Take a checkpoint at the first episode start after every this many env steps.
    pub checkpoint_every: u64,
    /// Stop (after a checkpoint) once this many env steps are done; `None` runs to the end.
    pub stop_after: Option<u64>,
    /// Where the run reports how far it is, and the name it reports under.
    pub progress: Sink,
    pub label: String,
    /// Save the actor as `actor-<step>.safetensors` when these env steps are done (a run of a
    /// smaller budget with the same seed ends with exactly that actor).
    pub snapshots: Vec<u64>,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            threads: 1,
            checkpoint_every: repro_learn::learn::train::defaults::CHECKPOINT_EVERY,
            stop_after: None,
            progress: repro_store::progress::silent(),
            label: String::new(),
            snapshots: Vec::new(),
        }
    }
}

/// Trains `spec` in `dir`. Returns the trainer when the budget is spent (or `None` when it
/// stopped early at `stop_after`, leaving a checkpoint).
pub fn train(spec: &TrainSpec, dir: &Path, opts: &RunOptions) -> Result<Option<Trainer>, RunError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads.max(1))
        .build()
        .map_err(|e| RunError::Threads {
            threads: opts.threads,
            message: e.to_string(),
        })?;
    pool.install(|| train_in_pool(spec, dir, opts))
}

fn train_in_pool(
    spec: &TrainSpec,
    dir: &Path,
    opts: &RunOptions,
) -> Result<Option<Trainer>, RunError> {
    let ckpt = checkpoint_path(dir);
    for d in [dir, ckpt.parent().unwrap_or(dir)] {
        repro_io::remove_stale_temps(d);
    }
    // A checkpoint holds the replay buffer: no bound but that it is a regular file.
    let mut trainer = match repro_io::read_regular(&ckpt, u64::MAX) {
        Ok(bytes) => Trainer::resume(spec.clone(), &ckpt, &bytes)?,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Trainer::new(spec.clone()),
        Err(e) => return Err(io_error(&ckpt)(e)),
    };
    let report = |event: Event| (opts.progress)(&event);
    report(Event::Started {
        run: opts.label.clone(),
        from: trainer.steps(),
        total: spec.steps,
    });
    let mut last_shown = Instant::now();
    let mut last_tenth = trainer.steps() * 10 / spec.steps.max(1);
    let mut next_ckpt = trainer.steps() + opts.checkpoint_every.max(1);
    while !trainer.done() {
        trainer.step();
        if opts.snapshots.contains(&trainer.steps()) {
            let file = dir.join(repro_store::layout::snapshot_file(trainer.steps()));
            save_actor(&file, &trainer.agent.actor, &actor_info(&trainer))?;
            report(Event::Snapshot {
                run: opts.label.clone(),
                steps: trainer.steps(),
                file: file.display().to_string(),
            });
        }
        let stop = opts.stop_after.is_some_and(|s| trainer.steps() >= s);
        if trainer.at_episode_start() && (trainer.steps() >= next_ckpt || stop) && !trainer.done() {
            repro_io::write_atomic(&ckpt, &trainer.checkpoint()).map_err(io_error(&ckpt))?;
            next_ckpt = trainer.steps() + opts.checkpoint_every.max(1);
            if stop {
                return Ok(None);
            }
        }
        // At least once a second, and at every tenth of the budget however short the run, so
        // that a log gets its line per tenth.
        let tenth = trainer.steps() * 10 / spec.steps.max(1);
        if last_shown.elapsed().as_secs_f64() >= 1.0 || tenth != last_tenth || trainer.done() {
            last_shown = Instant::now();
            last_tenth = tenth;
            report(Event::Trained {
                run: opts.label.clone(),
                steps: trainer.steps(),
                total: spec.steps,
                recent_return: recent_return(&trainer),
                warmup: spec.warmup,
            });
        }
    }
    Ok(Some(trainer))
}

/// The episode count and evaluation seed the metrics of the run in `dir` were evaluated on;
/// `None` without readable metrics (or metrics of an older schema).
pub fn evaluated(dir: &Path) -> Option<(u64, u64)> {
    let text =
        repro_io::read_regular_text(&dir.join(METRICS_FILE), repro_io::MAX_INPUT_BYTES).ok()?;
    serde_yaml::from_str::<Metrics>(&text)
        .ok()
        .map(|m| (m.episodes, m.seed))
}

/// The env steps a run in `dir` has done by its checkpoint, read from the checkpoint's header
/// alone (the replay buffer after it may be hundreds of MB); `None` without one.
pub fn checkpoint_steps(dir: &Path) -> Option<u64> {
    repro_learn::learn::train::checkpoint_steps(&checkpoint_path(dir))
}

/// The mean return of the last 20 episodes (NaN before the first ends).
fn recent_return(t: &Trainer) -> f64 {
    let recent: Vec<f64> = t
        .curves
        .episodes
        .iter()
        .rev()
        .take(20)
        .map(|e| e.episode_return)
        .collect();
    recent.iter().sum::<f64>() / recent.len() as f64
}

/// Writes the final actor, the critics and the curves of a finished run into `dir`.
pub fn write_results(t: &Trainer, dir: &Path) -> Result<(), RunError> {
    let info = actor_info(t);
    save_actor(&dir.join(ACTOR_FILE), &t.agent.actor, &info)?;
    let mut critics = TensorFile::default();
    for (i, q) in t.agent.critics.iter().enumerate() {
        critics.network(&format!("critic{i}/"), q);
    }
    critics.save(
        &dir.join(CRITICS_FILE),
        &serde_yaml::to_string(&info).expect("yaml"),
    )?;
    let (episodes, q) = curves_csv(&t.curves);
    for (name, text) in [(EPISODES_FILE, episodes), (Q_FILE, q)] {
        let file = dir.join(name);
        repro_io::write_atomic(&file, text.as_bytes()).map_err(io_error(&file))?;
    }
    Ok(())
}

/// Drops the checkpoint (with its replay buffer) of a run whose metrics are written: only then
/// is it no longer needed (a kill during the final evaluation resumes from the written results).
fn drop_checkpoint(dir: &Path) -> Result<(), RunError> {
    let ckpt = checkpoint_path(dir);
    match std::fs::remove_file(&ckpt) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(io_error(&ckpt)(e)),
        _ => Ok(()),
    }
}

/// Whether `dir` holds a trained run: its results and `spec.yaml` and `provenance.yaml`, which
/// are written after them, so that a run killed during its final evaluation is evaluated again,
/// never trained again.
pub(super) fn trained(dir: &Path) -> bool {
    [
        ACTOR_FILE,
        CRITICS_FILE,
        EPISODES_FILE,
        Q_FILE,
        SPEC_FILE,
        PROVENANCE_FILE,
    ]
    .iter()
    .all(|f| dir.join(f).is_file())
}

/// Trains `spec` in `dir` (resuming), writes its results, `spec.yaml` and `provenance.yaml`,
/// then evaluates the final actor on `episodes` episodes of `eval_seed` in the training world
/// and writes `metrics.yaml`. `None` when it stopped early with a checkpoint.
pub fn train_and_evaluate(
    spec: &TrainSpec,
    dir: &Path,
    opts: &RunOptions,
    episodes: u64,
    eval_seed: u64,
) -> Result<Option<Metrics>, RunError> {
    // A finished run is never overwritten: the same spec is done already, another is refused.
    let spec_file = dir.join(SPEC_FILE);
    if let Ok(made) = repro_io::read_regular_text(&spec_file, repro_io::MAX_INPUT_BYTES) {
        let wanted = serde_yaml::to_string(spec).expect("a training spec serializes");
        if made != wanted {
            return Err(RunError::OtherSpec { file: spec_file });
        }
    }
    if Status::of(dir) == Status::Done || (spec_file.is_file() && trained(dir)) {
        let metrics = dir.join(METRICS_FILE);
        let made: Option<Metrics> =
            repro_io::read_regular_text(&metrics, repro_io::MAX_INPUT_BYTES)
                .ok()
                .and_then(|text| serde_yaml::from_str(&text).ok());
        let outcomes = dir.join(OUTCOMES_FILE).is_file();
        if let Some(m) = made.filter(|m| m.episodes == episodes && m.seed == eval_seed) {
            if outcomes {
                drop_checkpoint(dir)?;
                return Ok(Some(m));
            }
        }
        // Done, its metrics of another evaluation (episode count or seed), unreadable (as
        // those of an older schema), without their outcomes (made before issue 33) or never
        // written (killed while evaluating): evaluate again, never retrain.
        let actor = ActorPolicy::load(&dir.join(ACTOR_FILE))?;
        (opts.progress)(&Event::Evaluating {
            run: opts.label.clone(),
            episodes,
        });
        let m = evaluate_into(dir, spec, &actor, episodes, eval_seed, opts.threads)?;
        drop_checkpoint(dir)?;
        return Ok(Some(m));
    }
    check_kernel(spec.kernel)?;
    let started = Instant::now();
    let Some(trainer) = train(spec, dir, opts)? else {
        return Ok(None);
    };
    write_results(&trainer, dir)?;
    let wall = started.elapsed().as_secs_f64();
    write_yaml(dir, SPEC_FILE, spec)?;
    let provenance = Provenance::here(super::BUILD, opts.threads, wall);
    let provenance = match spec.kernel {
        Kernel::Portable => provenance,
        Kernel::Native => provenance.on_native_kernel(),
    };
    write_yaml(dir, PROVENANCE_FILE, &provenance)?;
    let actor = ActorPolicy::new(
        trainer.agent.actor.clone(),
        actor_info(&trainer),
        spec.env.thrust_max,
    );
    (opts.progress)(&Event::Evaluating {
        run: opts.label.clone(),
        episodes,
    });
    let metrics = evaluate_into(dir, spec, &actor, episodes, eval_seed, opts.threads)?;
    drop_checkpoint(dir)?;
    Ok(Some(metrics))
}

/// The episodes of `actor` on `episodes` episodes of `eval_seed` in the world of `spec` (the
/// same for any `threads`).
pub fn evaluate_actor(
    spec: &TrainSpec,
    actor: &ActorPolicy,
    episodes: u64,
    eval_seed: u64,
    threads: usize,
) -> Result<Vec<EpisodeRecord>, RunError> {
    let eval = EvalSpec {
        task: spec.task,
        cfg: spec.env,
        max_steps: spec.max_steps,
        seed: eval_seed,
        episodes,
        threads,
        batch: EVAL_BATCH,
    };
    evaluate_on(&eval, spec.kernel, actor)
}

/// `actor`'s episodes of `eval`, its network on `kernel` (refused where the CPU lacks it).
pub fn evaluate_on(
    eval: &EvalSpec,
    kernel: Kernel,
    actor: &ActorPolicy,
) -> Result<Vec<EpisodeRecord>, RunError> {
    check_kernel(kernel)?;
    let actor = actor.clone().on(kernel);
    Ok(evaluate(eval, &|| {
        Box::new(actor.clone()) as Box<dyn Policy>
    })?)
}

/// Evaluates `actor` and writes the run's outcomes, then its metrics computed from them
/// (`make::outcomes`: one source).
fn evaluate_into(
    dir: &Path,
    spec: &TrainSpec,
    actor: &ActorPolicy,
    episodes: u64,
    eval_seed: u64,
    threads: usize,
) -> Result<Metrics, RunError> {
    let records = evaluate_actor(spec, actor, episodes, eval_seed, threads)?;
    let file = dir.join(OUTCOMES_FILE);
    let metrics = repro_outcomes::record(&file, &records, eval_seed).map_err(io_error(&file))?;
    write_yaml(dir, METRICS_FILE, &metrics)?;
    Ok(metrics)
}

pub(super) fn write_yaml<T: serde::Serialize>(
    dir: &Path,
    name: &str,
    value: &T,
) -> Result<(), RunError> {
    let file = dir.join(name);
    repro_io::write_yaml(&file, value).map_err(io_error(&file))
}

/// The description saved with the trainer's actor.
pub fn actor_info(t: &Trainer) -> ActorInfo {
    ActorInfo {
        // The run that made it (issue 47: an actor moved into another run's folder was adopted
        // and reported as that run's).
        made_by: Some(repro_experiment::runs::run_id(&t.spec)),
        ..ActorInfo::new(t.spec.task, t.spec.agent.hidden.clone(), &t.spec.env)
    }
}

/// The curves as CSV: one row per finished episode, one per block of target-Q updates.
pub fn curves_csv(c: &Curves) -> (String, String) {
    let mut e = format!("{}\n", repro_store::layout::EPISODE_COLUMNS);
    for p in &c.episodes {
        let _ = writeln!(
            e,
            "{},{},{},{},{},{}",
            p.step,
            p.episode_return,
            p.length,
            u8::from(p.collided),
            p.coverage,
            p.final_distance
        );
    }
    let mut q = String::from("step,updates,mean_y\n");
    for p in &c.q {
        let _ = writeln!(q, "{},{},{}", p.step, p.updates, p.mean_y);
    }
    (e, q)
}
