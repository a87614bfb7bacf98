//! A table's seeds as a picture (issue 33): one panel per column, one position per row, each
//! training seed's value as a dot, the seed-level 95 % interval as a bar with the mean, and the
//! paper's value as a red dashed line across the row's position. Where a reader would rather look
//! than read: how far apart the seeds are, and whether the paper's value is among them.

use std::path::Path;

use plotters::prelude::*;

use super::{atomic_draw, tick, DataError, FONT};
use crate::format::row_label;
use crate::Table;

/// The paper's value.
const PAPER: RGBColor = RGBColor(213, 94, 0);
/// Our seeds, interval and mean.
const OURS: RGBColor = RGBColor(0, 114, 178);

/// The file of a table's per-seed figure under the profile's folder.
pub fn per_seed_file(stem: &str) -> String {
    format!("{}/{stem}-seeds.png", repro_store::layout::FIGURES_DIR)
}

/// Whether `table` has a per-seed figure: some learned row has a seed's value.
pub fn has_seeds(table: &Table) -> bool {
    table.rows.iter().filter(|r| !r.row.is_scripted()).any(|r| {
        r.cells
            .iter()
            .any(|c| c.ours.as_ref().is_some_and(|v| !v.per_seed.is_empty()))
    })
}

/// Draws `table`'s per-seed figure into `file` (where `has_seeds`).
pub fn per_seed(table: &Table, title: &str, file: &Path) -> Result<(), DataError> {
    let rows: Vec<_> = table.rows.iter().filter(|r| !r.row.is_scripted()).collect();
    let panels = table.columns.len();
    atomic_draw(file, |tmp| {
        let root = BitMapBackend::new(tmp, (420 * panels as u32 + 40, 440)).into_drawing_area();
        root.fill(&WHITE)?;
        let (top, body) = root.split_vertically(36);
        top.draw(&Text::new(
            format!(
                "{title}: each training seed (dot), the mean with its 95 % t interval over \
                 seeds (bar), the paper's value (orange dashes)"
            ),
            (16, 8),
            (FONT, 18),
        ))?;
        for (col, area) in body.split_evenly((1, panels)).iter().enumerate() {
            panel(area, table, &rows, col)?;
        }
        root.present()?;
        Ok(())
    })
}

/// Column `col` of `table` drawn in `area`: each row's seeds, its mean and interval, the
/// paper's value.
fn panel(
    area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    table: &Table,
    rows: &[&crate::Row],
    col: usize,
) -> Result<(), Box<dyn std::error::Error>> {
    let metric = table.columns[col];
    let scale = if metric.is_rate() { 100.0 } else { 1.0 };
    let mut ys: Vec<f64> = Vec::new();
    for r in rows {
        let c = &r.cells[col];
        ys.extend(c.paper);
        if let Some(v) = &c.ours {
            ys.extend(v.per_seed.iter().map(|(_, x)| *x));
            ys.extend([v.estimate.low, v.estimate.high]);
        }
    }
    ys.retain(|y| y.is_finite());
    let lo = ys.iter().copied().fold(f64::INFINITY, f64::min) * scale;
    let hi = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max) * scale;
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let pad = ((hi - lo) * 0.08).max(1e-6);
    let labels: Vec<String> = rows.iter().map(|r| row_label(r.row)).collect();
    let mut chart = ChartBuilder::on(area)
        .caption(metric.heading(), (FONT, 18))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(-0.5..rows.len() as f64 - 0.5, (lo - pad)..(hi + pad))?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(rows.len())
        .x_label_formatter(&|x| {
            let i = x.round();
            if (x - i).abs() < 1e-9 && i >= 0.0 {
                labels.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_desc(if metric.is_rate() { "%" } else { "" })
        .y_label_formatter(&tick)
        .label_style((FONT, 15))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (i, r) in rows.iter().enumerate() {
        seeds_of_row(&mut chart, i as f64, &r.cells[col], scale)?;
    }
    Ok(())
}

/// One row's cell at `x`: the paper's value (dashes), each seed (a dot), our mean and its
/// interval (a bar).
fn seeds_of_row(
    chart: &mut ChartContext<
        BitMapBackend,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    x: f64,
    c: &crate::Cell,
    scale: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    if let Some(p) = c.paper {
        chart.draw_series(DashedLineSeries::new(
            [(x - 0.4, p * scale), (x + 0.4, p * scale)],
            8,
            5,
            PAPER.stroke_width(3),
        ))?;
    }
    let Some(v) = &c.ours else {
        return Ok(());
    };
    let n = v.per_seed.len().max(1) as f64;
    chart.draw_series(v.per_seed.iter().enumerate().map(|(k, (_, y))| {
        // Spread the dots a little left to right so that equal values stay visible.
        let dx = 0.3 * (k as f64 / n - 0.5);
        Circle::new((x - 0.12 + dx, y * scale), 4, OURS.mix(0.7).filled())
    }))?;
    let e = &v.estimate;
    if e.mean.is_finite() {
        let (bar, mean) = (OURS.stroke_width(2), OURS.stroke_width(3));
        let at = x + 0.2;
        chart.draw_series([
            PathElement::new(vec![(at, e.low * scale), (at, e.high * scale)], bar),
            PathElement::new(
                vec![(at - 0.06, e.low * scale), (at + 0.06, e.low * scale)],
                bar,
            ),
            PathElement::new(
                vec![(at - 0.06, e.high * scale), (at + 0.06, e.high * scale)],
                bar,
            ),
            PathElement::new(
                vec![(at - 0.1, e.mean * scale), (at + 0.1, e.mean * scale)],
                mean,
            ),
        ])?;
    }
    Ok(())
}
