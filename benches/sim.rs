//! Simulator throughput: env steps per second for each task with random thrust, one world and
//! vectorized, on one and two threads. Prints one `name: value unit` line per figure.
//!
//! Run: `cargo bench --bench sim` (or `scripts/bench.sh`).

use std::time::{Duration, Instant};

use repro_learn::policy::{Policy, Random};
use repro_sim::env::{Env, EnvConfig, EpisodeStarts, Observation, Task, VecEnv};

/// Wall time each figure runs for.
const BUDGET: Duration = Duration::from_millis(1500);
/// Worlds per vectorized batch.
const SLOTS: usize = 256;

/// One world, reset on its end: steps done within the budget.
fn single(task: Task, seed: u64) -> u64 {
    let cfg = EnvConfig::default();
    let starts = EpisodeStarts::new(seed);
    let mut env = Env::new(task, cfg, task.default_max_steps());
    let mut policy = Random::new(seed, cfg.thrust_max);
    let mut episode = 0;
    starts.reset(&mut env, episode).unwrap();
    let mut thrust = [[0.0; 2]];
    let started = Instant::now();
    let mut steps = 0;
    while started.elapsed() < BUDGET {
        for _ in 0..1000 {
            let ctx = [repro_sim::env::StepContext {
                episode: Some(episode),
                step: env.steps(),
            }];
            policy.act(&ctx, &[env.observe()], &mut thrust);
            if env.step(thrust[0]).done() {
                episode += 1;
                starts.reset(&mut env, episode).unwrap();
            }
        }
        steps += 1000;
    }
    steps
}

/// `SLOTS` worlds stepped together: steps done within the budget.
fn vectorized(task: Task, seed: u64) -> u64 {
    let cfg = EnvConfig::default();
    let mut venv = VecEnv::new(
        task,
        cfg,
        task.default_max_steps(),
        seed,
        0..u64::MAX,
        SLOTS,
    )
    .unwrap();
    let mut policy = Random::new(seed, cfg.thrust_max);
    let mut obs = vec![Observation::default(); SLOTS];
    let mut thrust = vec![[0.0; 2]; SLOTS];
    let started = Instant::now();
    let mut steps = 0;
    while started.elapsed() < BUDGET {
        venv.observe(&mut obs);
        policy.act(venv.contexts(), &obs, &mut thrust);
        venv.step(&thrust, |_, _, _| {}).unwrap();
        steps += SLOTS as u64;
    }
    steps
}

/// Runs `f` on `threads` threads at once (each its own seed) and returns total steps per second.
fn rate(threads: u64, f: fn(Task, u64) -> u64, task: Task) -> f64 {
    let started = Instant::now();
    let steps: u64 = std::thread::scope(|s| {
        let hs: Vec<_> = (0..threads).map(|t| s.spawn(move || f(task, t))).collect();
        hs.into_iter().map(|h| h.join().unwrap()).sum()
    });
    steps as f64 / started.elapsed().as_secs_f64()
}

fn main() {
    // `cargo bench` passes `--bench`; any other argument filters by task name.
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    for task in Task::ALL {
        if !filter.is_empty() && !filter.iter().any(|f| task.name().contains(f.as_str())) {
            continue;
        }
        for (name, f) in [
            ("single", single as fn(Task, u64) -> u64),
            ("vec", vectorized),
        ] {
            for threads in [1, 2] {
                let r = rate(threads, f, task);
                println!(
                    "sim.{}.{name}.t{threads}: {:.2} Msteps/s",
                    task.name(),
                    r / 1e6
                );
            }
        }
    }
}
