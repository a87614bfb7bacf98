//! The cells of the report: ours for a row and a metric (one value per training seed, with a
//! seed-level interval), against the paper's value and the bands (issue 33: the training run is
//! the sample). The claims decided on them are `claims`.

use crate::stats::seeds;
use crate::stats::Estimate;
use repro_experiment::manifest::{Manifest, Metric, Row as RowName};
use repro_learn::eval::{Metrics, Rate};

use super::data::{ItemData, RunData};

/// How the interval of a value was made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interval {
    /// Wilson score interval over the episodes of a scripted row (no training seed: its only
    /// spread is the episodes').
    Wilson,
    /// Student's t over this many training seeds' values (none when 1), clipped to [0, 1] for a
    /// rate.
    Seeds(usize),
}

impl Interval {
    /// Whether there is an interval to show: not for one seed.
    pub fn shown(self) -> bool {
        !matches!(self, Interval::Seeds(n) if n < 2)
    }
}

/// One number of ours.
#[derive(Clone, Debug, PartialEq)]
pub struct Value {
    pub estimate: Estimate,
    pub interval: Interval,
    /// For rates: (count, episodes) summed over seeds.
    pub counts: Option<(u64, u64)>,
    /// The value per training seed (`None` for a scripted row, which has no seed).
    pub per_seed: Vec<(Option<u64>, f64)>,
    /// A convergence step some seeds never reached: how many of the seeds did not converge
    /// within the budget (SPEC §5, `stats::Convergence::converged`), and the budget. The value
    /// is then no number to check or order: the estimate is over the seeds that converged.
    pub not_converged: Option<(usize, u64)>,
}

impl Value {
    /// The per-seed values alone.
    pub fn seed_values(&self) -> Vec<f64> {
        self.per_seed.iter().map(|(_, x)| *x).collect()
    }
}

/// A row's figure for one metric on one source (a run, a method's seed, a scripted row).
enum Sample {
    Rate(Rate),
    Scalar(f64),
    /// A mean number of steps over the episodes where the event happened (`None`: in none),
    /// and how often it happened.
    Steps(Option<f64>, Rate),
    /// A convergence step the run did not reach within its budget (env steps).
    NotConverged(u64),
}

/// What one source gives for `metric`. `run` is there for the learned rows, whose curves give
/// the convergence and Q metrics.
fn sample(metric: Metric, m: &Metrics, run: Option<&RunData>) -> Option<Sample> {
    Some(match metric {
        Metric::CollisionRate => Sample::Rate(m.collisions),
        Metric::TrackingSuccess => Sample::Rate(m.tracking_success),
        Metric::ReachedSafely => Sample::Rate(m.reached_safely),
        Metric::Coverage => Sample::Scalar(m.coverage),
        Metric::StepsToFind => Sample::Steps(m.mean_steps_to_find, m.found),
        Metric::StepsToTrack => Sample::Steps(m.mean_steps_to_track, m.reached_safely),
        Metric::ConvergenceReward => Sample::Scalar(run?.convergence()?.reward),
        Metric::ConvergenceStep => {
            let (run, c) = (run?, run?.convergence()?);
            if c.converged() {
                Sample::Scalar(c.step as f64)
            } else {
                Sample::NotConverged(run.spec.train.steps)
            }
        }
        Metric::FinalQ => {
            let run = run?;
            Sample::Scalar(run.q.tail_mean(run.spec.train.steps)?)
        }
    })
}

/// A rate metric's value in `m` (`None` for a metric that is not one of its rates).
pub(super) fn rate(metric: Metric, m: &Metrics) -> Option<f64> {
    match sample(metric, m, None)? {
        Sample::Rate(r) => Some(r.rate),
        _ => None,
    }
}

/// The mean over seeds of `per_seed` with its t-interval over seeds, clipped to [0, 1] for a
/// rate (NaN where no seed has a value: what it averages never happened).
fn over_seeds(per_seed: Vec<(Option<u64>, f64)>, counts: Option<(u64, u64)>, rate: bool) -> Value {
    let xs: Vec<f64> = per_seed.iter().map(|(_, x)| *x).collect();
    let estimate = if xs.is_empty() {
        Estimate {
            mean: f64::NAN,
            low: f64::NAN,
            high: f64::NAN,
        }
    } else {
        seeds::t_interval(&xs, rate.then_some([0.0, 1.0]))
    };
    Value {
        estimate,
        interval: Interval::Seeds(xs.len()),
        counts,
        per_seed,
        not_converged: None,
    }
}

