//! The `repro` command line: parses arguments, calls the library, prints the error chain.

use std::error::Error;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use repro::agent::Algorithm;
use repro::env::{Env, EnvConfig, EpisodeStarts, Task};
use repro::eval::{evaluate, EvalSpec, Metrics};
use repro::layout::Status;
use repro::manifest::Manifest;
use repro::policy::PolicySpec;
use repro::rollout::{rollout, trace_csv};
use repro::runner::{self, RunOptions};
use repro::scenario::Scenario;
use repro::train::{defaults, TrainSpec};

#[derive(Parser)]
#[command(
    name = "repro",
    version,
    about = "Reproduce Drones 2024, 8, 544 deterministically"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one episode and write its trace as CSV.
    Rollout {
        /// A scenario file fixing the start (task, UAV, target, obstacles).
        #[arg(long, conflicts_with_all = ["task", "episode"])]
        scenario: Option<PathBuf>,
        /// Without a scenario: the task of a random start.
        #[arg(long, value_parser = parse_task, required_unless_present = "scenario")]
        task: Option<Task>,
        /// Without a scenario: which random start (episode index under --seed).
        #[arg(long)]
        episode: Option<u64>,
        /// zero, random, pursuit, lawnmower, two_stage_scripted, or a CSV of thrusts
        /// (header `force_x,force_y`, N).
        #[arg(long, value_parser = PolicySpec::parse)]
        policy: PolicySpec,
        /// Seed of the random start and of the random policy.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Where the trace goes.
        #[arg(long)]
        trace: PathBuf,
        #[command(flatten)]
        world: WorldArgs,
    },
    /// Train one algorithm on one task into a directory, resuming from its checkpoint, then
    /// evaluate the final actor.
    Train {
        #[arg(long, value_parser = parse_task)]
        task: Task,
        /// ddpg, td3 or ddpg3c.
        #[arg(long, value_parser = parse_algorithm)]
        algorithm: Algorithm,
        /// Budget in env steps.
        #[arg(long, default_value_t = defaults::STEPS)]
        steps: u64,
        /// Mini-batch (Table 2: 1024).
        #[arg(long, default_value_t = defaults::BATCH)]
        batch: usize,
        /// Hidden widths of actor and critics, comma-separated, given once (Table 2: 400,300).
        #[arg(long, value_delimiter = ',', action = clap::ArgAction::Set)]
        hidden: Option<Vec<usize>>,
        /// Env steps of uniform random actions before learning starts.
        #[arg(long, default_value_t = defaults::WARMUP)]
        warmup: u64,
        /// Replay capacity in transitions (SPEC §4: 1,000,000).
        #[arg(long, default_value_t = defaults::REPLAY_CAPACITY)]
        replay_capacity: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Threads of the matmul.
        #[arg(long, default_value_t = 1)]
        threads: usize,
        #[arg(long)]
        out: PathBuf,
        #[arg(long, default_value_t = defaults::EVAL_EPISODES)]
        eval_episodes: u64,
        /// The evaluation seed (fixes the evaluation episodes).
        #[arg(long, default_value_t = 0)]
        eval_seed: u64,
        /// Checkpoint at the first episode start after every this many steps.
        #[arg(long, default_value_t = 10_000)]
        checkpoint_every: u64,
        /// Stop after this many steps (with a checkpoint), to be resumed later.
        #[arg(long)]
        stop_after: Option<u64>,
        /// Also save the actor after these env steps (comma-separated).
        #[arg(long, value_delimiter = ',')]
        snapshots: Vec<u64>,
        /// Override the discount γ (SPEC §4: 0.99).
        #[arg(long)]
        gamma: Option<f32>,
        /// Override σ of the exploration noise (SPEC §4: 0.1).
        #[arg(long)]
        exploration_sigma: Option<f32>,
        /// Store rewards in the replay times this factor, so the critics learn Q in scaled
        /// units (SPEC: 1).
        #[arg(long)]
        reward_scale: Option<f32>,
        #[command(flatten)]
        world: WorldArgs,
    },
    /// Make the training runs a manifest needs under a profile (resuming partial ones, reusing
    /// done ones) and record them with the hashes of their artifacts in RESULTS/PROFILE/repro.lock.
    Run {
        /// One or more manifests, made in the order given (all are parsed before any runs).
        #[arg(required = true)]
        manifests: Vec<PathBuf>,
        #[arg(long, default_value = "reference")]
        profile: String,
        #[arg(long, default_value = "results")]
        results: PathBuf,
        /// Runs made side by side, one thread each (results do not depend on it).
        #[arg(long, default_value_t = 2)]
        jobs: usize,
        /// Make again a finished run whose artifacts no longer match the lock (without it,
        /// such a run is an error naming the file).
        #[arg(long)]
        remake: bool,
        /// Start without asking even when the estimate exceeds two hours.
        #[arg(long)]
        yes: bool,
    },
    /// Re-hash every artifact against the lock files under RESULTS; exit status 1 on any
    /// mismatch, missing or extra file.
    Verify {
        #[arg(long, default_value = "results")]
        results: PathBuf,
        /// Also re-evaluate the final actors of PROFILE's runs on their evaluation episodes:
        /// the metrics must come out byte for byte as committed.
        #[arg(long, value_name = "PROFILE")]
        reevaluate: Option<String>,
        /// Pass (with a warning) when this machine's matmul kernel is not the one the runs
        /// recorded, so that they cannot be re-evaluated bit for bit; without it that is an error.
        #[arg(long, requires = "reevaluate")]
        allow_kernel_skip: bool,
    },
    /// Compare a lock made now with a golden one: bit-exact when this machine's matmul kernel
    /// is the one the golden runs recorded; otherwise say so and check the made results against
    /// the profile's bands instead.
    CompareLock {
        /// The committed profile folder, e.g. results/smoke.
        golden: PathBuf,
        /// The freshly made profile folder, e.g. /tmp/x/smoke.
        made: PathBuf,
        #[arg(long, default_value = "experiments")]
        experiments: PathBuf,
    },
    /// Write RESULTS/PROFILE/REPORT.md, tables/*.csv and figures/* from the run store (never
    /// trains): the paper's tables beside ours, its claims decided, its faults, provenance.
    Report {
        #[command(flatten)]
        store: StoreArgs,
        /// Also gate as `repro check` does: exit status 1 when a checked cell leaves its band.
        #[arg(long)]
        check: bool,
    },
    /// Exit status 1 when any checked cell of the profile lies outside its band, naming the
    /// table, the cell, the value and the band.
    Check {
        #[command(flatten)]
        store: StoreArgs,
    },
    /// List the training runs a manifest needs under a profile, with their status; with
    /// `--commands`, one self-contained `repro train` command per run still to do (for a
    /// cluster's scheduler: each writes only its own run directory).
    Plan {
        manifest: PathBuf,
        #[arg(long, default_value = "reference")]
        profile: String,
        /// The results folder; runs live in RESULTS/PROFILE/runs/NAME.
        #[arg(long, default_value = "results")]
        results: PathBuf,
        #[arg(long)]
        commands: bool,
    },
    /// Draw the learning study's curves (scripts/learning_study.sh): per variant of a task, its
    /// snapshots' evaluation metrics against env steps, as a PNG.
    PlotStudy {
        /// The study's CSV (work/study/study.csv).
        csv: PathBuf,
        #[arg(long, value_parser = parse_task)]
        task: Task,
        #[arg(long)]
        out: PathBuf,
    },
    /// Evaluate a policy over seeded episodes (SPEC §5 metrics).
    Evaluate {
        #[arg(long, value_parser = parse_task)]
        task: Task,
        #[arg(long, value_parser = PolicySpec::parse)]
        policy: PolicySpec,
        #[arg(long, default_value_t = 1000)]
        episodes: u64,
        /// The evaluation seed: it fixes the episodes.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long, default_value_t = 2)]
        threads: usize,
        /// Worlds stepped together per thread.
        #[arg(long, default_value_t = 256)]
        batch: usize,
        /// Write the metrics as YAML here.
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        world: WorldArgs,
    },
}

