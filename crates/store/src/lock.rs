//! The lock of a profile (`results/<profile>/repro.lock`, DVC's `dvc.lock` is the model): each
//! manifest's runs and the sha256 and size of every artifact, read, recorded and written here;
//! the advisory lock that keeps two writers apart; and what `verify` (`store::verify`) checks a
//! store with, which re-hashes a store against
//! its lock. Nothing here trains or evaluates.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::layout::{manifest_key, ARTIFACTS, PROVENANCE_FILE, STORE_LOCK};
use crate::progress::{Event, Sink};

/// The schema of the lock files this binary writes. 1: the fields below without `schema`
/// (read as they are); 2: with it; 3: each run's `kernel`, and its `outcomes.parquet` among its
/// artifacts (a repro of schema 2 refuses such a lock by its schema, rather than by an unknown
/// field); 4: a run's `adopted` mark. A lock of a later schema is refused.
pub const LOCK_SCHEMA: u32 = 4;

/// Locks written before the schema was recorded.
fn schema_1() -> u32 {
    1
}

/// The lock file of a profile.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lock {
    /// The schema this lock is written in (`LOCK_SCHEMA`).
    #[serde(default = "schema_1")]
    pub schema: u32,
    /// Manifest (`layout::manifest_key`: `experiments/table6.yaml`) → the runs it needs.
    pub manifests: BTreeMap<String, Vec<String>>,
    /// Run name → its artifacts.
    pub runs: BTreeMap<String, LockedRun>,
    /// Artifacts derived from several runs (Table 7's whole-period metrics), by path under the
    /// profile's folder.
    #[serde(default)]
    pub derived: BTreeMap<String, Artifact>,
}

impl Default for Lock {
    fn default() -> Self {
        Self {
            schema: LOCK_SCHEMA,
            manifests: BTreeMap::new(),
            runs: BTreeMap::new(),
            derived: BTreeMap::new(),
        }
    }
}

impl Lock {
    /// Records run `name`, of spec id `spec_sha256`, with the hash of each of its artifacts in
    /// its folder `dir` (an adopted run stays marked adopted).
    pub fn record_run(
        &mut self,
        name: &str,
        spec_sha256: &str,
        dir: &Path,
    ) -> Result<(), FileError> {
        self.record_run_of(name, spec_sha256, dir, &ARTIFACTS)
    }

    /// `record_run` of a run made of `files` (a peer run's: `layout::PEER_ARTIFACTS`).
    pub fn record_run_of(
        &mut self,
        name: &str,
        spec_sha256: &str,
        dir: &Path,
        files: &[&str],
    ) -> Result<(), FileError> {
        let mut artifacts = BTreeMap::new();
        for file in files {
            artifacts.insert(file.to_string(), hash_file(&dir.join(file))?);
        }
        let run = LockedRun {
            spec_sha256: spec_sha256.to_string(),
            artifacts,
            kernel: recorded_kernel(dir)?,
            adopted: self.runs.get(name).is_some_and(|r| r.adopted),
        };
        self.runs.insert(name.to_string(), run);
        Ok(())
    }

    /// Records a derived artifact, `rel` under the profile's folder `profile_dir`.
    pub fn record_derived(&mut self, profile_dir: &Path, rel: &str) -> Result<(), FileError> {
        let hash = hash_file(&profile_dir.join(rel))?;
        self.derived.insert(rel.to_string(), hash);
        Ok(())
    }

    /// Records the runs the manifest at `manifest` needs, under its key in a store under
    /// `results` (wherever it was given from).
    pub fn record_manifest(&mut self, manifest: &Path, results: &Path, runs: Vec<String>) {
        self.manifests.insert(manifest_key(manifest, results), runs);
    }

