//! How the profile's bands behave (issue 49): a band is meant to fail an unchanged rerun of the
//! profile's seeds rarely (5 % over all its cells, Bonferroni) and a changed one often. Measured
//! on the per-seed values the report holds: over every split of the seeds into two halves, a
//! band blessed on one half by `bless`'s rule (the prediction interval for the
//! mean of a rerun of the other half's size, at α = 0.05 / K per cell, K the checked cells) is
//! held against the other half's mean: the share of splits a cell falls out (its false-alarm
//! rate) and the share with any cell out (the family's). For each committed band, the smallest
//! shift of the seeds' mean that a rerun of as many seeds leaves it with probability 0.8; and
//! each band that cannot fail, or fails on one side only, named.

use statrs::distribution::{ContinuousCDF, Normal};

use super::{Report, Value, Verdict};
use crate::stats::seeds::{for_each_subset, students_t_quantile, Summary};
use repro_experiment::manifest::{Kind, Metric, Row};
use repro_experiment::profiles::ProfileBands;

/// One checked cell's band, measured.
#[derive(Clone, Debug, PartialEq)]
pub struct BandCheck {
    pub item: String,
    pub row: Row,
    pub metric: Metric,
    pub band: [f64; 2],
    pub seeds: usize,
    /// The share of the splits whose held-out half falls outside the band blessed on the other.
    pub false_alarm: Option<f64>,
    /// The smallest shift of the mean (in the metric's units) that a rerun of as many seeds
    /// leaves the band with, with probability 0.8, down and up (`None`: no such shift within
    /// the metric's range, that side cannot fail).
    pub shift_down: Option<f64>,
    pub shift_up: Option<f64>,
    /// A convergence step some seed did not reach: the runs' budget (no mean to hold; the band
    /// is judged by whether it covers every step of the budget).
    pub budget: Option<u64>,
    /// Whether its seeds have a spread to size the shifts from (two or more that differ).
    pub spread: bool,
}

/// The bands of a report, measured.
#[derive(Clone, Debug, PartialEq)]
pub struct BandsMeasured {
    pub cells: Vec<BandCheck>,
    /// Splits of the seeds into halves, and the share with any cell out of its band.
    pub splits: usize,
    pub family_false_alarm: Option<f64>,
    /// α per cell: 0.05 / K.
    pub alpha: f64,
}

/// The bounds a metric's value lies in (a rate's [0, 1], a count's [0, ∞)).
fn bounds(metric: Metric) -> (f64, f64) {
    match metric.facets().kind {
        Kind::Rate => (0.0, 1.0),
        Kind::StepsTo | Kind::TrainingStep => (0.0, f64::INFINITY),
        Kind::Value => (f64::NEG_INFINITY, f64::INFINITY),
    }
}

/// The bless rule's band for the mean of a rerun of `rerun` seeds from `values`:
/// mean ± t(1 − α/2, n − 1)·s·√(1/n + 1/rerun), at least half a point for a rate and 1 % of the
/// mean otherwise, clipped to the metric's bounds.
pub fn blessed(metric: Metric, values: &[f64], alpha: f64, rerun: usize) -> [f64; 2] {
    let s = Summary::of(values);
    let n = values.len() as f64;
    let mut half = students_t_quantile(n - 1.0, 1.0 - alpha / 2.0)
        * s.sd
        * (1.0 / n + 1.0 / rerun as f64).sqrt();
    let least = if metric.is_rate() {
        0.005
    } else {
        0.01 * s.mean.abs()
    };
    half = half.max(least);
    let (lo, hi) = bounds(metric);
    [(s.mean - half).max(lo), (s.mean + half).min(hi)]
}

/// Every split of `n` items into a first half of `n / 2` (lexicographic), as index lists.
fn halves(n: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    for_each_subset(n, n / 2, |pick| out.push(pick.to_vec()));
    out
}

/// The smallest shift of the mean, in the direction `sign`, at which a rerun of `n` seeds of
/// spread `sd` falls outside `band` with probability 0.8 (normal approximation of the rerun's
/// mean); `None` where no shift within the metric's bounds does.
fn shift_for(
    band: [f64; 2],
    mean: f64,
    sd: f64,
    n: usize,
    sign: f64,
    metric: Metric,
) -> Option<f64> {
    let (lo, hi) = bounds(metric);
    let se = sd / (n as f64).sqrt();
    if se == 0.0 || !se.is_finite() {
        return None;
    }
    let z = Normal::new(0.0, 1.0).expect("a unit normal");
    let outside = |m: f64| z.cdf((band[0] - m) / se) + 1.0 - z.cdf((band[1] - m) / se);
    let limit = if sign > 0.0 { hi - mean } else { mean - lo };
    let limit = limit.min(1e9 * (1.0 + mean.abs()));
    if outside(mean + sign * limit) < 0.8 {
        return None;
    }
    let (mut a, mut b) = (0.0, limit);
    for _ in 0..100 {
        let mid = 0.5 * (a + b);
        if outside(mean + sign * mid) >= 0.8 {
            b = mid;
        } else {
            a = mid;
        }
    }
    Some(b)
}

