//! The command line's parts: one file per command (its flags and what it does: parse, call
//! the library, print), the flags they share, and how progress is drawn.

use std::error::Error;
use std::path::Path;

use repro_learn::learn::agent::Algorithm;
use repro_sim::env::{EnvConfig, SettingValue, Task, WorldOverlay};

/// A line on stderr that never panics: a reader that closed the pipe ends the command's
/// messages, not the command (`eprintln!` panics on a closed stderr; issue 38).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

/// `repro run`'s runs side by side unless `--jobs` says otherwise (`plan` estimates for it too).
pub const DEFAULT_JOBS: usize = 2;

/// `--seeds`'s value: training seeds in the order given.
#[derive(Clone, Debug)]
pub struct SeedList(pub Vec<u64>);

/// `--seeds`: training seeds as a list of seeds and ranges, `0-9` or `0,2,5-7`, each seed once;
/// at most `MAX_SEEDS` in all, counted before a range is expanded (a long list of ranges was
/// expanded for minutes before the limit; issue 47).
fn parse_seeds(text: &str) -> Result<SeedList, String> {
    let max = repro_experiment::manifest::MAX_SEEDS;
    let mut seeds = Vec::new();
    let mut seen = std::collections::BTreeSet::new();
    for part in text.split(',') {
        let number = |s: &str| {
            s.trim().parse::<u64>().map_err(|_| {
                format!(
                    "`{s}` is not a seed (a whole number from 0; a list of seeds and ranges \
                         is written 0-9 or 0,2,5-7)"
                )
            })
        };
        let (from, to) = match part.split_once('-') {
            Some((a, b)) => (number(a)?, number(b)?),
            None => (number(part)?, number(part)?),
        };
        if from > to {
            return Err(format!("`{part}`: a range runs upwards (`0-9`)"));
        }
        if to - from >= (max - seeds.len()) as u64 {
            return Err(format!(
                "`{part}`: more than {max} in all; at most {max} seeds"
            ));
        }
        for seed in from..=to {
            if !seen.insert(seed) {
                return Err(format!("seed {seed} twice"));
            }
            seeds.push(seed);
        }
    }
    Ok(SeedList(seeds))
}

/// The manifest at `path` for `profile`, its seeds replaced by `--seeds` where given.
fn load_with_seeds(
    path: &Path,
    profile: &str,
    seeds: Option<&SeedList>,
) -> Result<repro_experiment::manifest::Manifest, Box<dyn Error>> {
    let m = repro_experiment::manifest::Manifest::load_for(path, profile)?;
    Ok(match seeds {
        None => m,
        Some(seeds) => m
            .with_seeds(profile, &seeds.0, path)
            .map_err(|e| usage(format!("--seeds: {e}")))?,
    })
}

/// What an output flag names.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Output {
    /// A file (`evaluate --out`, `rollout --trace`).
    File,
    /// A picture (`rollout --png`, `plot-study --out`): a file named `….png`.
    Png,
    /// A run's folder (`train --out`).
    Folder,
}

/// The one guard of every file a command writes, checked before any work: not a locked artifact,
/// nor a store's lock (`store::lock::locked_by`, which fails closed on a lock that does not
/// parse); a file is not a folder; a folder is not the root or a top-level system folder; and the
/// place is writable.
pub fn guard_output(flag: &str, path: &Path, what: Output) -> Result<(), Box<dyn Error>> {
    let refuse = |why: String| Err(usage(format!("{flag} {}: {why}", path.display())));
    if let Some(lock) = repro_store::lock::locked_by(path) {
        return refuse(format!(
            "locked by {}; a locked artifact changes only through `repro run`",
            lock.display()
        ));
    }
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let depth = abs
        .components()
        .filter(|c| matches!(c, std::path::Component::Normal(_)))
        .count();
    let is_png = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    let dir = match what {
        Output::File | Output::Png if path.is_dir() => {
            return refuse("a folder; name a file".into())
        }
        Output::Png if !is_png => return refuse("a picture is written as a .png file".into()),
        // The writer's own rule (`io::check_replaceable`), checked here before any work.
        Output::File | Output::Png => {
            if let Err(e) = repro_io::check_replaceable(path) {
                return refuse(e.to_string());
            }
            path.parent().unwrap_or(Path::new("."))
        }
        Output::Folder if path.is_file() => return refuse("a file; name a folder".into()),
        Output::Folder if depth < 2 => {
            return refuse("the root or a top-level system folder; name a run's own folder".into())
        }
        Output::Folder => path,
    };
    repro_io::check_writable(dir).or_else(|e| refuse(format!("cannot write there: {e}")))
}

