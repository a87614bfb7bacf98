//! The figures, drawn with plotters into PNG (and one GIF) with an embedded DejaVu Sans font, so
//! that nothing depends on the machine's fonts:
//! - Figures 7 and 8: (a) EMA-smoothed episode reward and (b) EMA-smoothed target Q against
//!   env steps, one line per algorithm, the mean over seeds with a min–max band;
//! - Figures 9 and 10: the two-stage traces from each fixed start, three snapshots each
//!   (searching, just after detection, tracking), and an animation of one whole-period episode
//!   (`arena`);
//! - under each table, its seeds: each seed's value, the interval and the paper's (`seeds`).

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use super::data::{Curve, DataError, ItemData};

pub(super) const FONT: &str = "sans-serif";

fn font() {
    static REGISTER: Once = Once::new();
    REGISTER.call_once(|| {
        register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
            .unwrap_or_else(|_| panic!("the embedded DejaVu Sans font is valid"));
    });
}

/// Line colours by algorithm, chosen to stay apart in greyscale (luminance ≈ 0, 0.35, 0.62)
/// and for colour-blind readers (Okabe–Ito), with TD3 also dashed.
fn style_of(algorithm: &str) -> (RGBColor, &'static str, bool) {
    match algorithm {
        "ddpg" => (RGBColor(0, 0, 0), "DDPG", false),
        "td3" => (RGBColor(230, 159, 0), "TD3", true),
        _ => (RGBColor(0, 114, 178), "DDPG-3C", false),
    }
}

fn draw_error(file: &Path, e: impl std::fmt::Display) -> DataError {
    DataError {
        file: file.to_path_buf(),
        message: format!("drawing: {e}"),
    }
}

/// Draws into a temporary file beside `file` and renames it into place.
pub(super) fn atomic_draw(
    file: &Path,
    draw: impl FnOnce(&Path) -> Result<(), Box<dyn std::error::Error>>,
) -> Result<(), DataError> {
    font();
    if let Some(dir) = file.parent() {
        std::fs::create_dir_all(dir).map_err(|e| draw_error(file, e))?;
    }
    let ext = file.extension().unwrap_or_default().to_string_lossy();
    let tmp = file.with_extension(format!("tmp.{ext}"));
    let result = draw(&tmp)
        .map_err(|e| draw_error(file, e))
        .and_then(|()| std::fs::rename(&tmp, file).map_err(|e| draw_error(file, e)));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// A curve's value at each grid step: the last smoothed point at or before it.
fn sample_at(curve: &Curve, grid: &[f64]) -> Vec<Option<f64>> {
    let mut i = 0;
    grid.iter()
        .map(|&x| {
            while i < curve.steps.len() && curve.steps[i] as f64 <= x {
                i += 1;
            }
            (i > 0).then(|| curve.smoothed[i - 1])
        })
        .collect()
}

/// One algorithm's line: (step, mean, min, max) over seeds where every seed has a point.
fn band(curves: &[&Curve], total: u64) -> Vec<(f64, f64, f64, f64)> {
    let grid: Vec<f64> = (0..=400).map(|i| total as f64 * i as f64 / 400.0).collect();
    let sampled: Vec<Vec<Option<f64>>> = curves.iter().map(|c| sample_at(c, &grid)).collect();
    grid.iter()
        .enumerate()
        .filter_map(|(g, &x)| {
            let ys: Option<Vec<f64>> = sampled.iter().map(|s| s[g]).collect();
            let ys = ys?;
            let mean = ys.iter().sum::<f64>() / ys.len() as f64;
            let lo = ys.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            Some((x, mean, lo, hi))
        })
        .collect()
}

/// A tick label without float noise: 20 for 20.0, 0.3 for 0.30000000000000004.
pub(super) fn tick(v: &f64) -> String {
    format!("{}", (v * 1e6).round() / 1e6)
}

type Lines = Vec<(String, Vec<(f64, f64, f64, f64)>)>;

fn curve_panel(
    area: &DrawingArea<BitMapBackend, Shift>,
    caption: &str,
    y_desc: &str,
    lines: &Lines,
    total: u64,
) -> Result<(), Box<dyn std::error::Error>> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, pts) in lines {
        for &(_, _, a, b) in pts {
            lo = lo.min(a);
            hi = hi.max(b);
        }
    }
    if !lo.is_finite() {
        (lo, hi) = (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-6);
    let scale = if total >= 1_000_000 { 1e6 } else { 1e3 };
    let unit = if scale == 1e6 { "M" } else { "k" };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 24))
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(72)
        .build_cartesian_2d(0.0..total as f64 / scale, (lo - pad)..(hi + pad))?;
    chart
        .configure_mesh()
        .x_desc(format!("env steps ({unit})"))
        .y_desc(y_desc)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 18))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (algorithm, pts) in lines {
        let (colour, _, dashed) = style_of(algorithm);
        let mut outline: Vec<(f64, f64)> = pts.iter().map(|p| (p.0 / scale, p.3)).collect();
        outline.extend(pts.iter().rev().map(|p| (p.0 / scale, p.2)));
        chart.draw_series(std::iter::once(Polygon::new(
            outline,
            colour.mix(0.18).filled(),
        )))?;
        let mean: Vec<(f64, f64)> = pts.iter().map(|p| (p.0 / scale, p.1)).collect();
        let style = colour.stroke_width(3);
        if dashed {
            chart.draw_series(DashedLineSeries::new(mean, 12, 6, style))?;
        } else {
            chart.draw_series(LineSeries::new(mean, style))?;
        }
    }
    Ok(())
}

