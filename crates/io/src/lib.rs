//! Atomic file writes (an artifact is either absent or complete, never half-written), and the
//! small helpers every layer may use: temporary folders, paths, error chains, counts in words.

use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename, so a
/// reader (or a crash) never sees a partial file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    check_replaceable(path)?;
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    if let Some(dir) = dir {
        std::fs::create_dir_all(dir)?;
    }
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::other(format!("{} names no file", path.display())))?;
    let tmp = path.with_file_name(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Whether `path` may be written over: it does not exist, or it is a regular file. A link, a
/// FIFO, a device or a folder is refused (the rename of an atomic write would replace the
/// thing itself: `--out /dev/null` as root made `/dev/null` a regular file; issue 47).
pub fn check_replaceable(path: &Path) -> std::io::Result<()> {
    match std::fs::symlink_metadata(path) {
        Ok(meta) if !meta.file_type().is_file() => Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "exists and is not a regular file (a link, a FIFO, a device or a folder is never \
             written over)",
        )),
        _ => Ok(()),
    }
}

/// The metadata of `path` if it is a regular file (or a link to one); anything else (a FIFO, a
/// device, a folder) is an error before any reader opens it, so that nothing blocks on it.
/// Every reader of the store and of an input goes through this or `read_regular`.
pub fn check_regular(path: &Path) -> std::io::Result<std::fs::Metadata> {
    let meta = std::fs::metadata(path)?;
    if meta.is_file() {
        Ok(meta)
    } else {
        Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file (a FIFO, a device or a folder is never read)",
        ))
    }
}

/// The most bytes a policy or weights file (`--policy`) may hold.
pub const MAX_INPUT_BYTES: u64 = 1 << 30;

/// The bytes of the regular file at `path`, at most `max` of them. Anything else (a FIFO, a
/// device such as `/dev/urandom`, a folder) is refused before it is opened, so that no read
/// blocks or runs without bound; a file over `max` is refused by its size.
pub fn read_regular(path: &Path, max: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read as _;
    let invalid = |m: String| std::io::Error::new(std::io::ErrorKind::InvalidInput, m);
    let meta = check_regular(path)?;
    if meta.len() > max {
        return Err(invalid(format!("{} bytes; at most {max}", meta.len())));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(max.saturating_add(1))
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(invalid(format!("more than {max} bytes")));
    }
    Ok(bytes)
}

/// `read_regular` as UTF-8 text.
pub fn read_regular_text(path: &Path, max: u64) -> std::io::Result<String> {
    String::from_utf8(read_regular(path, max)?).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "not UTF-8 text".to_string(),
        )
    })
}

/// An error and its sources, joined by ": " (each level's message once).
pub fn error_chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    clip_message(text)
}

/// The most characters an error message shows: a message that quotes what it refuses (a
/// cell of a 5 MB CSV, a whole file read as a scenario) names it, never echoes it (issue 38).
pub const MAX_MESSAGE_CHARS: usize = 1_000;

/// `text` cut to `MAX_MESSAGE_CHARS` characters, saying how many it left out.
pub fn clip_message(text: String) -> String {
    let n = text.chars().count();
    if n <= MAX_MESSAGE_CHARS {
        return text;
    }
    let kept: String = text.chars().take(MAX_MESSAGE_CHARS).collect();
    format!("{kept}… ({} more characters)", n - MAX_MESSAGE_CHARS)
}

/// A fresh folder under the system's temporary directory, removed with everything in it when
/// the value is dropped: scratch space for tests (the `tempfile` crate's `tempdir`, without the
/// features it switches on in shared dependencies, which made `cargo test` rebuild polars).
pub struct TempDir {
    path: std::path::PathBuf,
}

impl TempDir {
    pub fn new() -> Self {
        use std::sync::atomic::{AtomicU64, Ordering};
        static NEXT: AtomicU64 = AtomicU64::new(0);
        loop {
            let n = NEXT.fetch_add(1, Ordering::Relaxed);
            let path = std::env::temp_dir().join(format!("repro-{}-{n}", std::process::id()));
            match std::fs::create_dir(&path) {
                Ok(()) => return Self { path },
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => panic!("cannot create {}: {e}", path.display()),
            }
        }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Default for TempDir {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.path);
    }
}

