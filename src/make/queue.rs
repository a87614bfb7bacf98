//! A manifest's runs under a profile, made as a queue over `jobs` threads (reusing what is done
//! and matches the lock), then recorded with what is derived from them in the profile's lock,
//! all under the profile's advisory lock.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::{Arc, Mutex};

use super::derive::Stage;
use super::estimate::{estimate_left, estimate_seconds, fmt_duration};
use super::runner::{self, RunOptions};
use super::{file_error, MakeError};
use repro_experiment::manifest::Manifest;
use repro_experiment::runs::RunSpec;
use repro_io::count_of;
use repro_store::layout::{self, lock_path, Status};
use repro_store::lock::{check_artifact, lock_profile, names_in, read_lock, Lock};
use repro_store::progress::{Event, Sink};

/// The files an evaluation writes in a run's folder.
const EVALUATION_FILES: [&str; 2] = [layout::METRICS_FILE, layout::OUTCOMES_FILE];

/// What `run` may do with a finished run that is not as the lock says.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Reuse {
    /// Make again a finished run whose artifacts no longer match the lock, or that it does not
    /// list.
    pub remake: bool,
    /// Adopt a finished run the lock does not list (made elsewhere: a cluster's jobs, a lane):
    /// its spec and actor are checked (`check_adopted`), its curves and critics taken as they
    /// are, and the lock marks it adopted.
    pub adopt: bool,
}

/// A finished run is reused only if its artifacts are the ones the lock recorded: a mismatch is
/// an error naming the file, or, with `remake`, the run is removed to be made again. A finished
/// run the lock does not list is adopted with `adopt` once checked (`check_adopted`), marked so
/// in `lock`; without it, it is refused (or made again with `remake`): its curves and critics
/// cannot be checked short of training it again (issue 38). A run the lock lists with no
/// artifact was being made here when a `repro run` stopped: it is its own, not adopted.
fn check_reused(
    runs: &[RunSpec],
    root: &Path,
    lock: &mut Lock,
    reuse: Reuse,
    progress: &Sink,
) -> Result<(), MakeError> {
    for r in runs {
        let dir = root.join(&r.name);
        if Status::of(&dir) != Status::Done {
            continue;
        }
        // A dead writer's temporary file in a finished run would keep verify failing: it goes
        // before the run is reused (issue 38).
        repro_io::remove_stale_temps(&dir);
        let Some(locked) = lock.runs.get(&r.name) else {
            if reuse.adopt {
                check_adopted(r, &dir, progress)?;
                lock.record_run(&r.name, &r.id, &dir)?;
                lock.runs.get_mut(&r.name).expect("just recorded").adopted = true;
            } else if reuse.remake {
                progress(&Event::Note(format!(
                    "remaking {}: a finished run the lock does not list",
                    r.name
                )));
                std::fs::remove_dir_all(&dir).map_err(|e| file_error(&dir, e))?;
            } else {
                return Err(file_error(
                    &dir,
                    format!(
                        "not adopted: run {} is finished but not in the lock (made elsewhere?): \
                         its actor can be checked by evaluating it, its curves and critics only \
                         by training it again. Pass --adopt to take it as it is (the lock and \
                         the report say it was adopted), or --remake to train it here",
                        r.name
                    ),
                ));
            }
            continue;
        };
        for (file, want) in &locked.artifacts {
            let Some(problem) = check_artifact(&dir.join(file), want)? else {
                continue;
            };
            if !reuse.remake {
                return Err(file_error(
                    &dir.join(file),
                    format!(
                        "not reused: {problem}; restore it, or pass --remake to make run {} again",
                        r.name
                    ),
                ));
            }
            progress(&Event::Note(format!("remaking {}: {problem}", r.name)));
            std::fs::remove_dir_all(&dir).map_err(|e| file_error(&dir, e))?;
            break;
        }
    }
    Ok(())
}

/// A finished run the lock does not list, before it is adopted: no link in its folder, its
/// spec the one its name says, and its metrics what its actor makes (re-evaluated on the
/// metrics' own protocol; metrics of an older schema or another protocol are evaluated again
/// anyway). The curves and critics cannot be checked without training again: they are taken
/// with the actor they came with.
fn check_adopted(r: &RunSpec, dir: &Path, progress: &Sink) -> Result<(), MakeError> {
    check_adopted_folder(r, dir)?;
    let Some((episodes, seed)) = runner::evaluated(dir) else {
        return Ok(());
    };
    check_adopted_actor(r, dir, episodes, seed, progress)
}

