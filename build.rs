//! Records the compiler's version and the source's git commit for run provenance.
fn main() {
    let run = |cmd: &str, args: &[&str]| {
        std::process::Command::new(cmd)
            .args(args)
            // A git command that refreshes the index's stat data may rewrite .git/index, which
            // this script watches, and the next build would run again: `git status` writes
            // nothing with this set (`git describe --dirty` rewrites it anyway, after a fresh
            // clone or checkout, so it is not used).
            .env("GIT_OPTIONAL_LOCKS", "0")
            .output()
            .ok()
            .filter(|o| o.status.success())
            .and_then(|o| String::from_utf8(o.stdout).ok())
            .map(|s| s.trim().to_string())
            .unwrap_or_default()
    };
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    println!(
        "cargo:rustc-env=REPRO_RUSTC_VERSION={}",
        run(&rustc, &["--version"])
    );
    // The commit the binary is built from (`-dirty` when the tree has changes), refreshed when
    // a commit, the index or a source file changes.
    let commit = run("git", &["describe", "--always"]);
    let changed = !run("git", &["status", "--porcelain", "--untracked-files=no"]).is_empty();
    let dirty = if changed && !commit.is_empty() {
        "-dirty"
    } else {
        ""
    };
    println!("cargo:rustc-env=REPRO_GIT_DESCRIBE={commit}{dirty}");
    for path in [
        "build.rs",
        "src",
        "crates",
        "Cargo.toml",
        ".git/HEAD",
        ".git/index",
        ".git/refs",
    ] {
        println!("cargo:rerun-if-changed={path}");
    }
}
