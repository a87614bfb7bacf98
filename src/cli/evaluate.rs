//! A policy over seeded episodes, with SPEC §5's metrics.

use std::error::Error;
use std::path::PathBuf;

use repro_learn::eval::{evaluate, EvalSpec, Metrics};
use repro_learn::learn::nn::Kernel;
use repro_learn::learn::train::defaults;
use repro_learn::policy::PolicySpec;
use repro_sim::env::Task;

use repro_sim::env::WorldOverlay;

use super::*;

/// The metrics as the lines `repro train` and `repro evaluate` print.
pub(super) fn metrics_text(task: Task, m: &Metrics) -> String {
    let pct = |r: &repro_learn::eval::Rate| {
        format!(
            "{} of {} = {:.2} % [{:.2}, {:.2}]",
            r.count,
            r.of,
            100.0 * r.rate,
            100.0 * r.low,
            100.0 * r.high
        )
    };
    let opt = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.2}"));
    let mut t = format!("task            {}\n", task.name());
    t += &format!("collisions      {}\n", pct(&m.collisions));
    match task {
        Task::Search => t += &format!("coverage        {:.2} %\n", 100.0 * m.coverage),
        Task::Tracking | Task::SingleStage => {
            t += &format!(
                "tracking        {} (within 20 m at each of the last 50 steps)\n",
                pct(&m.tracking_success)
            )
        }
        Task::WholePeriod => {}
    }
    if matches!(task, Task::SingleStage | Task::WholePeriod) {
        t += &format!(
            "found           {}, mean step {}\n",
            pct(&m.found),
            opt(m.mean_steps_to_find)
        );
    }
    if task != Task::Search {
        t += &format!(
            "reached safely  {} (within 20 m for 10 consecutive steps, no collision), mean step {}\n",
            pct(&m.reached_safely),
            opt(m.mean_steps_to_track)
        );
        t += &format!(
            "reached at all  {} (the same, a later collision included)\n",
            pct(&m.reached_any)
        );
    }
    t += &format!("mean return     {:.2}\n", m.mean_return);
    t += &format!("mean length     {:.1}\n", m.mean_steps);
    t
}

#[derive(clap::Args)]
pub struct Args {
    /// The task: search, tracking, single_stage or whole_period (SPEC §3).
    #[arg(long, value_parser = parse_task)]
    pub task: Task,
    /// zero, random, pursuit, lawnmower, two_stage_scripted, a CSV of thrusts (header
    /// force_x,force_y) or a trained actor (a .safetensors file).
    #[arg(long, value_parser = PolicySpec::parse)]
    pub policy: PolicySpec,
    /// Episodes 0..N of the evaluation seed.
    #[arg(long, default_value_t = defaults::EVAL_EPISODES)]
    pub episodes: u64,
    /// The evaluation seed: it fixes the episodes.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Evaluation threads (1 to 64; the metrics do not depend on it).
    #[arg(long, default_value_t = 2, value_parser = super::threads())]
    pub threads: usize,
    /// Worlds stepped together per thread (1 to 4096; the metrics do not depend on it).
    #[arg(long, default_value_t = 256, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=4096))]
    pub batch: usize,
    /// Write the metrics as YAML here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The matmul of a trained actor's network: portable (dfdx 0.13's bytes) or native
    /// (gemm 0.19's AVX-512 kernel, refused on a CPU without AVX-512F).
    #[arg(long, value_parser = super::kernels(), default_value = "portable")]
    pub kernel: Kernel,
    #[command(flatten)]
    pub world: WorldArgs,
}

/// `repro evaluate`.
pub fn run(args: Args) -> Result<(), Box<dyn Error>> {
    let Args {
        task,
        policy,
        episodes,
        seed,
        threads,
        batch,
        out,
        kernel,
        world,
    } = args;
    check_kernel_flag(kernel)?;
    let policy = policy.on(kernel);
    let cfg = world.config_for(&policy)?;
    policy
        .check(task, &cfg)
        .map_err(|e| usage(format!("--policy: {e}")))?;
    repro_learn::eval::check_episodes(episodes).map_err(|e| usage(format!("--episodes: {e}")))?;
    if let Some(out) = &out {
        super::guard_output("--out", out, super::Output::File)?;
    }
    let spec = EvalSpec {
        task,
        cfg,
        max_steps: task.default_max_steps(),
        seed,
        episodes,
        threads,
        batch,
    };
    let started = std::time::Instant::now();
    let records = evaluate(&spec, &|| policy.build(&cfg, seed))?;
    let m = Metrics::of(&records, seed);
    print_piped(&metrics_text(task, &m))?;
    say!(
        "{episodes} episodes in {:.2} s",
        started.elapsed().as_secs_f64()
    );
    if let Some(out) = out {
        // The metrics with the task and the world they were made in (its departures from
        // SPEC's, an actor's recorded ones included): two files of one episode count and seed
        // but other worlds never read alike (issue 38).
        #[derive(serde::Serialize)]
        struct Made<'a> {
            #[serde(flatten)]
            metrics: &'a Metrics,
            task: &'a str,
            world: WorldOverlay,
        }
        let made = Made {
            metrics: &m,
            task: task.name(),
            world: WorldOverlay::departures(&cfg),
        };
        repro_io::write_yaml(&out, &made).map_err(|e| format!("{}: {e}", out.display()))?;
    }
    Ok(())
}
