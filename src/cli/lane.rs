//! `repro lane`: one of a manifest's runs trained in snapshots, each measured on the learning
//! study's episodes as it comes, and adopted into its profile's store once trained.

use std::error::Error;
use std::path::PathBuf;

use repro::make::lane::{self, Lane};
use repro::make::runner::RunOptions;
use repro_learn::learn::agent::Algorithm;
use repro_sim::env::Task;

use super::*;

#[derive(clap::Args)]
pub struct Args {
    /// The manifest whose run it is (the study's tracking lanes: experiments/table6.yaml).
    pub manifest: PathBuf,
    /// The profile the run is the manifest's under (its settings, its name).
    #[arg(long)]
    pub profile: String,
    /// The run's task.
    #[arg(long, value_parser = parse_task, default_value = "tracking")]
    pub task: Task,
    /// ddpg, td3 or ddpg3c.
    #[arg(long, value_parser = parse_algorithm)]
    pub algorithm: Algorithm,
    /// The run's training seed (one of the profile's).
    #[arg(long)]
    pub seed: u64,
    /// A snapshot every this many env steps [default: a tenth of the budget].
    #[arg(long)]
    pub every: Option<u64>,
    /// The study's episodes each snapshot is measured on.
    #[arg(long, default_value_t = 1000)]
    pub episodes: u64,
    /// The study's evaluation seed.
    #[arg(long, default_value_t = 0)]
    pub eval_seed: u64,
    /// The work folder: the run trains in WORK/PROFILE/RUN, with its checkpoint.
    #[arg(long, default_value = "work/lanes")]
    pub work: PathBuf,
    /// The study's table (results/study/study.csv's columns) the rows are added to.
    #[arg(long, default_value = "work/lanes/study-rows.csv")]
    pub rows: PathBuf,
    /// The rows' variant name [default: TASK-ALGORITHM-PROFILE-sSEED].
    #[arg(long)]
    pub variant: Option<String>,
    /// Threads of the matmul and of each measurement (the results do not depend on it).
    #[arg(long, default_value_t = 1, value_parser = super::threads())]
    pub threads: usize,
    /// Stop after this many steps (with a checkpoint), to be resumed later.
    #[arg(long)]
    pub stop_after: Option<u64>,
    /// A study's arm: a departure from the manifest's run, a training or a world setting by
    /// its field (`--set batch=1024 --set obstacle_reading=per_axis`); the arm is another run,
    /// named by its own spec, and never adopted.
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    pub set: Vec<String>,
    /// Once trained, copy the run into RESULTS/PROFILE/runs/, where `repro run --adopt`
    /// evaluates and locks it.
    #[arg(long)]
    pub adopt: bool,
    /// The results folder [default: results/ beside the manifests' folder].
    #[arg(long)]
    pub results: Option<PathBuf>,
}

/// `run` with the departures `--set` gives: the same run when none.
fn arm(
    run: &repro_experiment::runs::RunSpec,
    set: &[String],
) -> Result<repro_experiment::runs::RunSpec, Box<dyn Error>> {
    use repro_learn::learn::train::{settings, Settings};
    use repro_sim::env::{SettingValue, WorldOverlay};
    if set.is_empty() {
        return Ok(run.clone());
    }
    let (mut training, mut world) = (Settings::default(), Vec::new());
    for given in set {
        let bad = |why: String| usage(format!("--set {given}: {why}"));
        let (field, value) = given
            .split_once('=')
            .ok_or_else(|| bad("FIELD=VALUE, a training or world setting's field".into()))?;
        if settings::fields().any(|f| f == field) {
            training.set(field, value).map_err(bad)?;
        } else if WorldOverlay::SETTINGS.iter().any(|d| d.field == field) {
            let value = value.parse().map_or_else(
                |_| SettingValue::Word(value.to_string()),
                SettingValue::Number,
            );
            world.push((field, value));
        } else {
            return Err(bad(format!("no training or world setting `{field}`")));
        }
    }
    let mut train = run.train.clone();
    training.apply(&mut train);
    let overlay = WorldOverlay::from_values(&world).map_err(|e| usage(format!("--set: {e}")))?;
    train.env = overlay.apply(&train.env).for_task(train.task);
    train
        .validate()
        .map_err(|(field, msg)| usage(format!("--set {field}: {msg}")))?;
    Ok(repro_experiment::runs::RunSpec::new(
        train,
        run.eval_episodes,
        run.eval_seed,
    ))
}