/// A run folder to adopt holds no link and nothing but its artifacts, and its spec is its
/// name's.
fn check_adopted_folder(r: &RunSpec, dir: &Path) -> Result<(), MakeError> {
    if let Some(link) = repro_store::lock::links_in_run(dir) {
        return Err(file_error(
            &link,
            "not adopted: a link in a run folder (the store holds plain files and folders only)",
        ));
    }
    // A run folder holds its artifacts and provenance alone: what else is there, verify would
    // refuse once adopted (issue 47).
    if let Some(extra) = repro_store::lock::files_under(dir)
        .into_iter()
        .find(|f| !layout::ARTIFACTS.contains(&f.as_str()) && f != layout::PROVENANCE_FILE)
    {
        return Err(file_error(
            &dir.join(extra),
            "not adopted: a file that is no artifact of a run (a run folder holds its artifacts \
             and provenance.yaml alone); remove it",
        ));
    }
    let spec_file = dir.join(layout::SPEC_FILE);
    let made = repro_io::read_regular(&spec_file, repro_io::MAX_YAML_BYTES as u64)
        .map_err(|e| file_error(&spec_file, e))?;
    let wanted = serde_yaml::to_string(&r.train).expect("a training spec serializes");
    if made != wanted.as_bytes() {
        return Err(file_error(
            &spec_file,
            format!("not adopted: not the spec of run {}", r.name),
        ));
    }
    Ok(())
}

/// A run's actor to adopt is its run's, and makes the metrics and outcomes the folder holds
/// on `episodes` of `seed` (outcomes written from this evaluation where there are none).
fn check_adopted_actor(
    r: &RunSpec,
    dir: &Path,
    episodes: u64,
    seed: u64,
    progress: &Sink,
) -> Result<(), MakeError> {
    progress(&Event::Note(format!(
        "adopting {}: re-evaluating its actor on {episodes} episodes",
        r.name
    )));
    let metrics_file = dir.join(layout::METRICS_FILE);
    let actor_file = dir.join(layout::ACTOR_FILE);
    let actor =
        repro_learn::policy::ActorPolicy::load(&actor_file).map_err(runner::RunError::from)?;
    // An actor that records the run that made it is that run's (issue 47); one written before
    // actors recorded it is taken on its metrics alone.
    if let Some(made_by) = actor.info().made_by.as_ref().filter(|m| **m != r.id) {
        return Err(file_error(
            &actor_file,
            format!(
                "not adopted: the actor of another run (made by spec {made_by}, not run {}'s)",
                r.name
            ),
        ));
    }
    let records = runner::evaluate_actor(&r.train, &actor, episodes, seed, runner::EVAL_THREADS)?;
    let again = repro_learn::eval::Metrics::of(&records, seed);
    let text = repro_io::read_regular(&metrics_file, repro_io::MAX_YAML_BYTES as u64)
        .map_err(|e| file_error(&metrics_file, e))?;
    // Its outcomes, where it has them, must be the ones its actor makes too.
    let outcomes = dir.join(layout::OUTCOMES_FILE);
    if outcomes.exists() {
        let made = repro_outcomes::to_bytes(&records).map_err(|e| file_error(&outcomes, e))?;
        let there = repro_io::read_regular(&outcomes, repro_io::MAX_INPUT_BYTES)
            .map_err(|e| file_error(&outcomes, e))?;
        if made != there {
            return Err(file_error(
                &outcomes,
                format!(
                    "not adopted: run {} is not in the lock and its outcomes are not what its \
                     actor makes; remove the folder, or restore them",
                    r.name
                ),
            ));
        }
    }
    if text
        != serde_yaml::to_string(&again)
            .expect("metrics serialize")
            .as_bytes()
    {
        return Err(file_error(
            &metrics_file,
            format!(
                "not adopted: run {} is not in the lock and its metrics are not what its actor \
                 makes; remove the folder, or restore the metrics",
                r.name
            ),
        ));
    }
    // A run made before outcomes were written gets them from this evaluation, not another one
    // (the queue would evaluate it again for want of them).
    if !outcomes.exists() {
        repro_outcomes::write(&outcomes, &records).map_err(|e| file_error(&outcomes, e))?;
    }
    Ok(())
}

/// What `run` did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunReport {
    pub made: Vec<String>,
    pub reused: Vec<String>,
}