    /// Writes the lock to `path`, atomically.
    pub fn save(&self, path: &Path) -> Result<(), FileError> {
        repro_io::write_yaml(path, self).map_err(|e| file_error(path, e))
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LockedRun {
    /// sha256 of the canonical training spec (the name ends with its first 12 hex).
    pub spec_sha256: String,
    /// File name → hash and size. `provenance.yaml` is left out: its wall time differs from one
    /// making of the run to the next (verify does not count it as an extra file).
    pub artifacts: BTreeMap<String, Artifact>,
    /// The matmul kernel its provenance recorded, locked (issue 38): what decides whether a
    /// golden comparison is of bytes or of bands is never an unlocked line. Absent in locks
    /// written before it; `verify` holds the provenance to it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kernel: Option<String>,
    /// Made elsewhere and adopted with `repro run --adopt` (issue 38): its actor was checked by
    /// evaluating it again; its curves and critics could not be, short of training it again.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub adopted: bool,
}

impl LockedRun {
    /// The entry of a run of spec id `spec_sha256` that `repro run` is about to make: no
    /// artifact yet.
    pub fn being_made(spec_sha256: &str) -> Self {
        Self {
            spec_sha256: spec_sha256.to_string(),
            artifacts: BTreeMap::new(),
            kernel: None,
            adopted: false,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Artifact {
    pub sha256: String,
    pub size: u64,
}

/// A file of the store that cannot be read, written, parsed or trusted.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", file.display())]
pub struct FileError {
    pub file: PathBuf,
    pub message: String,
}

impl FileError {
    pub fn at(file: &Path, message: impl std::fmt::Display) -> Self {
        Self {
            file: file.to_path_buf(),
            message: message.to_string(),
        }
    }
}

pub(super) fn file_error(file: &Path, message: impl std::fmt::Display) -> FileError {
    FileError::at(file, message)
}

/// sha256 and size of a file.
pub fn hash_file(path: &Path) -> Result<Artifact, FileError> {
    // A store's largest artifacts are a few MB; a checkpoint is never hashed.
    let bytes = repro_io::read_regular(path, u64::MAX).map_err(|e| file_error(path, e))?;
    Ok(Artifact {
        sha256: format!("{:x}", Sha256::digest(&bytes)),
        size: bytes.len() as u64,
    })
}

/// A lock that must exist: a missing one is an error (nothing locked is nothing to compare).
pub fn load_lock(path: &Path) -> Result<Lock, FileError> {
    if !path.is_file() {
        return Err(file_error(path, "no such lock"));
    }
    read_lock(path)
}

/// The lock at `path`, or an empty one where none was written yet. A lock of an older schema
/// is read into this one (and written back in it); one of a newer schema is refused.
pub fn read_lock(path: &Path) -> Result<Lock, FileError> {
    let text = match repro_io::read_regular_text(path, repro_io::MAX_YAML_BYTES as u64) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Lock::default()),
        Err(e) => return Err(file_error(path, e)),
    };
    repro_io::check_yaml_text(&text).map_err(|m| file_error(path, m))?;
    // The schema first, so that a newer lock is named as such, not as unknown fields.
    #[derive(Deserialize)]
    struct Schema {
        #[serde(default = "schema_1")]
        schema: u32,
    }
    let schema = serde_yaml::from_str::<Schema>(&text).map_or(1, |s| s.schema);
    if schema == 0 {
        return Err(file_error(path, "lock schema 0: no repro writes it"));
    }
    if schema > LOCK_SCHEMA {
        return Err(file_error(
            path,
            format!(
                "lock schema {schema}, written by a newer repro; this one reads schemas 1 to \
                 {LOCK_SCHEMA}"
            ),
        ));
    }
    let mut lock: Lock = serde_yaml::from_str(&text).map_err(|e| file_error(path, e))?;
    lock.schema = LOCK_SCHEMA;
    lock.check_keys().map_err(|m| file_error(path, m))?;
    Ok(lock)
}

/// The matmul kernel `dir`'s `provenance.yaml` records; `None` without one.
pub(super) fn recorded_kernel(dir: &Path) -> Result<Option<String>, FileError> {
    let file = dir.join(PROVENANCE_FILE);
    if !file.exists() {
        return Ok(None);
    }
    let text = repro_io::read_regular_text(&file, repro_io::MAX_YAML_BYTES as u64)
        .map_err(|e| file_error(&file, e))?;
    let p: crate::provenance::Provenance =
        serde_yaml::from_str(&text).map_err(|e| file_error(&file, e))?;
    Ok(Some(p.kernel))
}

/// Whether `key` is a relative path of plain names inside the store: no root, no `..` or `.`,
/// no empty part, no backslash (issue 38: a key is never a way out of the store).
fn is_inner_path(key: &str) -> bool {
    !key.is_empty()
        && !key.contains('\\')
        && key
            .split('/')
            .all(|part| !part.is_empty() && part != "." && part != "..")
}

impl Lock {
    /// Every name the lock holds is a name inside the store: a run is one plain name, its
    /// artifacts plain paths inside its folder, a derived artifact a plain path under
    /// `derived/`.
    fn check_keys(&self) -> Result<(), String> {
        for (name, run) in &self.runs {
            if !is_inner_path(name) || name.contains('/') {
                return Err(format!(
                    "runs: `{name}` is not a run's name (one plain name)"
                ));
            }
            if let Some(f) = run.artifacts.keys().find(|f| !is_inner_path(f)) {
                return Err(format!("runs.{name}: `{f}` is not a file inside the run"));
            }
        }
        if let Some(key) = self.manifests.keys().find(|k| !is_inner_path(k)) {
            return Err(format!(
                "manifests: `{key}` is not a path inside the repository"
            ));
        }
        for key in self.derived.keys() {
            let under = key.strip_prefix("derived/").is_some_and(is_inner_path);
            if !under {
                return Err(format!("derived: `{key}` is not a file under derived/"));
            }
        }
        Ok(())
    }
}

/// A profile's advisory lock, held while the value lives (the OS drops it if the process dies).
pub struct ProfileLock {
    _file: std::fs::File,
}

/// Takes the advisory lock of `profile_dir`, waiting (and saying for whom) while another
/// process holds it, so that two `repro run`s on one store never train the same run twice or
/// lose each other's entries in `repro.lock`.
pub fn lock_profile(profile_dir: &Path, progress: &Sink) -> Result<ProfileLock, FileError> {
    use std::io::Write as _;
    std::fs::create_dir_all(profile_dir).map_err(|e| file_error(profile_dir, e))?;
    let path = profile_dir.join(STORE_LOCK);
    // The store is written, never through a link (issue 38): not the profile's folder, not its
    // runs/ or derived/, not the writer's lock file.
    for p in [
        profile_dir.to_path_buf(),
        profile_dir.join(crate::layout::RUNS_DIR),
        profile_dir.join(crate::layout::DERIVED_DIR),
        path.clone(),
    ] {
        if is_link(&p) {
            return Err(file_error(
                &p,
                "a link: the store holds plain files and folders only, and is never written \
                 through a link",
            ));
        }
    }
    let mut file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(|e| file_error(&path, e))?;
    match file.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            let holder = repro_io::read_regular_text(&path, 4096).unwrap_or_default();
            progress(&Event::Note(format!(
                "{}: another repro holds this profile ({}); waiting for it to finish",
                profile_dir.display(),
                holder.trim()
            )));
            file.lock().map_err(|e| file_error(&path, e))?;
        }
        Err(std::fs::TryLockError::Error(e)) => return Err(file_error(&path, e)),
    }
    let holder = format!(
        "pid {}: {}\n",
        std::process::id(),
        std::env::args_os()
            .map(|a| a.to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join(" ")
    );
    file.set_len(0)
        .and_then(|()| file.write_all(holder.as_bytes()))
        .map_err(|e| file_error(&path, e))?;
    Ok(ProfileLock { _file: file })
}

/// Every entry under `dir` that is not a folder (files, links, anything else), relative to it,
/// sorted; none if it does not exist. The walk never follows a link: a link is listed, never
/// entered, so that a loop of links or a link out of the store is never walked.
pub fn files_under(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(listing) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in listing.filter_map(|e| e.ok()) {
            let path = e.path();
            // `DirEntry::file_type` is the entry's own type: a link is not followed.
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                stack.push(path);
            } else if let Ok(rel) = path.strip_prefix(dir) {
                out.push(rel.to_string_lossy().into_owned());
            }
        }
    }
    out.sort();
    out
}