/// The largest YAML text the project reads (manifests, scenarios, file metadata), bytes.
pub const MAX_YAML_BYTES: usize = 1 << 20;
/// The deepest nesting of `[` and `{` a YAML text may have.
pub const MAX_YAML_DEPTH: usize = 64;

/// Refuses a YAML text too large or too deeply nested to be parsed quickly, before parsing
/// (a parser's cost can grow with the square of the depth), and one whose top level is not a
/// mapping of fields (every file the project reads as YAML is one), saying so without echoing
/// the text: a file that is not the project's (a link to `/etc/passwd`) was quoted back in a
/// parser's "invalid type: string …" (issue 47).
pub fn check_yaml_text(text: &str) -> Result<(), String> {
    check_yaml_bounds(text)?;
    let kind = match serde_yaml::from_str::<serde_yaml::Value>(text) {
        // What does not parse is the typed parser's to describe (its line and column).
        Err(_) | Ok(serde_yaml::Value::Mapping(_) | serde_yaml::Value::Null) => return Ok(()),
        Ok(serde_yaml::Value::Sequence(_)) => "a list",
        Ok(serde_yaml::Value::Tagged(_)) => "a tagged value",
        Ok(_) => "a single value (a string or a number)",
    };
    Err(format!(
        "not a YAML mapping of fields: the whole file is {kind}"
    ))
}

