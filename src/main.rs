//! The `repro` command line: parses arguments and hands each command to its file under
//! `src/cli/`, which calls the library and prints; errors print as their chain.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[macro_use]
mod cli;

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
    Rollout(cli::rollout::Args),
    /// Train one algorithm on one task into a directory, resuming from its checkpoint, then
    /// evaluate the final actor.
    Train(cli::train::Args),
    /// Make the training runs a manifest needs under a profile (resuming partial ones, reusing
    /// done ones) and record them with the hashes of their artifacts in RESULTS/PROFILE/repro.lock.
    Run(cli::run::Args),
    /// Train one of a manifest's runs in snapshots, each measured on the learning study's
    /// episodes as it is written (a row of the study's table), resuming from its checkpoint;
    /// with `--adopt`, copy the trained run into its profile's store for `repro run --adopt`.
    Lane(cli::lane::Args),
    /// Re-hash every artifact against the lock files under RESULTS; exit status 1 on any
    /// mismatch, missing or extra file.
    Verify(cli::verify::VerifyArgs),
    /// Compare a lock made now with a golden one: bit-exact when this machine's matmul kernel
    /// is the one the golden runs recorded; otherwise say so and check the made results against
    /// the profile's bands instead.
    CompareLock(cli::verify::CompareLockArgs),
    /// Write RESULTS/PROFILE/REPORT.md, tables/*.csv and figures/* from the run store (never
    /// trains): the paper's tables beside ours, its claims decided, its faults, provenance.
    Report(cli::report::ReportArgs),
    /// Exit status 1 when any checked cell of the profile lies outside its band, naming the
    /// table, the cell, the value and the band.
    Check(cli::report::CheckArgs),
    /// Measure the profile's bands on its per-seed values: each cell's false-alarm rate over
    /// every split of the seeds into halves, the shift each band catches, the bands that
    /// cannot fail (tab-separated, a line a cell); with `--bless`, write them afresh.
    Bands(cli::report::BandsArgs),
    /// List the training runs a manifest needs under a profile, with their status; with
    /// `--commands`, one self-contained `repro train` command per run still to do (for a
    /// cluster's scheduler: each writes only its own run directory).
    Plan(cli::plan::Args),
    /// Draw the learning study's curves (scripts/learning_study.sh): per variant of a task, its
    /// snapshots' evaluation metrics against env steps, as a PNG.
    PlotStudy(cli::report::PlotStudyArgs),
    /// Say why each run folder given is or is not converged by SPEC §5's rule (Tables 3 and 5
    /// say only which): the rule's parts, a tab-separated line per run.
    Convergence(cli::convergence::Args),
    /// Evaluate a policy over seeded episodes (SPEC §5 metrics).
    Evaluate(cli::evaluate::Args),
    /// Adopt the field's learners (a peers manifest's runs, trained by python/peers/) into
    /// their store: each trained actor evaluated on its item's episodes and locked.
    Peers(cli::peers::Args),
    /// List the world settings (departures from SPEC's world) that `train`, `evaluate` and
    /// `rollout` take as flags and a manifest's `world:` takes as fields, one per line:
    /// flag, field, description (with SPEC's value), tab-separated.
    World(cli::world::Args),
}

fn main() -> ExitCode {
    let Cli { command } = Cli::parse();
    let done = match command {
        Command::Rollout(a) => cli::rollout::run(a),
        Command::Train(a) => cli::train::run(a),
        Command::Lane(a) => cli::lane::run(a),
        Command::Run(a) => cli::run::run(a),
        Command::Verify(a) => cli::verify::verify(a),
        Command::CompareLock(a) => cli::verify::compare_lock(a),
        Command::Report(a) => cli::report::report(a),
        Command::Check(a) => cli::report::check(a),
        Command::Bands(a) => cli::report::bands(a),
        Command::Plan(a) => cli::plan::run(a),
        Command::PlotStudy(a) => cli::report::plot_study(a),
        Command::Convergence(a) => cli::convergence::run(a),
        Command::Evaluate(a) => cli::evaluate::run(a),
        Command::Peers(a) => cli::peers::run(a),
        Command::World(a) => cli::world::run(a),
    };
    match done {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            say!("error: {}", repro_io::error_chain(e.as_ref()));
            ExitCode::from(cli::exit_code(e.as_ref()))
        }
    }
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    /// Every flag and positional argument of every command says what it is (issue 25).
    #[test]
    fn every_argument_has_a_description() {
        let cli = super::Cli::command();
        let mut bare = Vec::new();
        for sub in cli.get_subcommands() {
            assert!(
                sub.get_about().is_some(),
                "{} has no description",
                sub.get_name()
            );
            for arg in sub.get_arguments() {
                let id = arg.get_id().as_str();
                if ["help", "version"].contains(&id) {
                    continue;
                }
                if arg.get_help().is_none() && arg.get_long_help().is_none() {
                    bare.push(format!("{} --{id}", sub.get_name()));
                }
            }
        }
        assert!(bare.is_empty(), "arguments without a description: {bare:?}");
    }
}