/// Every link at or under `dir` (never followed), sorted: the store holds plain files and
/// folders only, and a link may lead out of it.
pub(super) fn links_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if is_link(dir) {
        return vec![dir.to_path_buf()];
    }
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(listing) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in listing.filter_map(|e| e.ok()) {
            match e.file_type() {
                Ok(t) if t.is_symlink() => out.push(e.path()),
                Ok(t) if t.is_dir() => stack.push(e.path()),
                _ => {}
            }
        }
    }
    out.sort();
    out
}

/// The lock of the profile that holds `path` as a locked run folder, a file of one, or a derived
/// artifact, or the lock itself (or a store's writer lock) where `path` is one; `None` where no
/// lock vouches for it. A lock that does not parse vouches for everything beside it: the guard
/// fails closed. `repro train --out`, `repro evaluate --out` and `repro rollout --trace` refuse
/// such a path: a locked artifact changes only through `repro run`.
pub fn locked_by(path: &Path) -> Option<PathBuf> {
    let abs = std::path::absolute(path).ok()?;
    let name = abs.file_name().map(|n| n.to_string_lossy().into_owned());
    if matches!(name.as_deref(), Some(crate::layout::LOCK_FILE | STORE_LOCK)) {
        return Some(abs);
    }
    for profile in abs.ancestors().skip(1).take(3) {
        let lock_file = profile.join(crate::layout::LOCK_FILE);
        if !lock_file.is_file() {
            continue;
        }
        let Ok(lock) = read_lock(&lock_file) else {
            return Some(lock_file);
        };
        let rel = abs.strip_prefix(profile).ok()?;
        let parts: Vec<String> = rel
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        let run = parts.len() >= 2
            && parts[0] == crate::layout::RUNS_DIR
            && lock.runs.contains_key(&parts[1]);
        if run || lock.derived.contains_key(&parts.join("/")) {
            return Some(lock_file);
        }
    }
    None
}

