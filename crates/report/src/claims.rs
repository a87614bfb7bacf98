//! The paper's claims decided on our cells: each neighbouring pair of a claimed order tested on
//! the rows' per-seed values (Welch's t, or a paired t by seed for Table 7's controllers), Holm
//! over a claim's pairs, with three answers, rliable's probability of improvement and the seeds
//! that would decide (issue 33).

use crate::stats::seeds::{self, TTest, TestKind, ALPHA};
use crate::stats::Estimate;
use repro_experiment::manifest::{Metric, Row as RowName};

use super::cells::Value;

/// A qualitative claim, decided pair by pair.
#[derive(Clone, Debug, PartialEq)]
pub struct ClaimResult {
    pub item: usize,
    pub says: String,
    pub metric: Metric,
    /// The rows from the largest claimed to the smallest, with ours and the paper's value.
    pub order: Vec<(RowName, Option<Value>, Option<f64>)>,
    /// Each neighbouring pair of `order`, decided; empty where a row has no number to test
    /// (`verdict` says why). The claim's verdict is theirs.
    pub pairs: Vec<Pair>,
    /// The other pairs the order implies (the first row against the last, DDPG-3C against
    /// DDPG in a three-row order; issue 49), decided by the same tests with Holm over every pair
    /// of the order; shown, never part of the verdict.
    pub beyond: Vec<Pair>,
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
    /// The same over our difference's 95 % interval (issue 49: one number from the observed
    /// effect is observed power): the seeds its far end needs, and its near end's (`None` where
    /// the interval reaches no difference, which no number of seeds decides).
    pub seeds_range: Option<(u64, Option<u64>)>,
    /// Our difference higher − lower (of the means; of the per-seed differences where paired)
    /// with its 95 % interval, and the paper's (issue 49: a direction reproduced says nothing
    /// of the size).
    pub difference: Option<Estimate>,
    pub paper_difference: Option<f64>,
    /// The exact two-sided permutation p of the difference over the runs' relabellings, a
    /// check beside Welch's (`None` for a paired test).
    pub permutation_p: Option<f64>,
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
    /// The verdict in one word.
    pub fn word(self) -> &'static str {
        match self {
            ClaimVerdict::Reproduced => "reproduced",
            ClaimVerdict::Contradicted => "contradicted",
            ClaimVerdict::Undecided => "undecided",
            ClaimVerdict::NotMeasured | ClaimVerdict::NotConverged | ClaimVerdict::Undefined => {
                "not measured"
            }
        }
    }

    /// Whether the claim was tested at all (every row has a number).
    pub fn tested(self) -> bool {
        matches!(
            self,
            ClaimVerdict::Reproduced | ClaimVerdict::Contradicted | ClaimVerdict::Undecided
        )
    }
}

/// Error control over every pair test of a report at once (issue 49): the claims' own answers
/// adjust by Holm within each claim; here the family is every tested pair of the report.
#[derive(Clone, Debug, PartialEq)]
pub struct Family {
    /// The tested pairs.
    pub pairs: usize,
    /// Pairs significant at α after Holm over the family (family-wise error) and after
    /// Benjamini–Hochberg (false discovery rate).
    pub holm_significant: usize,
    pub bh_significant: usize,
    /// The claims' verdicts, in the report's order, with the pairs answered after each.
    pub holm: Vec<ClaimVerdict>,
    pub bh: Vec<ClaimVerdict>,
}

