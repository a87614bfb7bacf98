//! The training run as the sample (issue 33; Agarwal et al. 2021, Colas et al. 2018, Patterson
//! et al. 2024): a learned figure varies far more from training seed to training seed than from
//! episode to episode, so its interval, its tests and its power come from one value per seed.
//! Distributions are statrs's; nothing here is a hand-written special function.

use rand::Rng as _;
use statrs::distribution::{ContinuousCDF, StudentsT};

use super::{Estimate, BOOTSTRAP_RESAMPLES};
use repro_sim::rng::Streams;

/// The level of every test and of the intervals (two-sided, 95 %).
pub const ALPHA: f64 = 0.05;
/// The power the seeds-needed figure asks for (Colas et al. 2018's 0.8).
pub const POWER: f64 = 0.8;
/// The most seeds per arm the power calculation looks for; beyond it, "more than".
pub const MAX_SEEDS: u64 = 100_000;

/// The mean and sample standard deviation (n − 1) of one value per seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    pub n: usize,
    pub mean: f64,
    pub sd: f64,
}

impl Summary {
    pub fn of(values: &[f64]) -> Self {
        let n = values.len();
        let mean = values.iter().sum::<f64>() / n as f64;
        let sd = if n < 2 {
            f64::NAN
        } else {
            (values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        };
        Self { n, mean, sd }
    }
}

/// The `p` quantile of Student's t on `df` degrees of freedom.
pub fn students_t_quantile(df: f64, p: f64) -> f64 {
    students_t(df).inverse_cdf(p)
}

fn students_t(df: f64) -> StudentsT {
    StudentsT::new(0.0, 1.0, df).expect("a positive number of degrees of freedom")
}

/// The two-sided 1 − α quantile of Student's t with `df` degrees of freedom.
fn t_critical(df: f64) -> f64 {
    students_t(df).inverse_cdf(1.0 - ALPHA / 2.0)
}

/// The 95 % t-interval of the mean of one value per seed, clipped to `bounds` (a rate's [0, 1]).
/// Fewer than two seeds, or seeds that all agree, give the degenerate [mean, mean]: one seed
/// says nothing about the spread from seed to seed, and the report says how many it had.
pub fn t_interval(values: &[f64], bounds: Option<[f64; 2]>) -> Estimate {
    let s = Summary::of(values);
    if s.n < 2 || s.sd == 0.0 || !s.sd.is_finite() {
        return Estimate {
            mean: s.mean,
            low: s.mean,
            high: s.mean,
        };
    }
    let half = t_critical((s.n - 1) as f64) * s.sd / (s.n as f64).sqrt();
    let [lo, hi] = bounds.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]);
    Estimate {
        mean: s.mean,
        low: (s.mean - half).max(lo),
        high: (s.mean + half).min(hi),
    }
}

/// The 95 % prediction interval for the value of one new run, from one value per seed:
/// mean ± t(1 − α/2, n − 1)·s·√(1 + 1/n), clipped to `bounds` (issue 49: the paper's value is
/// most likely one run, so it is held against where one run of ours would fall, not against
/// where our mean lies). Degenerate, as `t_interval`, for fewer than two seeds or no spread.
pub fn prediction_interval(values: &[f64], bounds: Option<[f64; 2]>) -> Estimate {
    let s = Summary::of(values);
    if s.n < 2 || s.sd == 0.0 || !s.sd.is_finite() {
        return t_interval(values, bounds);
    }
    let half = t_critical((s.n - 1) as f64) * s.sd * (1.0 + 1.0 / s.n as f64).sqrt();
    let [lo, hi] = bounds.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]);
    Estimate {
        mean: s.mean,
        low: (s.mean - half).max(lo),
        high: (s.mean + half).min(hi),
    }
}

/// Which t-test decided a pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TestKind {
    /// Welch's unequal-variance t on the seed means of two independent sets of runs.
    Welch,
    /// Paired t on the per-seed differences, where both rows share their seeds and episodes.
    Paired,
}