/// The first link in a run's folder, the folder itself included.
pub fn links_in_run(dir: &Path) -> Option<PathBuf> {
    links_under(dir).into_iter().next()
}

fn is_link(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink())
}

/// The first link among `path` and its `levels` nearest ancestors.
fn link_in(path: &Path, levels: usize) -> Option<&Path> {
    path.ancestors().take(levels + 1).find(|p| is_link(p))
}

/// The entries of a folder by name, sorted; none if it does not exist.
pub fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|l| {
            l.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// Checks one file against its locked hash: a line for a missing or mismatching file.
pub fn check_artifact(path: &Path, want: &Artifact) -> Result<Option<String>, FileError> {
    // An artifact lies at most three levels below its profile (`runs/<run>/<file>`,
    // `derived/<item>/<file>`): none of them may be a link.
    if let Some(link) = link_in(path, 2) {
        return Ok(Some(format!(
            "link: {} (the store holds plain files and folders only; a link may lead out of it)",
            link.display()
        )));
    }
    if !path.is_file() {
        return Ok(Some(format!("missing: {}", path.display())));
    }
    let got = hash_file(path)?;
    Ok((&got != want).then(|| {
        format!(
            "mismatch: {} has sha256 {} ({} bytes), the lock says {} ({} bytes)",
            path.display(),
            got.sha256,
            got.size,
            want.sha256,
            want.size
        )
    }))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    fn artifact(sha: &str) -> Artifact {
        Artifact {
            sha256: sha.into(),
            size: 1,
        }
    }

    /// A lock of one run (its actor's hash `actor`) and one derived file (hash `derived`).
    pub(crate) fn lock(actor: &str, derived: &str) -> Lock {
        let mut l = Lock::default();
        l.manifests
            .insert("experiments/table6.yaml".into(), vec!["run-a".into()]);
        l.runs.insert(
            "run-a".into(),
            LockedRun {
                spec_sha256: "s".into(),
                artifacts: [("actor.safetensors".to_string(), artifact(actor))].into(),
                kernel: Some("fma".into()),
                adopted: false,
            },
        );
        l.derived
            .insert("derived/t/x.yaml".into(), artifact(derived));
        l
    }

    #[test]
    fn an_older_lock_is_read_and_a_newer_one_refused() {
        let dir = repro_io::TempDir::new();
        let file = dir.path().join("repro.lock");
        let now = serde_yaml::to_string(&lock("a", "d")).unwrap();
        assert!(
            now.starts_with(&format!("schema: {LOCK_SCHEMA}\n")),
            "{now}"
        );
        let old = now.replace(&format!("schema: {LOCK_SCHEMA}\n"), "");
        std::fs::write(&file, &old).unwrap();
        assert_eq!(read_lock(&file).unwrap(), lock("a", "d"));
        let newer = LOCK_SCHEMA + 1;
        std::fs::write(
            &file,
            now.replace(
                &format!("schema: {LOCK_SCHEMA}"),
                &format!("schema: {newer}"),
            ),
        )
        .unwrap();
        let err = read_lock(&file).unwrap_err().to_string();
        assert!(
            err.ends_with(&format!(
                "repro.lock: lock schema {newer}, written by a newer repro; this one reads \
                 schemas 1 to {LOCK_SCHEMA}"
            )),
            "{err}"
        );
    }
}