/// Pools the samples of a row over its training seeds: every figure's interval is over the
/// seeds' values (a rate's too: seeds differ far more than episodes do). A scripted row, which
/// has no seed, keeps the Wilson interval of its episodes.
fn pool(samples: Vec<(Option<u64>, Sample)>, metric: Metric) -> Option<Value> {
    if samples.is_empty() {
        return None;
    }
    let budgets: Vec<u64> = samples
        .iter()
        .filter_map(|(_, s)| match s {
            Sample::NotConverged(budget) => Some(*budget),
            _ => None,
        })
        .collect();
    if let Some(&budget) = budgets.iter().max() {
        let per_seed: Vec<(Option<u64>, f64)> = samples
            .iter()
            .filter_map(|(seed, s)| match s {
                Sample::Scalar(x) => Some((*seed, *x)),
                _ => None,
            })
            .collect();
        return Some(Value {
            not_converged: Some((budgets.len(), budget)),
            ..over_seeds(per_seed, None, false)
        });
    }
    let per_seed: Vec<(Option<u64>, f64)> = samples
        .iter()
        .filter_map(|(seed, s)| match s {
            Sample::Rate(r) => Some((*seed, r.rate)),
            Sample::Scalar(x) | Sample::Steps(Some(x), _) => Some((*seed, *x)),
            Sample::Steps(None, _) | Sample::NotConverged(_) => None,
        })
        .collect();
    let happened: Vec<&Rate> = samples
        .iter()
        .filter_map(|(_, s)| match s {
            Sample::Steps(_, r) => Some(r),
            _ => None,
        })
        .collect();
    if !happened.is_empty() {
        // Steps to find or track: the mean over the seeds where it happened at all, with how
        // often it happened over all episodes.
        let counts = Some((
            happened.iter().map(|r| r.count).sum(),
            happened.iter().map(|r| r.of).sum(),
        ));
        return Some(over_seeds(per_seed, counts, false));
    }
    let rates: Vec<&Rate> = samples
        .iter()
        .filter_map(|(_, s)| match s {
            Sample::Rate(r) => Some(r),
            _ => None,
        })
        .collect();
    let rate = rates.len() == samples.len();
    let counts = rate.then(|| {
        (
            rates.iter().map(|r| r.count).sum(),
            rates.iter().map(|r| r.of).sum(),
        )
    });
    let scripted = samples.iter().all(|(seed, _)| seed.is_none());
    if let (true, Some((count, of))) = (scripted, counts) {
        let w = Rate::wilson(count, of);
        return Some(Value {
            estimate: Estimate {
                mean: w.rate,
                low: w.low,
                high: w.high,
            },
            interval: Interval::Wilson,
            counts,
            per_seed,
            not_converged: None,
        });
    }
    Some(over_seeds(per_seed, counts, metric.is_rate()))
}

/// A row of a table: a learned algorithm, a whole-period method, or a scripted controller.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Which row; a scripted one is a yardstick, never one of the paper's rows.
    pub row: RowName,
    pub cells: Vec<Cell>,
}

/// One cell: the paper's value, ours, and the bands.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    pub metric: Metric,
    pub paper: Option<f64>,
    pub ours: Option<Value>,
    /// The band of the report's profile: the gate.
    pub band: Option<[f64; 2]>,
    /// The band of the paper profile: whether ours agrees with the paper.
    pub paper_band: Option<[f64; 2]>,
    /// Why the paper's value cannot agree with ours by design (another reward scale): the
    /// cell is then left out of the agreement count, named.
    pub incomparable: Option<&'static str>,
}