impl TestKind {
    pub fn name(self) -> &'static str {
        match self {
            TestKind::Welch => "Welch's t on seed means",
            TestKind::Paired => "paired t by seed",
        }
    }
}

/// A two-sided t-test of "the means differ".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TTest {
    pub kind: TestKind,
    /// The statistic, positive where the first set's mean is larger.
    pub t: f64,
    pub df: f64,
    pub p: f64,
}

/// The two-sided p-value of `t` on `df` degrees of freedom, with its degenerate cases: no
/// spread at all and no difference is p = 1, no spread and a difference is p = 0.
fn two_sided(diff: f64, se: f64, df: f64) -> (f64, f64) {
    if se == 0.0 {
        return if diff == 0.0 {
            (0.0, 1.0)
        } else {
            (diff.signum() * f64::INFINITY, 0.0)
        };
    }
    let t = diff / se;
    (t, 2.0 * students_t(df).sf(t.abs()))
}

/// Welch's t-test of `a` against `b` (one value per seed each); `None` below two seeds a side.
pub fn welch(a: &[f64], b: &[f64]) -> Option<TTest> {
    let (sa, sb) = (Summary::of(a), Summary::of(b));
    if sa.n < 2 || sb.n < 2 {
        return None;
    }
    let (va, vb) = (sa.sd.powi(2) / sa.n as f64, sb.sd.powi(2) / sb.n as f64);
    let se = (va + vb).sqrt();
    let df = if se == 0.0 {
        (sa.n + sb.n - 2) as f64
    } else {
        (va + vb).powi(2) / (va.powi(2) / (sa.n - 1) as f64 + vb.powi(2) / (sb.n - 1) as f64)
    };
    let (t, p) = two_sided(sa.mean - sb.mean, se, df);
    Some(TTest {
        kind: TestKind::Welch,
        t,
        df,
        p,
    })
}

/// The paired t-test of `a` against `b`, `a[i]` and `b[i]` from the same seed; `None` unless both
/// have the same two or more seeds.
pub fn paired(a: &[f64], b: &[f64]) -> Option<TTest> {
    if a.len() != b.len() || a.len() < 2 {
        return None;
    }
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let s = Summary::of(&d);
    let df = (s.n - 1) as f64;
    let (t, p) = two_sided(s.mean, s.sd / (s.n as f64).sqrt(), df);
    Some(TTest {
        kind: TestKind::Paired,
        t,
        df,
        p,
    })
}

/// Holm's step-down adjustment of the p-values of one family of tests (a claim's pairs), in
/// their given order: the family-wise error stays at α.
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| p[i].total_cmp(&p[j]));
    let mut adjusted = vec![0.0; m];
    let mut running = 0.0_f64;
    for (rank, &i) in order.iter().enumerate() {
        running = running.max(((m - rank) as f64 * p[i]).min(1.0));
        adjusted[i] = running;
    }
    adjusted
}

/// The 95 % interval of a difference of means `diff` that `test` tested: diff ± t(1 − α/2, df)·se,
/// se = diff / t (`diff` itself where t is 0 or the spread none: no interval to give).
pub fn difference_interval(diff: f64, test: &TTest) -> Estimate {
    interval_at(diff, test, ALPHA / 2.0)
}

/// diff ± t(1 − `tail`, df)·se of `test`: the two-sided interval of level 1 − 2·`tail`.
fn interval_at(diff: f64, test: &TTest, tail: f64) -> Estimate {
    let se = if test.t != 0.0 && test.t.is_finite() {
        (diff / test.t).abs()
    } else {
        0.0
    };
    let half = students_t(test.df).inverse_cdf(1.0 - tail) * se;
    Estimate {
        mean: diff,
        low: diff - half,
        high: diff + half,
    }
}

/// `a` against `b` (one value per run each) by Welch's t, with an equivalence margin: the
/// difference of means with its 95 % interval, and its 90 % interval, which lies inside
/// ± `margin` when two one-sided tests at α = 0.05 find the two equivalent.
#[derive(Clone, Debug, PartialEq)]
pub struct Equivalence {
    pub test: TTest,
    /// mean(a) − mean(b), with its 95 % interval.
    pub difference: Estimate,
    /// The same difference with its 90 % interval.
    pub tost: Estimate,
    pub margin: f64,
}

