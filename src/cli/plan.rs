//! A manifest's runs with their status, or the commands that make them.

use std::error::Error;
use std::path::PathBuf;

use repro_store::layout::Status;

use super::*;

#[derive(clap::Args)]
pub struct Args {
    /// The manifest (experiments/*.yaml).
    pub manifest: PathBuf,
    /// The profile: paper, reference or smoke (every item), or an optional one on the items it
    /// names (experiments/profiles/profiles.yaml declares them all).
    #[arg(long, default_value = "reference")]
    pub profile: String,
    /// The results folder; runs live in RESULTS/PROFILE/runs/NAME (default: `results/` of the
    /// manifest's repository, beside its `experiments/`; else `./results`).
    #[arg(long)]
    pub results: Option<PathBuf>,
    /// Print one self-contained `repro train` command per run still to make, a line each, every
    /// path quoted for a POSIX shell (for GNU parallel or a Slurm job array).
    #[arg(long)]
    pub commands: bool,
    /// Training seeds for every algorithm, replacing the profile's (`0-9`, `0,2,5-7`), as
    /// `repro run --seeds` takes them.
    #[arg(long, value_parser = super::parse_seeds)]
    pub seeds: Option<SeedList>,
}

/// `repro plan`.
pub fn run(args: Args) -> Result<(), Box<dyn Error>> {
    let Args {
        manifest,
        profile,
        results,
        commands,
        seeds,
    } = args;
    // The name first (it names a folder); whether it is declared, with the manifests.
    repro_experiment::profiles::check_name(&profile)
        .map_err(|m| usage(format!("--profile {m}")))?;
    let results = results_for(results, &manifest);
    if commands {
        check_command_path(&results)?;
    }
    let m = load_with_seeds(&manifest, &profile, seeds.as_ref())?;
    let runs = m.resolve(&profile);
    let root = results.join(&profile).join(repro_store::layout::RUNS_DIR);
    let mut text = String::new();
    if !commands {
        text += &format!(
            "{} ({}, §{}): {} — profile {profile}, {}\n",
            manifest.display(),
            m.reproduces.paper,
            m.reproduces.section,
            m.reproduces.what,
            repro_io::count_of(runs.len(), "run")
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
        text += &if todo.is_empty() {
            "  nothing to make: every run is done\n".to_string()
        } else {
            // On one job, and on `repro run`'s default two (issue 48: the plan said one job
            // where the run used two).
            let (_, two) = repro::make::estimate::work_left(
                std::slice::from_ref(&m),
                &profile,
                &results,
                super::DEFAULT_JOBS,
            );
            format!(
                "  estimate for the {} still to make: {} on one job, {} on {} (`repro run`'s default --jobs)\n",
                repro_io::count_of(todo.len(), "run"),
                repro::make::estimate::fmt_duration(repro::make::estimate::estimate_left(
                    &todo, &root
                )),
                repro::make::estimate::fmt_duration(two),
                super::DEFAULT_JOBS
            )
        };
    }
    print_piped(&text)?;
    Ok(())
}

/// A path `--commands` writes into a command line: a line per command and an argument per
/// path, so a path that is not UTF-8, holds a control character (a newline would split a
/// command) or starts with `-` (it would read as a flag) is refused rather than mangled.
fn check_command_path(path: &std::path::Path) -> Result<(), Box<dyn Error>> {
    let Some(text) = path.to_str() else {
        return Err(usage(format!(
            "--results {}: not UTF-8, so not written into a command line",
            path.display()
        )));
    };
    if text.chars().any(char::is_control) {
        return Err(usage(format!(
            "--results {text:?}: a control character (a newline, a tab) would break the command lines"
        )));
    }
    if text.starts_with('-') {
        return Err(usage(format!(
            "--results {text}: starts with '-', which a command would read as a flag (write ./{text})"
        )));
    }
    Ok(())
}