/// The algorithms' legend in one row, drawn in the header above the panels, where it covers no
/// curve.
fn legend_row(
    area: &DrawingArea<BitMapBackend, Shift>,
    algorithms: &[&str],
    x0: i32,
) -> Result<(), Box<dyn std::error::Error>> {
    for (i, a) in algorithms.iter().enumerate() {
        let (colour, label, dashed) = style_of(a);
        let x = x0 + 150 * i as i32;
        let style = colour.stroke_width(3);
        if dashed {
            area.draw(&PathElement::new(vec![(x, 20), (x + 12, 20)], style))?;
            area.draw(&PathElement::new(vec![(x + 20, 20), (x + 32, 20)], style))?;
        } else {
            area.draw(&PathElement::new(vec![(x, 20), (x + 32, 20)], style))?;
        }
        area.draw(&Text::new(label, (x + 40, 10), (FONT, 20)))?;
    }
    Ok(())
}

/// Figures 7 and 8: (a) reward and (b) target Q, one PNG with both panels.
pub fn training_curves(item: &ItemData, file: &Path) -> Result<bool, DataError> {
    let mut algorithms: Vec<_> = item.runs.iter().map(|r| r.spec.train.algorithm).collect();
    algorithms.dedup();
    if algorithms.is_empty() {
        return Ok(false);
    }
    let total = item
        .runs
        .iter()
        .map(|r| r.spec.train.steps)
        .max()
        .unwrap_or(1);
    let lines = |q: bool| -> Lines {
        algorithms
            .iter()
            .map(|&a| {
                let curves: Vec<&Curve> = item
                    .runs
                    .iter()
                    .filter(|r| r.spec.train.algorithm == a)
                    .map(|r| if q { &r.q } else { &r.reward })
                    .collect();
                (a.name().to_string(), band(&curves, total))
            })
            .collect()
    };
    let (reward, q) = (lines(false), lines(true));
    let seeds = item
        .runs
        .iter()
        .filter(|r| r.spec.train.algorithm == algorithms[0])
        .count();
    let task = item.runs[0].spec.train.task.name();
    let paper = &item.manifest.reproduces.paper;
    atomic_draw(file, |tmp| {
        let root = BitMapBackend::new(tmp, (1600, 620)).into_drawing_area();
        root.fill(&WHITE)?;
        let (top, body) = root.split_vertically(40);
        let spread = if seeds > 1 {
            format!("mean over {seeds} seeds, band min–max")
        } else {
            "one seed".to_string()
        };
        top.draw(&Text::new(
            format!("{paper}, {task} stage: {spread}; EMA s = 0.95 (Eq. 19)"),
            (16, 10),
            (FONT, 20),
        ))?;
        let names: Vec<&str> = algorithms.iter().map(|a| a.name()).collect();
        legend_row(&top, &names, 1120)?;
        let panels = body.split_evenly((1, 2));
        curve_panel(
            &panels[0],
            "(a) episode reward",
            "episode return",
            &reward,
            total,
        )?;
        curve_panel(&panels[1], "(b) target Q", "mean target value y", &q, total)?;
        root.present()?;
        Ok(())
    })?;
    Ok(true)
}

mod arena;
mod seeds;
pub use arena::{animation, episode, trajectories};
pub use seeds::{has_seeds, per_seed, per_seed_file};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_are_sampled_on_one_grid_and_banded() {
        let a = Curve {
            steps: vec![100, 200],
            smoothed: vec![1.0, 3.0],
        };
        let b = Curve {
            steps: vec![50, 150],
            smoothed: vec![5.0, 7.0],
        };
        // Before a seed's first episode there is no point; after it, its last value holds.
        assert_eq!(
            sample_at(&a, &[0.0, 100.0, 150.0, 250.0]),
            [None, Some(1.0), Some(1.0), Some(3.0)]
        );
        let pts = band(&[&a, &b], 400);
        assert_eq!(pts.first(), Some(&(100.0, 3.0, 1.0, 5.0)));
        assert_eq!(pts.last(), Some(&(400.0, 5.0, 3.0, 7.0)));
        assert_eq!(tick(&0.30000000000000004), "0.3");
    }
}
