//! Reading the run store: a manifest's runs for one profile, their metrics and curves (polars
//! reads the CSVs), the derived whole-period and scripted metrics, and provenance. Nothing here
//! trains or evaluates; what is not in the store is reported missing.

use std::path::{Path, PathBuf};

use polars::prelude::*;

use crate::stats::{ema, Convergence, EMA_S};
use repro_experiment::manifest::{Manifest, Method, Metric, Row, Scripted};
use repro_experiment::runs::RunSpec;
use repro_learn::eval::Ending;
use repro_learn::eval::Metrics;
use repro_store::layout::{self, Status, EPISODES_FILE, METRICS_FILE, PROVENANCE_FILE, Q_FILE};
use repro_store::lock::Lock;
use repro_store::provenance::Provenance;

#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", file.display())]
pub struct DataError {
    pub file: PathBuf,
    pub message: String,
}

pub(super) fn data_error(file: &Path, message: impl std::fmt::Display) -> DataError {
    DataError {
        file: file.to_path_buf(),
        message: message.to_string(),
    }
}

/// Columns of a CSV file, as f64, in the order asked. The asked columns are read as numbers
/// from the first row on, never as the type polars would infer from the first rows (a trace
/// whose first thrusts are whole numbers is not an integer column; issue 46).
pub fn read_columns(path: &Path, names: &[&str]) -> Result<Vec<Vec<f64>>, DataError> {
    let numbers: Schema = names
        .iter()
        .map(|n| Field::new((*n).into(), DataType::Float64))
        .collect();
    repro_io::check_regular(path).map_err(|e| data_error(path, e))?;
    let asked: Arc<[PlSmallStr]> = names.iter().map(|n| PlSmallStr::from(*n)).collect();
    let df = CsvReadOptions::default()
        .with_has_header(true)
        .with_columns(Some(asked))
        .with_schema_overwrite(Some(Arc::new(numbers)))
        .try_into_reader_with_file_path(Some(path.to_path_buf()))
        .and_then(|r| r.finish())
        .map_err(|e| data_error(path, polars_message(&e)))?;
    names
        .iter()
        .map(|name| {
            let column = df
                .column(name)
                .and_then(|c| c.cast(&DataType::Float64))
                .map_err(|e| data_error(path, format!("column `{name}`: {e}")))?;
            let values = column.f64().map_err(|e| data_error(path, e))?;
            if values.null_count() > 0 {
                return Err(data_error(path, format!("column `{name}`: empty cell")));
            }
            let values: Vec<f64> = values.into_no_null_iter().collect();
            // A non-finite number is no result: refused when read, never drawn or averaged
            // (an `inf` made the figures' axes spin; issue 38).
            if let Some(row) = values.iter().position(|x| !x.is_finite()) {
                return Err(data_error(
                    path,
                    format!(
                        "column `{name}`, data row {}: {} is not a finite number",
                        row + 1,
                        values[row]
                    ),
                ));
            }
            Ok(values)
        })
        .collect()
}

/// What polars says of a CSV it cannot read, without the advice it gives its own API's users
/// (`Consider setting 'truncate_ragged_lines=true'` names an option no user of repro has;
/// issue 47).
pub(super) fn polars_message(e: &PolarsError) -> String {
    let text = e.to_string();
    let said: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("Consider ") && !l.starts_with("You might"))
        .collect();
    let said = said.join(" ");
    match said.contains("found more fields than defined in 'Schema'") {
        true => "a row has more fields than the header names: not a CSV of this table".into(),
        false => said,
    }
}

