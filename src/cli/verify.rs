//! The store's hashes, re-evaluations, and a made lock against a golden one.

use std::error::Error;
use std::path::PathBuf;

use super::*;

#[derive(clap::Args)]
pub struct VerifyArgs {
    /// The results folder: profile P lives in RESULTS/P/ [default: results/ here, or of the
    /// repository above]
    #[arg(long)]
    pub results: Option<PathBuf>,
    /// Also re-evaluate the final actors of PROFILE's runs on their evaluation episodes:
    /// the metrics must come out byte for byte as committed.
    #[arg(long, value_name = "PROFILE")]
    pub reevaluate: Option<String>,
    /// Re-evaluate each actor on only the first N of its evaluation episodes, held against
    /// those rows of its committed outcomes.parquet (and its metrics against the whole file):
    /// every actor checked at N over its episode count of the cost (CI: 1000 of 10,000).
    #[arg(long, value_name = "N", requires = "reevaluate", value_parser = clap::value_parser!(u64).range(1..))]
    pub first: Option<u64>,
    /// Pass (with a warning) when this machine's matmul kernel is not the one the runs
    /// recorded, so that they cannot be re-evaluated bit for bit; without it that is an error.
    #[arg(long, requires = "reevaluate")]
    pub allow_kernel_skip: bool,
}

/// `repro verify`.
pub fn verify(args: VerifyArgs) -> Result<(), Box<dyn Error>> {
    let VerifyArgs {
        results,
        reevaluate,
        first,
        allow_kernel_skip,
    } = args;
    let results = repo_folder(results, "results")?;
    let mut problems = repro_store::verify::verify(&results)?;
    if let Some(profile) = reevaluate {
        repro_experiment::profiles::check_name(&profile)
            .map_err(|m| super::usage(format!("--reevaluate {m}")))?;
        use repro_store::golden::Kernel;
        match repro_store::golden::same_kernel(&results.join(&profile))? {
            Kernel::Same => problems.extend(repro::make::reevaluate::reevaluate(
                &results,
                &profile,
                first,
                &super::progress::sink(),
            )?),
            Kernel::Other(why) => {
                let why = format!(
                    "not re-evaluating {profile}: {why}, and evaluations are bit-exact per kernel only"
                );
                if !allow_kernel_skip {
                    return Err(format!("{why} (--allow-kernel-skip passes)").into());
                }
                say!("warning: {why}");
            }
        }
    }
    print_piped(
        &problems
            .iter()
            .map(|p| format!("{p}\n"))
            .collect::<String>(),
    )?;
    if !problems.is_empty() {
        return Err(format!(
            "{} under {}",
            repro_io::count_of(problems.len(), "problem"),
            results.display()
        )
        .into());
    }
    say!("every locked artifact under {} matches", results.display());
    // Matching bytes say nothing of whether the binary can be rebuilt: say where it cannot.
    for profile in std::fs::read_dir(&results)?.filter_map(|e| e.ok()) {
        let dir = profile.path();
        if !repro_store::layout::lock_path(&results, &profile.file_name().to_string_lossy())
            .is_file()
        {
            continue;
        }
        let dirty = repro_store::golden::dirty_runs(&dir)?;
        if let Some((run, commit)) = dirty.first() {
            let name = profile.file_name().to_string_lossy().into_owned();
            say!(
                "note: {}: {} of a binary built from a tree with uncommitted changes (first \
                 {run}, {commit}): the bytes are checked, but that binary cannot be rebuilt \
                 exactly; `scripts/remake_clean.sh {name}` remakes them from a clean commit \
                 and adopts their provenance where the bytes are the same",
                dir.display(),
                repro_io::count_of(dirty.len(), "run"),
            );
        }
    }
    Ok(())
}

#[derive(clap::Args)]
pub struct CompareLockArgs {
    /// The committed profile folder, e.g. results/smoke.
    pub golden: PathBuf,
    /// The freshly made profile folder, e.g. /tmp/x/smoke.
    pub made: PathBuf,
    /// The folder of the manifests (for the bands, when the kernels differ) [default:
    /// experiments/ here, or of the repository above]
    #[arg(long)]
    pub experiments: Option<PathBuf>,
}

/// `repro compare-lock`.
pub fn compare_lock(args: CompareLockArgs) -> Result<(), Box<dyn Error>> {
    let CompareLockArgs {
        golden,
        made,
        experiments,
    } = args;
    use repro_store::golden::Comparison;
    match repro_store::golden::compare_with_golden(&golden, &made)? {
        Comparison::Same => {
            say!(
                "{} and {} lock the same bytes",
                golden.display(),
                made.display()
            );
            return Ok(());
        }
        Comparison::Differ(diffs) => {
            print_piped(&diffs.iter().map(|d| format!("{d}\n")).collect::<String>())?;
            return Err(format!(
                "{} entries differ from {} although the kernel is the recorded one",
                diffs.len(),
                golden.display()
            )
            .into());
        }
        Comparison::OtherKernel { differing, why } => say!(
            "{differing} entries differ; {why}, so bit-exactness is not expected: checking the \
             bands instead"
        ),
    }
    let profile = golden
        .file_name()
        .ok_or("the golden folder names no profile")?
        .to_string_lossy()
        .into_owned();
    let results = made.parent().ok_or("the made folder has no parent")?;
    let experiments = repo_folder(experiments, "experiments")?;
    super::report::gate(&repro_report::Report::build(
        &experiments,
        results,
        &profile,
    )?)?;
    Ok(())
}