/// The bands of `report`'s checked cells, measured over every split of their seeds.
pub fn measure(report: &Report) -> BandsMeasured {
    let (mut cells, values) = banded_cells(report);
    // K: the cells with a mean, as `bless` counts them (a convergence step some seed
    // did not reach has none).
    let measured = cells.iter().filter(|c| c.budget.is_none()).count();
    let alpha = crate::stats::seeds::ALPHA / measured.max(1) as f64;
    // The splits of the seeds every checked cell has (the profile's).
    let seeds = repro_experiment::runs::seeds(
        report
            .items
            .iter()
            .flat_map(|i| i.runs.iter().map(|r| &r.spec)),
    );
    let splits = if seeds.len() >= 4 {
        halves(seeds.len())
    } else {
        Vec::new()
    };
    let mut alarms = vec![0usize; cells.len()];
    let mut any = 0usize;
    for half in &splits {
        let first: Vec<u64> = half.iter().map(|&i| seeds[i]).collect();
        let mut out = false;
        for (k, (cell, per_seed)) in cells.iter().zip(&values).enumerate() {
            let (a, b): (Vec<_>, Vec<_>) = per_seed.iter().partition(|(s, _)| first.contains(s));
            if a.len() < 2 || b.is_empty() {
                continue;
            }
            let xa: Vec<f64> = a.iter().map(|(_, x)| *x).collect();
            let mean_b = b.iter().map(|(_, x)| *x).sum::<f64>() / b.len() as f64;
            let [lo, hi] = blessed(cell.metric, &xa, alpha, b.len());
            if mean_b < lo || mean_b > hi {
                alarms[k] += 1;
                out = true;
            }
        }
        any += usize::from(out);
    }
    for (cell, n) in cells.iter_mut().zip(&alarms) {
        if !splits.is_empty() && cell.seeds == seeds.len() && cell.budget.is_none() {
            cell.false_alarm = Some(*n as f64 / splits.len() as f64);
        }
    }
    BandsMeasured {
        family_false_alarm: (!splits.is_empty()).then(|| any as f64 / splits.len() as f64),
        splits: splits.len(),
        cells,
        alpha,
    }
}

/// Each checked cell of `report` with a band and a value, measured on its own seeds (a
/// convergence step some seed did not reach: its budget, no mean), with its per-seed values.
fn banded_cells(report: &Report) -> (Vec<BandCheck>, Vec<Vec<(u64, f64)>>) {
    let mut cells = Vec::new();
    let mut values: Vec<Vec<(u64, f64)>> = Vec::new();
    for t in &report.tables {
        let item = report.items[t.item].manifest.reproduces.paper.clone();
        for r in &t.rows {
            for c in &r.cells {
                let (Some(band), Some(ours)) = (c.band, c.ours.as_ref()) else {
                    continue;
                };
                if let (Verdict::NotConverged, Some((_, budget))) =
                    (c.verdict(), ours.not_converged)
                {
                    cells.push(BandCheck {
                        item: item.clone(),
                        row: r.row,
                        metric: c.metric,
                        band,
                        seeds: ours.per_seed.len(),
                        false_alarm: None,
                        shift_down: None,
                        shift_up: None,
                        budget: Some(budget),
                        spread: false,
                    });
                    values.push(Vec::new());
                    continue;
                }
                let per_seed: Vec<(u64, f64)> = ours
                    .per_seed
                    .iter()
                    .filter_map(|(s, x)| s.map(|s| (s, *x)))
                    .collect();
                let xs: Vec<f64> = per_seed.iter().map(|(_, x)| *x).collect();
                let s = Summary::of(&xs);
                cells.push(BandCheck {
                    item: item.clone(),
                    row: r.row,
                    metric: c.metric,
                    band,
                    seeds: xs.len(),
                    false_alarm: None,
                    shift_down: shift_for(band, s.mean, s.sd, xs.len(), -1.0, c.metric),
                    shift_up: shift_for(band, s.mean, s.sd, xs.len(), 1.0, c.metric),
                    budget: None,
                    spread: xs.len() >= 2 && s.sd > 0.0,
                });
                values.push(per_seed);
            }
        }
    }
    (cells, values)
}