/// How a `repro run` makes a profile's store: the same for every manifest of the command.
#[derive(Clone, Copy)]
pub struct Make<'a> {
    pub profile: &'a str,
    /// The results folder (`results/`), the profile's store a folder of it.
    pub results: &'a Path,
    /// Runs made at once, one thread each (results do not depend on it).
    pub jobs: usize,
    pub reuse: Reuse,
    /// Where how far it is goes.
    pub progress: &'a Sink,
}

/// Makes every run `manifest` needs under the profile that is not done, `make.jobs` at a time,
/// then what is derived from them, and records them all in the profile's lock.
pub fn run(make: &Make, manifest_path: &Path, manifest: &Manifest) -> Result<RunReport, MakeError> {
    let Make {
        profile,
        results,
        jobs,
        reuse,
        progress,
    } = *make;
    let profile_dir = results.join(profile);
    let _held = lock_profile(&profile_dir, progress)?;
    // Temporary files of a killed `repro run` (the lock, derived files) go before anything.
    repro_io::remove_stale_temps(&profile_dir);
    for rel in names_in(&profile_dir.join(repro_store::layout::DERIVED_DIR)) {
        repro_io::remove_stale_temps(&profile_dir.join(repro_store::layout::DERIVED_DIR).join(rel));
    }
    let runs = manifest.resolve(profile);
    let root = layout::runs_dir(results, profile);
    let lock_file = lock_path(results, profile);
    let mut lock = read_lock(&lock_file)?;
    let as_read = lock.clone();
    check_reused(&runs, &root, &mut lock, reuse, progress)?;
    let (todo, reused) = to_make(&runs, &root, &lock)?;
    // Every run to make is listed before it starts, without its evaluation's entries (a new run
    // with no artifact at all), and regains them once made: a kill in between leaves it to be
    // evaluated again by the next `repro run`, as this store's own run, neither refused as a
    // mismatch (its training lost to --remake), nor reused unchecked, nor taken for one made
    // elsewhere.
    for r in &todo {
        let l = lock
            .runs
            .entry(r.name.clone())
            .or_insert_with(|| repro_store::lock::LockedRun::being_made(&r.id));
        for f in EVALUATION_FILES {
            l.artifacts.remove(f);
        }
    }
    if lock != as_read {
        lock.save(&lock_file)?;
    }
    let jobs = jobs.clamp(1, todo.len().max(1));
    progress(&Event::Note(format!(
        "{}: profile {profile}: {}, {} to make, {} reused; estimate {} on {}",
        manifest_path.display(),
        count_of(runs.len(), "run"),
        todo.len(),
        reused.len(),
        fmt_duration(estimate_left(&todo, &root) / jobs as f64),
        count_of(jobs, "job"),
    )));
    make_all(&todo, &root, &lock_file, jobs, progress)?;
    // Read again: the queue locked each run it made.
    lock = read_lock(&lock_file)?;
    for r in &runs {
        lock.record_run(&r.name, &r.id, &root.join(&r.name))?;
    }
    let world = manifest.world_config(profile);
    let locked_derived = lock.derived.clone();
    let stage = Stage {
        manifest_path,
        manifest,
        runs: &runs,
        cfg: &world,
        profile_dir: &profile_dir,
        locked: &locked_derived,
        progress,
    };
    for rel in stage.derive()? {
        lock.record_derived(&profile_dir, &rel)?;
    }
    let names = listed_runs(&runs, &lock, manifest_path, results, progress);
    lock.record_manifest(manifest_path, results, names);
    lock.save(&lock_file)?;
    Ok(RunReport {
        made: todo.iter().map(|r| r.name.clone()).collect(),
        reused: reused.iter().map(|r| r.name.clone()).collect(),
    })
}

/// The runs of `runs` to make, and those reused as they are, by the one reuse rule
/// (`make::kept`): a run's inputs match when it is done (its name holds its spec) and was
/// evaluated on at least the episodes this manifest asks, of its evaluation seed; its outputs
/// are its evaluation's files as the lock recorded them (a run evaluated before per-episode
/// outcomes were written, issue 33, or whose evaluation a stopped `repro run` had not locked
/// yet, is evaluated again; never retrained). One evaluated on more episodes of the same seed
/// is reused, so that manifests sharing a run with different counts leave it at the largest,
/// whatever their order. `check_reused` has refused or removed every done run whose locked
/// artifacts changed.
fn to_make<'a>(
    runs: &'a [RunSpec],
    root: &Path,
    lock: &Lock,
) -> Result<(Vec<&'a RunSpec>, Vec<&'a RunSpec>), MakeError> {
    let (mut todo, mut reused) = (Vec::new(), Vec::new());
    for r in runs {
        let dir = root.join(&r.name);
        let inputs_match = Status::of(&dir) == Status::Done
            && runner::evaluated(&dir)
                .is_some_and(|(n, seed)| n >= r.eval_episodes && seed == r.eval_seed);
        let locked = lock.runs.get(&r.name).map(|l| &l.artifacts);
        let kept = match locked {
            Some(locked) => super::kept(&dir, locked, inputs_match, &EVALUATION_FILES)?,
            None => false,
        };
        if kept {
            reused.push(r);
        } else {
            todo.push(r);
        }
    }
    Ok((todo, reused))
}

