//! One algorithm on one task into a folder, then its final actor evaluated.

use std::error::Error;
use std::path::PathBuf;

use repro::make::runner::{self, RunOptions};
use repro_learn::learn::agent::Algorithm;
use repro_learn::learn::train::{defaults, settings, Settings, TrainSpec};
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
    #[command(flatten)]
    pub training: TrainingArgs,
    #[command(flatten)]
    pub world: WorldArgs,
}

/// The training settings' flags, one a declared setting (`settings::DECLARED`, issue 51): the
/// flag is the field's name with hyphens, its help the declaration's doc, and a command always
/// states (`always`) defaults to a fresh spec's value.
pub struct TrainingArgs {
    pub settings: Settings,
}

impl clap::FromArgMatches for TrainingArgs {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let mut settings = Settings::default();
        for d in settings::DECLARED {
            if let Some(text) = matches.get_one::<String>(d.field) {
                settings.set(d.field, text).map_err(|e| {
                    let flag = settings::flag_of(d.field).expect("a declared field");
                    clap::Error::raw(
                        clap::error::ErrorKind::InvalidValue,
                        format!("{flag} {text}: {e}\n"),
                    )
                })?;
            }
        }
        Ok(Self { settings })
    }

    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(matches)?;
        Ok(())
    }
}

impl clap::Args for TrainingArgs {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        // What a command states when not told: a fresh spec's budget, batch, widths, warm-up
        // and replay (the task and algorithm change none of them).
        let fresh = Settings::of(&TrainSpec::new(
            Task::Tracking,
            Algorithm::Td3,
            defaults::STEPS,
            defaults::BATCH,
            0,
        ))
        .to_flags();
        let cmd = cmd.next_help_heading("Training (departures from SPEC §4's)");
        settings::DECLARED.iter().fold(cmd, |cmd, d| {
            let long = settings::flag_of(d.field).expect("a declared field");
            let help: Vec<&str> = d.help.lines().map(str::trim).collect();
            let mut arg = clap::Arg::new(d.field)
                .long(long.trim_start_matches("--").to_string())
                .value_name(d.field.to_uppercase())
                .help(help.join(" "));
            if !d.choices.is_empty() {
                arg = arg.value_parser(clap::builder::PossibleValuesParser::new(d.choices));
            }
            if let Some(default) = fresh.chunks(2).find(|w| w[0] == long) {
                arg = arg.default_value(default[1].clone());
            }
            cmd.arg(arg)
        })
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

/// The run's spec the flags give (every training setting through `Settings`, the one type a
/// manifest's `training:` gives too), validated; a bad value is a usage error naming its flag.
fn spec_of(args: &Args) -> Result<TrainSpec, Box<dyn Error>> {
    let mut spec = args
        .training
        .settings
        .spec(args.task, args.algorithm, args.seed);
    spec.env = args.world.config()?.for_task(args.task);
    spec.validate()
        .map_err(|(field, msg)| usage(format!("{}: {msg}", flag_of(&field))))?;
    Ok(spec)
}

/// `repro train`.
pub fn run(args: Args) -> Result<(), Box<dyn Error>> {
    let spec = spec_of(&args)?;
    check_kernel_flag(spec.kernel)?;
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
        let mut fields: Vec<&str> = settings::fields().collect();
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
        assert_eq!(
            (t.exploration, t.ou_theta),
            (repro_learn::learn::train::Exploration::Ou, 0.2)
        );
        let plain = m.resolve("reference").remove(0);
        assert_ne!(run.name, plain.name, "the settings are in the run's name");
        let command = run.command(std::path::Path::new("d"));
        let words: Vec<&str> = command.split_whitespace().skip(1).collect();
        let parsed = Train::try_parse_from(&words).unwrap().args;
        assert_eq!(&spec_of(&parsed).unwrap(), t, "{command}");
    }

    /// `repro train`'s flags are the declared settings' fields with hyphens, every one of them,
    /// and every training setting the committed profiles give is one of them (issue 51).
    #[test]
    fn the_flags_and_the_profiles_name_the_same_settings() {
        use clap::CommandFactory;
        let cmd = Train::command();
        let longs: Vec<String> = cmd
            .get_arguments()
            .filter_map(|a| a.get_long().map(str::to_string))
            .collect();
        for field in settings::fields() {
            assert!(longs.contains(&field.replace('_', "-")), "no --{field}");
        }
        for d in WorldOverlay::SETTINGS {
            assert_eq!(d.long(), d.field.replace('_', "-"));
            assert!(longs.contains(&d.long()), "no --{}", d.long());
        }
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let profiles =
            repro_experiment::profiles::Profiles::load(&root.join("experiments")).unwrap();
        let mut given = 0;
        for name in profiles.names() {
            let training = serde_yaml::to_value(&profiles.get(name).unwrap().training).unwrap();
            for (key, value) in training.as_mapping().unwrap() {
                let key = key.as_str().unwrap();
                assert!(
                    settings::fields().any(|f| f == key),
                    "{name}.training.{key}"
                );
                if !value.is_null() {
                    assert!(longs.contains(&key.replace('_', "-")), "{name}: --{key}");
                    given += 1;
                }
            }
        }
        assert!(given > 10, "the profiles give settings: {given}");
    }
}
