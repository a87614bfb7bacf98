//! A manifest's runs with their status, or the commands that make them.

use std::error::Error;
use std::path::PathBuf;

use repro::experiment::manifest::Manifest;
use repro::store::layout::Status;

use super::*;

#[derive(clap::Args)]
pub struct Args {
    pub manifest: PathBuf,
    #[arg(long, default_value = "reference")]
    pub profile: String,
    /// The results folder; runs live in RESULTS/PROFILE/runs/NAME.
    #[arg(long, default_value = "results")]
    pub results: PathBuf,
    #[arg(long)]
    pub commands: bool,
}

/// `repro plan`.
pub fn run(args: Args) -> Result<(), Box<dyn Error>> {
    let Args {
        manifest,
        profile,
        results,
        commands,
    } = args;
    check_profile(&profile)?;
    let m = Manifest::load_for(&manifest, &profile)?;
    let runs = m.resolve(&profile);
    let root = results.join(&profile).join(repro::store::layout::RUNS_DIR);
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
            repro::store::estimate::fmt_duration(repro::store::estimate::estimate_left(
                &todo, &root
            ))
        );
    }
    print_piped(&text)?;
    Ok(())
}
