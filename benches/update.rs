//! Update throughput of DDPG, TD3 and DDPG-3C (Table 2 networks, 400-300) at batch 256 and
//! 1024 on one and two threads, the actor's forward at batch 1 and 1024, the f32 matmul peak of
//! this machine, and the achieved GFLOP/s (the matmuls `nn` computes, `update_flops`) and its
//! share of that peak on as many threads. Where the CPU runs the native kernel (AVX-512F), the
//! updates, the peak and the shares once more on it, as `….native.…` lines.
//! Prints one `name: value unit` line per figure.
//!
//! Run: `cargo bench --bench update` (or `scripts/bench.sh`). Arguments filter the figures by
//! substring, e.g. `cargo bench --bench update -- ddpg3c.b256`.

use std::time::Instant;

use dfdx::prelude::*;
use repro_learn::learn::agent::{Agent, Algorithm};
use repro_learn::learn::nn::Kernel;
use repro_learn::learn::replay::Batch;
use repro_sim::rng::Streams;

const OBS: usize = 10;

fn batch(n: usize) -> Batch {
    let mut rng = Streams::new(0, "bench").get(0);
    use rand::Rng as _;
    let mut v = |k: usize| {
        (0..k)
            .map(|_| rng.gen_range(0.0..1.0))
            .collect::<Vec<f32>>()
    };
    Batch {
        size: n,
        obs: v(n * OBS),
        action: v(n * 2),
        reward: v(n),
        next_obs: v(n * OBS),
        terminal: vec![0.0; n],
    }
}

fn time_updates(algo: Algorithm, n: usize, threads: usize, kernel: Kernel) -> f64 {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut agent = Agent::new(algo.config(), OBS, 0).on(kernel);
        let b = batch(n);
        let mut noise = Streams::new(0, "noise").get(0);
        for _ in 0..3 {
            agent.update(&b, &mut noise);
        }
        let reps = if n >= 1024 { 10 } else { 30 };
        let started = Instant::now();
        for _ in 0..reps {
            agent.update(&b, &mut noise);
        }
        started.elapsed().as_secs_f64() / reps as f64
    })
}

/// Seconds per actor forward (Table 2 actor, no tape) on `n` states.
fn time_forward(n: usize, threads: usize) -> f64 {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let agent = Agent::new(Algorithm::Ddpg.config(), OBS, 0);
        let obs = batch(n).obs;
        let _ = agent.act(&obs);
        let reps = (200_000 / n).clamp(20, 20_000);
        let started = Instant::now();
        for _ in 0..reps {
            std::hint::black_box(agent.act(std::hint::black_box(&obs)));
        }
        started.elapsed().as_secs_f64() / reps as f64
    })
}

/// GFLOP/s of a 2048² f32 matmul on `threads` threads through the kernel's `gemm` (dfdx's
/// matmul for the portable kernel, the same call dfdx makes).
fn peak(threads: usize, kernel: Kernel) -> f64 {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let n = 2048;
        let (a, b) = (vec![0.5f32; n * n], vec![0.25f32; n * n]);
        let mut c = vec![0.0f32; n * n];
        let dev = Cpu::default();
        let ta: Tensor<(usize, usize), f32, _> = dev.tensor_from_vec(a.clone(), (n, n));
        let tb: Tensor<(usize, usize), f32, _> = dev.tensor_from_vec(b.clone(), (n, n));
        let mut once = || match kernel {
            Kernel::Portable => drop(ta.clone().matmul(tb.clone())),
            // SAFETY: three distinct n × n buffers, row-major strides.
            Kernel::Native => unsafe {
                gemm_native::gemm(
                    n,
                    n,
                    n,
                    c.as_mut_ptr(),
                    1,
                    n as isize,
                    false,
                    a.as_ptr(),
                    1,
                    n as isize,
                    b.as_ptr(),
                    1,
                    n as isize,
                    0.0,
                    1.0,
                    false,
                    false,
                    false,
                    gemm_native::Parallelism::Rayon(threads),
                )
            },
        };
        once();
        let reps = 5;
        let started = Instant::now();
        for _ in 0..reps {
            once();
        }
        2.0 * (n * n * n) as f64 * reps as f64 / started.elapsed().as_secs_f64() / 1e9
    })
}

fn main() {
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let wanted = |name: &str| filter.is_empty() || filter.iter().any(|f| name.contains(f.as_str()));
    // Each kernel this CPU runs, with its line prefix.
    for (kernel, prefix) in [(Kernel::Portable, ""), (Kernel::Native, "native.")]
        .into_iter()
        .filter(|(k, _)| k.unavailable().is_none())
    {
        let mut peaks = [0.0; 3];
        for threads in [1, 2] {
            let name = format!("peak.{prefix}matmul.t{threads}");
            peaks[threads] = peak(threads, kernel);
            if wanted(&name) {
                println!("{name}: {:.1} GFLOP/s", peaks[threads]);
            }
        }
        if kernel.is_portable() {
            for n in [1, 1024] {
                for threads in [1, 2] {
                    let name = format!("forward.actor.b{n}.t{threads}");
                    if wanted(&name) {
                        println!("{name}: {:.1} µs", time_forward(n, threads) * 1e6);
                    }
                }
            }
        }
        for algo in Algorithm::ALL {
            for n in [256, 1024] {
                for threads in [1, 2] {
                    let what = format!("{prefix}{}.b{n}.t{threads}", algo.name());
                    if !wanted(&format!("update.{what}")) {
                        continue;
                    }
                    let secs = time_updates(algo, n, threads, kernel);
                    println!("update.{what}: {:.2} ms", secs * 1e3);
                    let gflops = algo.config().update_flops(OBS, n) / secs / 1e9;
                    println!("gflops.{what}: {gflops:.1} GFLOP/s");
                    println!("of_peak.{what}: {:.0} %", 100.0 * gflops / peaks[threads]);
                }
            }
        }
    }
}
