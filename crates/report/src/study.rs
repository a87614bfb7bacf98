//! The learning study's figure (`scripts/learning_study.sh`, docs/LEARNING.md): per variant, the
//! evaluation metrics of its snapshots against env steps. Read from the study's CSV, one row per
//! (variant, snapshot); drawn with plotters like the paper's figures.

use std::collections::BTreeMap;
use std::path::Path;

use plotters::prelude::*;
use polars::prelude::*;

use super::data::DataError;
use super::figures::{atomic_draw, tick, FONT};

/// The most variants one figure draws (its legend grows a row each).
const MAX_VARIANTS: usize = 100;
/// The largest env-step count a row may have.
const MAX_STEPS: f64 = 1e10;
/// The largest value a metric may have to be drawn (returns are at most ~1e6 here).
const MAX_VALUE: f64 = 1e9;

/// One variant's points: env steps and the value of each panel's metric there.
type Series = BTreeMap<String, Vec<(f64, [f64; 3])>>;

/// The panels of a task: (CSV column, title).
fn panels(task: &str) -> [(&'static str, &'static str); 3] {
    if task == "search" {
        [
            ("coverage", "coverage rate"),
            ("collision_rate", "collision rate"),
            ("mean_return", "mean return"),
        ]
    } else {
        [
            (
                "tracking_success",
                "tracking success (last 50 steps within 20 m)",
            ),
            (
                "reached_any",
                "reached (within 20 m for 10 steps; a later collision included)",
            ),
            ("collision_rate", "collision rate"),
        ]
    }
}

/// A study row's values are drawable: its steps a count of env steps, each panel's value
/// bounded, a rate from 0 to 1 (what is wrong, else).
fn check_row(task: &str, steps: f64, values: [f64; 3]) -> Result<(), String> {
    if !(0.0..=MAX_STEPS).contains(&steps) {
        return Err(format!(
            "steps {steps} is not a count of env steps from 0 to {MAX_STEPS}"
        ));
    }
    for (value, (column, _)) in values.iter().zip(panels(task)) {
        if value.is_infinite() || value.abs() > MAX_VALUE {
            return Err(format!(
                "{column} {value} is not a value to draw (at most {MAX_VALUE} in size)"
            ));
        }
        // A rate is a share of episodes: 2.5 or −1 is no rate, never drawn clipped.
        if column != "mean_return" && !(0.0..=1.0).contains(value) && !value.is_nan() {
            return Err(format!("{column} {value} is not a rate from 0 to 1"));
        }
    }
    Ok(())
}