/// Departures from SPEC §1's world, for experiments (docs/LEARNING.md).
#[derive(clap::Args)]
struct WorldArgs {
    /// Sampling interval Δt in s (SPEC §1: 0.1).
    #[arg(long)]
    dt: Option<f64>,
    /// Spawn the target at most this far from the UAV at a random start, m (SPEC §1: anywhere).
    #[arg(long)]
    target_within: Option<f64>,
    /// The unit of d in the proximity reward 5/(d + 0.5), m (SPEC §3, an open reading: 1 reads
    /// metres, the default; 200 sensor ranges; 800 arena sides).
    #[arg(long)]
    proximity_unit: Option<f64>,
    /// The range the target offset d_target is normalized by, m (SPEC §2: the sensor range).
    #[arg(long)]
    target_offset_range: Option<f64>,
}

impl WorldArgs {
    fn config(&self) -> Result<EnvConfig, Box<dyn Error>> {
        let mut cfg = EnvConfig::default();
        cfg.dt = self.dt.unwrap_or(cfg.dt);
        cfg.target_spawn_within = self.target_within;
        cfg.proximity_unit = self.proximity_unit.unwrap_or(cfg.proximity_unit);
        cfg.target_offset_range = self.target_offset_range;
        cfg.validate()
            .map_err(|(field, msg)| usage(format!("{}: {msg}", flag_of(field))))?;
        Ok(cfg)
    }
}

