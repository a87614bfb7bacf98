//! Evaluation throughput: 10,000 tracking episodes on two threads (`repro_learn::eval::evaluate`, 256
//! worlds a thread, one batched actor forward a step), with
//! - `eval.tracking.10k`: an actor of Table 2's shape (400-300) whose last layer is zero, so that
//!   it outputs no thrust and episodes run to their 500 steps unless the UAV's random start
//!   velocity carries it into an obstacle or a wall (the `.steps` line says how many steps were
//!   made): close to the load of 10,000 × 500 steps, each with a forward of the paper's network;
//! - `eval.tracking.10k.reference`: the committed reference profile's trained tracking actor
//!   (64-64), episodes as long as it lasts (when `results/reference` holds it).
//!
//! Prints one `name: value unit` line per figure.
//!
//! Run: `cargo bench --bench eval` (or `scripts/bench.sh`).

use std::path::Path;
use std::time::Instant;

use repro_learn::eval::{evaluate, EvalSpec, Metrics};
use repro_learn::learn::nn::{Arch, Mlp, Output};
use repro_learn::learn::weights::ActorInfo;
use repro_learn::policy::{ActorPolicy, Policy};
use repro_sim::env::{EnvConfig, Task};
use repro_sim::rng::Streams;

const EPISODES: u64 = 10_000;

/// Seconds for the episodes, and what they did.
fn time(actor: &ActorPolicy) -> (f64, Metrics) {
    let spec = EvalSpec {
        task: Task::Tracking,
        cfg: EnvConfig::default(),
        max_steps: Task::Tracking.default_max_steps(),
        seed: 0,
        episodes: EPISODES,
        threads: 2,
        batch: 256,
    };
    let started = Instant::now();
    let records = evaluate(&spec, &|| Box::new(actor.clone()) as Box<dyn Policy>).unwrap();
    (
        started.elapsed().as_secs_f64(),
        Metrics::of(&records, spec.seed),
    )
}

fn report(name: &str, actor: &ActorPolicy) {
    let (secs, m) = time(actor);
    let steps = m.mean_steps * m.episodes as f64;
    println!("{name}: {secs:.2} s");
    println!("{name}.steps: {:.2} M steps", steps / 1e6);
    println!("{name}.rate: {:.2} M steps/s", steps / secs / 1e6);
}

fn main() {
    let hidden = vec![400, 300];
    let arch = Arch {
        inputs: vec![Task::Tracking.obs_dim()],
        hidden: hidden.clone(),
        output: 2,
    };
    let mut net = Mlp::new(
        arch,
        Output::Tanh,
        &mut Streams::new(0, "bench.eval").get(0),
    );
    let last = net.layers.last_mut().expect("layers");
    for p in last.weights.iter_mut().chain([&mut last.bias]) {
        p.values.fill(0.0);
    }
    let info = ActorInfo::new(Task::Tracking, hidden, &EnvConfig::default());
    let thrust_max = EnvConfig::default().thrust_max;
    report(
        "eval.tracking.10k",
        &ActorPolicy::new(net, info, thrust_max),
    );
    let runs = Path::new("results/reference/runs");
    let trained = std::fs::read_dir(runs).ok().and_then(|dir| {
        let mut paths: Vec<_> = dir
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with("tracking-ddpg3c-s0-"))
            })
            .collect();
        paths.sort();
        paths.into_iter().next()
    });
    match trained {
        Some(run) => report(
            "eval.tracking.10k.reference",
            &ActorPolicy::load(&run.join("actor.safetensors")).unwrap(),
        ),
        None => println!("(no reference tracking actor under {})", runs.display()),
    }
}
