//! The cells of the report: ours for a row and a metric (one value per training seed, with a
//! seed-level interval), against the paper's value and the bands, and the paper's claims decided
//! pair by pair by seed-level tests (issue 33: the training run is the sample).

use crate::eval::{Metrics, Rate};
use crate::experiment::manifest::{Manifest, Metric, Row as RowName};
use crate::stats::seeds::{self, TTest, TestKind, ALPHA};
use crate::stats::Estimate;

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

    /// Does the reproduction agree with the paper here: is the paper's value inside our
    /// seed-level 95 % interval? Not our mean alone against a band: with few seeds the mean
    /// is far from sure. One seed has no interval, so no agreement to state (`Unchecked`).
    pub fn agreement(&self) -> Verdict {
        let Some(paper) = self.paper else {
            return Verdict::Unchecked;
        };
        match &self.ours {
            None => Verdict::Missing,
            Some(v) if v.not_converged.is_some() => Verdict::NotConverged,
            Some(v) if !v.interval.shown() => Verdict::Unchecked,
            Some(v) if (v.estimate.low..=v.estimate.high).contains(&paper) => Verdict::Within,
            Some(_) => Verdict::Outside,
        }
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

/// A qualitative claim, decided pair by pair.
#[derive(Clone, Debug, PartialEq)]
pub struct ClaimResult {
    pub item: usize,
    pub says: String,
    pub metric: Metric,
    /// The rows from the largest claimed to the smallest, with ours and the paper's value.
    pub order: Vec<(RowName, Option<Value>, Option<f64>)>,
    /// Each neighbouring pair of `order`, decided; empty where a row has no number to test
    /// (`verdict` says why).
    pub pairs: Vec<Pair>,
}

/// One answer of a seed-level test on a claimed "higher > lower".
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Answer {
    /// The claimed order, significant at α after Holm's adjustment over the claim's pairs.
    Reproduced,
    /// The reverse order, significant.
    Contradicted,
    /// Neither: the seeds cannot tell.
    Undecided,
}

impl Answer {
    pub fn word(self) -> &'static str {
        match self {
            Answer::Reproduced => "reproduced",
            Answer::Contradicted => "contradicted",
            Answer::Undecided => "undecided",
        }
    }
}

/// A claimed "higher > lower", decided on the rows' per-seed values.
#[derive(Clone, Debug, PartialEq)]
pub struct Pair {
    pub higher: RowName,
    pub lower: RowName,
    /// The test (`None`: a row has fewer than two seeds).
    pub test: Option<TTest>,
    /// The test's p-value after Holm's adjustment over the claim's pairs.
    pub p_holm: Option<f64>,
    pub answer: Answer,
    /// rliable's probability of improvement P(higher > lower) over runs, with its 95 %
    /// stratified-bootstrap interval.
    pub improvement: Estimate,
    /// Seeds per arm that would decide the observed difference at α with power 0.8, and the
    /// paper's difference (with our seeds' spread); `None` where there is no difference or no
    /// spread to size it from.
    pub seeds_observed: Option<u64>,
    pub seeds_paper: Option<u64>,
}

/// How a claim fares on our runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClaimVerdict {
    /// Every pair reproduced.
    Reproduced,
    /// Some pair contradicted (significantly reversed).
    Contradicted,
    /// No pair contradicted, some undecided.
    Undecided,
    /// A row has no result: its runs are missing.
    NotMeasured,
    /// A row's metric is undefined: what it averages never happened (a mean over no episodes).
    Undefined,
    /// A row's convergence step was not reached within the budget by some seed.
    NotConverged,
}

impl ClaimVerdict {
    /// Whether the claim was tested at all (every row has a number).
    pub fn tested(self) -> bool {
        matches!(
            self,
            ClaimVerdict::Reproduced | ClaimVerdict::Contradicted | ClaimVerdict::Undecided
        )
    }
}

