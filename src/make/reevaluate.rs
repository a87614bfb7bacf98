//! Re-evaluation of a profile's committed actors: the metrics and outcomes they give now (or
//! the outcomes of their first episodes: `first`), byte for byte against the committed ones, on
//! the kernel the runs recorded (`store::golden::same_kernel`).

use std::collections::BTreeMap;
use std::path::Path;

use super::runner::{self, RunError};
use super::{file_error, MakeError};
use repro_experiment::manifest::Manifest;
use repro_experiment::peers::{is_peers_key, PeerSpec};
use repro_experiment::runs::RunSpec;
use repro_learn::eval::{EpisodeRecord, EvalSpec, Metrics};
use repro_learn::learn::nn::Kernel;
use repro_learn::policy::ActorPolicy;
use repro_store::layout::{lock_path, manifest_of_key, ACTOR_FILE, METRICS_FILE, SPEC_FILE};
use repro_store::lock::read_lock;

/// Re-evaluates the final actor of every run the locked manifests of `profile` need, on its
/// evaluation episodes, and returns the runs whose metrics or outcomes differ from their
/// `metrics.yaml` and `outcomes.parquet`, byte for byte. With `first`, each actor plays only
/// the first `first` of its episodes (an episode's outcome depends on its index alone, not on
/// the episodes evaluated beside it), held against those rows of its committed outcomes, and
/// the committed metrics against what the whole committed file gives: every actor checked at a
/// fraction of the cost. The lock's manifests are read from the repository `results` lies in
/// (`layout::manifest_of_key`).
/// Says on `progress` which run it re-evaluates, and how far it is.
pub fn reevaluate(
    results: &Path,
    profile: &str,
    first: Option<u64>,
    progress: &repro_store::progress::Sink,
) -> Result<Vec<String>, MakeError> {
    let profile_dir = results.join(profile);
    let lock_file = lock_path(results, profile);
    if !lock_file.is_file() {
        return Err(file_error(&lock_file, "no lock: nothing to re-evaluate"));
    }
    let lock = read_lock(&lock_file)?;
    let runs_dir = profile_dir.join(repro_store::layout::RUNS_DIR);
    let runs = evaluations(results, profile, &lock, &runs_dir)?;
    if runs.is_empty() {
        return Err(file_error(
            &lock_file,
            "its manifests need no runs: nothing to re-evaluate",
        ));
    }
    let mut problems = Vec::new();
    for (i, (name, (eval, kernel, id))) in runs.iter().enumerate() {
        let dir = runs_dir.join(name);
        let progress = |of: &str| {
            progress(&repro_store::progress::Event::Note(format!(
                "re-evaluating {name} on {of} ({} of {})",
                i + 1,
                runs.len()
            )))
        };
        problems.extend(check_run(&dir, eval, *kernel, id, first, &progress)?);
    }
    Ok(problems)
}

/// Each run of the lock's manifests under `profile`: its evaluation, kernel and id (a peer
/// run's from its spec, `make::peers`; the file verify holds to its id).
fn evaluations(
    results: &Path,
    profile: &str,
    lock: &repro_store::lock::Lock,
    runs_dir: &Path,
) -> Result<BTreeMap<String, (EvalSpec, Kernel, String)>, MakeError> {
    let mut runs = BTreeMap::new();
    for (key, names) in &lock.manifests {
        let manifest = manifest_of_key(results, key);
        if is_peers_key(key) {
            // A peer run's evaluation is its spec's (`make::peers`), the file verify holds to
            // its id.
            for name in names {
                let file = runs_dir.join(name).join(SPEC_FILE);
                let text = repro_io::read_regular_text(&file, repro_io::MAX_YAML_BYTES as u64)
                    .map_err(|e| file_error(&file, e))?;
                let spec: PeerSpec =
                    serde_yaml::from_str(&text).map_err(|e| file_error(&file, e))?;
                let run = spec.run();
                let eval = crate::make::peers::eval_spec(&run);
                runs.insert(name.clone(), (eval, run.spec.kernel, run.id));
            }
            continue;
        }
        // Its error names the file already (issue 47: the path was printed twice).
        let m = Manifest::load(&manifest)?;
        for RunSpec {
            name,
            id,
            train,
            eval_episodes,
            eval_seed,
        } in m.resolve(profile)
        {
            let eval = EvalSpec {
                task: train.task,
                cfg: train.env,
                max_steps: train.max_steps,
                seed: eval_seed,
                episodes: eval_episodes,
                threads: runner::EVAL_THREADS,
                batch: runner::EVAL_BATCH,
            };
            runs.insert(name, (eval, train.kernel, id));
        }
    }
    Ok(runs)
}

