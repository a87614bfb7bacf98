//! Records the compiler's version and the source's git commit for run provenance.
fn main() {
    let run = |cmd: &str, args: &[&str]| {
        std::process::Command::new(cmd)
            .args(args)
            // `git describe --dirty` refreshes the index's stat data and rewrites .git/index,
            // which this script watches: without this, every build would trigger the next.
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
    println!(
        "cargo:rustc-env=REPRO_GIT_DESCRIBE={}",
        run("git", &["describe", "--always", "--dirty"])
    );
    for path in [
        "build.rs",
        "src",
        "Cargo.toml",
        ".git/HEAD",
        ".git/index",
        ".git/refs",
    ] {
        println!("cargo:rerun-if-changed={path}");
    }
}