/// The test of a pair: paired by seed where both rows are whole-period methods evaluated on the
/// same seeds (the same search, tracking and single-stage seed, the same episodes), Welch's
/// otherwise (different algorithms' runs are independent).
fn test_pair(a: &Value, b: &Value, both_methods: bool) -> Option<TTest> {
    let seeds = |v: &Value| v.per_seed.iter().map(|(s, _)| *s).collect::<Vec<_>>();
    if both_methods && seeds(a) == seeds(b) {
        return seeds::paired(&a.seed_values(), &b.seed_values());
    }
    seeds::welch(&a.seed_values(), &b.seed_values())
}

/// What sizes the seeds a pair needs: our difference of means, the s.d. it is measured against
/// (the arms' pooled s.d.; the per-seed differences' where the pair was tested paired) and the
/// design.
fn spread(a: &Value, b: &Value, test: Option<TTest>) -> (f64, f64, TestKind) {
    let (xa, xb) = (a.seed_values(), b.seed_values());
    if test.is_some_and(|t| t.kind == TestKind::Paired) {
        let d: Vec<f64> = xa.iter().zip(&xb).map(|(x, y)| x - y).collect();
        let s = seeds::Summary::of(&d);
        return (s.mean, s.sd, TestKind::Paired);
    }
    let (sa, sb) = (seeds::Summary::of(&xa), seeds::Summary::of(&xb));
    (
        sa.mean - sb.mean,
        seeds::pooled_sd(sa.sd, sb.sd),
        TestKind::Welch,
    )
}

impl ClaimResult {
    /// Decides `order`'s neighbouring pairs; `item` names the paper item, for the bootstrap
    /// streams of the probability of improvement.
    pub fn decide(
        item: usize,
        paper_item: &str,
        says: String,
        metric: Metric,
        order: Vec<(RowName, Option<Value>, Option<f64>)>,
    ) -> Self {
        let mut claim = Self {
            item,
            says,
            metric,
            order,
            pairs: Vec::new(),
        };
        if claim.verdict_of_rows().is_some() {
            return claim;
        }
        let rows: Vec<(RowName, &Value, Option<f64>)> = claim
            .order
            .iter()
            .filter_map(|(r, v, p)| Some((*r, v.as_ref()?, *p)))
            .collect();
        let tests: Vec<Option<TTest>> = rows
            .windows(2)
            .map(|w| {
                let methods = matches!((w[0].0, w[1].0), (RowName::Method(_), RowName::Method(_)));
                test_pair(w[0].1, w[1].1, methods)
            })
            .collect();
        let tested: Vec<f64> = tests.iter().flatten().map(|t| t.p).collect();
        let mut adjusted = seeds::holm(&tested).into_iter();
        claim.pairs = rows
            .windows(2)
            .zip(tests)
            .map(|(w, test)| {
                let ((hi, a, pa), (lo, b, pb)) = (w[0], w[1]);
                let p_holm = test.map(|_| adjusted.next().expect("one per test"));
                let answer = match (test, p_holm) {
                    (Some(t), Some(p)) if p < ALPHA && t.t > 0.0 => Answer::Reproduced,
                    (Some(t), Some(p)) if p < ALPHA && t.t < 0.0 => Answer::Contradicted,
                    _ => Answer::Undecided,
                };
                let (diff, sd, kind) = spread(a, b, test);
                let stream = stream_of(paper_item, &format!("{hi}>{lo}"), metric);
                Pair {
                    higher: hi,
                    lower: lo,
                    test,
                    p_holm,
                    answer,
                    improvement: seeds::probability_of_improvement_interval(
                        &a.seed_values(),
                        &b.seed_values(),
                        stream,
                    ),
                    seeds_observed: seeds::seeds_to_decide(diff, sd, kind),
                    seeds_paper: match (pa, pb) {
                        (Some(pa), Some(pb)) => seeds::seeds_to_decide(pa - pb, sd, kind),
                        _ => None,
                    },
                }
            })
            .collect();
        claim
    }

