//! A manifest's runs made under a profile, after asking where the work is long.

use std::error::Error;
use std::path::{Path, PathBuf};

use repro::make::estimate::fmt_duration;
use repro_experiment::manifest::Manifest;
use repro_io::count_of;

use super::*;

/// Work beyond this many seconds starts only when the user agrees (or passes `--yes`).
const ASK_ABOVE_SECONDS: f64 = 2.0 * 3600.0;
/// The same, into a store that holds nothing of the profile yet: 15 minutes.
const ASK_FRESH_ABOVE_SECONDS: f64 = 15.0 * 60.0;

/// Asks before `repro run` starts more than two hours of training, or more than 15 minutes into
/// a store that holds nothing of the profile: on a terminal, a question; elsewhere, an error
/// unless `--yes` says so. Returns the runs left to make.
fn confirm_work(
    manifests: &[Manifest],
    profile: &str,
    results: &Path,
    jobs: usize,
    yes: bool,
) -> Result<usize, Box<dyn Error>> {
    let (runs, seconds) = repro::make::estimate::work_left(manifests, profile, results, jobs);
    // A store that holds nothing of the profile reuses nothing: a long start there is more
    // often the wrong store than the wanted one (issue 35), so it is asked about sooner.
    let fresh = !repro_store::layout::lock_path(results, profile).is_file();
    let limit = if fresh {
        ASK_FRESH_ABOVE_SECONDS
    } else {
        ASK_ABOVE_SECONDS
    };
    if yes || seconds <= limit {
        return Ok(runs);
    }
    let what = format!(
        "{} to make, {} on {} by the estimate{}",
        count_of(runs, "run"),
        fmt_duration(seconds),
        count_of(jobs.max(1), "job"),
        if fresh {
            format!(
                ", into {}, which holds nothing of profile {profile} to reuse",
                results.join(profile).display()
            )
        } else {
            String::new()
        }
    );
    use std::io::IsTerminal as _;
    if !std::io::stdin().is_terminal() {
        return Err(usage(format!("{what}: pass --yes to start it")));
    }
    {
        use std::io::Write as _;
        let _ = write!(std::io::stderr(), "{what}. Start? [y/N] ");
    }
    let mut answer = String::new();
    std::io::stdin().read_line(&mut answer)?;
    if matches!(answer.trim(), "y" | "Y" | "yes") {
        Ok(runs)
    } else {
        Err(usage(format!("{what}: not started")))
    }
}

/// Refuses, before any job starts, a profile whose runs still to make need a matmul kernel this
/// CPU lacks (a finished run needs none).
fn check_kernels(
    paths: &[PathBuf],
    manifests: &[Manifest],
    profile: &str,
    results: &Path,
) -> Result<(), Box<dyn Error>> {
    let runs = repro_store::layout::runs_dir(results, profile);
    for (path, m) in paths.iter().zip(manifests) {
        let refused = m.resolve(profile).into_iter().find_map(|r| {
            let reason = r.train.kernel.unavailable()?;
            let done = repro_store::layout::Status::of(&runs.join(&r.name))
                == repro_store::layout::Status::Done;
            (!done).then_some((r, reason))
        });
        if let Some((run, reason)) = refused {
            return Err(usage(format!(
                "{}: profile {profile}: training.kernel {}: {reason} (run {})",
                path.display(),
                run.train.kernel.name(),
                run.name
            )));
        }
    }
    Ok(())
}

#[derive(clap::Args)]
pub struct Args {
    /// One or more manifests, made in the order given (all are parsed before any runs).
    #[arg(required = true)]
    pub manifests: Vec<PathBuf>,
    /// The profile: paper, reference or smoke (every item), or an optional one on the items it
    /// names (experiments/profiles/profiles.yaml declares them all).
    #[arg(long, default_value = "reference")]
    pub profile: String,
    /// The results folder: profile P lives in RESULTS/P/ (default: `results/` of the first
    /// manifest's repository, beside its `experiments/`; else `./results`).
    #[arg(long)]
    pub results: Option<PathBuf>,
    /// Runs made side by side, one thread each (1 to 64; results do not depend on it).
    #[arg(long, default_value_t = super::DEFAULT_JOBS, value_parser = super::threads())]
    pub jobs: usize,
    /// Make again a finished run whose artifacts no longer match the lock, or that the lock
    /// does not list (without it, such a run is an error naming the file).
    #[arg(long)]
    pub remake: bool,
    /// Adopt finished runs the lock does not list (made elsewhere: a cluster's jobs, a lane's
    /// `repro train`): each is checked by its spec and by evaluating its actor again, its
    /// curves and critics are taken as they are, and the lock and the report say it was
    /// adopted. Without it, such a run is an error naming it.
    #[arg(long)]
    pub adopt: bool,
    /// Start without asking even when the estimate exceeds two hours.
    #[arg(long)]
    pub yes: bool,
    /// Training seeds for every algorithm, replacing the profile's for this command: a list of
    /// seeds and ranges (`0-9`, `0,2,5-7`). The lock records the runs made, and the report
    /// shows them.
    #[arg(long, value_parser = super::parse_seeds)]
    pub seeds: Option<SeedList>,
}

/// `repro run`.
pub fn run(args: Args) -> Result<(), Box<dyn Error>> {
    let Args {
        manifests,
        profile,
        results,
        jobs,
        remake,
        adopt,
        yes,
        seeds,
    } = args;
    // The name first (it names a folder); whether it is declared, with the manifests.
    repro_experiment::profiles::check_name(&profile)
        .map_err(|m| usage(format!("--profile {m}")))?;
    let reuse = repro::make::queue::Reuse { remake, adopt };
    let results = results_for(results, &manifests[0]);
    let loaded = manifests
        .iter()
        .map(|p| load_with_seeds(p, &profile, seeds.as_ref()))
        .collect::<Result<Vec<_>, _>>()?;
    // Two manifests of one paper item would write one item's derived files twice.
    for (i, m) in loaded.iter().enumerate() {
        if let Some(j) = loaded[..i]
            .iter()
            .position(|o| o.reproduces.paper == m.reproduces.paper)
        {
            return Err(usage(format!(
                "{} and {} both reproduce {}: one manifest an item (their derived files would \
                 overwrite each other)",
                manifests[j].display(),
                manifests[i].display(),
                m.reproduces.paper
            )));
        }
    }
    check_kernels(&manifests, &loaded, &profile, &results)?;
    let to_make = confirm_work(&loaded, &profile, &results, jobs, yes)?;
    if to_make > 0 {
        // What a stop leaves (issue 48: Ctrl-C said nothing).
        say!(
            "a stop (Ctrl-C, a kill) keeps each run's checkpoint: the same command resumes from it"
        );
    }
    let progress = super::progress::sink();
    let make = repro::make::queue::Make {
        profile: &profile,
        results: &results,
        jobs,
        reuse,
        progress: &progress,
    };
    for (path, m) in manifests.iter().zip(&loaded) {
        let report = repro::make::queue::run(&make, path, m)?;
        say!(
            "{} made, {} reused; lock: {}",
            report.made.len(),
            report.reused.len(),
            repro_store::layout::lock_path(&results, &profile).display()
        );
    }
    // Where the tables go next (issue 48: the last line named no report).
    say!(
        "next: `repro report --profile {profile}` writes {}",
        results
            .join(&profile)
            .join(repro_store::layout::REPORT_FILE)
            .display()
    );
    Ok(())
}
