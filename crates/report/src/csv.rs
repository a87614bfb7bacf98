//! The tables as CSV, written with polars: one line per cell, and one per seed of each cell.

use polars::prelude::*;

use super::{Interval, Table};

/// The CSV of a table (one line per cell) and of its per-seed values.
pub fn table(t: &Table) -> PolarsResult<(String, String)> {
    let (mut row, mut metric, mut scripted) = (vec![], vec![], vec![]);
    let (mut paper, mut mean, mut low, mut high) = (vec![], vec![], vec![], vec![]);
    let (mut interval, mut count, mut of) = (vec![], vec![], vec![]);
    let (mut band_low, mut band_high, mut verdict) = (vec![], vec![], vec![]);
    let (mut pb_low, mut pb_high, mut agreement) = (vec![], vec![], vec![]);
    let (mut s_row, mut s_metric, mut s_seed, mut s_value) = (vec![], vec![], vec![], vec![]);
    for r in &t.rows {
        for c in &r.cells {
            row.push(r.row.name());
            metric.push(c.metric.name());
            scripted.push(r.row.is_scripted());
            paper.push(c.paper);
            let v = c.ours.as_ref();
            mean.push(v.map(|v| v.estimate.mean));
            low.push(v.map(|v| v.estimate.low));
            high.push(v.map(|v| v.estimate.high));
            interval.push(v.map(|v| match v.interval {
                Interval::Wilson => "wilson over episodes".to_string(),
                Interval::Seeds(n) => format!("student t over {n} seeds"),
            }));
            count.push(v.and_then(|v| v.counts.map(|c| c.0)));
            of.push(v.and_then(|v| v.counts.map(|c| c.1)));
            band_low.push(c.band.map(|b| b[0]));
            band_high.push(c.band.map(|b| b[1]));
            verdict.push(c.verdict().word());
            pb_low.push(c.paper_band.map(|b| b[0]));
            pb_high.push(c.paper_band.map(|b| b[1]));
            agreement.push(c.agreement().word());
            for (seed, x) in v.map_or(&[][..], |v| &v.per_seed[..]) {
                s_row.push(r.row.name());
                s_metric.push(c.metric.name());
                s_seed.push(*seed);
                s_value.push(*x);
            }
        }
    }
    // The profile's band under a fixed name (the profile is the report's), so that the paper
    // profile's band and the paper's band never share a column name.
    let mut cells = df!(
        "row" => row, "metric" => metric, "scripted" => scripted, "paper" => paper,
        "mean" => mean, "low" => low, "high" => high, "interval" => interval,
        "count" => count, "episodes" => of,
        "profile_band_low" => band_low, "profile_band_high" => band_high,
        "verdict" => verdict, "paper_band_low" => pb_low, "paper_band_high" => pb_high,
        "agreement_with_paper" => agreement,
    )?;
    let mut seeds = df!(
        "row" => s_row, "metric" => s_metric, "seed" => s_seed, "value" => s_value,
    )?;
    Ok((write(&mut cells)?, write(&mut seeds)?))
}

pub(super) fn write(df: &mut DataFrame) -> PolarsResult<String> {
    let mut buf = Vec::new();
    CsvWriter::new(&mut buf).include_header(true).finish(df)?;
    Ok(String::from_utf8(buf).expect("polars writes UTF-8"))
}