/// The `repro train` flag that sets a spec field, for errors (`target_spawn_within` is
/// `--target-within`); a field without a flag is named as a field.
fn flag_of(field: &str) -> String {
    match field {
        "target_spawn_within" => "--target-within".to_string(),
        "steps"
        | "batch"
        | "hidden"
        | "warmup"
        | "replay_capacity"
        | "gamma"
        | "exploration_sigma"
        | "reward_scale"
        | "dt"
        | "proximity_unit"
        | "target_offset_range" => {
            format!("--{}", field.replace('_', "-"))
        }
        other => format!("spec field `{other}`"),
    }
}

fn parse_task(s: &str) -> Result<Task, String> {
    Task::ALL
        .into_iter()
        .find(|t| t.name() == s)
        .ok_or_else(|| {
            format!("unknown task `{s}`: expected search, tracking, single_stage or whole_period")
        })
}

fn parse_algorithm(s: &str) -> Result<Algorithm, String> {
    Algorithm::ALL
        .into_iter()
        .find(|a| a.name() == s)
        .ok_or_else(|| format!("unknown algorithm `{s}`: expected ddpg, td3 or ddpg3c"))
}

/// Where a report reads from.
#[derive(clap::Args)]
struct StoreArgs {
    #[arg(long, default_value = "results")]
    results: PathBuf,
    #[arg(long, default_value = "reference")]
    profile: String,
    /// The folder of the manifests.
    #[arg(long, default_value = "experiments")]
    experiments: PathBuf,
}

impl StoreArgs {
    fn report(&self) -> Result<repro::report::Report, Box<dyn Error>> {
        check_profile(&self.profile)?;
        Ok(repro::report::Report::build(
            &self.experiments,
            &self.results,
            &self.profile,
        )?)
    }
}

/// `repro check`: every failing cell on stdout (those outside their band, then the tables whose
/// results are missing), and an error unless cells were checked and all are within.
fn gate(report: &repro::report::Report) -> Result<(), Box<dyn std::error::Error>> {
    let gate = report.gate();
    let lines: String = gate
        .outside
        .iter()
        .chain(&gate.missing)
        .map(|l| format!("{l}\n"))
        .collect();
    print_piped(&lines)?;
    let p = &report.profile;
    if gate.passed() {
        eprintln!(
            "every checked cell of profile {p} is within its band ({} cells)",
            gate.within
        );
        return Ok(());
    }
    if gate.within + gate.outside.len() + gate.missing_cells == 0 {
        return Err(format!("profile {p}: no manifest has a band for it, nothing to check").into());
    }
    Err(format!(
        "profile {p}: {} checked cells outside their bands, {} without a result (missing), {} within",
        gate.outside.len(),
        gate.missing_cells,
        gate.within
    )
    .into())
}

/// A bad flag, field or input file: exit status 2, as clap's own usage errors.
#[derive(Debug)]
struct Usage(String);

impl std::fmt::Display for Usage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl Error for Usage {}

/// `message` as a usage error.
fn usage(message: impl Into<String>) -> Box<dyn Error> {
    Box::new(Usage(message.into()))
}