pub mod convergence;
pub mod evaluate;
pub mod lane;
pub mod peers;
pub mod plan;
pub mod progress;
pub mod report;
pub mod rollout;
pub mod run;
pub mod train;
pub mod verify;
pub mod world;

/// The world flags of `repro train`, `evaluate` and `rollout`: departures from SPEC's world,
/// built from `WorldOverlay::SETTINGS` (the simulator declares them and their help; it parses
/// no command line).
pub struct WorldArgs {
    flags: WorldOverlay,
}

impl clap::FromArgMatches for WorldArgs {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let values: Vec<(&str, SettingValue)> = WorldOverlay::SETTINGS
            .iter()
            .filter_map(|d| {
                let value = if d.choices.is_empty() {
                    SettingValue::Number(*matches.get_one::<f64>(d.field)?)
                } else {
                    SettingValue::Word(matches.get_one::<String>(d.field)?.clone())
                };
                Some((d.field, value))
            })
            .collect();
        let given = WorldOverlay::from_values(&values)
            .map_err(|e| clap::Error::raw(clap::error::ErrorKind::InvalidValue, e))?;
        // `--world PROFILE`: a profile's world by name (the paper profile's under it), as the
        // Python environments take `world="reference"`; a setting flag given beside it wins.
        let flags = match matches.get_one::<String>(WORLD_PROFILE) {
            None => given,
            Some(name) => given.over(&profile_world(name).map_err(|e| {
                clap::Error::raw(
                    clap::error::ErrorKind::InvalidValue,
                    format!("--world {name}: {e}\n"),
                )
            })?),
        };
        Ok(Self { flags })
    }

    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(matches)?;
        Ok(())
    }
}