impl Equivalence {
    /// Two one-sided tests at α = 0.05: the 90 % interval inside ± the margin.
    pub fn equivalent(&self) -> bool {
        self.tost.low > -self.margin && self.tost.high < self.margin
    }
}

/// `Equivalence` of `a` and `b` at `margin`; `None` below two values a side.
pub fn equivalence(a: &[f64], b: &[f64], margin: f64) -> Option<Equivalence> {
    let test = welch(a, b)?;
    let diff = Summary::of(a).mean - Summary::of(b).mean;
    Some(Equivalence {
        test,
        difference: difference_interval(diff, &test),
        tost: interval_at(diff, &test, ALPHA),
        margin,
    })
}

/// The most relabellings a permutation test enumerates; beyond them it draws this many at random
/// (ten seeds a side have 184,756).
pub const PERMUTATIONS: u64 = 200_000;

/// Calls `f` with every k-subset of 0..n, ascending indices, in lexicographic order.
pub fn for_each_subset(n: usize, k: usize, mut f: impl FnMut(&[usize])) {
    if k > n {
        return;
    }
    let mut pick: Vec<usize> = (0..k).collect();
    loop {
        f(&pick);
        let Some(i) = (0..k).rev().find(|&i| pick[i] < n - k + i) else {
            return;
        };
        pick[i] += 1;
        for j in i + 1..k {
            pick[j] = pick[j - 1] + 1;
        }
    }
}

/// The two-sided permutation p-value of mean(a) − mean(b) over the runs' relabellings (every run
/// is exchangeable under "no difference"), as `scipy.stats.permutation_test` computes it with
/// `permutation_type='independent'`: twice the smaller one-sided share of relabellings at least
/// as extreme, counted with a relative tolerance of 100 ε, capped at 1. Exact where the
/// relabellings number at most `PERMUTATIONS`; else over that many drawn from the seeded
/// stream `stream` (the drawn ones count with the observed one, as scipy's do). `None` below
/// one value a side.
pub fn permutation_p(a: &[f64], b: &[f64], stream: u64) -> Option<f64> {
    if a.is_empty() || b.is_empty() {
        return None;
    }
    let all: Vec<f64> = a.iter().chain(b).copied().collect();
    let (n, k) = (all.len(), a.len());
    let total: f64 = all.iter().sum();
    let diff = |sum_a: f64| sum_a / k as f64 - (total - sum_a) / (n - k) as f64;
    let observed = diff(a.iter().sum());
    let gamma = (100.0 * f64::EPSILON * observed).abs();
    let (mut less, mut greater, mut count) = (0u64, 0u64, 0u64);
    let mut tally = |d: f64| {
        less += u64::from(d <= observed + gamma);
        greater += u64::from(d >= observed - gamma);
        count += 1;
    };
    let combinations = (0..k).fold(1.0_f64, |c, i| c * (n - i) as f64 / (i + 1) as f64);
    if combinations <= PERMUTATIONS as f64 {
        // Every k-subset of the n runs as the first group.
        for_each_subset(n, k, |pick| tally(diff(pick.iter().map(|&i| all[i]).sum())));
    } else {
        let mut rng = Streams::new(0, repro_sim::rng::purpose::REPORT_PERMUTATION).get(stream);
        let mut order: Vec<usize> = (0..n).collect();
        tally(observed);
        for _ in 0..PERMUTATIONS {
            // A partial Fisher–Yates shuffle: the first k places are a uniform k-subset.
            for i in 0..k {
                let j = rng.gen_range(i..n);
                order.swap(i, j);
            }
            tally(diff(order[..k].iter().map(|&i| all[i]).sum()));
        }
    }
    let share = |m: u64| m as f64 / count as f64;
    Some((2.0 * share(less).min(share(greater))).min(1.0))
}

