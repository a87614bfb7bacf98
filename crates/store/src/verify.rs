//! `repro verify`: a store re-hashed against its lock, every file and folder it does not know
//! named, and every run's identity checked. Nothing here writes.

use std::path::Path;

use sha2::{Digest, Sha256};

use super::layout::{PROFILE_ENTRIES, PROVENANCE_FILE, SPEC_FILE};
use super::lock::{
    check_artifact, file_error, files_under, links_under, names_in, read_lock, recorded_kernel,
    FileError,
};

/// Re-hashes one profile's artifacts against its lock: one line per missing or mismatching
/// file, per file or folder the lock does not know (in `runs/`, `derived/`, a run's folder or
/// the profile's top level), and per run whose spec does not hash to its locked id and name.
pub fn verify_profile(profile_dir: &Path) -> Result<Vec<String>, FileError> {
    let lock_file = profile_dir.join(crate::layout::LOCK_FILE);
    if !lock_file.is_file() {
        return Err(file_error(
            &lock_file,
            "no lock: nothing here has been made by `repro run`",
        ));
    }
    let lock = read_lock(&lock_file)?;
    if lock.manifests.is_empty() || lock.runs.is_empty() {
        return Err(file_error(
            &lock_file,
            "the lock lists no manifest or no run: nothing to verify is not a pass",
        ));
    }
    let mut problems: Vec<String> = links_under(profile_dir)
        .iter()
        .map(|l| {
            format!(
                "link: {} (the store holds plain files and folders only; a link may lead out of it)",
                l.display()
            )
        })
        .collect();
    for name in names_in(profile_dir) {
        if !PROFILE_ENTRIES.contains(&name.as_str()) {
            problems.push(format!("extra: {}", profile_dir.join(name).display()));
        }
    }
    let derived = profile_dir.join(crate::layout::DERIVED_DIR);
    for rel in files_under(&derived) {
        if !lock.derived.contains_key(&format!("derived/{rel}")) {
            problems.push(format!("extra: {}", derived.join(rel).display()));
        }
    }
    for (rel, want) in &lock.derived {
        problems.extend(check_artifact(&profile_dir.join(rel), want)?);
    }
    let runs = profile_dir.join(crate::layout::RUNS_DIR);
    for name in names_in(&runs) {
        if !lock.runs.contains_key(&name) {
            problems.push(format!(
                "extra: {} (a run the lock does not list)",
                runs.join(name).display()
            ));
        }
    }
    // Every run a manifest's list names is a run of the lock (a list naming a run that does
    // not exist passed, and the report then failed on its missing spec; issue 47).
    for (manifest, names) in &lock.manifests {
        for name in names.iter().filter(|n| !lock.runs.contains_key(*n)) {
            problems.push(format!(
                "missing: {} (a run the lock's list for {manifest} names, not among its runs)",
                runs.join(name).display()
            ));
        }
    }
    for (name, run) in &lock.runs {
        problems.extend(verify_run(&runs.join(name), name, run)?);
    }
    Ok(problems)
}

/// The problems of run `name` in `dir` against its entry of the lock: missing, an artifact
/// that differs, an extra file, another kernel than the locked one, a spec that does not hash
/// to its id.
fn verify_run(
    dir: &Path,
    name: &str,
    run: &super::lock::LockedRun,
) -> Result<Vec<String>, FileError> {
    let mut problems = Vec::new();
    if !dir.is_dir() || run.artifacts.is_empty() {
        problems.push(format!(
            "missing: {} (a run the lock lists{})",
            dir.display(),
            if run.artifacts.is_empty() {
                " with no artifact"
            } else {
                ""
            }
        ));
        return Ok(problems);
    }
    for (file, want) in &run.artifacts {
        problems.extend(check_artifact(&dir.join(file), want)?);
    }
    for f in files_under(dir) {
        if !run.artifacts.contains_key(&f) && f != PROVENANCE_FILE {
            problems.push(format!("extra: {}", dir.join(f).display()));
        }
    }
    // The kernel its provenance records is the locked one.
    if let Some(locked) = &run.kernel {
        let here = recorded_kernel(dir)?;
        if here.as_ref() != Some(locked) {
            problems.push(format!(
                "mismatch: {} records kernel {}; the lock says {locked} for run {name}",
                dir.join(PROVENANCE_FILE).display(),
                here.as_deref().unwrap_or("none")
            ));
        }
    }
    // The run's identity: its spec hashes to the locked id, which its name ends with.
    let spec = dir.join(SPEC_FILE);
    if let Ok(bytes) = repro_io::read_regular(&spec, repro_io::MAX_INPUT_BYTES) {
        let id = format!("{:x}", Sha256::digest(&bytes));
        if id != run.spec_sha256
            || !name.ends_with(&run.spec_sha256[..12.min(run.spec_sha256.len())])
        {
            problems.push(format!(
                "mismatch: {} hashes to spec id {id}; the lock says {} for run {name}",
                spec.display(),
                run.spec_sha256
            ));
        }
    }
    Ok(problems)
}

/// `verify_profile` for every profile under `results` that has a lock; a profile folder with
/// runs but no lock is a problem too, and a results folder with no lock at all is an error
/// (nothing verified is not a pass).
pub fn verify(results: &Path) -> Result<Vec<String>, FileError> {
    let mut problems = Vec::new();
    let mut verified = 0;
    for name in names_in(results) {
        let profile = results.join(&name);
        if profile.join(crate::layout::LOCK_FILE).is_file() {
            problems.extend(verify_profile(&profile)?);
            verified += 1;
        } else if profile.join(crate::layout::RUNS_DIR).is_dir() {
            problems.push(format!(
                "unlocked: {} holds runs but no repro.lock",
                profile.display()
            ));
        }
    }
    if verified == 0 {
        return Err(file_error(
            results,
            "no profile here has a repro.lock: nothing to verify",
        ));
    }
    Ok(problems)
}