/// Makes `todo`, `jobs` at a time (one thread each), each locked in `lock_file` as soon as it
/// is made; the first failure stops the queue and is returned.
fn make_all(
    todo: &[&RunSpec],
    root: &Path,
    lock_file: &Path,
    jobs: usize,
    progress: &Sink,
) -> Result<(), MakeError> {
    let queue = Mutex::new(todo.to_vec());
    // What is left: the estimate of every run not yet made, scaled by the steps it has left
    // (from its checkpoint while queued, from its reports while it trains).
    let left: Arc<Mutex<BTreeMap<String, f64>>> = Arc::new(Mutex::new(
        todo.iter()
            .map(|r| (r.name.clone(), estimate_left(&[r], root)))
            .collect(),
    ));
    let finished = Mutex::new(0usize);
    let failure: Mutex<Option<MakeError>> = Mutex::new(None);
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| loop {
                let Some(r) = queue.lock().expect("queue").pop() else {
                    break;
                };
                if failure.lock().expect("failure").is_some() {
                    break;
                }
                let opts = RunOptions {
                    threads: 1,
                    label: r.name.clone(),
                    progress: tracking_left(r, &left, progress),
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
                        // Locked as soon as it is made, one writer at a time (`finished` is
                        // held), so that a kill before this manifest's end loses none of it.
                        let mut done = finished.lock().expect("finished");
                        if let Err(e) = read_lock(lock_file).and_then(|mut lock| {
                            lock.record_run(&r.name, &r.id, &dir)?;
                            lock.save(lock_file)
                        }) {
                            failure.lock().expect("failure").get_or_insert(e.into());
                            break;
                        }
                        *done += 1;
                        let mut left = left.lock().expect("left");
                        left.remove(&r.name);
                        progress(&Event::Made {
                            run: r.name.clone(),
                            done: *done,
                            of: todo.len(),
                            left_seconds: left.values().sum::<f64>() / jobs as f64,
                        });
                    }
                    Err(e) => {
                        // Named by the run's folder, so that an error deep in its training or
                        // evaluation (a non-finite action, say) says which run it was.
                        let named = file_error(
                            &dir,
                            format!("run {}: {}", r.name, repro_io::error_chain(&e)),
                        );
                        failure.lock().expect("failure").get_or_insert(named);
                    }
                }
            });
        }
    });
    if let Some(e) = failure.into_inner().expect("failure") {
        return Err(e);
    }
    Ok(())
}

/// `progress`, with what is left of `r`'s estimate in `left` kept up to date from its reports.
fn tracking_left(r: &RunSpec, left: &Arc<Mutex<BTreeMap<String, f64>>>, progress: &Sink) -> Sink {
    let full = estimate_seconds(&r.train);
    let (progress, left, name) = (progress.clone(), left.clone(), r.name.clone());
    Arc::new(move |e: &Event| {
        if let Event::Trained { steps, total, .. } = e {
            let share = 1.0 - *steps as f64 / (*total).max(1) as f64;
            if let Some(l) = left.lock().expect("left").get_mut(&name) {
                *l = full * share;
            }
        }
        progress(e)
    })
}

