//! The cells of the report: ours for a row and a metric (pooled over seeds with an interval),
//! against the paper's value and the bands, and the paper's claims decided on them.

use crate::eval::{Metrics, Rate};
use crate::experiment::manifest::{Manifest, Metric, Row as RowName};
use crate::stats::{bootstrap_mean, Estimate};

use super::data::{ItemData, RunData};

/// How the interval of a value was made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interval {
    /// Wilson score interval of the rate over all episodes of all seeds.
    Wilson,
    /// Percentile bootstrap of the mean over this many seeds (none when 1).
    Bootstrap(usize),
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
            if c.converged {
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

/// The mean over seeds of `per_seed` with its bootstrap interval (NaN where no seed has a
/// value: what it averages never happened).
fn over_seeds(per_seed: Vec<(Option<u64>, f64)>, counts: Option<(u64, u64)>, stream: u64) -> Value {
    let xs: Vec<f64> = per_seed.iter().map(|(_, x)| *x).collect();
    let estimate = if xs.is_empty() {
        Estimate {
            mean: f64::NAN,
            low: f64::NAN,
            high: f64::NAN,
        }
    } else {
        bootstrap_mean(&xs, stream)
    };
    Value {
        estimate,
        interval: Interval::Bootstrap(xs.len()),
        counts,
        per_seed,
        not_converged: None,
    }
}

/// Pools the samples of a row: rates over all episodes (Wilson), scalars over seeds
/// (bootstrap, drawn from `stream`).
fn pool(samples: Vec<(Option<u64>, Sample)>, stream: u64) -> Option<Value> {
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
            ..over_seeds(per_seed, None, stream)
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
        return Some(over_seeds(per_seed, counts, stream));
    }
    let rates: Vec<&Rate> = samples
        .iter()
        .filter_map(|(_, s)| match s {
            Sample::Rate(r) => Some(r),
            _ => None,
        })
        .collect();
    if rates.len() == samples.len() {
        let count = rates.iter().map(|r| r.count).sum();
        let of = rates.iter().map(|r| r.of).sum();
        let w = Rate::wilson(count, of);
        return Some(Value {
            estimate: Estimate {
                mean: w.rate,
                low: w.low,
                high: w.high,
            },
            interval: Interval::Wilson,
            counts: Some((count, of)),
            per_seed,
            not_converged: None,
        });
    }
    let xs: Vec<f64> = per_seed.iter().map(|(_, x)| *x).collect();
    Some(Value {
        estimate: bootstrap_mean(&xs, stream),
        interval: Interval::Bootstrap(xs.len()),
        counts: None,
        per_seed,
        not_converged: None,
    })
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

    /// Against the paper's band: does the reproduction agree with the paper here?
    pub fn agreement(&self) -> Verdict {
        Verdict::of(self.paper_band, self.ours.as_ref())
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

/// A qualitative claim, decided.
#[derive(Clone, Debug, PartialEq)]
pub struct ClaimResult {
    pub item: usize,
    pub says: String,
    pub metric: Metric,
    /// The rows from the largest claimed to the smallest, with ours.
    pub order: Vec<(RowName, Option<Value>)>,
}

/// How a claim fares on our runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClaimVerdict {
    /// The means are in the claimed order and neighbouring intervals do not overlap.
    Reproduced,
    /// The means are in the claimed order, but neighbouring intervals overlap.
    OrderOnly,
    NotReproduced,
    /// A row has no result: its runs are missing.
    NotMeasured,
    /// A row's metric is undefined: what it averages never happened (a mean over no episodes).
    Undefined,
    /// A row's convergence step was not reached within the budget by some seed.
    NotConverged,
}

impl ClaimResult {
    pub fn verdict(&self) -> ClaimVerdict {
        let values: Option<Vec<&Value>> = self.order.iter().map(|(_, v)| v.as_ref()).collect();
        let Some(values) = values else {
            return ClaimVerdict::NotMeasured;
        };
        if values.iter().any(|v| v.not_converged.is_some()) {
            return ClaimVerdict::NotConverged;
        }
        if values.iter().any(|v| v.estimate.mean.is_nan()) {
            return ClaimVerdict::Undefined;
        }
        let pairs: Vec<(&Value, &Value)> = values.windows(2).map(|w| (w[0], w[1])).collect();
        if !pairs.iter().all(|(a, b)| a.estimate.mean > b.estimate.mean) {
            return ClaimVerdict::NotReproduced;
        }
        if pairs.iter().all(|(a, b)| a.estimate.low > b.estimate.high) {
            ClaimVerdict::Reproduced
        } else {
            ClaimVerdict::OrderOnly
        }
    }
}

/// A bootstrap stream per (item, row, metric), stable under adding other items.
fn stream_of(item: &str, row: &str, metric: Metric) -> u64 {
    use sha2::{Digest, Sha256};
    let h = Sha256::digest(format!("{item}\0{row}\0{}", metric.name()).as_bytes());
    u64::from_le_bytes(h[..8].try_into().expect("8 bytes"))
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
    pool(
        samples,
        stream_of(&item.manifest.reproduces.paper, row.name(), metric),
    )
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

pub(super) fn table(index: usize, item: &ItemData, profile: &str) -> Table {
    let m = &item.manifest;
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
mod tests {
    use super::*;

    fn value(mean: f64, low: f64, high: f64) -> Value {
        Value {
            estimate: Estimate { mean, low, high },
            interval: Interval::Bootstrap(3),
            counts: None,
            per_seed: vec![],
            not_converged: None,
        }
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

    #[test]
    fn claims_by_means_and_intervals() {
        let claim = |values: Vec<Option<Value>>| ClaimResult {
            item: 0,
            says: String::new(),
            metric: Metric::FinalQ,
            order: values
                .into_iter()
                .map(|v| (RowName::Algorithm(crate::learn::agent::Algorithm::Ddpg), v))
                .collect(),
        };
        let apart = claim(vec![Some(value(3.0, 2.5, 3.5)), Some(value(1.0, 0.5, 1.5))]);
        assert_eq!(apart.verdict(), ClaimVerdict::Reproduced);
        let overlap = claim(vec![Some(value(3.0, 0.9, 3.5)), Some(value(1.0, 0.5, 1.5))]);
        assert_eq!(overlap.verdict(), ClaimVerdict::OrderOnly);
        let wrong = claim(vec![Some(value(1.0, 0.5, 1.5)), Some(value(3.0, 2.5, 3.5))]);
        assert_eq!(wrong.verdict(), ClaimVerdict::NotReproduced);
        let tie = claim(vec![Some(value(1.0, 1.0, 1.0)), Some(value(1.0, 1.0, 1.0))]);
        assert_eq!(tie.verdict(), ClaimVerdict::NotReproduced);
        let missing = claim(vec![Some(value(1.0, 0.5, 1.5)), None]);
        assert_eq!(missing.verdict(), ClaimVerdict::NotMeasured);
        let never = claim(vec![
            Some(value(f64::NAN, 0.0, 0.0)),
            Some(value(1.0, 0.5, 1.5)),
        ]);
        assert_eq!(never.verdict(), ClaimVerdict::Undefined);
    }

    #[test]
    fn rates_pool_episodes_and_steps_keep_their_counts() {
        let pooled = pool(
            vec![
                (Some(0), Sample::Rate(Rate::wilson(10, 100))),
                (Some(1), Sample::Rate(Rate::wilson(30, 100))),
            ],
            0,
        )
        .unwrap();
        assert_eq!(pooled.counts, Some((40, 200)));
        assert_eq!(pooled.estimate.mean, 0.2);
        assert_eq!(pooled.estimate.low, Rate::wilson(40, 200).low);
        assert_eq!(pooled.per_seed, vec![(Some(0), 0.1), (Some(1), 0.3)]);
        let steps = pool(
            vec![
                (Some(0), Sample::Steps(Some(100.0), Rate::wilson(5, 50))),
                (Some(1), Sample::Steps(None, Rate::wilson(0, 50))),
            ],
            0,
        )
        .unwrap();
        assert_eq!((steps.estimate.mean, steps.counts), (100.0, Some((5, 100))));
        assert_eq!(steps.interval, Interval::Bootstrap(1));
    }
}