/// A run's metrics on the item's own `episodes`: a run shared with an item that evaluates more
/// (Table 7's 20,000 episodes for DDPG-3C's tracking runs) is held to the others on the first
/// `episodes` of its outcomes, the episodes every row of the item shares (an episode's outcome
/// depends on its index alone; issue 49: DDPG-3C's rows averaged 20,000 episodes against the
/// others' 10,000).
fn metrics_on(dir: &Path, episodes: u64) -> Result<Metrics, DataError> {
    let metrics: Metrics = read_yaml(&dir.join(METRICS_FILE))?;
    if metrics.episodes <= episodes {
        return Ok(metrics);
    }
    let file = dir.join(layout::OUTCOMES_FILE);
    let records = repro_outcomes::read(&file).map_err(|e| data_error(&file, e))?;
    if (records.len() as u64) < episodes {
        return Err(data_error(
            &file,
            format!(
                "{} episodes; its metrics say {}",
                records.len(),
                metrics.episodes
            ),
        ));
    }
    Ok(Metrics::of(&records[..episodes as usize], metrics.seed))
}

pub(super) fn read_yaml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, DataError> {
    let text = repro_io::read_regular_text(path, repro_io::MAX_INPUT_BYTES)
        .map_err(|e| data_error(path, e))?;
    serde_yaml::from_str(&text).map_err(|e| data_error(path, e))
}

/// A smoothed curve: x in env steps, y smoothed with Eq. 19.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    pub steps: Vec<u64>,
    pub smoothed: Vec<f64>,
}

/// The largest magnitude of a return or a target value a curve may hold: no task's rewards
/// come near it (a few hundred at most a step, over at most 1,000 steps), so a larger number is
/// a corrupt file, not a result (a return of 1e308 made a run "converged"; issue 47).
pub const MAX_CURVE_VALUE: f64 = 1e7;

impl Curve {
    fn read(path: &Path, y: &str) -> Result<Self, DataError> {
        let cols = read_columns(path, &["step", y])?;
        if let Some(row) = cols[1].iter().position(|v| v.abs() > MAX_CURVE_VALUE) {
            return Err(data_error(
                path,
                format!(
                    "column `{y}`, data row {}: {} is no value an episode can give (at most \
                     {MAX_CURVE_VALUE:e} in magnitude)",
                    row + 1,
                    cols[1][row]
                ),
            ));
        }
        Ok(Self {
            steps: cols[0].iter().map(|&s| s as u64).collect(),
            smoothed: ema(&cols[1], EMA_S),
        })
    }

    /// Mean of the smoothed values at steps past the last 10 % of `total`.
    pub fn tail_mean(&self, total: u64) -> Option<f64> {
        let from = total - total / 10;
        let tail: Vec<f64> = self
            .steps
            .iter()
            .zip(&self.smoothed)
            .filter(|(&s, _)| s > from)
            .map(|(_, &y)| y)
            .collect();
        (!tail.is_empty()).then(|| tail.iter().sum::<f64>() / tail.len() as f64)
    }
}

/// SPEC §5's convergence of the run in `dir` (a run's folder: its `spec.yaml` for the budget,
/// its `episodes.csv` for the reward curve), as the report computes it for Tables 3 and 5:
/// the budget in env steps, and the convergence (`None` when no episode ended in the last 10 %
/// of the budget).
pub fn run_convergence(dir: &Path) -> Result<(u64, Option<Convergence>), DataError> {
    // Only its budget is read here (the report reads the store, not the training spec).
    #[derive(serde::Deserialize)]
    struct Budget {
        steps: u64,
    }
    let Budget { steps: budget } = read_yaml(&dir.join(layout::SPEC_FILE))?;
    let reward = Curve::read(&dir.join(EPISODES_FILE), "return")?;
    Ok((
        budget,
        Convergence::of(&reward.steps, &reward.smoothed, budget),
    ))
}

/// One finished training run, read back.
#[derive(Clone, Debug)]
pub struct RunData {
    pub spec: RunSpec,
    pub metrics: Metrics,
    /// Episode returns against env steps (Figures 7a, 8a; Tables 3, 5).
    pub reward: Curve,
    /// Mean target value y per 1,000 updates against env steps (Figures 7b, 8b).
    pub q: Curve,
    pub provenance: Option<Provenance>,
    /// Adopted by `repro run --adopt` (the lock says so): its curves and critics were made
    /// elsewhere and not checked.
    pub adopted: bool,
}