fn read(csv: &Path, task: &str, only: &[String]) -> Result<Series, DataError> {
    let error = |e: PolarsError| DataError {
        file: csv.to_path_buf(),
        message: super::data::polars_message(&e),
    };
    // A regular file only, read whole and bounded: a FIFO or a device is never opened (polars
    // would block on a FIFO; issue 38).
    let bytes = repro_io::read_regular(csv, repro_io::MAX_INPUT_BYTES).map_err(|e| DataError {
        file: csv.to_path_buf(),
        message: e.to_string(),
    })?;
    let df = CsvReadOptions::default()
        .with_has_header(true)
        .with_infer_schema_length(None)
        .into_reader_with_file_handle(std::io::Cursor::new(bytes))
        .finish()
        .map_err(error)?;
    let text = |name: &str| -> Result<Vec<String>, DataError> {
        let c = df.column(name).map_err(error)?;
        let c = c.cast(&DataType::String).map_err(error)?;
        let c = c.str().map_err(error)?;
        Ok((0..c.len())
            .map(|i| c.get(i).unwrap_or_default().to_string())
            .collect())
    };
    let number = |name: &str| -> Result<Vec<f64>, DataError> {
        let c = df.column(name).map_err(error)?;
        let c = c.cast(&DataType::Float64).map_err(error)?;
        let c = c.f64().map_err(error)?;
        Ok((0..c.len()).map(|i| c.get(i).unwrap_or(f64::NAN)).collect())
    };
    let (variants, tasks, steps) = (text("variant")?, text("task")?, number("steps")?);
    let [a, b, c] = panels(task).map(|(column, _)| number(column));
    let (a, b, c) = (a?, b?, c?);
    // An error at data row `i` (row `i + 2` of the file: the header is row 1).
    let bad_row = |i: usize, what: String| DataError {
        file: csv.to_path_buf(),
        message: format!("row {}: {what}", i + 2),
    };
    let mut series = Series::new();
    // The row each drawn point came from: one row a variant and budget.
    let mut row_of = BTreeMap::new();
    for i in 0..variants.len() {
        let chosen = only.is_empty() || only.iter().any(|p| variants[i].starts_with(p.as_str()));
        if tasks[i] == task && chosen {
            if let Some(first) = row_of.insert((variants[i].as_str(), steps[i].to_bits()), i + 2) {
                return Err(bad_row(
                    i,
                    format!(
                        "variant {} at {} steps again (first in row {first}): one row a variant and budget",
                        variants[i], steps[i]
                    ),
                ));
            }
            check_row(task, steps[i], [a[i], b[i], c[i]]).map_err(|what| bad_row(i, what))?;
            series
                .entry(variants[i].clone())
                .or_default()
                .push((steps[i], [a[i], b[i], c[i]]));
        }
    }
    if series.len() > MAX_VARIANTS {
        return Err(DataError {
            file: csv.to_path_buf(),
            message: format!(
                "{} variants of task {task}: at most {MAX_VARIANTS} in one figure (choose with --only)",
                series.len()
            ),
        });
    }
    for points in series.values_mut() {
        points.sort_by(|p, q| p.0.total_cmp(&q.0));
    }
    Ok(series)
}

/// A colour per variant, Okabe–Ito first, then darker greys.
fn colour(i: usize) -> RGBColor {
    const PALETTE: [RGBColor; 8] = [
        RGBColor(0, 114, 178),
        RGBColor(230, 159, 0),
        RGBColor(0, 158, 115),
        RGBColor(204, 121, 167),
        RGBColor(86, 180, 233),
        RGBColor(213, 94, 0),
        RGBColor(240, 228, 66),
        RGBColor(0, 0, 0),
    ];
    PALETTE
        .get(i)
        .copied()
        .unwrap_or(RGBColor((i * 37 % 160) as u8, (i * 61 % 160) as u8, 90))
}

/// Variants a row of the legend holds.
const LEGEND_COLUMNS: usize = 4;