/// Where a value lies against a band.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Within,
    Outside,
    /// The band exists but there is no value: the runs are missing.
    Missing,
    /// No band for this cell.
    Unchecked,
    /// A convergence step some seed did not reach within its budget: no number to hold
    /// against a band (`repro check` lists it apart, never as within or outside).
    NotConverged,
}

impl Verdict {
    pub fn of(band: Option<[f64; 2]>, ours: Option<&Value>) -> Self {
        match (band, ours) {
            (None, _) => Verdict::Unchecked,
            (Some(_), Some(v)) if v.not_converged.is_some() => Verdict::NotConverged,
            (Some(_), None) => Verdict::Missing,
            (Some([lo, hi]), Some(v)) if (lo..=hi).contains(&v.estimate.mean) => Verdict::Within,
            (Some(_), Some(_)) => Verdict::Outside,
        }
    }

    pub fn word(self) -> &'static str {
        match self {
            Verdict::Within => "within",
            Verdict::Outside => "outside",
            Verdict::Missing => "missing",
            Verdict::Unchecked => "unchecked",
            Verdict::NotConverged => "not converged",
        }
    }
}

impl Cell {
    /// Against the profile's band (what `repro check` gates on).
    pub fn verdict(&self) -> Verdict {
        Verdict::of(self.band, self.ours.as_ref())
    }

    /// Does the reproduction agree with the paper here: is the paper's value inside the 95 %
    /// prediction interval of one new run of ours (issue 49)? The paper states no seed count,
    /// so its value is most likely one run: held against where one run of ours falls, not
    /// against where our mean lies (the mean's interval narrows with seeds; one run's does
    /// not). One seed has no spread, so no agreement to state (`Unchecked`); a cell on another
    /// reward scale by design cannot agree (`Unchecked`, and `incomparable` says why).
    pub fn agreement(&self) -> Verdict {
        let Some(paper) = self.paper else {
            return Verdict::Unchecked;
        };
        if self.incomparable.is_some() {
            return Verdict::Unchecked;
        }
        match (&self.ours, self.one_run()) {
            (None, _) => Verdict::Missing,
            (Some(v), _) if v.not_converged.is_some() => Verdict::NotConverged,
            (Some(_), None) => Verdict::Unchecked,
            (Some(_), Some(p)) if (p.low..=p.high).contains(&paper) => Verdict::Within,
            (Some(_), Some(_)) => Verdict::Outside,
        }
    }

    /// The 95 % prediction interval of one new run of ours (`None` without two seeds).
    pub fn one_run(&self) -> Option<Estimate> {
        let v = self.ours.as_ref()?;
        let xs = v.seed_values();
        (matches!(v.interval, Interval::Seeds(n) if n >= 2) && xs.len() >= 2)
            .then(|| seeds::prediction_interval(&xs, self.metric.is_rate().then_some([0.0, 1.0])))
    }
}

/// A paper table, reproduced.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Index into `Report::items`.
    pub item: usize,
    /// The metrics of the columns.
    pub columns: Vec<Metric>,
    pub rows: Vec<Row>,
}

/// The learned runs of an algorithm row: those of the first task that lists it (none for
/// another row).
fn runs_of(item: &ItemData, row: RowName) -> Vec<&RunData> {
    let RowName::Algorithm(algorithm) = row else {
        return Vec::new();
    };
    let task = item
        .manifest
        .needs
        .iter()
        .find(|n| n.algorithms.contains(&algorithm))
        .map(|n| n.task);
    item.runs
        .iter()
        .filter(|r| Some(r.spec.train.task) == task && r.spec.train.algorithm == algorithm)
        .collect()
}

/// Ours for `row` and `metric` in `item`.
pub(super) fn value(item: &ItemData, row: RowName, metric: Metric) -> Option<Value> {
    let samples: Vec<(Option<u64>, Sample)> = match row {
        RowName::Scripted(policy) => item
            .scripted
            .iter()
            .filter(|(p, _)| *p == policy)
            .filter_map(|(_, m)| Some((None, sample(metric, m, None)?)))
            .collect(),
        RowName::Method(method) => item
            .methods
            .iter()
            .filter(|(m, _, _)| *m == method)
            .filter_map(|(_, seed, m)| Some((Some(*seed), sample(metric, m, None)?)))
            .collect(),
        RowName::Algorithm(_) => runs_of(item, row)
            .into_iter()
            .filter_map(|r| {
                Some((
                    Some(r.spec.train.seed),
                    sample(metric, &r.metrics, Some(r))?,
                ))
            })
            .collect(),
    };
    pool(samples, metric)
}