impl RunData {
    pub fn convergence(&self) -> Option<Convergence> {
        Convergence::of(
            &self.reward.steps,
            &self.reward.smoothed,
            self.spec.train.steps,
        )
    }
}

/// What the store holds for one manifest and profile.
#[derive(Clone, Debug)]
pub struct ItemData {
    pub manifest_path: PathBuf,
    pub manifest: Manifest,
    /// Finished runs, in manifest order.
    pub runs: Vec<RunData>,
    /// Runs the manifest needs that are not finished.
    pub missing: Vec<String>,
    /// Whole-period metrics per (method, seed).
    pub methods: Vec<(Method, u64, Metrics)>,
    /// Scripted rows: (controller, metrics).
    pub scripted: Vec<(Scripted, Metrics)>,
    /// How the tracking rows' episodes ended (issue 46), for an item that checks tracking
    /// (Tables 6 and 7): per row, each seed's shares of `Ending::ALL`, read from the outcomes
    /// files (a scripted row: its one evaluation).
    pub endings: Endings,
}

/// The runs of `manifest` under `profile` in the store at `profile_dir`: the manifest's own,
/// and those the store's lock lists for it beyond them (made with `repro run --seeds`), each
/// once, in the manifest's order of tasks, algorithms and seeds.
fn runs_of(
    manifest: &Manifest,
    manifest_path: &Path,
    profile_dir: &Path,
    profile: &str,
    lock: &Lock,
) -> Result<Vec<RunSpec>, Error> {
    let own = manifest.resolve(profile);
    if !manifest.defines(profile) {
        return Ok(own);
    }
    let results = profile_dir.parent().unwrap_or(Path::new(""));
    let Some(listed) = lock
        .manifests
        .get(&layout::manifest_key(manifest_path, results))
    else {
        return Ok(own);
    };
    let mut seeds = repro_experiment::runs::seeds(&own);
    for name in listed.iter().filter(|n| own.iter().all(|r| &r.name != *n)) {
        let spec = profile_dir
            .join(layout::RUNS_DIR)
            .join(name)
            .join(layout::SPEC_FILE);
        // Only its seed is read here: the run's whole spec is the manifest's, checked by name.
        #[derive(serde::Deserialize)]
        struct Seeded {
            seed: u64,
        }
        let run: Seeded = read_yaml(&spec)?;
        seeds.push(run.seed);
    }
    seeds.sort_unstable();
    seeds.dedup();
    let wider = manifest
        .clone()
        .with_seeds(profile, &seeds, manifest_path)?
        .resolve(profile);
    Ok(wider
        .into_iter()
        .filter(|r| own.iter().any(|o| o.name == r.name) || listed.contains(&r.name))
        .collect())
}

impl ItemData {
    /// The item without the runs and whole-period results of `seeds`.
    pub fn without_seeds(&self, seeds: &[u64]) -> Self {
        let mut item = self.clone();
        item.runs.retain(|r| !seeds.contains(&r.spec.train.seed));
        item.methods.retain(|(_, seed, _)| !seeds.contains(seed));
        item.endings.clear();
        item
    }

    /// The manifest's file stem (`table6`): the name of the item's CSVs and figures.
    pub fn stem(&self) -> String {
        self.manifest_path
            .file_stem()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned()
    }