/// The lane the flags name: the manifest's run (or a study's arm of it), checked.
fn lane_of(args: &Args) -> Result<Lane, Box<dyn Error>> {
    let experiments = args.manifest.parent().unwrap_or(Path::new("."));
    check_profile(&args.profile, experiments)?;
    let m = load_with_seeds(&args.manifest, &args.profile, None)?;
    let runs = m.resolve(&args.profile);
    let Some(run) = runs.iter().find(|r| {
        (r.train.task, r.train.algorithm, r.train.seed) == (args.task, args.algorithm, args.seed)
    }) else {
        let names: Vec<&str> = runs.iter().map(|r| r.name.as_str()).collect();
        return Err(usage(format!(
            "{} has no {} run of {} seed {} under profile {} (it has {})",
            args.manifest.display(),
            args.task.name(),
            args.algorithm.name(),
            args.seed,
            args.profile,
            names.join(", ")
        )));
    };
    let run = &arm(run, &args.set)?;
    if args.adopt && !args.set.is_empty() {
        return Err(usage(
            "--adopt: a study's arm (--set) is another run than the profile's: it is never adopted",
        ));
    }
    repro_learn::eval::check_episodes(args.episodes)
        .map_err(|e| usage(format!("--episodes: {e}")))?;
    let variant = args.variant.clone().unwrap_or_else(|| {
        format!(
            "{}-{}-{}-s{}",
            args.task.name(),
            args.algorithm.name(),
            args.profile,
            args.seed
        )
    });
    if variant.is_empty() || variant.contains([',', '\n', '\r', '"']) {
        return Err(usage(format!(
            "--variant {variant:?}: a name of the study's table has no comma, quote or line break"
        )));
    }
    let steps = run.train.steps;
    let every = args.every.unwrap_or((steps / 10).max(1));
    if every == 0 {
        return Err(usage("--every 0: a snapshot every 0 steps is none"));
    }
    let dir = args.work.join(&args.profile).join(&run.name);
    super::guard_output("--work", &dir, super::Output::Folder)?;
    super::guard_output("--rows", &args.rows, super::Output::File)?;
    Ok(Lane {
        run: run.clone(),
        dir,
        snapshots: lane::every(steps, every),
        episodes: args.episodes,
        seed: args.eval_seed,
        rows: args.rows.clone(),
        variant,
    })
}

/// `repro lane`.
pub fn run(args: Args) -> Result<(), Box<dyn Error>> {
    let lane = lane_of(&args)?;
    let run = &lane.run;
    check_kernel_flag(run.train.kernel)?;
    say!(
        "{}: {} snapshots, each measured on {} episodes into {} as `{}`",
        lane.dir.display(),
        lane.snapshots.len(),
        lane.episodes,
        lane.rows.display(),
        lane.variant
    );
    let opts = RunOptions {
        threads: args.threads,
        stop_after: args.stop_after,
        progress: super::progress::sink(),
        label: run.name.clone(),
        ..RunOptions::default()
    };
    if !lane.train(opts)? {
        say!(
            "stopped with a checkpoint in {}: the same command resumes it",
            lane.dir.display()
        );
        return Ok(());
    }
    say!("trained: {}", lane.dir.display());
    if args.adopt {
        let results = results_for(args.results.clone(), &args.manifest);
        let profile_dir = results.join(&args.profile);
        match lane.adopt(&profile_dir)? {
            Some(dest) => say!(
                "adopted as {}: `repro run {} --profile {} --adopt` evaluates and locks it",
                dest.display(),
                args.manifest.display(),
                args.profile
            ),
            None => say!("{} holds {} already", profile_dir.display(), run.name),
        }
    }
    Ok(())
}
