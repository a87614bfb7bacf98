//! The peers' runs (`experiment::peers`, issue 50) into their store: each trained (learner,
//! seed) found in the trainers' folder is checked against the manifest, its actor written in
//! repro's format with its world and the run that made it, evaluated on the item's episodes
//! (repro's evaluation, bit-exact), and the run adopted into `results/<store>/runs/` and
//! locked; a locked run whose files are as locked is reused. Nothing is trained here.

use std::path::{Path, PathBuf};

use super::runner::{self, RunError};
use super::{file_error, MakeError};
use repro_experiment::peers::{Made, PeerRun, Peers};
use repro_learn::eval::EvalSpec;
use repro_learn::learn::weights::{load_peer_actor, save_actor, ActorInfo};
use repro_learn::policy::ActorPolicy;
use repro_store::layout::{
    lock_path, ACTOR_FILE, EPISODES_FILE, EPISODE_COLUMNS, MADE_FILE, METRICS_FILE, OUTCOMES_FILE,
    PEER_ARTIFACTS, PROVENANCE_FILE, RUNS_DIR, SPEC_FILE,
};
use repro_store::lock::{check_artifact, lock_profile, read_lock, Lock};
use repro_store::progress::{Event, Sink};
use repro_store::provenance::Provenance;

/// The actor's layers as a trainer of `python/peers/` writes them (repro's tensor names, no
/// metadata).
pub const WEIGHTS_FILE: &str = "weights.safetensors";

/// What `adopt` did, pair by pair.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PeersDone {
    pub adopted: Vec<String>,
    pub reused: Vec<String>,
    /// The (learner, seed) pairs with no trained run yet, as `learner-s<seed>`.
    pub untrained: Vec<String>,
}

/// The folder where `python/peers/` leaves `learner`'s trained run of `seed`, under `from`.
pub fn trained_dir(from: &Path, peers: &Peers, learner: &str, seed: u64) -> PathBuf {
    from.join(&peers.store).join(format!("{learner}-s{seed}"))
}

/// Adopts every trained peer run of `peers` found under `from` into `results/<store>/`, reusing
/// the locked ones, and records the manifest's runs in the store's lock (saved after each run,
/// so a stop keeps what is adopted). Says on `progress` what it evaluates.
pub fn adopt(
    peers: &Peers,
    from: &Path,
    results: &Path,
    progress: &Sink,
) -> Result<PeersDone, MakeError> {
    let store = results.join(&peers.store);
    let _held = lock_profile(&store, progress)?;
    repro_io::remove_stale_temps(&store);
    let lock_file = lock_path(results, &peers.store);
    let mut lock = match lock_file.is_file() {
        true => read_lock(&lock_file)?,
        false => Lock::default(),
    };
    let runs = store.join(RUNS_DIR);
    let mut done = PeersDone::default();
    let mut names = Vec::new();
    for (learner, seed) in peers.pairs() {
        let prefix = format!("{}-{learner}-s{seed}-", peers.task.name());
        if let Some(name) = lock.runs.keys().find(|n| n.starts_with(&prefix)).cloned() {
            for (file, want) in &lock.runs[&name].artifacts {
                let path = runs.join(&name).join(file);
                if let Some(problem) = check_artifact(&path, want)? {
                    return Err(file_error(
                        &path,
                        format!("not reused: {problem}; restore it, or remove run {name} to adopt it again"),
                    ));
                }
            }
            done.reused.push(name.clone());
            names.push(name);
            continue;
        }
        let trained = trained_dir(from, peers, learner, seed);
        if !trained.join(MADE_FILE).exists() {
            done.untrained.push(format!("{learner}-s{seed}"));
            continue;
        }
        let run = adopt_one(peers, learner, seed, &trained, &runs, progress)?;
        lock.record_run_of(&run.name, &run.id, &runs.join(&run.name), &PEER_ARTIFACTS)?;
        lock.runs.get_mut(&run.name).expect("just recorded").adopted = true;
        names.push(run.name.clone());
        lock.save(&lock_file)?;
        done.adopted.push(run.name);
    }
    if !names.is_empty() {
        lock.record_manifest(&peers.file, results, names);
        lock.save(&lock_file)?;
    }
    Ok(done)
}

/// One trained run: checked, its actor written and evaluated in a staging folder, which then
/// A trained run's record is the run `learner`, `seed` of `peers` asks: its learner and seed,
/// its budget and its library.
fn check_made(
    peers: &Peers,
    learner: &str,
    seed: u64,
    made: &Made,
    made_file: &Path,
) -> Result<(), MakeError> {
    let wanted = &peers.learners[learner];
    let refuse =
        |field: &str, message: String| file_error(made_file, format!("{field}: {message}"));
    if (made.learner.as_str(), made.seed) != (learner, seed) {
        return Err(refuse(
            "learner, seed",
            format!(
                "{} of seed {}; this folder is {learner}'s of seed {seed}",
                made.learner, made.seed
            ),
        ));
    }
    if made.steps != peers.steps {
        return Err(refuse(
            "steps",
            format!(
                "trained {} steps; {}'s runs are {} (a trial run of --steps is not adopted)",
                made.steps,
                peers.file.display(),
                peers.steps
            ),
        ));
    }
    if made.library != wanted.library {
        return Err(refuse(
            "library",
            format!(
                "{}; the manifest's {learner} is {}'s",
                made.library, wanted.library
            ),
        ));
    }
    Ok(())
}