/// Benjamini–Hochberg's adjusted p-values (step-up; the false discovery rate over the family):
/// p_(i)·m/i made monotone from the largest down, capped at 1, in the input's order.
pub fn benjamini_hochberg(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| p[i].total_cmp(&p[j]));
    let mut adjusted = vec![0.0; m];
    let mut running = 1.0_f64;
    for (rank, &i) in order.iter().enumerate().rev() {
        running = running.min(p[i] * m as f64 / (rank + 1) as f64).min(1.0);
        adjusted[i] = running;
    }
    adjusted
}

/// rliable's probability of improvement P(X > Y): the chance that a run drawn from `a` beats one
/// drawn from `b`, ties counting half (the Mann–Whitney U over the product of the sizes).
pub fn probability_of_improvement(a: &[f64], b: &[f64]) -> f64 {
    let wins: f64 = a
        .iter()
        .flat_map(|x| {
            b.iter().map(move |y| match x.total_cmp(y) {
                std::cmp::Ordering::Greater => 1.0,
                std::cmp::Ordering::Equal => 0.5,
                std::cmp::Ordering::Less => 0.0,
            })
        })
        .sum();
    wins / (a.len() * b.len()) as f64
}

/// The probability of improvement with rliable's 95 % stratified-bootstrap interval: each
/// resample draws the runs of `a` and of `b` with replacement, apart, from stream `stream` of the
/// report's bootstrap purpose, so that the same runs always give the same interval.
pub fn probability_of_improvement_interval(a: &[f64], b: &[f64], stream: u64) -> Estimate {
    let mean = probability_of_improvement(a, b);
    let mut rng = Streams::new(0, repro_sim::rng::purpose::REPORT_BOOTSTRAP).get(stream);
    let mut draws: Vec<f64> = (0..BOOTSTRAP_RESAMPLES)
        .map(|_| {
            let ra: Vec<f64> = (0..a.len()).map(|_| a[rng.gen_range(0..a.len())]).collect();
            let rb: Vec<f64> = (0..b.len()).map(|_| b[rng.gen_range(0..b.len())]).collect();
            probability_of_improvement(&ra, &rb)
        })
        .collect();
    draws.sort_by(f64::total_cmp);
    let at = |q: f64| draws[((q * (BOOTSTRAP_RESAMPLES - 1) as f64).round()) as usize];
    Estimate {
        mean,
        low: at(ALPHA / 2.0),
        high: at(1.0 - ALPHA / 2.0),
    }
}

/// The power of a two-sided t-test at α with `n` seeds per arm (pairs, for a paired test), for
/// a standardized difference `d` (|Δ| over the pooled s.d. of the arms, or over the s.d. of the
/// per-seed differences when paired): the shifted central t approximation of the noncentral t,
/// P(T_df > t_crit − ncp), with df = 2n − 2 and ncp = d·√(n/2) for two independent arms, df =
/// n − 1 and ncp = d·√n for pairs.
fn power(d: f64, n: u64, kind: TestKind) -> f64 {
    let (df, ncp) = match kind {
        TestKind::Welch => ((2 * n - 2) as f64, d * (n as f64 / 2.0).sqrt()),
        TestKind::Paired => ((n - 1) as f64, d * (n as f64).sqrt()),
    };
    students_t(df).sf(t_critical(df) - ncp)
}

/// Seeds per arm (pairs, for a paired test) that would decide a difference `diff` at α = 0.05
/// with power 0.8 (Colas et al. 2018's question), `sd` being the pooled s.d. of the two arms
/// (`pooled_sd`) or, paired, the s.d. of the per-seed differences: `None` for no difference or
/// no spread to size it from, `Some(MAX_SEEDS + 1)` beyond `MAX_SEEDS`; no spread at all and a
/// difference: two seeds.
pub fn seeds_to_decide(diff: f64, sd: f64, kind: TestKind) -> Option<u64> {
    if diff == 0.0 || !diff.is_finite() || !sd.is_finite() {
        return None;
    }
    if sd == 0.0 {
        return Some(2);
    }
    let d = diff.abs() / sd;
    // Power grows with n: find the first n by doubling, then bisection.
    let (mut lo, mut hi) = (1_u64, 2_u64);
    while power(d, hi, kind) < POWER {
        if hi > MAX_SEEDS {
            return Some(MAX_SEEDS + 1);
        }
        lo = hi;
        hi *= 2;
    }
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if power(d, mid, kind) >= POWER {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi.max(2))
}

