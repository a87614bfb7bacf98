//! Re-evaluation of a profile's committed actors (the metrics they give now, byte for byte
//! against the committed ones) and a made lock against a golden one, each under the kernel
//! policy: bytes are compared only where this machine's matmul kernel is the one the runs
//! recorded, since evaluations are bit-exact per kernel only.

use std::collections::BTreeMap;
use std::path::Path;

use super::{file_error, StoreError};
use crate::eval::Metrics;
use crate::experiment::manifest::Manifest;
use crate::experiment::runs::RunSpec;
use crate::policy::ActorPolicy;
use crate::store::layout::{lock_path, ACTOR_FILE, METRICS_FILE};
use crate::store::lock::read_lock;
use crate::store::runner::{self, RunError};

/// Whether this machine runs the matmul kernel the runs under a profile recorded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// The one they recorded: bytes are comparable.
    Same,
    /// Another: says which they recorded and which runs here.
    Other(String),
}

/// Whether this machine runs the matmul kernel the runs under `profile_dir` recorded.
pub fn same_kernel(profile_dir: &Path) -> Result<Kernel, StoreError> {
    let recorded = crate::store::lock::recorded_kernels(profile_dir)?;
    let here = crate::provenance::kernel().1;
    Ok(if recorded == [here.clone()] {
        Kernel::Same
    } else {
        Kernel::Other(format!(
            "its runs recorded kernel {recorded:?}, this machine's gemm runs {here}"
        ))
    })
}

/// What comparing a made lock with a golden one found.
#[derive(Debug, PartialEq)]
pub enum Comparison {
    /// Both lock the same bytes.
    Same,
    /// Entries differ although the kernel is the recorded one: a real difference.
    Differ(Vec<String>),
    /// Entries differ on another kernel, where bit-exactness is not expected: the made results
    /// are to be checked against the profile's bands instead.
    OtherKernel { differing: usize, why: String },
}

/// Compares the lock of `made` (a freshly made profile folder) with that of `golden` (the
/// committed one), under the kernel policy.
pub fn compare_with_golden(golden: &Path, made: &Path) -> Result<Comparison, StoreError> {
    let read =
        |dir: &Path| crate::store::lock::load_lock(&dir.join(crate::store::layout::LOCK_FILE));
    let diffs = crate::store::lock::compare_locks(&read(golden)?, &read(made)?);
    if diffs.is_empty() {
        return Ok(Comparison::Same);
    }
    Ok(match same_kernel(golden)? {
        Kernel::Same => Comparison::Differ(diffs),
        Kernel::Other(why) => Comparison::OtherKernel {
            differing: diffs.len(),
            why,
        },
    })
}

/// Re-evaluates the final actor of every run the locked manifests of `profile` need, on its
/// evaluation episodes, and returns the runs whose metrics differ from their `metrics.yaml`,
/// byte for byte. Manifest paths are the lock's, relative to the working directory.
/// Says on `progress` which run it re-evaluates, and how far it is.
pub fn reevaluate(
    results: &Path,
    profile: &str,
    progress: &crate::progress::Sink,
) -> Result<Vec<String>, StoreError> {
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
    for (i, (name, r)) in runs.iter().enumerate() {
        let dir = profile_dir.join(crate::store::layout::RUNS_DIR).join(name);
        let actor = ActorPolicy::load(&dir.join(ACTOR_FILE)).map_err(RunError::from)?;
        let file = dir.join(METRICS_FILE);
        let committed = std::fs::read_to_string(&file).map_err(|e| file_error(&file, e))?;
        // A run shared by manifests with different evaluation counts was evaluated by the one
        // that made it: take the count from its metrics.
        let episodes = serde_yaml::from_str::<Metrics>(&committed)
            .map_err(|e| file_error(&file, e))?
            .episodes;
        progress(&crate::progress::Event::Note(format!(
            "re-evaluating {name} on {episodes} episodes ({} of {})",
            i + 1,
            runs.len()
        )));
        let metrics = runner::evaluate_actor(
            &r.train,
            &actor,
            episodes,
            r.eval_seed,
            runner::EVAL_THREADS,
        )?;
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