    /// The item of `manifest_path` under `profile` in the store at `profile_dir`, whose lock
    /// (read once by the report) is `lock`.
    pub fn load(
        manifest_path: &Path,
        profile_dir: &Path,
        profile: &str,
        lock: &Lock,
    ) -> Result<Self, Error> {
        let manifest = Manifest::load(manifest_path)?;
        let mut runs = Vec::new();
        let mut missing = Vec::new();
        let specs = runs_of(&manifest, manifest_path, profile_dir, profile, lock)?;
        for spec in &specs {
            let dir = profile_dir
                .join(repro_store::layout::RUNS_DIR)
                .join(&spec.name);
            if Status::of(&dir) != Status::Done {
                missing.push(spec.name.clone());
                continue;
            }
            let provenance = dir.join(PROVENANCE_FILE);
            runs.push(RunData {
                metrics: metrics_on(&dir, spec.eval_episodes)?,
                reward: Curve::read(&dir.join(EPISODES_FILE), "return")?,
                q: Curve::read(&dir.join(Q_FILE), "mean_y")?,
                provenance: provenance
                    .exists()
                    .then(|| read_yaml(&provenance))
                    .transpose()?,
                adopted: lock.runs.get(&spec.name).is_some_and(|r| r.adopted),
                spec: spec.clone(),
            });
        }
        let mut methods = Vec::new();
        if let Some(wp) = &manifest.whole_period {
            let seeds = repro_experiment::runs::seeds(&specs);
            for &method in &wp.methods {
                for &seed in &seeds {
                    let rel = layout::method_metrics_path(
                        &manifest.reproduces.stem(),
                        method.name(),
                        seed,
                    );
                    let file = profile_dir.join(rel);
                    if file.exists() {
                        methods.push((method, seed, read_yaml(&file)?));
                    }
                }
            }
        }
        let mut scripted = Vec::new();
        let mut scripted_outcomes = Vec::new();
        let world = manifest.world_config(profile);
        for row in &manifest.scripted {
            let rel = layout::scripted_metrics_path(
                &manifest.reproduces.stem(),
                row.policy.name(),
                row.world_tag(&world).as_deref(),
            );
            let file = profile_dir.join(&rel);
            if file.exists() {
                scripted.push((row.policy, read_yaml(&file)?));
                scripted_outcomes.push((
                    Row::Scripted(row.policy),
                    profile_dir.join(layout::outcomes_beside(&rel)),
                ));
            }
        }
        let endings = endings_of(&manifest, profile_dir, &runs, &methods, scripted_outcomes)?;
        Ok(Self {
            manifest_path: manifest_path.to_path_buf(),
            manifest,
            runs,
            missing,
            methods,
            scripted,
            endings,
        })
    }
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Manifest(#[from] repro_experiment::manifest::ManifestError),
    #[error(transparent)]
    Data(#[from] DataError),
}

/// Each row's shares of the five endings, one entry a seed.
pub type Endings = Vec<(Row, Vec<[f64; 5]>)>;

/// How each tracking row's episodes end (`Ending::shares`), per seed: its learned runs' (on
/// their item's episode count), its whole-period methods' and its scripted rows' outcomes;
/// nothing for an item that checks no tracking.
fn endings_of(
    manifest: &Manifest,
    profile_dir: &Path,
    runs: &[RunData],
    methods: &[(Method, u64, Metrics)],
    scripted_outcomes: Vec<(Row, PathBuf)>,
) -> Result<Endings, Error> {
    let tracks = manifest
        .checks
        .iter()
        .any(|c| matches!(c.metric, Metric::TrackingSuccess | Metric::StepsToTrack));
    let mut endings: Endings = Vec::new();
    if !tracks {
        return Ok(endings);
    }
    let mut files: Vec<(Row, PathBuf, Option<u64>)> = Vec::new();
    // A whole-period item's rows are its methods; its tracking runs are their parts.
    let learned = runs.iter().filter(|r| {
        r.spec.train.task == repro_sim::env::Task::Tracking && manifest.whole_period.is_none()
    });
    for r in learned {
        let dir = profile_dir
            .join(repro_store::layout::RUNS_DIR)
            .join(&r.spec.name);
        files.push((
            Row::Algorithm(r.spec.train.algorithm),
            dir.join(layout::OUTCOMES_FILE),
            Some(r.spec.eval_episodes),
        ));
    }
    for (method, seed, _) in methods {
        let rel = layout::method_metrics_path(&manifest.reproduces.stem(), method.name(), *seed);
        files.push((
            Row::Method(*method),
            profile_dir.join(layout::outcomes_beside(&rel)),
            None,
        ));
    }
    files.extend(scripted_outcomes.into_iter().map(|(r, f)| (r, f, None)));
    for (row, file, first) in files {
        let records = repro_outcomes::read(&file).map_err(|e| data_error(&file, e))?;
        let n = first.map_or(records.len(), |n| (n as usize).min(records.len()));
        let shares = Ending::shares(&records[..n]);
        match endings.iter_mut().find(|(r, _)| *r == row) {
            Some((_, seeds)) => seeds.push(shares),
            None => endings.push((row, vec![shares])),
        }
    }
    Ok(endings)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 49: a run evaluated on more episodes than its item asks (DDPG-3C's 20,000, shared
    /// with Table 7) is held to the item's first episodes, from its outcomes, as a run
    /// evaluated on that count would be; one evaluated on as many is read as it is.
    #[test]
    fn a_run_is_held_to_the_episodes_its_item_shares() {
        let dir = repro_io::TempDir::new();
        let records: Vec<repro_learn::eval::EpisodeRecord> = (0..30)
            .map(|i| repro_learn::eval::EpisodeRecord {
                episode: i,
                steps: 10 + i as u32,
                episode_return: f64::from(i as u32) * 1.5,
                collided: i % 4 == 0,
                coverage: 0.1,
                tracking_success: i % 3 == 0,
                steps_to_find: Some(3),
                steps_to_track: None,
                final_distance: 12.5,
            })
            .collect();
        repro_outcomes::write(&dir.path().join(layout::OUTCOMES_FILE), &records).unwrap();
        let all = Metrics::of(&records, 0);
        repro_io::write_yaml(&dir.path().join(METRICS_FILE), &all).unwrap();
        assert_eq!(metrics_on(dir.path(), 30).unwrap(), all);
        assert_eq!(metrics_on(dir.path(), 40).unwrap(), all);
        let first = metrics_on(dir.path(), 20).unwrap();
        assert_eq!(first, Metrics::of(&records[..20], 0));
        assert_eq!((first.episodes, first.collisions.count), (20, 5));
    }

    /// Issue 38: an `inf` laundered into a curve is refused when read, by file, column and row
    /// (it made the figures' axes spin until killed).
    #[test]
    fn a_non_finite_number_in_a_curve_is_refused_by_row() {
        let dir = repro_io::TempDir::new();
        let q = dir.path().join("q.csv");
        std::fs::write(&q, "step,mean_y\n1000,1.5\n2000,inf\n").unwrap();
        let e = read_columns(&q, &["step", "mean_y"]).unwrap_err();
        assert_eq!(e.file, q);
        assert_eq!(
            e.message,
            "column `mean_y`, data row 2: inf is not a finite number"
        );
        std::fs::write(&q, "step,mean_y\n1000,1.5\n").unwrap();
        assert_eq!(read_columns(&q, &["mean_y"]).unwrap(), vec![vec![1.5]]);
    }

    /// Issue 46: a column whose first few hundred rows are whole numbers is still a column of
    /// numbers (polars inferred an integer column from the first rows and then refused
    /// −338.37…, so `rollout --png` failed on episode 28 of the reference's DDPG-3C seed 0).
    #[test]
    fn a_column_of_whole_numbers_first_reads_its_fractions() {
        let dir = repro_io::TempDir::new();
        let trace = dir.path().join("trace.csv");
        let mut text = String::from("step,force_x,force_y\n");
        for i in 0..300 {
            text.push_str(&format!("{i},400,0\n"));
        }
        text.push_str("300,-338.375,-1.5\n");
        std::fs::write(&trace, text).unwrap();
        let cols = read_columns(&trace, &["step", "force_x"]).unwrap();
        assert_eq!(cols[1].len(), 301);
        assert_eq!(cols[1][300], -338.375);
        // A column not asked for is not read, whatever it holds.
        assert_eq!(read_columns(&trace, &["step"]).unwrap()[0].len(), 301);
    }
}