/// Draws the variants of `task` in `csv` into `out` (PNG): one panel per metric against env
/// steps, one line per variant; with `only`, just the variants whose names start with one of
/// its prefixes; with `highlight`, those whose names start with one of its prefixes in colour
/// over the others in grey, so that a reader finds the chosen settings among many. Returns how
/// many variants it drew.
pub fn study_curves(
    csv: &Path,
    task: &str,
    only: &[String],
    highlight: &[String],
    out: &Path,
) -> Result<usize, DataError> {
    let series = read(csv, task, only)?;
    let lit = |name: &str| highlight.is_empty() || highlight.iter().any(|p| name.starts_with(p));
    // A colour per variant: the palette in order over the highlighted ones, grey for the rest.
    let mut styles: Vec<(RGBColor, u32)> = Vec::new();
    let mut next = 0;
    for name in series.keys() {
        if lit(name) {
            styles.push((colour(next), 3));
            next += 1;
        } else {
            styles.push((RGBColor(200, 200, 200), 1));
        }
    }
    // Grey lines first, so that the highlighted ones lie on top.
    let mut order: Vec<usize> = (0..series.len()).collect();
    order.sort_by_key(|&i| styles[i].1);
    let drawn: Vec<(usize, (RGBColor, u32))> = order.iter().map(|&i| (i, styles[i])).collect();
    if series.is_empty() {
        let which = if only.is_empty() {
            String::new()
        } else {
            format!(" among the variants starting {}", only.join(" or "))
        };
        return Err(DataError {
            file: csv.to_path_buf(),
            message: format!("no rows of task {task}{which}"),
        });
    }
    let max_step = series
        .values()
        .flat_map(|p| p.iter().map(|q| q.0))
        .fold(1.0, f64::max);
    // The legend takes a row of four variants per 24 pixels under the panels.
    let legend_rows = series.len().div_ceil(LEGEND_COLUMNS) as u32;
    let height = 40 + 520 + 20 + 24 * legend_rows;
    atomic_draw(out, |tmp| {
        let root = BitMapBackend::new(tmp, (1800, height)).into_drawing_area();
        root.fill(&WHITE)?;
        let (top, body) = root.split_vertically(40);
        top.draw(&Text::new(
            format!(
                "Learning study, {task}: each snapshot evaluated on the same 1,000 episodes \
                 (evaluation seed 0)"
            ),
            (16, 10),
            (FONT, 20),
        ))?;
        let (plots, legend) = body.split_vertically(520);
        let areas = plots.split_evenly((1, 3));
        for (k, (area, (column, title))) in areas.iter().zip(panels(task)).enumerate() {
            curves_panel(area, &series, k, column, title, &drawn, max_step)?;
        }
        // The legend: one entry per variant, in rows under the panels.
        for (i, name) in series.keys().enumerate() {
            let (col, row) = ((i % LEGEND_COLUMNS) as i32, (i / LEGEND_COLUMNS) as i32);
            let (x, y) = (24 + col * 440, 10 + row * 24);
            legend.draw(&PathElement::new(
                vec![(x, y + 9), (x + 32, y + 9)],
                styles[i].0.stroke_width(styles[i].1 + 1),
            ))?;
            legend.draw(&Text::new(name.clone(), (x + 40, y), (FONT, 17)))?;
        }
        root.present()?;
        Ok(())
    })?;
    Ok(series.len())
}