impl BandCheck {
    /// Why it cannot fail, or fails on one side only, if so.
    pub fn blind_side(&self) -> Option<&'static str> {
        if let Some(budget) = self.budget {
            return Some(match self.band[0] <= 0.0 && self.band[1] >= budget as f64 {
                true => "cannot fail: it holds every step of the budget",
                false => "not converged within the budget: no mean to hold",
            });
        }
        if !self.spread {
            return Some("no spread among its seeds to size a shift from");
        }
        match (self.shift_down, self.shift_up) {
            (None, None) => Some("cannot fail"),
            (None, Some(_)) => Some("fails only upward"),
            (Some(_), None) => Some("fails only downward"),
            _ => None,
        }
    }
}

/// A profile's bands blessed afresh from its report: the bands file's text and what was done.
#[derive(Clone, Debug, PartialEq)]
pub struct Blessing {
    /// The bands file as it is to be written.
    pub text: String,
    /// The bands written afresh (the cells of the metrics asked for, or every checked cell).
    pub blessed: usize,
    /// The checked cells with a value (K), and those of them blessed by a prediction interval
    /// (two seeds or more; the rest are widened intervals).
    pub cells: usize,
    pub by_prediction: usize,
    /// α per cell: 0.05 / K.
    pub alpha: f64,
}

/// The header of a bands file blessed for the first time.
fn header(profile: &str) -> String {
    format!(
        "# The bands of the {profile} profile's checked cells ([low, high] by paper item, row and metric;\n\
         # a cell without one is not checked), blessed by `repro bands --profile {profile} --bless`.\n"
    )
}

/// The band of a cell of one seed (or none, a scripted row): its interval widened by half its
/// width and a floor per metric (no spread to predict a rerun from).
fn widened(metric: Metric, mean: f64, low: f64, high: f64) -> [f64; 2] {
    let floor = match metric {
        _ if metric.is_rate() => 0.05,
        Metric::ConvergenceStep => 0.25 * mean.abs() + 1000.0,
        _ => 0.2 * mean.abs() + 10.0,
    };
    let w = (high - low) / 2.0 + floor;
    let (lo, hi) = bounds(metric);
    [(low - w).max(lo), (high + w).min(hi)]
}

/// A band's bound as the bands file writes it: four decimals for a rate, one otherwise (a
/// number's shortest form, with a point).
fn written(metric: Metric, x: f64) -> String {
    let digits = if metric.is_rate() { 4 } else { 1 };
    let x: f64 = format!("{x:.digits$}").parse().expect("a formatted number");
    let x = if x == 0.0 { 0.0 } else { x };
    let text = format!("{x}");
    if text.contains(['.', 'e']) || !x.is_finite() {
        text
    } else {
        format!("{text}.0")
    }
}

/// The bands of `report`'s profile blessed afresh (`metrics`: only these, the rest kept as
/// `existing`, the bands as the profiles read them, has them): each checked cell with a value,
/// by the rule of docs/CHOICES.md. Two seeds or more: the prediction interval for the mean of a
/// rerun of as many, `blessed`, at α = 0.05 / K per cell (K the checked cells with a value:
/// Bonferroni, so a rerun of an unchanged profile leaves some band with probability at most
/// 5 %); fewer: the cell's interval `widened`. Items, rows and metrics in the manifests' order,
/// tables first; the first two comment lines of `existing_text` (the bands file as it is) kept
/// as the header.
pub fn bless(
    report: &Report,
    existing_text: &str,
    existing: &ProfileBands,
    metrics: &[Metric],
) -> Blessing {
    let mut bands = existing.clone();
    let (found, order) = checked_cells(report);
    let alpha = crate::stats::seeds::ALPHA / found.len().max(1) as f64;
    let (mut blessed_now, mut by_prediction) = (0, 0);
    for (stem, row, metric, v) in &found {
        let seeds: Vec<f64> = v
            .per_seed
            .iter()
            .filter(|(s, _)| s.is_some())
            .map(|(_, x)| *x)
            .collect();
        by_prediction += usize::from(seeds.len() >= 2);
        if !metrics.is_empty() && !metrics.contains(metric) {
            continue;
        }
        let band = if seeds.len() >= 2 {
            blessed(*metric, &seeds, alpha, seeds.len())
        } else {
            widened(*metric, v.estimate.mean, v.estimate.low, v.estimate.high)
        };
        let band = band.map(|x| written(*metric, x).parse().expect("a written number"));
        bands
            .entry(stem.clone())
            .or_default()
            .entry(*row)
            .or_default()
            .insert(*metric, band);
        blessed_now += 1;
    }
    let kept: Vec<&str> = existing_text
        .lines()
        .filter(|l| l.starts_with('#'))
        .take(2)
        .collect();
    let header = if kept.is_empty() {
        header(&report.profile)
    } else {
        kept.iter().map(|l| format!("{l}\n")).collect()
    };
    Blessing {
        text: header + &bands_text(&bands, &order),
        blessed: blessed_now,
        cells: found.len(),
        by_prediction,
        alpha,
    }
}

