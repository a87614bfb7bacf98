//! The paper's claims under every reading: one row per claim, one column per profile whose store
//! exists (the report's own and the optional profiles beside it: the paper as printed, the
//! reference, the wider networks), each cell the claim's verdict with the ordered means; then
//! per claim whether the verdict is robust or which reading flips it. Pure: it reads the
//! claims the reports already decided.

use std::fmt::Write as _;

use polars::prelude::*;

use super::format::{claim_order, heading};
use super::{ClaimResult, ClaimVerdict, Report};
use crate::experiment::manifest::Metric;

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
        ClaimVerdict::OrderOnly => "order only",
        ClaimVerdict::NotReproduced => "not reproduced",
        ClaimVerdict::NotMeasured => "not measured",
        ClaimVerdict::Undefined => "undefined",
        ClaimVerdict::NotConverged => "not converged",
    }
}

/// Whether a verdict decides the claim (it was measured on every row).
fn decided(v: ClaimVerdict) -> bool {
    matches!(
        v,
        ClaimVerdict::Reproduced | ClaimVerdict::OrderOnly | ClaimVerdict::NotReproduced
    )
}

impl ClaimAcross<'_> {
    /// The decided readings: (profile, verdict).
    fn decided(&self) -> Vec<(&str, ClaimVerdict)> {
        self.readings
            .iter()
            .filter_map(|(p, c)| c.map(|c| (*p, c.verdict())))
            .filter(|(_, v)| decided(*v))
            .collect()
    }

    /// One line: robust (one verdict under every reading that decides it), or which readings
    /// flip it away from the first reading's verdict.
    pub fn robustness(&self) -> String {
        let decided = self.decided();
        let Some(&(first, verdict)) = decided.first() else {
            return "decided under no reading".to_string();
        };
        let flips: Vec<String> = decided
            .iter()
            .filter(|(_, v)| *v != verdict)
            .map(|(p, v)| format!("`{p}` ({})", verdict_word(*v)))
            .collect();
        if flips.is_empty() {
            format!(
                "robust: {} under every reading that decides it ({})",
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

/// A claim's cell: the verdict and the ordered means.
fn cell(c: &ClaimResult) -> String {
    format!("**{}**: {}", verdict_word(c.verdict()), claim_order(c))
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
         Each claim decided on the runs of every profile whose store exists, with the means in \
         the claimed order (largest first): `{}` is this report's; the others are its optional \
         readings (their reports say what each changes). A blank cell: the profile does not \
         make that item. `tables/claims-by-reading.csv` has the same cells.\n",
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
            heading(c.metric),
            c.item,
            cells.join(" | ")
        );
    }
    out.push('\n');
    for c in &across {
        let _ = writeln!(out, "- {} ({}): {}.", c.says, c.item, c.robustness());
    }
}

/// The CSV: one line per (claim, reading that has it).
pub fn csv(report: &Report) -> PolarsResult<String> {
    let (mut item, mut says, mut metric, mut profile) = (vec![], vec![], vec![], vec![]);
    let (mut verdict, mut order, mut robust) = (vec![], vec![], vec![]);
    for c in claims_across(report) {
        let line = c.robustness();
        for (p, r) in &c.readings {
            let Some(r) = r else { continue };
            item.push(c.item.clone());
            says.push(c.says.clone());
            metric.push(c.metric.name());
            profile.push(p.to_string());
            verdict.push(verdict_word(r.verdict()));
            order.push(
                r.order
                    .iter()
                    .map(|(row, v)| {
                        format!("{row}={}", v.as_ref().map_or(f64::NAN, |v| v.estimate.mean))
                    })
                    .collect::<Vec<_>>()
                    .join(";"),
            );
            robust.push(line.clone());
        }
    }
    let mut df = df!(
        "item" => item, "claim" => says, "metric" => metric, "profile" => profile,
        "verdict" => verdict, "means_in_claimed_order" => order, "across_readings" => robust,
    )?;
    super::csv::write(&mut df)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::manifest::Row;
    use crate::learn::agent::Algorithm;
    use crate::report::{Interval, Value};
    use crate::stats::Estimate;

    fn claim(means: &[f64]) -> ClaimResult {
        ClaimResult {
            item: 0,
            says: "a > b".into(),
            metric: Metric::CollisionRate,
            order: means
                .iter()
                .zip([Algorithm::Ddpg, Algorithm::Td3])
                .map(|(&mean, row)| {
                    let v = Value {
                        estimate: Estimate {
                            mean,
                            low: mean - 0.01,
                            high: mean + 0.01,
                        },
                        interval: Interval::Wilson,
                        counts: None,
                        per_seed: vec![],
                        not_converged: None,
                    };
                    (Row::Algorithm(row), Some(v))
                })
                .collect(),
        }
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
        let (apart, close, wrong) = (claim(&[0.5, 0.1]), claim(&[0.5, 0.495]), claim(&[0.1, 0.5]));
        let robust = across(vec![("reference", Some(&apart)), ("wide128", Some(&apart))]);
        assert_eq!(
            robust.robustness(),
            "robust: reproduced under every reading that decides it (2)"
        );
        let flipped = across(vec![
            ("reference", Some(&apart)),
            ("literal", None),
            ("wide128", Some(&wrong)),
            ("wide400", Some(&close)),
        ]);
        assert_eq!(
            flipped.robustness(),
            "reproduced under `reference`; flipped by `wide128` (not reproduced), `wide400` (order only)"
        );
        let none = across(vec![("reference", None)]);
        assert_eq!(none.robustness(), "decided under no reading");
        assert_eq!(
            cell(&wrong),
            "**not reproduced**: DDPG 10.00 % > TD3 50.00 %"
        );
    }
}