/// The size and depth bounds of `check_yaml_text` alone, for a YAML text that need not be a
/// mapping (a checkpoint's metadata is a sequence).
pub fn check_yaml_bounds(text: &str) -> Result<(), String> {
    if text.len() > MAX_YAML_BYTES {
        return Err(format!(
            "{} bytes of YAML; at most {MAX_YAML_BYTES}",
            text.len()
        ));
    }
    let mut depth = 0usize;
    for b in text.bytes() {
        match b {
            b'[' | b'{' => {
                depth += 1;
                if depth > MAX_YAML_DEPTH {
                    return Err(format!("YAML nested deeper than {MAX_YAML_DEPTH} levels"));
                }
            }
            b']' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    Ok(())
}

/// The path of `to` relative to the directory `from`, with `/` separators (for a Markdown
/// link). Both are made absolute, resolving links through their longest existing ancestor, so
/// either may not exist yet.
pub fn relative_path(from: &Path, to: &Path) -> String {
    let from = resolved(from);
    let to = resolved(to);
    let common = from
        .components()
        .zip(to.components())
        .take_while(|(a, b)| a == b)
        .count();
    let ups = from.components().count() - common;
    let mut parts: Vec<String> = vec!["..".to_string(); ups];
    parts.extend(
        to.components()
            .skip(common)
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    if parts.is_empty() {
        ".".to_string()
    } else {
        parts.join("/")
    }
}

/// `path` made absolute, its longest existing ancestor canonicalized.
fn resolved(path: &Path) -> std::path::PathBuf {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut rest = Vec::new();
    let mut head = absolute.as_path();
    loop {
        if let Ok(real) = head.canonicalize() {
            return rest.iter().rev().fold(real, |p, c| p.join(c));
        }
        match (head.parent(), head.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                head = parent;
            }
            _ => return absolute,
        }
    }
}

/// Whether files can be written in `dir` (created if missing): a probe file is written and
/// removed, so that work whose results could not be saved is refused before it starts.
pub fn check_writable(dir: &Path) -> std::io::Result<()> {
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    std::fs::create_dir_all(dir)?;
    let probe = dir.join(format!(".write-probe.{}.tmp", std::process::id()));
    std::fs::write(&probe, b"")?;
    std::fs::remove_file(&probe)
}

/// Removes the temporary files `write_atomic` left in `dir` when its writer was killed: those
/// named `.NAME.PID.tmp` whose process no longer runs. Where processes cannot be looked up
/// (no `/proc`), nothing is removed.
pub fn remove_stale_temps(dir: &Path) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(listing) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in listing.filter_map(|e| e.ok()) {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(stem) = name.strip_prefix('.').and_then(|n| n.strip_suffix(".tmp")) else {
            continue;
        };
        let Some(pid) = stem.rsplit('.').next().and_then(|p| p.parse::<u32>().ok()) else {
            continue;
        };
        let alive = pid == std::process::id() || Path::new(&format!("/proc/{pid}")).exists();
        if !alive {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Writes `value` as YAML to `path`, atomically.
pub fn write_yaml<T: serde::Serialize>(path: &Path, value: &T) -> std::io::Result<()> {
    let text = serde_yaml::to_string(value).map_err(std::io::Error::other)?;
    write_atomic(path, text.as_bytes())
}

/// Whether a parse error says where the input is wrong: a field, a line, or what is wrong with
/// the whole text (for the tests of mangled inputs).
/// `n` of `noun` as a person writes it: "1 job", "2 jobs".
pub fn count_of(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// Whether a parse error says where in its file it lies (a field, a line): what the tests of
/// every parser (manifests, scenarios) hold their errors to.
pub fn names_a_place(message: &str) -> bool {
    [
        "field `",
        "line ",
        "nested deeper",
        "missing field",
        "invalid type",
        "EOF",
        "the whole file",
    ]
    .iter()
    .any(|w| message.contains(w))
}

/// What can be wrong with a YAML input file (a manifest, a scenario): unreadable, unparsable,
/// or a field that fails validation. Each names the file; `Invalid` the field too.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    #[error("{}: cannot read the {what}", file.display())]
    Read {
        file: std::path::PathBuf,
        /// "manifest", "scenario".
        what: &'static str,
        source: std::io::Error,
    },
    /// serde_yaml's message names the field, line and column.
    #[error("{}: {message}", file.display())]
    Parse {
        file: std::path::PathBuf,
        message: String,
    },
    #[error("{}: field `{field}`: {message}", file.display())]
    Invalid {
        file: std::path::PathBuf,
        field: String,
        message: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_message_is_clipped_and_says_so() {
        assert_eq!(clip_message("short".into()), "short");
        let long = clip_message("x".repeat(5_000_000));
        assert!(
            long.ends_with("… (4999000 more characters)"),
            "{}",
            &long[990..]
        );
        assert_eq!(
            long.chars().filter(|&c| c == 'x').count(),
            MAX_MESSAGE_CHARS
        );
    }

    #[test]
    fn a_count_of_one_is_singular() {
        assert_eq!(count_of(1, "job"), "1 job");
        assert_eq!(count_of(0, "run"), "0 runs");
        assert_eq!(count_of(2, "job"), "2 jobs");
    }

    #[test]
    fn stale_temp_files_of_dead_writers_go() {
        let dir = TempDir::new();
        let d = dir.path();
        // PIDs above the kernel's limit (2^22) never run; this process's own file stays.
        let dead = d.join(".checkpoint.safetensors.4999999.tmp");
        let mine = d.join(format!(".metrics.yaml.{}.tmp", std::process::id()));
        let other = d.join("notes.4999999.tmp");
        for f in [&dead, &mine, &other] {
            std::fs::write(f, b"x").unwrap();
        }
        remove_stale_temps(d);
        assert!(!dead.exists());
        assert!(mine.exists() && other.exists());
    }

    #[test]
    fn relative_paths_between_folders() {
        let root = crate::TempDir::new();
        let r = root.path();
        std::fs::create_dir_all(r.join("experiments")).unwrap();
        for (from, to, want) in [
            ("results/reference", "experiments", "../../experiments"),
            (
                "work/first-run/smoke",
                "experiments",
                "../../../experiments",
            ),
            ("experiments", "experiments", "."),
            ("experiments", "docs/CHOICES.md", "../docs/CHOICES.md"),
        ] {
            assert_eq!(
                relative_path(&r.join(from), &r.join(to)),
                want,
                "{from} -> {to}"
            );
        }
    }

    #[test]
    fn a_yaml_text_that_is_no_mapping_is_named_by_its_kind_alone() {
        assert!(check_yaml_text("a: 1\nb: [1, 2]\n").is_ok());
        assert!(
            check_yaml_text("").is_ok(),
            "empty: the typed parser says what is missing"
        );
        assert!(
            check_yaml_text("a: [").is_ok(),
            "broken: the typed parser says where"
        );
        for (text, kind) in [
            ("root:x:0:0 SECRET", "a single value"),
            ("- 1\n- 2\n", "a list"),
        ] {
            let e = check_yaml_text(text).unwrap_err();
            assert!(e.contains(kind) && !e.contains("SECRET"), "{e}");
        }
    }
}
