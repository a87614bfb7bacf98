//! Where a result came from: the binary, the machine and the CPU kernel it ran on.
//!
//! Bit-exactness holds per kernel: the networks' matmul (the `gemm` crate) picks its SIMD kernel
//! from the CPU at run time, and a different kernel may round differently. `kernel` names it.

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    pub crate_version: String,
    /// `git describe --always --dirty` of the source tree the binary was built from (build.rs),
    /// if it was a git checkout.
    pub git_commit: Option<String>,
    pub rustc: String,
    pub cpu_model: String,
    /// The SIMD features gemm chooses among, as detected.
    pub cpu_features: Vec<String>,
    /// The matmul kernel gemm runs on those features: `fma`, `avx`, `sse` or `scalar` (the
    /// portable kernel, gemm 0.15), or `NATIVE_KERNEL`.
    pub kernel: String,
    pub threads: usize,
    pub wall_seconds: f64,
    /// The command line that made the result.
    pub command: Vec<String>,
}

/// What a run on the native kernel (`--kernel native`: gemm 0.19, AVX-512F CPUs only) records
/// as its kernel.
pub const NATIVE_KERNEL: &str = "native-avx512f";

/// The kernels this machine runs, by their recorded names: the portable kernel's (`kernel`),
/// and `NATIVE_KERNEL` where the CPU has AVX-512F.
pub fn kernels_here() -> Vec<String> {
    let (features, portable) = kernel();
    let mut here = vec![portable];
    if features.iter().any(|f| f == "avx512f") {
        here.push(NATIVE_KERNEL.to_string());
    }
    here
}

/// The SIMD features gemm selects its kernel by, and the kernel it selects.
///
/// This mirrors `gemm-common` 0.15's `init_gemm_fn`: `fma` if the CPU has FMA, else `avx`,
/// else `sse`, else `scalar`. Its AVX-512 kernel exists only under gemm's `nightly` feature,
/// which this project never enables, so a CPU with AVX-512 runs the `fma` kernel.
pub fn kernel() -> (Vec<String>, String) {
    #[allow(unused_mut)]
    let mut features: Vec<String> = Vec::new();
    #[cfg(target_arch = "x86_64")]
    {
        for (name, on) in [
            ("sse", std::arch::is_x86_feature_detected!("sse")),
            ("sse2", std::arch::is_x86_feature_detected!("sse2")),
            ("avx", std::arch::is_x86_feature_detected!("avx")),
            ("fma", std::arch::is_x86_feature_detected!("fma")),
            ("avx512f", std::arch::is_x86_feature_detected!("avx512f")),
        ] {
            if on {
                features.push(name.to_string());
            }
        }
    }
    let has = |f: &str| features.iter().any(|x| x == f);
    let kernel = if has("fma") {
        "fma"
    } else if has("avx") {
        "avx"
    } else if has("sse") && has("sse2") {
        "sse"
    } else {
        "scalar"
    };
    (features, kernel.to_string())
}

/// What the binary records of its own build (its crate's build script sets these): this crate is
/// below the binary, so the binary passes them in.
#[derive(Clone, Copy, Debug)]
pub struct Build {
    pub crate_version: &'static str,
    /// `git describe --always`, `-dirty` when the tree had changes; empty outside a checkout.
    pub git_describe: Option<&'static str>,
    pub rustc: &'static str,
}

impl Provenance {
    /// The provenance of a result made now, by this process of `build`, on `threads` threads.
    pub fn here(build: Build, threads: usize, wall_seconds: f64) -> Self {
        let (cpu_features, kernel) = kernel();
        let cpu_model = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|s| {
                s.lines()
                    .find(|l| l.starts_with("model name"))
                    .and_then(|l| l.split(':').nth(1))
                    .map(|m| m.trim().to_string())
            })
            .unwrap_or_else(|| "unknown".into());
        let git_commit = build
            .git_describe
            .filter(|d| !d.is_empty())
            .map(str::to_string);
        Self {
            crate_version: build.crate_version.to_string(),
            git_commit,
            rustc: build.rustc.to_string(),
            cpu_model,
            cpu_features,
            kernel,
            threads,
            wall_seconds,
            command: std::env::args_os()
                .map(|a| a.to_string_lossy().into_owned())
                .collect(),
        }
    }

    /// The provenance of a result made on the native kernel.
    pub fn on_native_kernel(self) -> Self {
        Self {
            kernel: NATIVE_KERNEL.to_string(),
            ..self
        }
    }
}