/// becomes the run's.
fn adopt_one(
    peers: &Peers,
    learner: &str,
    seed: u64,
    trained: &Path,
    runs: &Path,
    progress: &Sink,
) -> Result<PeerRun, MakeError> {
    let made_file = trained.join(MADE_FILE);
    let made_text = repro_io::read_regular_text(&made_file, repro_io::MAX_YAML_BYTES as u64)
        .map_err(|e| file_error(&made_file, e))?;
    repro_io::check_yaml_text(&made_text).map_err(|m| file_error(&made_file, m))?;
    let made: Made = serde_yaml::from_str(&made_text).map_err(|e| file_error(&made_file, e))?;
    check_made(peers, learner, seed, &made, &made_file)?;
    let run = peers.spec(learner, seed, &made.version).run();
    let task = peers.task;
    if made.world.config().for_task(task) != run.spec.env.for_task(task) {
        return Err(file_error(
            &made_file,
            format!(
                "world: not the world of {}'s {} runs under profile {}",
                peers.beside,
                task.name(),
                peers.profile
            ),
        ));
    }
    let episodes = trained.join(EPISODES_FILE);
    let curve = repro_io::read_regular_text(&episodes, repro_io::MAX_INPUT_BYTES)
        .map_err(|e| file_error(&episodes, e))?;
    check_episodes(&curve, made.steps).map_err(|m| file_error(&episodes, m))?;
    let final_dir = runs.join(&run.name);
    if final_dir.exists() {
        return Err(file_error(
            &final_dir,
            "not adopted: a folder of this run that the lock does not list; remove it to adopt \
             the trained run",
        ));
    }
    let started = std::time::Instant::now();
    runner::stage_folder(&final_dir, |stage| {
        let write = |name: &str, bytes: &[u8]| {
            let file = stage.join(name);
            repro_io::write_atomic(&file, bytes).map_err(|e| file_error(&file, e))
        };
        let net = load_peer_actor(&trained.join(WEIGHTS_FILE), task, &run.spec.hidden)
            .map_err(RunError::from)?;
        let info = ActorInfo {
            made_by: Some(run.id.clone()),
            ..ActorInfo::new(task, run.spec.hidden.clone(), &run.spec.env)
        };
        save_actor(&stage.join(ACTOR_FILE), &net, &info).map_err(RunError::from)?;
        write(EPISODES_FILE, curve.as_bytes())?;
        write(MADE_FILE, made_text.as_bytes())?;
        runner::write_yaml(stage, SPEC_FILE, &run.spec)?;
        progress(&Event::Note(format!(
            "adopting {}: evaluating its actor on {} episodes",
            run.name, run.spec.episodes
        )));
        let actor = ActorPolicy::new(net, info, run.spec.env.thrust_max);
        let records = runner::evaluate_on(&eval_spec(&run), run.spec.kernel, &actor)?;
        let outcomes = stage.join(OUTCOMES_FILE);
        let metrics = repro_outcomes::record(&outcomes, &records, run.spec.eval_seed)
            .map_err(|e| file_error(&outcomes, e))?;
        runner::write_yaml(stage, METRICS_FILE, &metrics)?;
        let provenance = Provenance::here(
            super::BUILD,
            runner::EVAL_THREADS,
            started.elapsed().as_secs_f64(),
        );
        runner::write_yaml(stage, PROVENANCE_FILE, &provenance)?;
        Ok::<(), MakeError>(())
    })?;
    Ok(run)
}

/// The evaluation a peer run's spec names: its task, world, step limit and episodes.
pub fn eval_spec(run: &PeerRun) -> EvalSpec {
    EvalSpec {
        task: run.spec.task,
        cfg: run.spec.env,
        max_steps: run.spec.max_steps,
        seed: run.spec.eval_seed,
        episodes: run.spec.episodes,
        threads: runner::EVAL_THREADS,
        batch: runner::EVAL_BATCH,
    }
}

/// A peer's training curve: repro's columns, one row per finished episode, its steps rising
/// and never past the run's `steps`.
fn check_episodes(csv: &str, steps: u64) -> Result<(), String> {
    let mut lines = csv.lines();
    if lines.next() != Some(EPISODE_COLUMNS) {
        return Err(format!(
            "not a training curve: its header is not {EPISODE_COLUMNS}"
        ));
    }
    let mut last = 0u64;
    for (i, line) in lines.enumerate() {
        let row = i + 2;
        let cells: Vec<&str> = line.split(',').collect();
        let step: Option<u64> = cells.first().and_then(|c| c.parse().ok());
        let numbers = cells.len() == 6 && cells[1..].iter().all(|c| c.parse::<f64>().is_ok());
        match step {
            Some(s) if numbers && s > last && s <= steps => last = s,
            _ => {
                return Err(format!(
                    "line {row}: not a row of {EPISODE_COLUMNS} with rising steps up to {steps}"
                ))
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_training_curve_is_repros_columns_with_rising_steps() {
        let head = EPISODE_COLUMNS;
        assert!(check_episodes(
            &format!("{head}\n10,1.5,10,0,0.1,30\n25,2,15,1,0.2,40\n"),
            25
        )
        .is_ok());
        for (body, wanted) in [
            ("10,1.5,10,0,0.1,30\n5,2,15,1,0.2,40\n", "line 3"),
            ("10,1.5,10,0,0.1,30\n30,2,15,1,0.2,40\n", "line 3"),
            ("10,x,10,0,0.1,30\n", "line 2"),
            ("10,1.5,10,0,0.1\n", "line 2"),
        ] {
            let e = check_episodes(&format!("{head}\n{body}"), 25).unwrap_err();
            assert!(e.contains(wanted), "{body}: {e}");
        }
        assert!(check_episodes("step,return\n", 25)
            .unwrap_err()
            .contains("header"));
    }
}
