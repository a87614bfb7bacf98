//! A manifest's run trained in snapshots (`repro lane`, issue 51: what `scripts/lanes.sh` did by
//! hand). The run is exactly the one the manifest resolves under the profile (the same spec, so
//! the same name), trained in a work folder with a checkpoint and a snapshot of its actor every
//! so many steps; each snapshot is evaluated on the learning study's episodes as soon as it is
//! written, so that a long run answers part of its question while it trains, and recorded as a
//! row of the study's table (`results/study/study.csv`'s columns). A stopped lane resumes from
//! its checkpoint and measures what it has not. Once trained, the run may be adopted into its
//! profile's store (`adopt`), where `repro run --adopt` evaluates and locks it.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use repro_experiment::runs::RunSpec;
use repro_learn::eval::Metrics;
use repro_learn::policy::ActorPolicy;
use repro_sim::env::WorldOverlay;
use repro_store::layout::{self, ACTOR_FILE, ARTIFACTS};
use repro_store::progress::Event;

use super::runner::{self, RunError, RunOptions};

/// The columns of the study's table, in order.
pub const STUDY_COLUMNS: &str = "variant,task,algorithm,hidden,seed,flags,steps,collision_rate,\
tracking_success,reached_any,reached_safely,found,coverage,mean_return";

/// One lane: the run, where it trains, when it is snapshot and how a snapshot is measured.
#[derive(Clone, Debug)]
pub struct Lane {
    pub run: RunSpec,
    /// The run's work folder (`<work>/<profile>/<run name>`).
    pub dir: PathBuf,
    /// Env steps after which the actor is saved and measured (the final actor is measured too).
    pub snapshots: Vec<u64>,
    /// The study's episodes: how many, and their evaluation seed.
    pub episodes: u64,
    pub seed: u64,
    /// The study's table the rows go to, and the variant name they carry.
    pub rows: PathBuf,
    pub variant: String,
}

/// A snapshot every `every` env steps of a run of `steps`, before its end.
pub fn every(steps: u64, every: u64) -> Vec<u64> {
    (1..)
        .map(|k| k * every.max(1))
        .take_while(|&s| s < steps)
        .collect()
}

impl Lane {
    /// The row of the actor after `steps` env steps, measured by `m`.
    fn row(&self, steps: u64, m: &Metrics) -> String {
        let t = &self.run.train;
        let hidden: Vec<String> = t.agent.hidden.iter().map(usize::to_string).collect();
        // What departs from SPEC besides the budget, the batch and the widths (a column of
        // their own): the world and the settings, as the study writes them.
        let departures = repro_learn::learn::train::Settings {
            hidden: None,
            ..repro_learn::learn::train::Settings::departures(t)
        };
        let flags: Vec<String> = WorldOverlay::departures(&t.env)
            .to_flags()
            .into_iter()
            .chain(departures.to_flags())
            .collect();
        let rate = |r: &repro_learn::eval::Rate| format!("{:.4}", r.rate);
        [
            self.variant.clone(),
            t.task.name().to_string(),
            t.algorithm.name().to_string(),
            hidden.join("-"),
            t.seed.to_string(),
            // A cell of the table holds no comma.
            flags.join("_").replace(',', ";"),
            steps.to_string(),
            rate(&m.collisions),
            rate(&m.tracking_success),
            rate(&m.reached_any),
            rate(&m.reached_safely),
            rate(&m.found),
            format!("{:.4}", m.coverage),
            format!("{:.2}", m.mean_return),
        ]
        .join(",")
    }

    /// The steps of the rows of this variant the study's table holds.
    fn measured(&self) -> Result<Vec<u64>, RunError> {
        Ok(self
            .table()?
            .lines()
            .skip(1)
            .filter_map(|l| {
                let cells: Vec<&str> = l.split(',').collect();
                (cells.first() == Some(&self.variant.as_str()))
                    .then(|| cells.get(6)?.parse().ok())
                    .flatten()
            })
            .collect())
    }