/// 2 for bad input (a flag, a manifest, a scenario), 1 for anything else.
fn exit_code(e: &(dyn Error + 'static)) -> u8 {
    let bad_input = e.is::<Usage>()
        || e.is::<repro::manifest::ManifestError>()
        || e.is::<repro::scenario::ScenarioError>();
    if bad_input {
        2
    } else {
        1
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", repro::io::error_chain(e.as_ref()));
            ExitCode::from(exit_code(e.as_ref()))
        }
    }
}

fn run(cli: Cli) -> Result<(), Box<dyn Error>> {
    match cli.command {
        Command::Rollout {
            scenario,
            task,
            episode,
            policy,
            seed,
            trace,
            world,
        } => {
            let cfg = world.config()?;
            let (mut env, episode) = match scenario {
                Some(path) => {
                    let s = Scenario::load(&path, &cfg)?;
                    let mut env = Env::new(s.task, cfg, s.max_steps);
                    env.reset_to(&s.start);
                    (env, 0)
                }
                None => {
                    let task = task.expect("clap requires --task without --scenario");
                    let episode = episode.unwrap_or(0);
                    let mut env = Env::new(task, cfg, task.default_max_steps());
                    EpisodeStarts::new(seed).reset(&mut env, episode)?;
                    (env, episode)
                }
            };
            policy
                .check(env.task(), &cfg)
                .map_err(|e| usage(format!("--policy: {e}")))?;
            let rows = rollout(&mut env, episode, policy.build(&cfg, seed).as_mut());
            if env.task() == Task::WholePeriod {
                eprintln!("whole_period has no reward: the trace's reward column is 0 throughout");
            }
            repro::io::write_atomic(&trace, trace_csv(&rows).as_bytes())
                .map_err(|e| format!("{}: {e}", trace.display()))?;
            let last = rows.last().expect("a trace has its start row");
            let obstacles: Vec<String> = env
                .world()
                .obstacles
                .iter()
                .map(|c| format!("({:.1}, {:.1})", c.x, c.y))
                .collect();
            eprintln!(
                "{} steps, return {:.2}, coverage {:.1} %, collided {}, obstacles [{}]: {}",
                last.step,
                rows.iter().map(|r| r.reward).sum::<f64>(),
                100.0 * last.coverage,
                last.collided,
                obstacles.join(", "),
                trace.display()
            );
        }
        Command::Train {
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
            world,
        } => {
            let mut spec = TrainSpec::new(task, algorithm, steps, batch, seed);
            spec.agent.hidden = hidden.unwrap_or(spec.agent.hidden);
            spec.warmup = warmup;
            spec.replay_capacity = replay_capacity;
            spec.agent.gamma = gamma.unwrap_or(spec.agent.gamma);
            spec.exploration_sigma = exploration_sigma.unwrap_or(spec.exploration_sigma);
            spec.reward_scale = reward_scale.unwrap_or(spec.reward_scale);
            spec.env = world.config()?;
            spec.validate()
                .map_err(|(field, msg)| usage(format!("{}: {msg}", flag_of(&field))))?;
            repro::eval::check_episodes(eval_episodes)
                .map_err(|e| usage(format!("--eval-episodes: {e}")))?;
            repro::io::check_writable(&out)
                .map_err(|e| usage(format!("--out {}: cannot write there: {e}", out.display())))?;
            let opts = RunOptions {
                threads,
                checkpoint_every,
                stop_after,
                progress: true,
                snapshots,
            };
            match runner::train_and_evaluate(&spec, &out, &opts, eval_episodes, eval_seed)? {
                Some(m) => print_piped(&metrics_text(task, &m))?,
                None => eprintln!("stopped with a checkpoint in {}", out.display()),
            }
        }
        Command::Run {
            manifests,
            profile,
            results,
            jobs,
            remake,
            yes,
        } => {
            check_profile(&profile)?;
            let loaded = manifests
                .iter()
                .map(|p| Manifest::load(p))
                .collect::<Result<Vec<_>, _>>()?;
            confirm_work(&loaded, &profile, &results, jobs, yes)?;
            for (path, m) in manifests.iter().zip(&loaded) {
                let report = repro::store::run(path, m, &profile, &results, jobs, remake)?;
                eprintln!(
                    "{} made, {} reused; lock: {}",
                    report.made.len(),
                    report.reused.len(),
                    repro::layout::lock_path(&results, &profile).display()
                );
            }
        }
        Command::Report { store, check } => {
            let report = store.report()?;
            let written = repro::report::write(&report, &store.results)?;
            eprintln!(
                "wrote {} files under {}",
                written.len(),
                store.results.join(&store.profile).display()
            );
            if check {
                gate(&report)?;
            }
        }
        Command::Check { store } => gate(&store.report()?)?,
        Command::PlotStudy { csv, task, out } => {
            let n = repro::report::study::study_curves(&csv, task.name(), &out)?;
            eprintln!(
                "drew {n} variants of {} into {}",
                task.name(),
                out.display()
            );
        }
        Command::Verify {
            results,
            reevaluate,
            allow_kernel_skip,
        } => {
            let mut problems = repro::lock::verify(&results)?;
            if let Some(profile) = reevaluate {
                check_profile(&profile)?;
                let recorded = repro::lock::recorded_kernels(&results.join(&profile))?;
                let here = repro::provenance::kernel().1;
                if recorded == [here.clone()] {
                    problems.extend(repro::store::reevaluate(&results, &profile)?);
                } else {
                    let why = format!(
                        "not re-evaluating {profile}: its runs recorded kernel {recorded:?}, this \
                         machine's gemm runs {here}, and evaluations are bit-exact per kernel only"
                    );
                    if !allow_kernel_skip {
                        return Err(format!("{why} (--allow-kernel-skip passes)").into());
                    }
                    eprintln!("warning: {why}");
                }
            }
            print_piped(
                &problems
                    .iter()
                    .map(|p| format!("{p}\n"))
                    .collect::<String>(),
            )?;
            if !problems.is_empty() {
                return Err(
                    format!("{} problems under {}", problems.len(), results.display()).into(),
                );
            }
            eprintln!("every locked artifact under {} matches", results.display());
        }
        Command::CompareLock {
            golden,
            made,
            experiments,
        } => {
            let read = |dir: &Path| repro::lock::load_lock(&dir.join("repro.lock"));
            let diffs = repro::lock::compare_locks(&read(&golden)?, &read(&made)?);
            if diffs.is_empty() {
                eprintln!(
                    "{} and {} lock the same bytes",
                    golden.display(),
                    made.display()
                );
                return Ok(());
            }
            let recorded = repro::lock::recorded_kernels(&golden)?;
            let here = repro::provenance::kernel().1;
            if recorded == [here.clone()] {
                print_piped(&diffs.iter().map(|d| format!("{d}\n")).collect::<String>())?;
                return Err(format!(
                    "{} entries differ from {} although the kernel ({here}) is the recorded one",
                    diffs.len(),
                    golden.display()
                )
                .into());
            }
            eprintln!(
                "{} entries differ; the golden runs recorded kernel {recorded:?} and this machine                  uses {here}, so bit-exactness is not expected: checking the bands instead",
                diffs.len()
            );
            let profile = golden
                .file_name()
                .ok_or("the golden folder names no profile")?
                .to_string_lossy()
                .into_owned();
            let results = made.parent().ok_or("the made folder has no parent")?;
            gate(&repro::report::Report::build(
                &experiments,
                results,
                &profile,
            )?)?;
        }
        Command::Plan {
            manifest,
            profile,
            results,
            commands,
        } => {
            check_profile(&profile)?;
            let m = Manifest::load(&manifest)?;
            let runs = m.resolve(&profile);
            let root = results.join(&profile).join("runs");
            let mut text = String::new();
            if !commands {
                text += &format!(
                    "{} ({}, §{}): {} — profile {profile}, {} runs\n",
                    manifest.display(),
                    m.reproduces.paper,
                    m.reproduces.section,
                    m.reproduces.what,
                    runs.len()
                );
            }
            for r in &runs {
                let dir = root.join(&r.name);
                let status = Status::of(&dir);
                if !commands {
                    text += &format!("  {:<8} {}\n", status.label(), r.name);
                } else if status != Status::Done {
                    text += &format!("{}\n", r.command(&dir));
                }
            }
            if !commands {
                let todo: Vec<_> = runs
                    .iter()
                    .filter(|r| Status::of(&root.join(&r.name)) != Status::Done)
                    .collect();
                text += &format!(
                    "  estimate for the runs still to make: {} on one job\n",
                    repro::store::fmt_duration(repro::store::estimate_all(&todo))
                );
            }
            print_piped(&text)?;
        }
        Command::Evaluate {
            task,
            policy,
            episodes,
            seed,
            threads,
            batch,
            out,
            world,
        } => {
            let cfg = world.config()?;
            policy
                .check(task, &cfg)
                .map_err(|e| usage(format!("--policy: {e}")))?;
            repro::eval::check_episodes(episodes).map_err(|e| usage(format!("--episodes: {e}")))?;
            if let Some(out) = &out {
                let dir = out.parent().unwrap_or(Path::new("."));
                repro::io::check_writable(dir).map_err(|e| {
                    usage(format!("--out {}: cannot write there: {e}", out.display()))
                })?;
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
            let m = Metrics::of(&records);
            print_piped(&metrics_text(task, &m))?;
            eprintln!(
                "{episodes} episodes in {:.2} s",
                started.elapsed().as_secs_f64()
            );
            if let Some(out) = out {
                repro::io::write_yaml(&out, &m).map_err(|e| format!("{}: {e}", out.display()))?;
            }
        }
    }
    Ok(())
}

/// Work beyond this many seconds starts only when the user agrees (or passes `--yes`).
const ASK_ABOVE_SECONDS: f64 = 2.0 * 3600.0;

/// Asks before `repro run` starts more than two hours of training: on a terminal, a question;
/// elsewhere, an error unless `--yes` says so.
fn confirm_work(
    manifests: &[Manifest],
    profile: &str,
    results: &Path,
    jobs: usize,
    yes: bool,
) -> Result<(), Box<dyn Error>> {
    let root = results.join(profile).join("runs");
    let mut todo: Vec<repro::manifest::RunSpec> = manifests
        .iter()
        .flat_map(|m| m.resolve(profile))
        .filter(|r| Status::of(&root.join(&r.name)) != Status::Done)
        .collect();
    todo.sort_by(|a, b| a.name.cmp(&b.name));
    todo.dedup_by(|a, b| a.name == b.name);
    let refs: Vec<&repro::manifest::RunSpec> = todo.iter().collect();
    let seconds = repro::store::estimate_all(&refs) / jobs.clamp(1, todo.len().max(1)) as f64;
    if yes || seconds <= ASK_ABOVE_SECONDS {
        return Ok(());
    }
    let what = format!(
        "{} runs to make, {} on {} jobs by the estimate",
        todo.len(),
        repro::store::fmt_duration(seconds),
        jobs.max(1)
    );
    use std::io::IsTerminal as _;
    if !std::io::stdin().is_terminal() {
        return Err(usage(format!("{what}: pass --yes to start it")));
    }
    eprint!("{what}. Start? [y/N] ");
    let mut answer = String::new();
    std::io::stdin().read_line(&mut answer)?;
    if matches!(answer.trim(), "y" | "Y" | "yes") {
        Ok(())
    } else {
        Err(usage(format!("{what}: not started")))
    }
}

fn check_profile(profile: &str) -> Result<(), Box<dyn Error>> {
    if repro::manifest::PROFILES.contains(&profile) {
        Ok(())
    } else {
        Err(usage(format!(
            "--profile {profile}: expected one of {:?}",
            repro::manifest::PROFILES
        )))
    }
}

/// Prints `text` to stdout; a reader that stops early (`| head`) is not an error.
fn print_piped(text: &str) -> std::io::Result<()> {
    use std::io::Write as _;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => other,
    }
}

/// The metrics as the lines `repro train` and `repro evaluate` print.
fn metrics_text(task: Task, m: &Metrics) -> String {
    let pct = |r: &repro::eval::Rate| {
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
            "reached         {} (within 20 m for 10 consecutive steps), mean step {}\n",
            pct(&m.tracked),
            opt(m.mean_steps_to_track)
        );
    }
    t += &format!("mean return     {:.2}\n", m.mean_return);
    t += &format!("mean length     {:.1}\n", m.mean_steps);
    t
}
