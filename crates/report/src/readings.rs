//! The paper's claims under every reading: one row per claim, one column per profile whose store
//! exists (the report's own and the optional profiles beside it: the paper as printed, the
//! reference, the wider networks), each cell the claim's verdict with the ordered means; then
//! per claim whether the verdict is robust or which reading flips it. Pure: it reads the
//! claims the reports already decided.

use std::fmt::Write as _;

use polars::prelude::*;

use super::format::{claim_order, fmt_p};
use super::{ClaimResult, ClaimVerdict, Report};
use repro_experiment::manifest::Metric;

/// One claim, decided under each reading that has the item.
pub struct ClaimAcross<'a> {
    /// The paper item ("Table 6") and the claim in the paper's words.
    pub item: String,
    pub says: String,
    pub metric: Metric,
    /// (profile, the claim decided on that profile's runs), in column order; `None` where the
    /// profile does not define the item.
    pub readings: Vec<(&'a str, Option<&'a ClaimResult>)>,
}

/// The readings in column order: the report's own profile, then those beside it.
fn profiles(report: &Report) -> Vec<&Report> {
    std::iter::once(report).chain(&report.beside).collect()
}

/// Every claim of `report`, decided under each of its readings.
pub fn claims_across(report: &Report) -> Vec<ClaimAcross<'_>> {
    let readings = profiles(report);
    report
        .claims
        .iter()
        .map(|c| {
            let path = &report.items[c.item].manifest_path;
            ClaimAcross {
                item: report.items[c.item].manifest.reproduces.paper.clone(),
                says: c.says.clone(),
                metric: c.metric,
                readings: readings
                    .iter()
                    .map(|r| {
                        let same = r
                            .claims
                            .iter()
                            .find(|o| &r.items[o.item].manifest_path == path && o.says == c.says);
                        (r.profile.as_str(), same)
                    })
                    .collect(),
            }
        })
        .collect()
}

/// A verdict as one word.
pub fn verdict_word(v: ClaimVerdict) -> &'static str {
    match v {
        ClaimVerdict::Reproduced => "reproduced",
        ClaimVerdict::Contradicted => "contradicted",
        ClaimVerdict::Undecided => "undecided",
        ClaimVerdict::NotMeasured => "not measured",
        ClaimVerdict::Undefined => "undefined",
        ClaimVerdict::NotConverged => "not converged",
    }
}

impl ClaimAcross<'_> {
    /// The decided readings: (profile, verdict).
    fn decided(&self) -> Vec<(&str, ClaimVerdict)> {
        self.readings
            .iter()
            .filter_map(|(p, c)| c.map(|c| (*p, c.verdict())))
            .filter(|(_, v)| v.tested())
            .collect()
    }

    /// One line: robust (one verdict under every reading that tests it), or which readings
    /// flip it away from the first reading's verdict.
    pub fn robustness(&self) -> String {
        let decided = self.decided();
        let Some(&(first, verdict)) = decided.first() else {
            return "tested under no reading".to_string();
        };
        let flips: Vec<String> = decided
            .iter()
            .filter(|(_, v)| *v != verdict)
            .map(|(p, v)| format!("`{p}` ({})", verdict_word(*v)))
            .collect();
        if flips.is_empty() {
            format!(
                "robust: {} under every reading that tests it ({})",
                verdict_word(verdict),
                decided.len()
            )
        } else {
            format!(
                "{} under `{first}`; flipped by {}",
                verdict_word(verdict),
                flips.join(", ")
            )
        }
    }
}

/// A claim's cell: the verdict, the seeds, the ordered means and each pair's answer with its
/// p-value after Holm's adjustment.
fn cell(c: &ClaimResult) -> String {
    let mut s = format!("**{}**", verdict_word(c.verdict()));
    if c.verdict().tested() {
        let _ = write!(s, " at {}", repro_io::count_of(c.seeds(), "seed"));
    }
    let _ = write!(s, ": {}", claim_order(c));
    for p in &c.pairs {
        let _ = write!(
            s,
            "; {} > {} {}",
            p.higher.label(),
            p.lower.label(),
            p.answer.word()
        );
        if let Some(holm) = p.p_holm {
            let _ = write!(s, " ({})", fmt_p(holm));
        }
    }
    s
}