/// An item's stem and its checked cells (row, metric) in its manifest's order.
type Order = Vec<(String, Vec<(Row, Metric)>)>;

/// Every checked cell of `report` with a value (its item's stem, row, metric and value), in its
/// manifest's order of checks; and every item's checked cells, tables first, by number.
fn checked_cells(report: &Report) -> (Vec<(String, Row, Metric, &Value)>, Order) {
    let (mut found, mut order): (_, Vec<(String, _, Vec<_>)>) = (Vec::new(), Vec::new());
    for t in &report.tables {
        let manifest = &report.items[t.item].manifest;
        let stem = manifest.reproduces.stem();
        let cells = manifest.checks.iter().map(|c| (c.row, c.metric)).collect();
        order.push((stem.clone(), manifest.reproduces.item(), cells));
        for check in &manifest.checks {
            let value = t
                .rows
                .iter()
                .filter(|r| r.row == check.row)
                .flat_map(|r| &r.cells)
                .find(|c| c.metric == check.metric)
                .and_then(|c| c.ours.as_ref());
            let Some(v) = value else { continue };
            let e = &v.estimate;
            if [e.mean, e.low, e.high].iter().all(|x| x.is_finite()) {
                found.push((stem.clone(), check.row, check.metric, v));
            }
        }
    }
    order.sort_by_key(|(_, item, _)| *item);
    let order = order
        .into_iter()
        .map(|(stem, _, cells)| (stem, cells))
        .collect();
    (found, order)
}

/// `bands` as a bands file writes them, items, rows and metrics in `order` (an item, a row or a
/// metric without a band left out).
fn bands_text(bands: &ProfileBands, order: &Order) -> String {
    let mut text = String::new();
    for (stem, cells) in order {
        let Some(rows) = bands.get(stem).filter(|r| !r.is_empty()) else {
            continue;
        };
        let mut lines = String::new();
        let mut seen = Vec::new();
        for (row, _) in cells {
            if seen.contains(row) {
                continue;
            }
            seen.push(*row);
            let Some(metrics) = rows.get(row) else {
                continue;
            };
            let parts: Vec<String> = cells
                .iter()
                .filter(|(r, m)| r == row && metrics.contains_key(m))
                .map(|(_, m)| {
                    let [lo, hi] = metrics[m];
                    format!("{}: [{}, {}]", m.name(), written(*m, lo), written(*m, hi))
                })
                .collect();
            if !parts.is_empty() {
                lines += &format!("  {row}: {{{}}}\n", parts.join(", "));
            }
        }
        if !lines.is_empty() {
            text += &format!("{stem}:\n{lines}");
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The blessed band is the rule's (the Python script's before it, held to scipy): for [0.70, 0.72, 0.68, 0.71, 0.69] at α = 0.01 and
    /// a rerun of 5, mean 0.70 ± t(0.995, 4)·s·√(2/5): scipy's t.ppf(0.995, 4) = 4.604094,
    /// s = 0.0158114, so ± 0.0460409.
    #[test]
    fn a_band_is_the_bless_rule() {
        let [lo, hi] = blessed(
            Metric::TrackingSuccess,
            &[0.70, 0.72, 0.68, 0.71, 0.69],
            0.01,
            5,
        );
        assert!((lo - (0.70 - 0.0460409)).abs() < 1e-6 && (hi - (0.70 + 0.0460409)).abs() < 1e-6);
        // Clipped to a rate's bounds, and at least half a point wide each side.
        let [lo, hi] = blessed(Metric::CollisionRate, &[0.0, 0.0, 0.0], 0.01, 3);
        assert_eq!((lo, hi), (0.0, 0.005));
        assert_eq!(
            halves(4),
            vec![
                vec![0, 1],
                vec![0, 2],
                vec![0, 3],
                vec![1, 2],
                vec![1, 3],
                vec![2, 3]
            ]
        );
        assert_eq!(halves(10).len(), 252);
    }

    /// A band of the whole range cannot fail; a narrow one fails at a shift of a few standard
    /// errors (0.8 = Φ(z) at z ≈ 0.8416 past the edge).
    #[test]
    fn the_shift_a_band_detects() {
        let se = 0.01 / (10f64).sqrt();
        let up = shift_for([0.6, 0.8], 0.7, 0.01, 10, 1.0, Metric::TrackingSuccess).unwrap();
        assert!((up - (0.1 + 0.841_621 * se)).abs() < 1e-5, "{up}");
        assert_eq!(
            shift_for([0.0, 1.0], 0.7, 0.01, 10, 1.0, Metric::TrackingSuccess),
            None
        );
        assert_eq!(
            shift_for([0.0, 1.0], 0.7, 0.01, 10, -1.0, Metric::TrackingSuccess),
            None
        );
    }
}