/// The rows of a table: its whole-period methods, or else its algorithms; then its scripted
/// controllers.
fn row_names(m: &Manifest) -> Vec<RowName> {
    let mut rows: Vec<RowName> = match &m.whole_period {
        Some(wp) => wp.methods.iter().map(|&x| RowName::Method(x)).collect(),
        None => m
            .needs
            .iter()
            .flat_map(|n| n.algorithms.iter().map(|&a| RowName::Algorithm(a)))
            .collect(),
    };
    rows.sort_by_key(|r| RowName::CHECKED.iter().position(|x| x == r));
    rows.dedup();
    rows.extend(m.scripted.iter().map(|s| RowName::Scripted(s.policy)));
    rows
}

/// Why `metric` of manifest `m` under `profile` cannot be held to the paper's value, if it
/// cannot: the paper's returns are in its reward's units, and a world whose r_pro reads d in
/// another unit pays other returns for the same flight, so the convergence rewards of the tasks
/// that earn r_pro cannot agree by design (nor their differences).
pub(super) fn incomparable(
    m: &repro_experiment::manifest::Manifest,
    profile: &str,
    metric: Metric,
) -> Option<&'static str> {
    let world = m.world_config(profile);
    let earns_r_pro = m.needs.iter().any(|n| {
        matches!(
            n.task,
            repro_sim::env::Task::Tracking | repro_sim::env::Task::SingleStage
        )
    });
    (metric == Metric::ConvergenceReward && earns_r_pro && world.proximity_unit != 1.0).then_some(
        "another reward scale by design (r_pro with d in the profile's unit, not metres)",
    )
}