/// The markdown section.
pub fn markdown(report: &Report, out: &mut String) {
    let across = claims_across(report);
    let names: Vec<&str> = profiles(report)
        .iter()
        .map(|r| r.profile.as_str())
        .collect();
    let _ = writeln!(
        out,
        "\n## The claims under every reading\n\n\
         Each claim decided on the runs of every profile whose store exists, by the same \
         seed-level tests as above, with the means in the claimed order (largest first) and each \
         pair's answer with its Holm-adjusted p-value: `{}` is this report's; the others are its \
         optional readings (their reports say what each changes). A blank cell: the profile does \
         not make that item. `tables/claims-by-reading.csv` has one line per claim, reading and \
         pair, with the test, its statistic, the probability of improvement and the seeds \
         needed.\n",
        report.profile
    );
    let _ = writeln!(
        out,
        "| claim | item | {} |\n|---|---|{}",
        names
            .iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(" | "),
        "---|".repeat(names.len())
    );
    for c in &across {
        let cells: Vec<String> = c
            .readings
            .iter()
            .map(|(_, r)| r.map(cell).unwrap_or_default())
            .collect();
        let _ = writeln!(
            out,
            "| {} ({}) | {} | {} |",
            c.says,
            c.metric.heading(),
            c.item,
            cells.join(" | ")
        );
    }
    out.push('\n');
    for c in &across {
        let _ = writeln!(out, "- {} ({}): {}.", c.says, c.item, c.robustness());
    }
}

/// Each claim's pairs' p-values of report `r`, adjusted by Benjamini–Hochberg over every tested
/// pair of the report (its family; the headline's), by claim and pair.
fn bh_of(r: &Report) -> Vec<Vec<Option<f64>>> {
    let raw: Vec<f64> = r
        .claims
        .iter()
        .flat_map(|c| c.pairs.iter().filter_map(|p| p.test.map(|t| t.p)))
        .collect();
    let mut adjusted = crate::stats::seeds::benjamini_hochberg(&raw).into_iter();
    r.claims
        .iter()
        .map(|c| {
            c.pairs
                .iter()
                .map(|p| p.test.map(|_| adjusted.next().expect("one per test")))
                .collect()
        })
        .collect()
}

/// The CSV: one line per (claim, reading that has it, pair of the claim's order: its
/// neighbouring pairs, which decide it, then the others, `pair_of` saying which; one line with
/// Where reading `name`'s claim `r` lies among `reports`: its report and its index there.
fn place_of(reports: &[&Report], name: &str, r: &ClaimResult) -> (usize, usize) {
    reports
        .iter()
        .enumerate()
        .find_map(|(k, rep)| {
            (rep.profile == name)
                .then(|| rep.claims.iter().position(|o| std::ptr::eq(o, r)))
                .flatten()
                .map(|at| (k, at))
        })
        .expect("a reading is one of the reports' claims")
}

/// A claim's pairs as the CSV lists them: its own (neighbours), then the others its order
/// implies (beyond, issue 49); one empty line for a claim without a pair.
fn pairs_of(r: &ClaimResult) -> Vec<(Option<&super::Pair>, &'static str)> {
    if r.pairs.is_empty() {
        return vec![(None, "")];
    }
    r.pairs
        .iter()
        .map(|x| (Some(x), "neighbours"))
        .chain(r.beyond.iter().map(|x| (Some(x), "beyond")))
        .collect()
}

