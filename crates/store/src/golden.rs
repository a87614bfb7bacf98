//! What a profile's runs recorded of the binary that made them (their provenance: the kernel,
//! a dirty tree), and a made lock against a golden one under the kernel policy: bytes are
//! compared only where this machine's matmul kernel is the one the runs recorded, since
//! training and evaluation are bit-exact per kernel only.

use std::path::Path;

use crate::layout::{LOCK_FILE, PROVENANCE_FILE, RUNS_DIR};
use crate::lock::{load_lock, FileError, Lock};
use crate::provenance::Provenance;

/// Whether this machine runs the matmul kernel the runs under a profile recorded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// The one they recorded: bytes are comparable.
    Same,
    /// Another: says which they recorded and which runs here.
    Other(String),
}

/// Whether this machine runs every matmul kernel the runs under `profile_dir` recorded.
pub fn same_kernel(profile_dir: &Path) -> Result<Kernel, FileError> {
    Ok(kernel_policy(
        &recorded_kernels(profile_dir)?,
        &crate::provenance::kernels_here(),
    ))
}

/// `Same` where every kernel of `recorded` (at least one) is among those `here` runs.
fn kernel_policy(recorded: &[String], here: &[String]) -> Kernel {
    if !recorded.is_empty() && recorded.iter().all(|k| here.contains(k)) {
        Kernel::Same
    } else {
        Kernel::Other(format!(
            "its runs recorded kernel {recorded:?}, this machine runs {here:?}"
        ))
    }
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
pub fn compare_with_golden(golden: &Path, made: &Path) -> Result<Comparison, FileError> {
    let read = |dir: &Path| load_lock(&dir.join(LOCK_FILE));
    let (golden_lock, made_lock) = (read(golden)?, read(made)?);
    let diffs = compare_locks(&golden_lock, &made_lock);
    if diffs.is_empty() {
        return Ok(Comparison::Same);
    }
    // A lock of no run records no kernel: nothing was compared, on any kernel.
    if golden_lock.runs.is_empty() || made_lock.runs.is_empty() {
        return Ok(Comparison::Differ(diffs));
    }
    Ok(match same_kernel(golden)? {
        Kernel::Same => Comparison::Differ(diffs),
        Kernel::Other(why) => Comparison::OtherKernel {
            differing: diffs.len(),
            why,
        },
    })
}

/// The entries in which two locks differ: each run's and derived artifact's hash, and the
/// manifests' run lists.
pub fn compare_locks(golden: &Lock, made: &Lock) -> Vec<String> {
    let mut diffs = Vec::new();
    for (which, lock) in [("golden", golden), ("made", made)] {
        if lock.runs.is_empty() {
            diffs.push(format!(
                "the {which} lock lists no run: nothing compared is not the same"
            ));
        }
    }
    let mut names: Vec<&String> = golden.runs.keys().chain(made.runs.keys()).collect();
    names.sort();
    names.dedup();
    for name in names {
        match (golden.runs.get(name), made.runs.get(name)) {
            (Some(g), Some(m)) => {
                for (file, want) in &g.artifacts {
                    match m.artifacts.get(file) {
                        None => diffs.push(format!("run {name}: {file} is not in the made lock")),
                        Some(got) if got != want => {
                            diffs.push(format!("run {name}: {file} differs"))
                        }
                        Some(_) => {}
                    }
                }
                for file in m.artifacts.keys().filter(|f| !g.artifacts.contains_key(*f)) {
                    diffs.push(format!("run {name}: {file} is not in the golden lock"));
                }
            }
            (Some(_), None) => diffs.push(format!("run {name}: only in the golden lock")),
            (None, _) => diffs.push(format!("run {name}: not in the golden lock")),
        }
    }
    let mut rels: Vec<&String> = golden.derived.keys().chain(made.derived.keys()).collect();
    rels.sort();
    rels.dedup();
    for rel in rels {
        match (golden.derived.get(rel), made.derived.get(rel)) {
            (Some(_), None) => diffs.push(format!("derived {rel}: only in the golden lock")),
            (None, Some(_)) => diffs.push(format!("derived {rel}: not in the golden lock")),
            (g, m) if g != m => diffs.push(format!("derived {rel} differs")),
            _ => {}
        }
    }
    if golden.manifests != made.manifests {
        diffs.push("the manifests' run lists differ".to_string());
    }
    diffs
}

/// The provenance of each locked run of a profile, by run name.
fn recorded_provenance(profile_dir: &Path) -> Result<Vec<(String, Provenance)>, FileError> {
    let lock = load_lock(&profile_dir.join(LOCK_FILE))?;
    let mut out = Vec::new();
    for name in lock.runs.keys() {
        let file = profile_dir.join(RUNS_DIR).join(name).join(PROVENANCE_FILE);
        let text = repro_io::read_regular_text(&file, repro_io::MAX_YAML_BYTES as u64)
            .map_err(|e| FileError::at(&file, e))?;
        let p: Provenance = serde_yaml::from_str(&text).map_err(|e| FileError::at(&file, e))?;
        out.push((name.clone(), p));
    }
    Ok(out)
}

/// The kernels a profile's lock records for its runs (bit-exactness holds per kernel): locked,
/// so that no unlocked edit turns a byte comparison into a band comparison (issue 38). A lock
/// that records none for some run (written before kernels were locked) is an error: relock it
/// with `repro run`.
pub fn recorded_kernels(profile_dir: &Path) -> Result<Vec<String>, FileError> {
    let lock_file = profile_dir.join(LOCK_FILE);
    let lock = load_lock(&lock_file)?;
    let mut kernels = Vec::new();
    for (name, run) in &lock.runs {
        match &run.kernel {
            Some(k) => kernels.push(k.clone()),
            None => {
                return Err(FileError::at(
                    &lock_file,
                    format!(
                        "run {name}: the lock records no kernel (a lock of before issue 38); \
                         `repro run` on the profile relocks it"
                    ),
                ))
            }
        }
    }
    kernels.sort();
    kernels.dedup();
    Ok(kernels)
}

/// The runs of a profile made by a binary built from a tree with uncommitted changes (a
/// commit recorded as `…-dirty`): a reader cannot rebuild that binary exactly. Run name and
/// commit, sorted by name.
pub fn dirty_runs(profile_dir: &Path) -> Result<Vec<(String, String)>, FileError> {
    Ok(recorded_provenance(profile_dir)?
        .into_iter()
        .filter_map(|(name, p)| {
            p.git_commit
                .filter(|c| c.ends_with("-dirty"))
                .map(|c| (name, c))
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lock::tests::lock;

    /// Bytes are compared only where this machine runs every kernel the runs recorded: a
    /// portable profile on a CPU that also runs the native kernel, not a native profile on one
    /// that does not, nor a profile of both kernels there.
    #[test]
    fn bytes_are_compared_only_on_every_recorded_kernel() {
        let names = |k: &[&str]| k.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let native = crate::provenance::NATIVE_KERNEL;
        let both = names(&["fma", native]);
        assert_eq!(kernel_policy(&names(&["fma"]), &both), Kernel::Same);
        assert_eq!(kernel_policy(&both, &both), Kernel::Same);
        for (recorded, here) in [
            (names(&[native]), names(&["fma"])),
            (both.clone(), names(&["fma"])),
            (names(&["fma"]), names(&["avx"])),
            (Vec::new(), both.clone()),
        ] {
            assert!(
                matches!(kernel_policy(&recorded, &here), Kernel::Other(_)),
                "{recorded:?} on {here:?}"
            );
        }
        let here = crate::provenance::kernels_here();
        assert_eq!(
            here[0],
            crate::provenance::kernel().1,
            "the portable kernel first"
        );
    }

    #[test]
    fn compare_locks_names_each_difference() {
        let golden = lock("aa", "dd");
        assert!(compare_locks(&golden, &golden.clone()).is_empty());
        assert_eq!(
            compare_locks(&golden, &lock("ab", "dd")),
            ["run run-a: actor.safetensors differs"]
        );
        assert_eq!(
            compare_locks(&golden, &lock("aa", "de")),
            ["derived derived/t/x.yaml differs"]
        );
        let mut extra = golden.clone();
        extra
            .runs
            .insert("run-b".into(), golden.runs["run-a"].clone());
        assert_eq!(
            compare_locks(&golden, &extra),
            ["run run-b: not in the golden lock"]
        );
        assert_eq!(
            compare_locks(&extra, &golden),
            ["run run-b: only in the golden lock"]
        );
    }
}