impl clap::Args for WorldArgs {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        let cmd = cmd.next_help_heading("World (departures from SPEC's)").arg(
            clap::Arg::new(WORLD_PROFILE)
                .long("world")
                .value_name("PROFILE")
                .help(
                    "A profile's world by name (experiments/profiles/profiles.yaml: \
                         reference, literal, …); the settings below given beside it win",
                ),
        );
        WorldOverlay::SETTINGS.iter().fold(cmd, |cmd, d| {
            let arg = clap::Arg::new(d.field)
                .long(d.long())
                .help(d.about)
                .value_name(d.field.to_uppercase());
            cmd.arg(if d.choices.is_empty() {
                arg.allow_hyphen_values(true)
                    .value_parser(clap::value_parser!(f64))
            } else {
                arg.value_parser(clap::builder::PossibleValuesParser::new(d.choices))
            })
        })
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

impl WorldArgs {
    /// The world for `policy`: these flags, and for a trained actor the settings its file
    /// records wherever no flag sets them (a flag that contradicts the file is refused later,
    /// by the actor's check). Says on stderr what it took from the file.
    fn config_for(
        &self,
        policy: &repro_learn::policy::PolicySpec,
    ) -> Result<EnvConfig, Box<dyn Error>> {
        let own = self.config()?;
        let repro_learn::policy::PolicySpec::Actor(actor) = policy else {
            return Ok(own);
        };
        // A store's run folder records the whole world its actor trained in (its spec.yaml,
        // locked with it), the unit of r_pro included; an actor elsewhere records its inputs.
        let beside = actor.source().and_then(run_beside);
        // An actor that records the run that made it must be that run's (issue 47).
        if let (Some((_, id)), Some(made_by)) = (&beside, &actor.info().made_by) {
            if id != made_by {
                return Err(usage(format!(
                    "--policy {}: the actor of another run: it was made by spec {made_by}, \
                     the spec.yaml beside it is {id}",
                    actor.source().unwrap_or(Path::new("")).display()
                )));
            }
        }
        let run_world = beside.map(|(w, _)| w);
        let (recorded, from) = match &run_world {
            Some(w) => (*w, "the run's spec.yaml beside the actor records"),
            None => (actor.info().world, "its file records"),
        };
        let taken = recorded.without(&self.flags);
        let reads_r_pro = matches!(actor.info().task, Task::Tracking | Task::SingleStage);
        // A file that records its maker records its rewards' settings too (issue 48): only an
        // older one leaves the unit of r_pro unsaid.
        let older = actor.info().made_by.is_none() && actor.info().world.proximity_unit.is_none();
        let hint = if run_world.is_none()
            && reads_r_pro
            && older
            && self.flags.proximity_unit.is_none()
        {
            " (an actor's file does not record the unit of r_pro: give --proximity-unit for its \
             returns)"
        } else {
            ""
        };
        if taken.is_empty() {
            if !hint.is_empty() {
                say!("world: SPEC's{hint}");
            }
            return Ok(own);
        }
        let cfg = self.flags.over(&taken).config();
        cfg.validate()
            .map_err(|(field, msg)| usage(format!("--policy: {}: {msg}", flag_of(field))))?;
        say!("world: {}, as {from}{hint}", taken.to_flags().join(" "));
        Ok(cfg)
    }