impl Family {
    /// Every tested pair of `claims` adjusted together.
    pub fn of(claims: &[ClaimResult]) -> Self {
        let raw: Vec<f64> = claims
            .iter()
            .flat_map(|c| c.pairs.iter().filter_map(|p| p.test.map(|t| t.p)))
            .collect();
        let verdicts = |adjusted: &[f64]| -> (usize, Vec<ClaimVerdict>) {
            let mut next = adjusted.iter();
            let mut significant = 0;
            let verdicts = claims
                .iter()
                .map(|c| {
                    let answers: Vec<Answer> = c
                        .pairs
                        .iter()
                        .map(|p| {
                            match (p.test, p.test.map(|_| *next.next().expect("one a test"))) {
                                (Some(t), Some(q)) if q < ALPHA => {
                                    significant += 1;
                                    if t.t > 0.0 {
                                        Answer::Reproduced
                                    } else {
                                        Answer::Contradicted
                                    }
                                }
                                _ => Answer::Undecided,
                            }
                        })
                        .collect();
                    c.verdict_with(&answers)
                })
                .collect();
            (significant, verdicts)
        };
        let (holm_significant, holm) = verdicts(&seeds::holm(&raw));
        let (bh_significant, bh) = verdicts(&seeds::benjamini_hochberg(&raw));
        Self {
            pairs: raw.len(),
            holm_significant,
            bh_significant,
            holm,
            bh,
        }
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

/// "`hi` > `lo`" decided by `test`, its Holm-adjusted p `p_holm`.
fn decide_pair(
    (hi, a, pa): (RowName, &Value, Option<f64>),
    (lo, b, pb): (RowName, &Value, Option<f64>),
    test: Option<TTest>,
    p_holm: Option<f64>,
    paper_item: &str,
    metric: Metric,
) -> Pair {
    let answer = match (test, p_holm) {
        (Some(t), Some(p)) if p < ALPHA && t.t > 0.0 => Answer::Reproduced,
        (Some(t), Some(p)) if p < ALPHA && t.t < 0.0 => Answer::Contradicted,
        _ => Answer::Undecided,
    };
    let (diff, sd, kind) = spread(a, b, test);
    let stream = stream_of(paper_item, &format!("{hi}>{lo}"), metric);
    let (xa, xb) = (a.seed_values(), b.seed_values());
    Pair {
        higher: hi,
        lower: lo,
        test,
        p_holm,
        answer,
        improvement: seeds::probability_of_improvement_interval(&xa, &xb, stream),
        seeds_observed: seeds::seeds_to_decide(diff, sd, kind),
        seeds_paper: match (pa, pb) {
            (Some(pa), Some(pb)) => seeds::seeds_to_decide(pa - pb, sd, kind),
            _ => None,
        },
        difference: test.map(|t| seeds::difference_interval(diff, &t)),
        seeds_range: test.and_then(|t| {
            let d = seeds::difference_interval(diff, &t);
            let (near, far) = match d.low.abs() < d.high.abs() {
                true => (d.low, d.high),
                false => (d.high, d.low),
            };
            let reaches_zero = d.low <= 0.0 && d.high >= 0.0;
            let far = seeds::seeds_to_decide(far, sd, kind)?;
            let near = (!reaches_zero)
                .then(|| seeds::seeds_to_decide(near, sd, kind))
                .flatten();
            Some((far, near))
        }),
        paper_difference: pa.zip(pb).map(|(pa, pb)| pa - pb),
        permutation_p: match test {
            Some(t) if t.kind == TestKind::Welch => seeds::permutation_p(&xa, &xb, stream),
            _ => None,
        },
    }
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
            beyond: Vec::new(),
        };
        if claim.verdict_of_rows().is_some() {
            return claim;
        }
        let rows: Vec<(RowName, &Value, Option<f64>)> = claim
            .order
            .iter()
            .filter_map(|(r, v, p)| Some((*r, v.as_ref()?, *p)))
            .collect();
        let test_of = |i: usize, j: usize| {
            let methods = matches!(
                (rows[i].0, rows[j].0),
                (RowName::Method(_), RowName::Method(_))
            );
            test_pair(rows[i].1, rows[j].1, methods)
        };
        let neighbours: Vec<(usize, usize)> = (1..rows.len()).map(|j| (j - 1, j)).collect();
        let beyond: Vec<(usize, usize)> = (0..rows.len())
            .flat_map(|i| (i + 2..rows.len()).map(move |j| (i, j)))
            .collect();
        // The claim's own pairs adjust among themselves (its rule); the others with them.
        let decided = |pairs: &[(usize, usize)], family: &[(usize, usize)]| -> Vec<Pair> {
            let tests: Vec<Option<TTest>> = family.iter().map(|&(i, j)| test_of(i, j)).collect();
            let tested: Vec<f64> = tests.iter().flatten().map(|t| t.p).collect();
            let mut adjusted = seeds::holm(&tested).into_iter();
            let holm: Vec<Option<f64>> = tests
                .iter()
                .map(|t| t.map(|_| adjusted.next().expect("one per test")))
                .collect();
            pairs
                .iter()
                .map(|pair| {
                    let k = family
                        .iter()
                        .position(|f| f == pair)
                        .expect("in its family");
                    let (i, j) = *pair;
                    decide_pair(rows[i], rows[j], tests[k], holm[k], paper_item, metric)
                })
                .collect()
        };
        claim.pairs = decided(&neighbours, &neighbours);
        let every: Vec<(usize, usize)> = neighbours.iter().chain(&beyond).copied().collect();
        claim.beyond = decided(&beyond, &every);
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
        self.verdict_with(&self.pairs.iter().map(|p| p.answer).collect::<Vec<_>>())
    }

    /// The verdict by the claim's rule with its pairs answered `answers` (one a pair).
    fn verdict_with(&self, answers: &[Answer]) -> ClaimVerdict {
        if let Some(v) = self.verdict_of_rows() {
            return v;
        }
        if answers.contains(&Answer::Contradicted) {
            ClaimVerdict::Contradicted
        } else if answers.iter().all(|a| *a == Answer::Reproduced) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cells::tests::{seeded, value};
    use repro_learn::learn::agent::Algorithm;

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
        // The first row against the last (issue 49): Welch p = 5.1650e-05 (scipy), Holm over
        // the order's three pairs 3 · 5.1650e-05 = 1.5495e-04; the exact permutation p of
        // three runs against three is scipy's 0.1 (2 of 20 relabellings).
        assert_eq!(c.beyond.len(), 1);
        let b = &c.beyond[0];
        assert_eq!(
            (b.higher, b.lower),
            (RowName::Algorithm(ddpg), RowName::Algorithm(ddpg3c))
        );
        assert!(
            (b.test.unwrap().p - 5.165036e-5).abs() < 1e-9,
            "{:?}",
            b.test
        );
        assert!(
            (b.p_holm.unwrap() - 3.0 * 5.165036e-5).abs() < 1e-9,
            "{:?}",
            b.p_holm
        );
        assert!((b.permutation_p.unwrap() - 0.1).abs() < 1e-12);
        assert_eq!(b.answer, Answer::Reproduced);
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
        use repro_experiment::manifest::Method;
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
}
