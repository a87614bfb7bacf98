//! `repro peers`: the field's learners (a peers manifest, `experiments/peers/`), trained outside
//! repro by `python/peers/`, evaluated and adopted into their store and locked.

use std::error::Error;
use std::path::PathBuf;

use repro_experiment::peers::Peers;

use super::*;

#[derive(clap::Args)]
pub struct Args {
    /// The peers manifest (its store is named by its file: results/sb3/ for sb3.yaml).
    #[arg(default_value = "experiments/peers/sb3.yaml")]
    pub manifest: PathBuf,
    /// Where the trainers left their runs (`python/peers/sb3_peers.py --out`): FROM/STORE/LEARNER-sSEED/.
    #[arg(long, default_value = "work/peers")]
    pub from: PathBuf,
    /// The results folder (default: `results/` of the repository the manifest is in).
    #[arg(long)]
    pub results: Option<PathBuf>,
}

/// Adopts what is trained, then says what was adopted, reused and is still to train (with the
/// command that trains it).
pub fn run(args: Args) -> Result<(), Box<dyn Error>> {
    let peers = Peers::load(&args.manifest)?;
    // `results_for` takes a manifest of `experiments/`: the peers' folder stands in for one.
    let results = results_for(
        args.results,
        args.manifest.parent().unwrap_or(Path::new("")),
    );
    let progress = super::progress::sink();
    let done = repro::make::peers::adopt(&peers, &args.from, &results, &progress)?;
    for name in &done.adopted {
        say!("adopted {name}");
    }
    say!(
        "{} adopted, {} reused; lock: {}",
        done.adopted.len(),
        done.reused.len(),
        repro_store::layout::lock_path(&results, &peers.store).display()
    );
    if !done.untrained.is_empty() {
        say!(
            "not trained yet ({}): {}; train each with python/peers/sb3_peers.py --learner L --seed S \
             (scripts/peers.sh queues them all)",
            done.untrained.len(),
            done.untrained.join(", ")
        );
    }
    Ok(())
}