    /// Why the rows cannot be tested, if they cannot.
    fn verdict_of_rows(&self) -> Option<ClaimVerdict> {
        let values: Option<Vec<&Value>> = self.order.iter().map(|(_, v, _)| v.as_ref()).collect();
        let Some(values) = values else {
            return Some(ClaimVerdict::NotMeasured);
        };
        if values.iter().any(|v| v.not_converged.is_some()) {
            return Some(ClaimVerdict::NotConverged);
        }
        if values.iter().any(|v| v.estimate.mean.is_nan()) {
            return Some(ClaimVerdict::Undefined);
        }
        None
    }

    pub fn verdict(&self) -> ClaimVerdict {
        if let Some(v) = self.verdict_of_rows() {
            return v;
        }
        if self.pairs.iter().any(|p| p.answer == Answer::Contradicted) {
            ClaimVerdict::Contradicted
        } else if self.pairs.iter().all(|p| p.answer == Answer::Reproduced) {
            ClaimVerdict::Reproduced
        } else {
            ClaimVerdict::Undecided
        }
    }

    /// The fewest training seeds any row of the claim has.
    pub fn seeds(&self) -> usize {
        self.order
            .iter()
            .filter_map(|(_, v, _)| v.as_ref().map(|v| v.per_seed.len()))
            .min()
            .unwrap_or(0)
    }
}