/// The pooled s.d. of two arms for sizing a two-sample test: the root mean square of theirs.
pub fn pooled_sd(sd_a: f64, sd_b: f64) -> f64 {
    ((sd_a.powi(2) + sd_b.powi(2)) / 2.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Benjamini–Hochberg held to scipy's `false_discovery_control([0.01, 0.04, 0.03, 0.2,
    /// 0.005], method='bh')`: [0.025, 0.05, 0.05, 0.2, 0.025].
    #[test]
    fn benjamini_hochberg_is_scipys() {
        let got = benjamini_hochberg(&[0.01, 0.04, 0.03, 0.2, 0.005]);
        for (g, want) in got.iter().zip([0.025, 0.05, 0.05, 0.2, 0.025]) {
            assert!((g - want).abs() < 1e-12, "{got:?}");
        }
        assert!(benjamini_hochberg(&[]).is_empty());
    }

    /// The one-run prediction interval, held to scipy: for values [0.6, 0.7, 0.8, 0.75],
    /// `m ± stats.t.ppf(0.975, 3) * s * sqrt(1 + 1/4)` with s = 0.0853913, t = 3.1824463:
    /// [0.4086708, 1.0163292], clipped to 1 for a rate.
    #[test]
    fn the_prediction_interval_is_scipys() {
        let e = prediction_interval(&[0.6, 0.7, 0.8, 0.75], Some([0.0, 1.0]));
        assert!((e.mean - 0.7125).abs() < 1e-12);
        assert!((e.low - 0.408_670_8).abs() < 1e-7, "{e:?}");
        assert_eq!(e.high, 1.0);
        let wider = prediction_interval(&[0.6, 0.7, 0.8, 0.75], None);
        assert!((wider.high - 1.016_329_2).abs() < 1e-7, "{wider:?}");
        let mean_only = t_interval(&[0.6, 0.7, 0.8, 0.75], None);
        assert!(wider.high - wider.low > 2.0 * (mean_only.high - mean_only.low));
    }

    fn close(got: f64, want: f64, tol: f64) {
        assert!((got - want).abs() <= tol, "got {got}, want {want}");
    }

    /// Issue 33's example: Table 6 DDPG-3C strict success by seed. The numbers quoted were
    /// computed with scipy 1.x: `scipy.stats.t.interval(0.95, 2, loc=mean, scale=sem)`.
    #[test]
    fn the_t_interval_over_seeds_matches_scipy() {
        let e = t_interval(&[0.633, 0.843, 0.705], Some([0.0, 1.0]));
        close(e.mean, 0.727, 1e-12);
        close(e.low, 0.4619063, 1e-6);
        close(e.high, 0.9920937, 1e-6);
        // Clipped to a rate's range.
        let e = t_interval(&[0.0, 0.02, 0.01], Some([0.0, 1.0]));
        assert_eq!(e.low, 0.0);
        close(e.high, 0.0348414, 1e-6);
        // One seed, or seeds that agree: no spread to show.
        let one = t_interval(&[0.4], None);
        assert_eq!((one.low, one.high), (0.4, 0.4));
        let same = t_interval(&[0.0, 0.0, 0.0], Some([0.0, 1.0]));
        assert_eq!((same.low, same.high), (0.0, 0.0));
    }

    /// scipy: `ttest_ind(a, b, equal_var=False)` and `ttest_rel(a, b)`.
    #[test]
    fn welch_and_paired_match_scipy() {
        // Table 4 DDPG collisions by seed against a made-up second arm.
        let a = [0.228, 0.009, 0.138];
        let b = [0.05, 0.06, 0.07, 0.04];
        let w = welch(&a, &b).unwrap();
        close(w.t, 1.0958030, 1e-6);
        close(w.df, 2.0413324, 1e-6);
        close(w.p, 0.3855254, 1e-6);
        let w = welch(&[1.0, 2.0, 3.0, 4.0, 5.0], &[6.0, 7.0, 8.0, 9.0, 12.0]).unwrap();
        close(w.t, -4.3234602, 1e-6);
        close(w.df, 7.0867793, 1e-6);
        close(w.p, 0.0033669, 1e-6);
        let p = paired(&[0.11, 0.192, 0.168], &[0.13, 0.25, 0.20]).unwrap();
        close(p.t, -3.2694106, 1e-6);
        assert_eq!(p.df, 2.0);
        close(p.p, 0.0821853, 1e-6);
        // Too few seeds, or unmatched seeds, decide nothing.
        assert!(welch(&[1.0], &[2.0, 3.0]).is_none());
        assert!(paired(&[1.0, 2.0], &[1.0]).is_none());
        // No spread: equal is p = 1, apart is p = 0.
        assert_eq!(welch(&[0.0, 0.0], &[0.0, 0.0]).unwrap().p, 1.0);
        assert_eq!(welch(&[1.0, 1.0], &[0.0, 0.0]).unwrap().p, 0.0);
    }

    /// statsmodels: `multipletests([0.01, 0.04, 0.03], method='holm')`.
    #[test]
    fn holm_by_hand() {
        let adj = holm(&[0.01, 0.04, 0.03]);
        close(adj[0], 0.03, 1e-12);
        close(adj[1], 0.06, 1e-12);
        close(adj[2], 0.06, 1e-12);
        assert_eq!(holm(&[0.6, 0.4]), vec![0.8, 0.8]);
        assert_eq!(holm(&[0.2]), vec![0.2]);
    }

    #[test]
    fn probability_of_improvement_counts_pairs() {
        // 9 pairs: 3 > 2.5 > 2 wins etc.; ties count half.
        let p = probability_of_improvement(&[1.0, 2.0, 3.0], &[2.0, 2.5]);
        // Pairs won: 3>2, 3>2.5, and 2=2 half: 2.5 of 6.
        close(p, 2.5 / 6.0, 1e-12);
        let e = probability_of_improvement_interval(&[1.0, 2.0, 3.0], &[2.0, 2.5], 3);
        assert_eq!(
            e,
            probability_of_improvement_interval(&[1.0, 2.0, 3.0], &[2.0, 2.5], 3)
        );
        assert!(e.low <= e.mean && e.mean <= e.high && e.low >= 0.0 && e.high <= 1.0);
        // Every run of one arm above every run of the other: 1 whatever the resample.
        let e = probability_of_improvement_interval(&[5.0, 6.0], &[1.0, 2.0, 3.0], 0);
        assert_eq!((e.mean, e.low, e.high), (1.0, 1.0, 1.0));
    }

    /// The seeds per arm for a standardized difference d at α = 0.05 and power 0.8, against
    /// statsmodels' exact noncentral t, `TTestIndPower().solve_power(d, alpha=0.05,
    /// power=0.8)` rounded up: d = 0.5 → 63.77 (64), 0.8 → 25.52 (26), 1.0 → 16.71 (17),
    /// 2.0 → 5.09 (6), 3.0 → 3.07 (4), 0.7071 → 32.38 (33); paired, `TTestPower()`: d = 0.5 →
    /// 33.37 (34), 1.0 → 9.94 (10), 2.0 → 4.22 (5).
    #[test]
    fn seeds_to_decide_matches_the_noncentral_t() {
        for (d, want) in [(0.5, 64), (0.8, 26), (1.0, 17), (2.0, 6), (3.0, 4)] {
            assert_eq!(
                seeds_to_decide(d, 1.0, TestKind::Welch),
                Some(want),
                "d = {d}"
            );
        }
        for (d, want) in [(0.5, 34), (1.0, 10), (2.0, 5)] {
            assert_eq!(
                seeds_to_decide(d, 1.0, TestKind::Paired),
                Some(want),
                "d = {d}"
            );
        }
        // Two arms with s.d. 0.06 and 0.08 pool to √0.005 = 0.0707: a difference of 0.05 is
        // d = 0.7071.
        let sd = pooled_sd(0.06, 0.08);
        assert_eq!(seeds_to_decide(0.05, sd, TestKind::Welch), Some(33));
        assert_eq!(seeds_to_decide(-0.05, sd, TestKind::Welch), Some(33));
        assert_eq!(seeds_to_decide(0.0, 1.0, TestKind::Welch), None);
        assert_eq!(seeds_to_decide(1.0, 0.0, TestKind::Welch), Some(2));
        assert_eq!(seeds_to_decide(1.0, f64::NAN, TestKind::Welch), None);
        assert_eq!(
            seeds_to_decide(1e-6, 1.0, TestKind::Welch),
            Some(MAX_SEEDS + 1)
        );
    }

    /// The equivalence of two sets of runs against scipy: a = [0.70, 0.72, 0.68, 0.71],
    /// b = [0.69, 0.70, 0.71]: diff 0.0025, Welch's se 0.0103078 and df 4.84960;
    /// `scipy.stats.t.ppf` 2.028936 at 0.95 and 2.594747 at 0.975 on that df.
    #[test]
    fn equivalence_is_welch_with_a_ninety_percent_interval() {
        let e = equivalence(&[0.70, 0.72, 0.68, 0.71], &[0.69, 0.70, 0.71], 0.05).unwrap();
        assert!((e.difference.mean - 0.0025).abs() < 1e-12);
        assert!((e.test.df - 4.849596).abs() < 1e-5, "{}", e.test.df);
        let se = 0.010307764;
        assert!(
            (e.tost.high - e.tost.mean - 2.028936 * se).abs() < 1e-7,
            "{:?}",
            e.tost
        );
        assert!((e.difference.high - e.difference.mean - 2.594747 * se).abs() < 1e-7);
        assert!(e.equivalent());
        assert!(
            !equivalence(&[0.70, 0.72, 0.68, 0.71], &[0.69, 0.70, 0.71], 0.01)
                .unwrap()
                .equivalent()
        );
        assert!(equivalence(&[0.7], &[0.6, 0.5], 0.05).is_none());
    }

    /// The exact permutation p against scipy 1.x (`scipy.stats.permutation_test((a, b),
    /// lambda x, y: np.mean(x) - np.mean(y), permutation_type='independent',
    /// n_resamples=np.inf)`): 0.2857142857142857 for a = [0.70, 0.72, 0.68, 0.71],
    /// b = [0.69, 0.70, 0.71, 0.60, 0.65]; 0.1 for [1, 2, 3] against [4, 5, 6].
    #[test]
    fn the_permutation_p_is_scipys() {
        let p = permutation_p(
            &[0.70, 0.72, 0.68, 0.71],
            &[0.69, 0.70, 0.71, 0.60, 0.65],
            0,
        );
        assert!((p.unwrap() - 0.2857142857142857).abs() < 1e-12, "{p:?}");
        let p = permutation_p(&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0], 0).unwrap();
        assert!((p - 0.1).abs() < 1e-12, "{p}");
        // Equal groups: every relabelling is as extreme.
        assert_eq!(permutation_p(&[1.0, 1.0], &[1.0, 1.0], 0), Some(1.0));
        assert_eq!(permutation_p(&[], &[1.0], 0), None);
        // Too many relabellings to enumerate (155,117,520): drawn, seeded, within Monte Carlo
        // error of scipy's 0.08239 (200,000 drawn, `random_state=0`).
        let a: Vec<f64> = (0..15).map(|i| f64::from(i) + 3.0).collect();
        let b: Vec<f64> = (0..15).map(f64::from).collect();
        let drawn = permutation_p(&a, &b, 7).unwrap();
        assert_eq!(
            permutation_p(&a, &b, 7).unwrap(),
            drawn,
            "the same stream, the same p"
        );
        assert!((drawn - 0.08239).abs() < 0.004, "{drawn}");
    }
}
