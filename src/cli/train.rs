//! One algorithm on one task into a folder, then its final actor evaluated.

use std::error::Error;
use std::path::PathBuf;

use repro::make::runner::{self, RunOptions};
use repro_learn::learn::agent::Algorithm;
use repro_learn::learn::nn::Kernel;
use repro_learn::learn::train::{defaults, Exploration, Settings, TrainSpec};
use repro_sim::env::Task;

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
    /// The exploration noise: gaussian (SPEC §4, afresh each step) or ou (Ornstein–Uhlenbeck,
    /// DDPG's, restarted at each episode).
    #[arg(long, value_parser = super::named(&Exploration::ALL, Exploration::name))]
    pub exploration: Option<Exploration>,
    /// θ of the OU noise per step (DDPG's 0.15; read only with --exploration ou).
    #[arg(long)]
    pub ou_theta: Option<f32>,
    /// Store rewards in the replay times this factor, so the critics learn Q in scaled
    /// units (SPEC: 1).
    #[arg(long)]
    pub reward_scale: Option<f32>,
    /// The networks' matmul: portable (dfdx 0.13's bytes) or native (gemm 0.19's AVX-512
    /// kernel, refused on a CPU without AVX-512F; its runs are named apart).
    #[arg(long, value_parser = super::kernels(), default_value = "portable")]
    pub kernel: Kernel,
    #[command(flatten)]
    pub world: WorldArgs,
}

/// The run's spec the flags give (every training setting through `Settings`, the one type a
/// manifest's `training:` gives too), validated; a bad value is a usage error naming its flag.
fn spec_of(args: &Args) -> Result<TrainSpec, Box<dyn Error>> {
    let settings = Settings {
        steps: Some(args.steps),
        batch: Some(args.batch),
        hidden: args.hidden.clone(),
        warmup: Some(args.warmup),
        replay_capacity: Some(args.replay_capacity),
        gamma: args.gamma,
        exploration_sigma: args.exploration_sigma,
        exploration: args.exploration,
        ou_theta: args.ou_theta,
        reward_scale: args.reward_scale,
        kernel: Some(args.kernel),
    };
    let mut spec = TrainSpec::new(args.task, args.algorithm, args.steps, args.batch, args.seed);
    settings.apply(&mut spec);
    spec.env = args.world.config()?.for_task(args.task);
    spec.validate()
        .map_err(|(field, msg)| usage(format!("{}: {msg}", flag_of(&field))))?;
    Ok(spec)
}

/// `repro train`.
pub fn run(args: Args) -> Result<(), Box<dyn Error>> {
    let spec = spec_of(&args)?;
    check_kernel_flag(args.kernel)?;
    let Args {
        task,
        algorithm,
        seed,
        threads,
        out,
        eval_episodes,
        eval_seed,
        checkpoint_every,
        stop_after,
        snapshots,
        ..
    } = args;
    repro_learn::eval::check_episodes(eval_episodes)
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

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Train {
        #[command(flatten)]
        args: Args,
    }

    /// Every training setting a manifest's `training:` takes, `repro train` takes as a flag, and
    /// the other way round: a manifest giving each one reaches the run's spec, its name and the
    /// command `repro plan --commands` writes, and that command's flags give the same spec.
    #[test]
    fn every_training_setting_goes_round_trip_through_manifest_spec_and_flags() {
        let manifest = "reproduces: {paper: Table 6, section: '5.2', what: tracking}
needs: [{task: tracking, algorithms: [td3]}]
";
        let profiles = "paper: {training: {steps: 20000, batch: 32}, evaluation: {episodes: 10}, seeds: [4]}
reference: {}
smoke: {training: {steps: 3000, batch: 48, hidden: [24, 12], warmup: 600, replay_capacity: 9000, gamma: 0.9, exploration_sigma: 0.3, exploration: ou, ou_theta: 0.2, reward_scale: 0.25, kernel: portable}}
";
        let profiles = repro_experiment::profiles::Profiles::parse(
            profiles,
            std::path::Path::new("profiles.yaml"),
        )
        .unwrap();
        let m = repro_experiment::manifest::Manifest::parse(
            manifest,
            std::path::Path::new("m.yaml"),
            &profiles,
        )
        .unwrap();
        let given = serde_yaml::to_value(&m.profiles["smoke"].training).unwrap();
        let named: Vec<&str> = given
            .as_mapping()
            .unwrap()
            .iter()
            .filter(|(_, v)| !v.is_null())
            .map(|(k, _)| k.as_str().unwrap())
            .collect();
        let mut fields = repro_learn::learn::train::settings::FIELDS.to_vec();
        let mut named_sorted = named.clone();
        fields.sort_unstable();
        named_sorted.sort_unstable();
        assert_eq!(named_sorted, fields, "the manifest names every setting");
        let run = m.resolve("smoke").remove(0);
        let t = &run.train;
        assert_eq!(
            (
                t.steps,
                t.batch,
                t.agent.hidden.clone(),
                t.warmup,
                t.replay_capacity
            ),
            (3000, 48, vec![24, 12], 600, 9000)
        );
        assert_eq!(
            (t.agent.gamma, t.exploration_sigma, t.reward_scale),
            (0.9, 0.3, 0.25)
        );
        assert_eq!((t.exploration, t.ou_theta), (Exploration::Ou, 0.2));
        let plain = m.resolve("reference").remove(0);
        assert_ne!(run.name, plain.name, "the settings are in the run's name");
        let command = run.command(std::path::Path::new("d"));
        let words: Vec<&str> = command.split_whitespace().skip(1).collect();
        let parsed = Train::try_parse_from(&words).unwrap().args;
        assert_eq!(&spec_of(&parsed).unwrap(), t, "{command}");
    }
}