/// Panel `k` of the study's figure in `area`: each variant's snapshots as a line, in the
/// order `drawn` gives (grey first), in its colour and width.
fn curves_panel(
    area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    series: &Series,
    k: usize,
    column: &str,
    title: &str,
    drawn: &[(usize, (RGBColor, u32))],
    max_step: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    let rate = column != "mean_return";
    let values = series.values().flat_map(|p| p.iter().map(|q| q.1[k]));
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    let (lo, hi) = if rate {
        (0.0, 100.0)
    } else if lo.is_finite() {
        (
            lo - 0.05 * (hi - lo).max(1.0),
            hi + 0.05 * (hi - lo).max(1.0),
        )
    } else {
        (0.0, 1.0)
    };
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 20))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..max_step / 1e3, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc("env steps (k)")
        .y_desc(if rate { "% of episodes" } else { "return" })
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let all: Vec<&Vec<(f64, [f64; 3])>> = series.values().collect();
    for &(i, (c, width)) in drawn {
        let scale = if rate { 100.0 } else { 1.0 };
        let line: Vec<(f64, f64)> = all[i]
            .iter()
            .filter(|p| p.1[k].is_finite())
            .map(|p| (p.0 / 1e3, p.1[k] * scale))
            .collect();
        chart.draw_series(LineSeries::new(line.clone(), c.stroke_width(width)))?;
        let dot = width + 1;
        chart.draw_series(line.iter().map(|&p| Circle::new(p, dot, c.filled())))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_each_variant_of_a_task() {
        let dir = repro_io::TempDir::new();
        let csv = dir.path().join("study.csv");
        std::fs::write(
            &csv,
            "variant,task,algorithm,hidden,seed,flags,steps,collision_rate,tracking_success,reached_any,reached_safely,found,coverage,mean_return,wall_s\n\
             a,tracking,td3,64-64,0,,100,0.2,0.0,0.1,,0.9,0.4,-10.5,60\n\
             a,tracking,td3,64-64,0,,200,0.1,0.3,0.6,0.5,0.9,0.4,50.0,60\n\
             b,tracking,td3,64-64,0,--proximity-unit_200,100,0.3,0.1,0.2,0.2,0.9,0.4,20.0,60\n\
             c,search,ddpg3c,64-64,0,,100,0.1,,,,,0.7,300.0,60\n",
        )
        .unwrap();
        let out = dir.path().join("tracking.png");
        assert_eq!(study_curves(&csv, "tracking", &[], &[], &out).unwrap(), 2);
        assert!(std::fs::metadata(&out).unwrap().len() > 1000);
        assert_eq!(
            study_curves(&csv, "search", &[], &[], &dir.path().join("s.png")).unwrap(),
            1
        );
        assert!(study_curves(&csv, "single_stage", &[], &[], &dir.path().join("x.png")).is_err());
        let only = |p: &str| vec![p.to_string()];
        let b = dir.path().join("b.png");
        assert_eq!(
            study_curves(&csv, "tracking", &only("b"), &[], &b).unwrap(),
            1
        );
        // Highlighting draws every variant, the chosen ones in colour.
        let lit = dir.path().join("lit.png");
        assert_eq!(
            study_curves(&csv, "tracking", &[], &only("a"), &lit).unwrap(),
            2
        );
        assert!(std::fs::metadata(&lit).unwrap().len() > 1000);
        let none = study_curves(&csv, "tracking", &only("c"), &[], &b).unwrap_err();
        assert!(none.message.contains("starting c"), "{}", none.message);
    }

    /// Issue 38: a FIFO as the study's CSV is refused at once, never opened (it blocked).
    #[test]
    fn a_fifo_is_never_read() {
        let dir = repro_io::TempDir::new();
        let fifo = dir.path().join("study.csv");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        assert!(made.is_ok_and(|s| s.success()), "mkfifo (coreutils)");
        let e = read(&fifo, "tracking", &[]).unwrap_err();
        assert!(e.message.contains("not a regular file"), "{}", e.message);
    }

    #[test]
    fn refuses_a_rate_outside_0_to_1() {
        let dir = repro_io::TempDir::new();
        let csv = dir.path().join("study.csv");
        std::fs::write(
            &csv,
            "variant,task,algorithm,hidden,seed,flags,steps,collision_rate,tracking_success,reached_any,reached_safely,found,coverage,mean_return\n\
             a,tracking,td3,64-64,0,,40000,2.5,0.1,0.1,0.1,0.5,0.3,10.0\n",
        )
        .unwrap();
        let e = read(&csv, "tracking", &[]).unwrap_err();
        assert!(
            e.message
                .contains("row 2: collision_rate 2.5 is not a rate from 0 to 1"),
            "{}",
            e.message
        );
    }

    #[test]
    fn refuses_a_second_row_of_a_variant_at_the_same_budget() {
        let dir = repro_io::TempDir::new();
        let csv = dir.path().join("study.csv");
        let row = "a,tracking,td3,64-64,0,,100,0.2,0.0,0.1,,0.9,0.4,-10.5\n";
        std::fs::write(
            &csv,
            format!("variant,task,algorithm,hidden,seed,flags,steps,collision_rate,tracking_success,reached_any,reached_safely,found,coverage,mean_return\n{row}{row}"),
        )
        .unwrap();
        let out = dir.path().join("tracking.png");
        let e = study_curves(&csv, "tracking", &[], &[], &out).unwrap_err();
        assert_eq!(e.file, csv);
        assert!(
            e.message
                .contains("row 3: variant a at 100 steps again (first in row 2)"),
            "{}",
            e.message
        );
        assert!(!out.exists());
    }
}