    fn config(&self) -> Result<EnvConfig, Box<dyn Error>> {
        let cfg = self.flags.config();
        cfg.validate()
            .map_err(|(field, msg)| usage(format!("{}: {msg}", flag_of(field))))?;
        Ok(cfg)
    }
}

/// The id of `--world`'s argument (no world setting is named so).
const WORLD_PROFILE: &str = "world_profile";

/// The world of profile `name`, the paper profile's under its own, from the repository's
/// profiles file.
fn profile_world(name: &str) -> Result<WorldOverlay, String> {
    use repro_experiment::profiles::Profiles;
    let experiments = repo_folder(None, "experiments").map_err(|_| {
        "a profile's world is read from the repository's experiments/profiles/profiles.yaml: \
         run in the repository (or give the world's settings as flags)"
            .to_string()
    })?;
    let profiles = Profiles::load(&experiments).map_err(|e| e.to_string())?;
    let paper = profiles.get("paper").map(|p| p.world).unwrap_or_default();
    match profiles.get(name) {
        Some(p) => Ok(p.world.over(&paper)),
        None => Err(format!(
            "{} declares no such profile (it declares {})",
            profiles.file.display(),
            profiles.names().collect::<Vec<_>>().join(", ")
        )),
    }
}

/// The world departures of the run whose folder holds `actor` (its `spec.yaml`'s world, a run's
/// or a peer run's) and that spec's id (the sha256 of its bytes), where it parses as one (a
/// regular file, bounded); `None` elsewhere.
fn run_beside(actor: &Path) -> Option<(WorldOverlay, String)> {
    use sha2::Digest as _;
    let spec = actor.parent()?.join(repro_store::layout::SPEC_FILE);
    let text = repro_io::read_regular_text(&spec, repro_io::MAX_INPUT_BYTES).ok()?;
    let env = match serde_yaml::from_str::<repro_learn::learn::train::TrainSpec>(&text) {
        Ok(spec) => spec.env,
        Err(_) => {
            serde_yaml::from_str::<repro_experiment::peers::PeerSpec>(&text)
                .ok()?
                .env
        }
    };
    let id = format!("{:x}", sha2::Sha256::digest(text.as_bytes()));
    Some((WorldOverlay::departures(&env), id))
}

/// The `repro train` flag that sets a spec field, for errors; a field without a flag is named
/// as a field.
fn flag_of(field: &str) -> String {
    WorldOverlay::flag_of(field)
        .or_else(|| repro_learn::learn::train::settings::flag_of(field))
        .unwrap_or_else(|| format!("spec field `{field}`"))
}

/// The results folder of a command on `manifest`: `--results` as given; without it, `results/`
/// of the repository the manifest lies in (the folder that holds the manifest's folder, found
/// from its canonical path, so `cd experiments; repro plan table6.yaml` finds it too) where that
/// folder exists; else `./results`. Said on stderr once, either way (`results: PATH`).
fn results_for(
    given: Option<std::path::PathBuf>,
    manifest: &std::path::Path,
) -> std::path::PathBuf {
    use std::path::{Path, PathBuf};
    let (results, why) = match given {
        Some(results) => (results, "--results"),
        None => {
            let beside = std::fs::canonicalize(manifest)
                .ok()
                .as_deref()
                .and_then(Path::parent)
                .and_then(Path::parent)
                .map(|repo| repo.join("results"))
                .filter(|b| b.is_dir());
            match beside {
                Some(b) => {
                    // Relative to the working directory where it lies under it.
                    let cwd = std::env::current_dir()
                        .ok()
                        .and_then(|d| d.canonicalize().ok());
                    let shown = cwd
                        .and_then(|cwd| b.strip_prefix(cwd).ok().map(Path::to_path_buf))
                        .unwrap_or(b);
                    (
                        shown,
                        "beside the manifests' folder; --results sets another",
                    )
                }
                None => (
                    PathBuf::from("results"),
                    "no results/ beside the manifests' folder; --results sets another",
                ),
            }
        }
    };
    say!("results: {} ({why})", results.display());
    results
}

/// A folder of the repository (`results`, `experiments`) for a command that reads no manifest:
/// `given` as given; without it `./NAME` where it exists, else NAME in the nearest folder above
/// the working directory that holds both `experiments/` and `results/` (said on stderr), else
/// `./NAME`, refused with a hint when it is not a folder.
fn repo_folder(
    given: Option<std::path::PathBuf>,
    name: &str,
) -> Result<std::path::PathBuf, Box<dyn Error>> {
    use std::path::PathBuf;
    // The store a command reads is said once, however it was found (issue 35).
    let said = |dir: PathBuf, how: &str| {
        if name == "results" {
            say!("results: {} ({how})", dir.display());
        }
        dir
    };
    if let Some(dir) = given {
        return Ok(said(dir, "--results"));
    }
    let here = PathBuf::from(name);
    if here.is_dir() {
        return Ok(said(here, "here; --results sets another"));
    }
    let cwd = std::env::current_dir()?;
    let repo = cwd
        .ancestors()
        .skip(1)
        .find(|d| d.join("experiments").is_dir() && d.join("results").is_dir());
    match repo {
        Some(repo) => {
            let dir = repo.join(name);
            say!(
                "{name}: {} (the repository above; --{name} sets another)",
                dir.display()
            );
            Ok(dir)
        }
        None => Err(usage(format!(
            "--{name}: no folder {name}/ here or in a repository above {}; run in the \
             repository, or give --{name}",
            cwd.display()
        ))),
    }
}

/// The most threads (or jobs) a command may ask for: more than a machine has only slows it.
const MAX_THREADS: u64 = 64;

/// A count of threads or jobs, 1 to `MAX_THREADS`.
fn threads() -> clap::builder::RangedU64ValueParser<usize> {
    clap::builder::RangedU64ValueParser::<usize>::new().range(1..=MAX_THREADS)
}

/// `--kernel`'s values: a training setting's words (`SettingText`), which the library declares
/// without clap.
fn kernels() -> impl clap::builder::TypedValueParser<Value = repro_learn::learn::nn::Kernel> {
    use clap::builder::TypedValueParser;
    use repro_learn::learn::{nn::Kernel, train::settings::SettingText};
    clap::builder::PossibleValuesParser::new(Kernel::CHOICES)
        .map(|s| Kernel::from_text(&s).expect("a possible value"))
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
    parse_named(&Algorithm::ALL, Algorithm::name, "algorithm", s)
}

/// The one of `all` named `s`; an error names `what` it is and every name it may be.
fn parse_named<T: Copy>(
    all: &[T],
    name: fn(T) -> &'static str,
    what: &str,
    s: &str,
) -> Result<T, String> {
    all.iter().copied().find(|&v| name(v) == s).ok_or_else(|| {
        let names: Vec<&str> = all.iter().map(|&v| name(v)).collect();
        format!("unknown {what} `{s}`: expected one of {}", names.join(", "))
    })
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

/// `--kernel`'s value, refused as a usage error where this CPU cannot run it.
fn check_kernel_flag(kernel: repro_learn::learn::nn::Kernel) -> Result<(), Box<dyn Error>> {
    match kernel.unavailable() {
        Some(reason) => Err(usage(format!("--kernel {}: {reason}", kernel.name()))),
        None => Ok(()),
    }
}

/// The one exit-code rule of every command: 2 for bad input (a flag, a manifest, a profiles or
/// bands file, a scenario), whichever command read it; 1 for a check that failed and anything
/// else.
pub fn exit_code(e: &(dyn Error + 'static)) -> u8 {
    let bad_input = e.is::<Usage>()
        || e.is::<repro_experiment::InputError>()
        || matches!(
            e.downcast_ref::<repro::make::MakeError>(),
            Some(repro::make::MakeError::Input(_))
        )
        || matches!(
            e.downcast_ref::<repro_report::Error>(),
            Some(repro_report::Error::Manifest(_))
        );
    if bad_input {
        2
    } else {
        1
    }
}

/// `--profile`: a profile that the profiles file of `experiments` declares.
fn check_profile(profile: &str, experiments: &Path) -> Result<(), Box<dyn Error>> {
    use repro_experiment::profiles::{check_name, Profiles};
    check_name(profile).map_err(|m| usage(format!("--profile {m}")))?;
    let profiles = Profiles::load(experiments)?;
    if profiles.get(profile).is_some() {
        return Ok(());
    }
    let names: Vec<&str> = profiles.names().collect();
    Err(usage(format!(
        "--profile {profile}: {} declares no such profile (it declares {})",
        profiles.file.display(),
        names.join(", ")
    )))
}

/// Prints `text` to stdout; a reader that stops early (`| head`) is not an error.
fn print_piped(text: &str) -> std::io::Result<()> {
    use std::io::Write as _;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Flags {
        #[command(flatten)]
        world: WorldArgs,
    }

    /// The flags built from the simulator's declarations give back the overlay they were
    /// written from (`WorldOverlay::to_flags`), every setting a value of its own.
    #[test]
    fn every_world_setting_goes_round_trip_through_its_flag() {
        let overlay = WorldOverlay::from_values(&WorldOverlay::every_value()).unwrap();
        let mut argv = vec!["repro".to_string()];
        argv.extend(overlay.to_flags());
        assert_eq!(argv.len(), 1 + 2 * WorldOverlay::SETTINGS.len());
        assert_eq!(Flags::try_parse_from(&argv).unwrap().world.flags, overlay);
        let negative = Flags::try_parse_from(["repro", "--collision-reward", "-50"]).unwrap();
        assert_eq!(negative.world.flags.collision_reward, Some(-50.0));
        assert!(Flags::try_parse_from(["repro", "--dt", "abc"]).is_err());
        assert!(Flags::try_parse_from(["repro", "--obstacle-reading", "nearst"]).is_err());
    }
}