    /// The study's table as it is (its header alone when it is new), refused when its header
    /// is not the study's.
    fn table(&self) -> Result<String, RunError> {
        let text = match repro_io::read_regular_text(&self.rows, repro_io::MAX_INPUT_BYTES) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => format!("{STUDY_COLUMNS}\n"),
            Err(e) => return Err(runner::io_error(&self.rows)(e)),
        };
        if text.lines().next() != Some(STUDY_COLUMNS) {
            return Err(RunError::Io {
                file: self.rows.clone(),
                source: std::io::Error::other(format!(
                    "its header is not the study's ({STUDY_COLUMNS})"
                )),
            });
        }
        Ok(text)
    }

    /// Appends `row` to the study's table, atomically.
    fn append(&self, row: &str) -> Result<(), RunError> {
        let mut text = self.table()?;
        text += row;
        text.push('\n');
        repro_io::write_atomic(&self.rows, text.as_bytes()).map_err(runner::io_error(&self.rows))
    }

    /// Measures the actor in `file` after `steps` env steps, unless its row is there.
    fn measure(&self, steps: u64, file: &Path, threads: usize) -> Result<bool, RunError> {
        if self.measured()?.contains(&steps) {
            return Ok(false);
        }
        let actor = ActorPolicy::load(file)?;
        let records =
            runner::evaluate_actor(&self.run.train, &actor, self.episodes, self.seed, threads)?;
        self.append(&self.row(steps, &Metrics::of(&records, self.seed)))?;
        Ok(true)
    }

    /// Every snapshot and the final actor the folder holds that has no row yet, measured: the
    /// number of rows added.
    pub fn measure_all(&self, threads: usize) -> Result<usize, RunError> {
        let mut added = 0;
        for &steps in &self.snapshots {
            let file = self.dir.join(layout::snapshot_file(steps));
            if file.is_file() {
                added += usize::from(self.measure(steps, &file, threads)?);
            }
        }
        let last = self.dir.join(ACTOR_FILE);
        if runner::trained(&self.dir) && last.is_file() {
            added += usize::from(self.measure(self.run.train.steps, &last, threads)?);
        }
        Ok(added)
    }

    /// Trains the run (resuming from its checkpoint), measuring each snapshot as it is written,
    /// then the final actor; `false` when it stopped early with a checkpoint (`stop_after`).
    pub fn train(&self, opts: RunOptions) -> Result<bool, RunError> {
        // A table the rows cannot go to is refused before any training.
        self.table()?;
        std::fs::create_dir_all(&self.dir).map_err(runner::io_error(&self.dir))?;
        // A snapshot from before a stop is measured before training goes on.
        self.measure_all(opts.threads)?;
        let failed: Arc<Mutex<Option<RunError>>> = Arc::default();
        let (lane, show, threads) = (self.clone(), opts.progress.clone(), opts.threads);
        let seen = failed.clone();
        let progress: repro_store::progress::Sink = Arc::new(move |e: &Event| {
            show(e);
            if let Event::Snapshot { steps, file, .. } = e {
                if let Err(err) = lane.measure(*steps, Path::new(file), threads) {
                    seen.lock().expect("one writer").get_or_insert(err);
                }
            }
        });
        let opts = RunOptions {
            snapshots: self.snapshots.clone(),
            progress,
            ..opts
        };
        let run = &self.run;
        let done = runner::train_and_evaluate(
            &run.train,
            &self.dir,
            &opts,
            run.eval_episodes,
            run.eval_seed,
        )?;
        if let Some(err) = failed.lock().expect("one writer").take() {
            return Err(err);
        }
        if done.is_some() {
            self.measure_all(opts.threads)?;
        }
        Ok(done.is_some())
    }

    /// Copies the trained run into `runs/` of its profile's store under its name (its
    /// artifacts, without its snapshots), staged and moved into place: the folder made, or
    /// `None` when it is there already. `repro run --adopt` then evaluates and locks it.
    pub fn adopt(&self, profile_dir: &Path) -> Result<Option<PathBuf>, RunError> {
        let dest = profile_dir.join(layout::RUNS_DIR).join(&self.run.name);
        if dest.exists() {
            return Ok(None);
        }
        let missing: Vec<&str> = ARTIFACTS
            .iter()
            .filter(|f| !self.dir.join(f).is_file())
            .copied()
            .collect();
        if !missing.is_empty() {
            return Err(RunError::Io {
                file: self.dir.clone(),
                source: std::io::Error::other(format!(
                    "not trained (no {}): nothing adopted",
                    missing.join(", ")
                )),
            });
        }
        runner::stage_folder(&dest, |stage| {
            for f in ARTIFACTS {
                let from = self.dir.join(f);
                std::fs::copy(&from, stage.join(f)).map_err(runner::io_error(&from))?;
            }
            Ok::<(), RunError>(())
        })?;
        Ok(Some(dest))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapshots_every_so_many_steps_before_the_end() {
        assert_eq!(every(400_000, 40_000).len(), 9);
        assert_eq!(every(100, 40), vec![40, 80]);
        assert_eq!(every(100, 0).len(), 99);
    }
}