/// The runs the lock lists for the manifest: `runs`, and the runs of other seeds that an
/// earlier `run --seeds` listed while the lock holds them (a plain run after one with more
/// seeds unlisted them, and the report then dropped seeds without a word; issue 47). The report
/// reads them as it always did (`report::data::runs_of`: those the current manifest makes for
/// their seeds).
fn listed_runs(
    runs: &[RunSpec],
    lock: &Lock,
    manifest_path: &Path,
    results: &Path,
    progress: &Sink,
) -> Vec<String> {
    let mut names: Vec<String> = runs.iter().map(|r| r.name.clone()).collect();
    let key = repro_store::layout::manifest_key(manifest_path, results);
    if let Some(before) = lock.manifests.get(&key) {
        let kept: Vec<String> = before
            .iter()
            .filter(|n| !names.contains(n) && lock.runs.contains_key(*n))
            .cloned()
            .collect();
        if !kept.is_empty() {
            progress(&Event::Note(format!(
                "kept {} of other seeds listed before (made with --seeds): {}",
                repro_io::count_of(kept.len(), "run"),
                kept.join(", ")
            )));
        }
        names.extend(kept);
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;
    use repro_learn::learn::agent::Algorithm;
    use repro_learn::learn::train::TrainSpec;
    use repro_sim::env::Task;

    /// A small run's spec, and a folder under a fresh store that holds a finished run of it
    /// (files of made-up bytes: nothing here trains or evaluates).
    fn done_run() -> (repro_io::TempDir, RunSpec, std::path::PathBuf) {
        let store = repro_io::TempDir::new();
        let r = RunSpec::new(
            TrainSpec::new(Task::Tracking, Algorithm::Td3, 1000, 16, 0),
            10,
            0,
        );
        let dir = store.path().join(&r.name);
        std::fs::create_dir_all(&dir).unwrap();
        for file in layout::ARTIFACTS {
            std::fs::write(dir.join(file), format!("{file} bytes")).unwrap();
        }
        let spec = serde_yaml::to_string(&r.train).unwrap();
        std::fs::write(dir.join(layout::SPEC_FILE), spec).unwrap();
        assert_eq!(Status::of(&dir), Status::Done);
        (store, r, dir)
    }

    fn quiet() -> Sink {
        std::sync::Arc::new(|_: &Event| {})
    }

    #[test]
    fn a_done_run_that_is_not_what_the_lock_recorded_is_refused_or_made_again() {
        let (store, r, dir) = done_run();
        let mut lock = Lock::default();
        lock.record_run(&r.name, &r.id, &dir).unwrap();
        let runs = [r.clone()];
        assert!(check_reused(&runs, store.path(), &mut lock, Reuse::default(), &quiet()).is_ok());
        std::fs::write(dir.join(layout::ACTOR_FILE), "other bytes").unwrap();
        let e = check_reused(&runs, store.path(), &mut lock, Reuse::default(), &quiet())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("actor.safetensors: not reused: ") && e.contains("--remake"),
            "{e}"
        );
        assert!(dir.is_dir(), "refused, nothing removed");
        let remake = Reuse {
            remake: true,
            ..Reuse::default()
        };
        check_reused(&runs, store.path(), &mut lock, remake, &quiet()).unwrap();
        assert!(!dir.exists(), "with --remake the run is made again");
    }

    #[test]
    fn a_run_the_lock_does_not_list_is_adopted_only_when_asked_with_its_own_spec_and_no_link() {
        let (store, r, dir) = done_run();
        let runs = [r.clone()];
        let check = |reuse| {
            let mut lock = Lock::default();
            check_reused(&runs, store.path(), &mut lock, reuse, &quiet()).map(|()| lock)
        };
        let e = check(Reuse::default()).unwrap_err().to_string();
        assert!(
            e.contains(&format!(
                "not adopted: run {} is finished but not in the lock",
                r.name
            )) && e.contains("--adopt"),
            "{e}"
        );
        assert!(dir.is_dir(), "refused, nothing removed");
        // Its metrics are not readable as metrics: no protocol to re-evaluate on, so the
        // spec alone decides (the queue evaluates it).
        let adopt = Reuse {
            adopt: true,
            ..Reuse::default()
        };
        assert!(
            check(adopt).unwrap().runs[&r.name].adopted,
            "marked adopted"
        );
        std::fs::write(dir.join(layout::SPEC_FILE), "task: search\n").unwrap();
        let e = check(adopt).unwrap_err().to_string();
        assert!(
            e.contains("spec.yaml: not adopted: not the spec of run"),
            "{e}"
        );
        std::fs::write(
            dir.join(layout::SPEC_FILE),
            serde_yaml::to_string(&r.train).unwrap(),
        )
        .unwrap();
        std::os::unix::fs::symlink("/etc/hostname", dir.join("extra")).unwrap();
        let e = check(adopt).unwrap_err().to_string();
        assert!(e.contains("not adopted: a link in a run folder"), "{e}");
        std::fs::remove_file(dir.join("extra")).unwrap();
        let remake = Reuse {
            remake: true,
            ..Reuse::default()
        };
        check(remake).unwrap();
        assert!(!dir.exists(), "with --remake it is trained here");
    }
}