/// A bootstrap stream per (item, row or pair, metric), stable under adding other items.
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
    use crate::learn::agent::Algorithm;

    fn value(mean: f64, low: f64, high: f64) -> Value {
        Value {
            estimate: Estimate { mean, low, high },
            interval: Interval::Seeds(3),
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

    /// Agreement with the paper is its value inside our seed-level interval, not our mean in
    /// a band; one seed has no interval and states none.
    #[test]
    fn agreement_is_the_paper_inside_our_interval() {
        let cell = |paper: f64, ours: Value| Cell {
            metric: Metric::CollisionRate,
            paper: Some(paper),
            ours: Some(ours),
            band: None,
            paper_band: Some([paper - 0.02, paper + 0.02]),
        };
        let wide = value(0.10, 0.01, 0.19);
        assert_eq!(cell(0.019, wide.clone()).agreement(), Verdict::Within);
        // The mean is within the paper's ±2-point band, the paper's value not in our interval.
        let narrow = value(0.035, 0.034, 0.036);
        assert_eq!(cell(0.019, narrow).agreement(), Verdict::Outside);
        let one = Value {
            interval: Interval::Seeds(1),
            ..value(0.019, 0.019, 0.019)
        };
        assert_eq!(cell(0.019, one).agreement(), Verdict::Unchecked);
    }

    fn seeded(xs: &[f64]) -> Value {
        over_seeds(
            xs.iter()
                .enumerate()
                .map(|(s, &x)| (Some(s as u64), x))
                .collect(),
            None,
            true,
        )
    }

    fn decide(rows: Vec<(RowName, Value)>) -> ClaimResult {
        let order = rows.into_iter().map(|(r, v)| (r, Some(v), None)).collect();
        ClaimResult::decide(0, "Table 6", String::new(), Metric::CollisionRate, order)
    }

    /// Three answers per pair, Holm over a claim's pairs: the numbers are scipy's
    /// (`ttest_ind(equal_var=False)`) and statsmodels' (`multipletests(method='holm')`).
    #[test]
    fn claims_are_decided_pair_by_pair_with_holm() {
        let [ddpg, td3, ddpg3c] = [Algorithm::Ddpg, Algorithm::Td3, Algorithm::Ddpg3c];
        // Pair 1: Welch p = 0.00017564 (t = 13.47, df 4.0); pair 2: p = 0.0080499 (t = 4.90,
        // df 4.0). Holm: 0.00035127 and 0.0080499: both reproduced.
        let c = decide(vec![
            (RowName::Algorithm(ddpg), seeded(&[0.30, 0.32, 0.31])),
            (RowName::Algorithm(td3), seeded(&[0.20, 0.21, 0.19])),
            (RowName::Algorithm(ddpg3c), seeded(&[0.15, 0.17, 0.16])),
        ]);
        let p: Vec<f64> = c.pairs.iter().map(|p| p.test.unwrap().p).collect();
        let holm: Vec<f64> = c.pairs.iter().map(|p| p.p_holm.unwrap()).collect();
        assert!(
            (p[0] - 0.00017564).abs() < 1e-7 && (p[1] - 0.0080499).abs() < 1e-6,
            "{p:?}"
        );
        assert!(
            (holm[0] - 2.0 * p[0]).abs() < 1e-12 && holm[1] == p[1],
            "{holm:?}"
        );
        assert_eq!(c.verdict(), ClaimVerdict::Reproduced);
        assert_eq!(c.pairs[0].improvement.mean, 1.0);
        // The second pair reversed and significant: contradicted.
        let c = decide(vec![
            (RowName::Algorithm(ddpg), seeded(&[0.30, 0.32, 0.31])),
            (RowName::Algorithm(td3), seeded(&[0.15, 0.17, 0.16])),
            (RowName::Algorithm(ddpg3c), seeded(&[0.20, 0.21, 0.19])),
        ]);
        assert_eq!(c.pairs[1].answer, Answer::Contradicted);
        assert_eq!(c.verdict(), ClaimVerdict::Contradicted);
        // Seeds that overlap: undecided, with the seeds that would decide it.
        let c = decide(vec![
            (RowName::Algorithm(ddpg), seeded(&[0.228, 0.009, 0.138])),
            (RowName::Algorithm(td3), seeded(&[0.05, 0.06, 0.07, 0.04])),
        ]);
        assert_eq!(c.verdict(), ClaimVerdict::Undecided);
        assert!(c.pairs[0].seeds_observed.unwrap() > 4);
        // One seed a row: no test, undecided.
        let c = decide(vec![
            (RowName::Algorithm(ddpg), seeded(&[0.9])),
            (RowName::Algorithm(td3), seeded(&[0.1])),
        ]);
        assert!(c.pairs[0].test.is_none());
        assert_eq!(c.verdict(), ClaimVerdict::Undecided);
        // A row without result: not measured, no pairs.
        let c = ClaimResult::decide(
            0,
            "Table 6",
            String::new(),
            Metric::CollisionRate,
            vec![
                (RowName::Algorithm(ddpg), Some(seeded(&[0.1, 0.2])), None),
                (RowName::Algorithm(td3), None, None),
            ],
        );
        assert_eq!((c.verdict(), c.pairs.len()), (ClaimVerdict::NotMeasured, 0));
        let never = decide(vec![
            (RowName::Algorithm(ddpg), value(f64::NAN, 0.0, 0.0)),
            (RowName::Algorithm(td3), seeded(&[0.1, 0.2])),
        ]);
        assert_eq!(never.verdict(), ClaimVerdict::Undefined);
    }

    /// Table 7's two controllers share their seeds and episodes: a paired t by seed (scipy
    /// `ttest_rel`: t = -3.2694, p = 0.08219).
    #[test]
    fn methods_on_shared_seeds_are_paired() {
        use crate::experiment::manifest::Method;
        let c = decide(vec![
            (
                RowName::Method(Method::SingleStage),
                seeded(&[0.11, 0.192, 0.168]),
            ),
            (
                RowName::Method(Method::TwoStage),
                seeded(&[0.13, 0.25, 0.20]),
            ),
        ]);
        let t = c.pairs[0].test.unwrap();
        assert_eq!(t.kind, TestKind::Paired);
        assert!((t.t + 3.2694106).abs() < 1e-6 && (t.p - 0.0821853).abs() < 1e-6);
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