/// The problems of the run in `dir`: its actor another run's, or its metrics or outcomes not
/// what its actor makes on `eval` (on the first `first` episodes where given); `progress` is
/// told what is played.
fn check_run(
    dir: &Path,
    eval: &EvalSpec,
    kernel: Kernel,
    id: &str,
    first: Option<u64>,
    progress: &dyn Fn(&str),
) -> Result<Vec<String>, MakeError> {
    let mut problems = Vec::new();
    let actor = ActorPolicy::load(&dir.join(ACTOR_FILE)).map_err(RunError::from)?;
    // An actor that records the run that made it is that run's (issue 47).
    if let Some(made_by) = actor.info().made_by.as_ref().filter(|m| *m != id) {
        problems.push(format!(
            "{}: the actor of another run (its file says it was made by spec {made_by}, \
             not this run's {id})",
            dir.join(ACTOR_FILE).display()
        ));
        return Ok(problems);
    }
    let file = dir.join(METRICS_FILE);
    let committed = repro_io::read_regular_text(&file, repro_io::MAX_INPUT_BYTES)
        .map_err(|e| file_error(&file, e))?;
    // A run shared by manifests with different evaluation counts was evaluated by the one
    // that made it: take the count from its metrics.
    let episodes = serde_yaml::from_str::<Metrics>(&committed)
        .map_err(|e| file_error(&file, e))?
        .episodes;
    let played = first.map_or(episodes, |f| f.min(episodes));
    let of = match played < episodes {
        true => format!("the first {played} of its {episodes} episodes"),
        false => format!("{episodes} episodes"),
    };
    progress(&of);
    let eval_seed = eval.seed;
    let played_eval = EvalSpec {
        episodes: played,
        ..*eval
    };
    let records = runner::evaluate_on(&played_eval, kernel, &actor)?;
    if played == episodes {
        let metrics = repro_learn::eval::Metrics::of(&records, eval_seed);
        let made = serde_yaml::to_string(&metrics).map_err(|e| file_error(dir, e))?;
        if made != committed {
            problems.push(format!(
                "{}: the actor re-evaluated gives other metrics than these",
                file.display()
            ));
        }
    }
    let whole = played == episodes;
    problems.extend(check_outcomes(
        dir, &records, whole, &committed, &of, eval_seed,
    )?);
    Ok(problems)
}

/// The outcomes of the run in `dir` against `records` (the whole file byte for byte where
/// `whole`, else the rows played), and its committed metrics against what its outcomes give.
fn check_outcomes(
    dir: &Path,
    records: &[EpisodeRecord],
    whole: bool,
    committed: &str,
    of: &str,
    eval_seed: u64,
) -> Result<Vec<String>, MakeError> {
    let mut problems = Vec::new();
    let file = dir.join(METRICS_FILE);
    let outcomes = dir.join(repro_store::layout::OUTCOMES_FILE);
    let bytes_of = |records: &[EpisodeRecord]| {
        repro_outcomes::to_bytes(records).map_err(|e| file_error(&outcomes, e))
    };
    // The outcomes too, byte for byte (the rows played), and the committed metrics are
    // what the committed outcomes give.
    let there = match repro_outcomes::read(&outcomes) {
        Ok(there) => there,
        Err(e) => {
            problems.push(format!("{}: {e}", outcomes.display()));
            return Ok(problems);
        }
    };
    // The whole file byte for byte; a prefix as the rows it holds, written the same way.
    let same = match whole {
        true => repro_io::read_regular(&outcomes, repro_io::MAX_INPUT_BYTES)
            .map_err(|e| file_error(&outcomes, e))?,
        false => bytes_of(&there[..(records.len()).min(there.len())])?,
    } == bytes_of(records)?;
    if !same {
        problems.push(format!(
            "{}: the actor re-evaluated on {of} gives other outcomes than these",
            outcomes.display()
        ));
    }
    let from = repro_learn::eval::Metrics::of(&there, eval_seed);
    if serde_yaml::to_string(&from).map_err(|e| file_error(dir, e))? != committed {
        problems.push(format!(
            "{}: not the metrics its outcomes give",
            file.display()
        ));
    }
    Ok(problems)
}