pub(super) fn table(index: usize, item: &ItemData, profile: &str) -> Table {
    let m = &item.manifest;
    let incomparable = |metric: Metric| incomparable(m, profile, metric);
    let mut columns: Vec<Metric> = Vec::new();
    for c in &m.checks {
        if !columns.contains(&c.metric) {
            columns.push(c.metric);
        }
    }
    let rows = row_names(m)
        .into_iter()
        .map(|row| {
            let cells = columns
                .iter()
                .map(|metric| {
                    let check = m
                        .checks
                        .iter()
                        .find(|c| c.row == row && c.metric == *metric);
                    Cell {
                        metric: *metric,
                        paper: check.map(|c| c.paper),
                        ours: value(item, row, *metric),
                        band: check.and_then(|c| c.bands.get(profile).copied()),
                        paper_band: check.and_then(|c| c.bands.get("paper").copied()),
                        incomparable: check.and_then(|_| incomparable(*metric)),
                    }
                })
                .collect();
            Row { row, cells }
        })
        .collect();
    Table {
        item: index,
        columns,
        rows,
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// A value of three seeds with this mean and interval (no per-seed values).
    pub(crate) fn value(mean: f64, low: f64, high: f64) -> Value {
        Value {
            estimate: Estimate { mean, low, high },
            interval: Interval::Seeds(3),
            counts: None,
            per_seed: vec![],
            not_converged: None,
        }
    }

    /// A rate's value over one seed per entry of `xs` (seeds 0, 1, …).
    pub(crate) fn seeded(xs: &[f64]) -> Value {
        over_seeds(
            xs.iter()
                .enumerate()
                .map(|(s, &x)| (Some(s as u64), x))
                .collect(),
            None,
            true,
        )
    }

    #[test]
    fn verdicts_against_a_band() {
        let v = value(0.5, 0.4, 0.6);
        for (band, ours, want) in [
            (Some([0.4, 0.5]), Some(&v), Verdict::Within),
            (Some([0.51, 0.9]), Some(&v), Verdict::Outside),
            (Some([0.0, 1.0]), None, Verdict::Missing),
            (None, Some(&v), Verdict::Unchecked),
            (
                Some([0.0, 1.0]),
                Some(&value(f64::NAN, 0.0, 0.0)),
                Verdict::Outside,
            ),
        ] {
            assert_eq!(Verdict::of(band, ours), want, "{band:?}");
        }
    }

    /// Agreement with the paper is its value inside the prediction interval of one run of
    /// ours (issue 49), not inside our mean's interval nor our mean in a band; one seed has no
    /// spread and states none; a cell on another scale by design states none.
    #[test]
    fn agreement_is_the_paper_inside_one_runs_interval() {
        let cell = |paper: f64, ours: Value| Cell {
            metric: Metric::CollisionRate,
            paper: Some(paper),
            ours: Some(ours),
            band: None,
            paper_band: Some([paper - 0.02, paper + 0.02]),
            incomparable: None,
        };
        // Ten seeds at 3-5 %: mean 4.0 %, s 0.816 points; our mean's interval [3.42, 4.58] %,
        // one run's [2.06, 5.94] % (scipy: 0.04 ± 2.2622·0.008165·√1.1).
        let xs = [0.03, 0.04, 0.05, 0.04, 0.03, 0.05, 0.04, 0.03, 0.05, 0.04];
        let ten = over_seeds(xs.iter().map(|&x| (Some(0), x)).collect(), None, true);
        assert!(
            (ten.estimate.low - 0.034_159).abs() < 1e-5,
            "{:?}",
            ten.estimate
        );
        let one_run = cell(0.025, ten.clone()).one_run().unwrap();
        assert!((one_run.low - 0.020_627).abs() < 1e-5, "{one_run:?}");
        assert_eq!(cell(0.025, ten.clone()).agreement(), Verdict::Within);
        assert_eq!(cell(0.019, ten.clone()).agreement(), Verdict::Outside);
        let one = over_seeds(vec![(Some(0), 0.019)], None, true);
        assert_eq!(cell(0.019, one).agreement(), Verdict::Unchecked);
        let other_scale = Cell {
            incomparable: Some("another scale"),
            ..cell(0.04, ten)
        };
        assert_eq!(other_scale.agreement(), Verdict::Unchecked);
    }

    /// Rates are intervals over the seeds' rates (issue 33's Table 6 DDPG-3C strict success:
    /// scipy's t-interval [46.19 %, 99.21 %], not the pooled Wilson [72.33 %, 73.05 %]); a
    /// scripted row, with no seed, keeps Wilson over its episodes.
    #[test]
    fn rates_are_intervals_over_seeds_and_scripted_rows_over_episodes() {
        let pooled = pool(
            vec![
                (Some(0), Sample::Rate(Rate::wilson(6330, 10_000))),
                (Some(1), Sample::Rate(Rate::wilson(8430, 10_000))),
                (Some(2), Sample::Rate(Rate::wilson(7050, 10_000))),
            ],
            Metric::TrackingSuccess,
        )
        .unwrap();
        assert_eq!(pooled.counts, Some((21_810, 30_000)));
        assert_eq!(pooled.interval, Interval::Seeds(3));
        assert!((pooled.estimate.mean - 0.727).abs() < 1e-12);
        assert!((pooled.estimate.low - 0.4619063).abs() < 1e-6, "{pooled:?}");
        assert!(
            (pooled.estimate.high - 0.9920937).abs() < 1e-6,
            "{pooled:?}"
        );
        let scripted = pool(
            vec![(None, Sample::Rate(Rate::wilson(189, 10_000)))],
            Metric::CollisionRate,
        )
        .unwrap();
        assert_eq!(scripted.interval, Interval::Wilson);
        assert_eq!(scripted.estimate.low, Rate::wilson(189, 10_000).low);
        let steps = pool(
            vec![
                (Some(0), Sample::Steps(Some(100.0), Rate::wilson(5, 50))),
                (Some(1), Sample::Steps(None, Rate::wilson(0, 50))),
            ],
            Metric::StepsToFind,
        )
        .unwrap();
        assert_eq!((steps.estimate.mean, steps.counts), (100.0, Some((5, 100))));
        assert_eq!(steps.interval, Interval::Seeds(1));
    }
}
