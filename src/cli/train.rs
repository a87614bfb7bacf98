//! One algorithm on one task into a folder, then its final actor evaluated.

use std::error::Error;
use std::path::PathBuf;

use repro::env::Task;
use repro::learn::agent::Algorithm;
use repro::learn::nn::Kernel;
use repro::learn::train::{defaults, TrainSpec};
use repro::make::runner::{self, RunOptions};

use super::*;

#[derive(clap::Args)]
pub struct Args {
    /// The task: search, tracking or single_stage (SPEC §3; whole_period is evaluation only).
    #[arg(long, value_parser = parse_task)]
    pub task: Task,
    /// ddpg, td3 or ddpg3c.
    #[arg(long, value_parser = parse_algorithm)]
    pub algorithm: Algorithm,
    /// Budget in env steps.
    #[arg(long, default_value_t = defaults::STEPS)]
    pub steps: u64,
    /// Mini-batch (Table 2: 1024).
    #[arg(long, default_value_t = defaults::BATCH)]
    pub batch: usize,
    /// Hidden widths of actor and critics, comma-separated, given once (Table 2: 400,300).
    #[arg(long, value_delimiter = ',', action = clap::ArgAction::Set)]
    pub hidden: Option<Vec<usize>>,
    /// Env steps of uniform random actions before learning starts.
    #[arg(long, default_value_t = defaults::WARMUP)]
    pub warmup: u64,
    /// Replay capacity in transitions (SPEC §4: 1,000,000).
    #[arg(long, default_value_t = defaults::REPLAY_CAPACITY)]
    pub replay_capacity: usize,
    /// The training seed: every random draw of the run derives from it.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Threads of the matmul (1 to 64; the results do not depend on it).
    #[arg(long, default_value_t = 1, value_parser = super::threads())]
    pub threads: usize,
    /// The run's folder: its artifacts, and scratch/ with the checkpoint while it trains.
    #[arg(long)]
    pub out: PathBuf,
    /// Episodes the final actor is evaluated on.
    #[arg(long, default_value_t = defaults::EVAL_EPISODES)]
    pub eval_episodes: u64,
    /// The evaluation seed (fixes the evaluation episodes).
    #[arg(long, default_value_t = 0)]
    pub eval_seed: u64,
    /// Checkpoint at the first episode start after every this many steps.
    #[arg(long, default_value_t = defaults::CHECKPOINT_EVERY)]
    pub checkpoint_every: u64,
    /// Stop after this many steps (with a checkpoint), to be resumed later.
    #[arg(long)]
    pub stop_after: Option<u64>,
    /// Also save the actor after these env steps (comma-separated).
    #[arg(long, value_delimiter = ',')]
    pub snapshots: Vec<u64>,
    /// Override the discount γ (SPEC §4: 0.99).
    #[arg(long)]
    pub gamma: Option<f32>,
    /// Override σ of the exploration noise (SPEC §4: 0.1).
    #[arg(long)]
    pub exploration_sigma: Option<f32>,
    /// Store rewards in the replay times this factor, so the critics learn Q in scaled
    /// units (SPEC: 1).
    #[arg(long)]
    pub reward_scale: Option<f32>,
    /// The networks' matmul: portable (dfdx 0.13's bytes) or native (gemm 0.19's AVX-512
    /// kernel, refused on a CPU without AVX-512F; its runs are named apart).
    #[arg(long, value_enum, default_value_t = Kernel::Portable)]
    pub kernel: Kernel,
    #[command(flatten)]
    pub world: WorldArgs,
}

/// `repro train`.
pub fn run(args: Args) -> Result<(), Box<dyn Error>> {
    let Args {
        task,
        algorithm,
        steps,
        batch,
        hidden,
        warmup,
        replay_capacity,
        seed,
        threads,
        out,
        eval_episodes,
        eval_seed,
        checkpoint_every,
        stop_after,
        snapshots,
        gamma,
        exploration_sigma,
        reward_scale,
        kernel,
        world,
    } = args;
    let mut spec = TrainSpec::new(task, algorithm, steps, batch, seed);
    spec.agent.hidden = hidden.unwrap_or(spec.agent.hidden);
    spec.warmup = warmup;
    spec.replay_capacity = replay_capacity;
    spec.agent.gamma = gamma.unwrap_or(spec.agent.gamma);
    spec.exploration_sigma = exploration_sigma.unwrap_or(spec.exploration_sigma);
    spec.reward_scale = reward_scale.unwrap_or(spec.reward_scale);
    spec.kernel = kernel;
    check_kernel_flag(kernel)?;
    spec.env = world.config()?.for_task(task);
    spec.validate()
        .map_err(|(field, msg)| usage(format!("{}: {msg}", flag_of(&field))))?;
    repro::eval::check_episodes(eval_episodes)
        .map_err(|e| usage(format!("--eval-episodes: {e}")))?;
    super::guard_output("--out", &out, super::Output::Folder)?;
    let opts = RunOptions {
        threads,
        checkpoint_every,
        stop_after,
        progress: super::progress::sink(),
        label: format!("{} {} s{seed}", task.name(), algorithm.name()),
        snapshots,
    };
    match runner::train_and_evaluate(&spec, &out, &opts, eval_episodes, eval_seed)? {
        Some(m) => print_piped(&super::evaluate::metrics_text(task, &m))?,
        None => say!("stopped with a checkpoint in {}", out.display()),
    }
    Ok(())
}