/// empty pair fields where the claim could not be tested).
pub fn csv(report: &Report) -> PolarsResult<String> {
    let (mut item, mut says, mut metric, mut profile) = (vec![], vec![], vec![], vec![]);
    let (mut verdict, mut order, mut robust, mut seeds) = (vec![], vec![], vec![], vec![]);
    let (mut pair, mut answer, mut test, mut t, mut df) = (vec![], vec![], vec![], vec![], vec![]);
    let (mut p, mut p_holm, mut poi, mut poi_low, mut poi_high) =
        (vec![], vec![], vec![], vec![], vec![]);
    let (mut needed_ours, mut needed_paper) = (vec![], vec![]);
    let (mut kind, mut diff, mut diff_low, mut diff_high) = (vec![], vec![], vec![], vec![]);
    let (mut paper_diff, mut perm) = (vec![], vec![]);
    let (mut p_bh, mut stability) = (vec![], vec![]);
    let reports = profiles(report);
    let families: Vec<Vec<Vec<Option<f64>>>> = reports.iter().map(|r| bh_of(r)).collect();
    for c in claims_across(report) {
        let line = c.robustness();
        for (name, r) in &c.readings {
            let Some(r) = r else { continue };
            // The reading's report and the claim's place in it: its family and its stability.
            let (k, at) = place_of(&reports, name, r);
            let kept = reports[k].stability.get(at).copied().flatten();
            for (j, (x, which)) in pairs_of(r).into_iter().enumerate() {
                kind.push(which);
                // Neighbouring pairs come first: their index is the pair's.
                p_bh.push(
                    (which == "neighbours")
                        .then(|| families[k][at][j])
                        .flatten(),
                );
                stability.push(kept.map(|(kept, n)| format!("{kept}/{n}")));
                let d = x.and_then(|x| x.difference.as_ref());
                diff.push(d.map(|d| d.mean));
                diff_low.push(d.map(|d| d.low));
                diff_high.push(d.map(|d| d.high));
                paper_diff.push(x.and_then(|x| x.paper_difference));
                perm.push(x.and_then(|x| x.permutation_p));
                item.push(c.item.clone());
                says.push(c.says.clone());
                metric.push(c.metric.name());
                profile.push(name.to_string());
                verdict.push(verdict_word(r.verdict()));
                seeds.push(r.seeds() as u64);
                order.push(
                    r.order
                        .iter()
                        .map(|(row, v, _)| {
                            format!("{row}={}", v.as_ref().map_or(f64::NAN, |v| v.estimate.mean))
                        })
                        .collect::<Vec<_>>()
                        .join(";"),
                );
                robust.push(line.clone());
                pair.push(x.map(|x| format!("{}>{}", x.higher, x.lower)));
                answer.push(x.map(|x| x.answer.word()));
                test.push(x.and_then(|x| x.test).map(|t| t.kind.name()));
                t.push(x.and_then(|x| x.test).map(|t| t.t));
                df.push(x.and_then(|x| x.test).map(|t| t.df));
                p.push(x.and_then(|x| x.test).map(|t| t.p));
                p_holm.push(x.and_then(|x| x.p_holm));
                poi.push(x.map(|x| x.improvement.mean));
                poi_low.push(x.map(|x| x.improvement.low));
                poi_high.push(x.map(|x| x.improvement.high));
                needed_ours.push(x.and_then(|x| x.seeds_observed));
                needed_paper.push(x.and_then(|x| x.seeds_paper));
            }
        }
    }
    let mut df = df!(
        "item" => item, "claim" => says, "metric" => metric, "profile" => profile,
        "verdict" => verdict, "seeds" => seeds, "means_in_claimed_order" => order,
        "pair" => pair, "pair_of" => kind, "answer" => answer, "test" => test, "t" => t,
        "df" => df, "p" => p, "permutation_p" => perm, "p_holm" => p_holm,
        "difference" => diff, "difference_low" => diff_low, "difference_high" => diff_high,
        "paper_difference" => paper_diff, "p_bh_report" => p_bh,
        "stability_leave_one_out" => stability, "probability_of_improvement" => poi, "poi_low" => poi_low,
        "poi_high" => poi_high, "seeds_to_decide_ours" => needed_ours,
        "seeds_to_decide_paper" => needed_paper, "across_readings" => robust,
    )?;
    super::csv::write(&mut df)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::seeds::t_interval;
    use crate::{Interval, Value};
    use repro_experiment::manifest::Row;
    use repro_learn::learn::agent::Algorithm;

    /// A claim "DDPG > TD3" decided on these per-seed values of the two rows.
    fn claim(ddpg: &[f64], td3: &[f64]) -> ClaimResult {
        let value = |xs: &[f64]| Value {
            estimate: t_interval(xs, Some([0.0, 1.0])),
            interval: Interval::Seeds(xs.len()),
            counts: None,
            per_seed: xs
                .iter()
                .enumerate()
                .map(|(s, &x)| (Some(s as u64), x))
                .collect(),
            not_converged: None,
        };
        let order = [(Algorithm::Ddpg, ddpg), (Algorithm::Td3, td3)]
            .into_iter()
            .map(|(a, xs)| (Row::Algorithm(a), Some(value(xs)), None))
            .collect();
        ClaimResult::decide(0, "Table 6", "a > b".into(), Metric::CollisionRate, order)
    }

    fn across<'a>(readings: Vec<(&'a str, Option<&'a ClaimResult>)>) -> ClaimAcross<'a> {
        ClaimAcross {
            item: "Table 6".into(),
            says: "a > b".into(),
            metric: Metric::CollisionRate,
            readings,
        }
    }

    #[test]
    fn a_claim_is_robust_or_names_the_readings_that_flip_it() {
        let apart = claim(&[0.50, 0.51, 0.49], &[0.10, 0.11, 0.09]);
        let close = claim(&[0.50, 0.30, 0.40], &[0.45, 0.35, 0.38]);
        let wrong = claim(&[0.10, 0.11, 0.09], &[0.50, 0.51, 0.49]);
        assert_eq!(
            (apart.verdict(), close.verdict(), wrong.verdict()),
            (
                ClaimVerdict::Reproduced,
                ClaimVerdict::Undecided,
                ClaimVerdict::Contradicted
            )
        );
        let robust = across(vec![("reference", Some(&apart)), ("wide128", Some(&apart))]);
        assert_eq!(
            robust.robustness(),
            "robust: reproduced under every reading that tests it (2)"
        );
        let flipped = across(vec![
            ("reference", Some(&apart)),
            ("literal", None),
            ("wide128", Some(&wrong)),
            ("wide400", Some(&close)),
        ]);
        assert_eq!(
            flipped.robustness(),
            "reproduced under `reference`; flipped by `wide128` (contradicted), `wide400` (undecided)"
        );
        let none = across(vec![("reference", None)]);
        assert_eq!(none.robustness(), "tested under no reading");
        assert_eq!(
            cell(&wrong),
            "**contradicted** at 3 seeds: DDPG 10.00 % > TD3 50.00 %; DDPG > TD3 contradicted (p < 0.001)"
        );
    }
}
