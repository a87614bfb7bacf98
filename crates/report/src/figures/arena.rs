//! Figures 9 and 10 and the animation: the arena from a fixed start (obstacles, both paths, the
//! sensor range) at chosen steps of a two-stage trace, and what the episode did.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{atomic_draw, FONT};
use crate::data::{read_columns, DataError, ItemData};
use repro_experiment::manifest::Method;
use repro_sim::env::EnvConfig;
use repro_sim::scenario::Scenario;
use repro_store::layout;

/// A trace of `repro rollout`, the columns a trajectory figure needs.
struct Trajectory {
    uav: Vec<(f64, f64)>,
    target: Vec<(f64, f64)>,
    sensed: Vec<bool>,
    collided: bool,
}

impl Trajectory {
    fn read(path: &Path) -> Result<Self, DataError> {
        let c = read_columns(
            path,
            &[
                "uav_x",
                "uav_y",
                "target_x",
                "target_y",
                "target_sensed",
                "collided",
            ],
        )?;
        Ok(Self {
            uav: c[0].iter().copied().zip(c[1].iter().copied()).collect(),
            target: c[2].iter().copied().zip(c[3].iter().copied()).collect(),
            sensed: c[4].iter().map(|&s| s != 0.0).collect(),
            collided: c[5].iter().any(|&x| x != 0.0),
        })
    }

    /// What the episode did, as the report says it under the figure; a crash names what was
    /// struck, the nearer of the walls and the discs centred at `obstacles`.
    fn outcome(&self, obstacles: &[(f64, f64)], cfg: &EnvConfig) -> String {
        let last = self.uav.len() - 1;
        let found = self.sensed.iter().position(|&s| s);
        let close = |t: usize| {
            let (u, g) = (self.uav[t], self.target[t]);
            ((u.0 - g.0).powi(2) + (u.1 - g.1).powi(2)).sqrt()
        };
        let end = if self.collided {
            let (x, y) = self.uav[last];
            let wall = x.min(cfg.arena - x).min(y).min(cfg.arena - y);
            let disc = obstacles
                .iter()
                .map(|&(cx, cy)| ((x - cx).powi(2) + (y - cy).powi(2)).sqrt() - cfg.obstacle_radius)
                .fold(f64::INFINITY, f64::min);
            let struck = if disc < wall { "an obstacle" } else { "a wall" };
            format!("**crashes into {struck} at step {last}**")
        } else {
            format!("ends at step {last} {:.0} m from the target", close(last))
        };
        match found {
            Some(d) => format!("senses the target at step {d} and {end}"),
            None => format!("never senses the target and {end}"),
        }
    }

    /// Three instants and their panel titles: searching, 10 steps after detection (saying the
    /// step of detection, which the episode's text gives: a panel titled by its own step alone
    /// read as a contradiction; issue 48), tracking (the last step); evenly spread when the
    /// target is never sensed.
    fn snapshots(&self) -> [(usize, String); 3] {
        let last = self.uav.len() - 1;
        match self.sensed.iter().position(|&s| s) {
            Some(d) => {
                let after = (d + 10).min(last);
                [
                    (d / 2, format!("searching, step {}", d / 2)),
                    (
                        after,
                        format!("step {after}, {} after detection at {d}", after - d),
                    ),
                    (last, format!("tracking, step {last}")),
                ]
            }
            None => [
                (last / 3, format!("searching, step {}", last / 3)),
                (
                    2 * last / 3,
                    format!("searching (never sensed), step {}", 2 * last / 3),
                ),
                (last, format!("end (never sensed), step {last}")),
            ],
        }
    }
}

/// SPEC §7's colours: obstacles dark green, target blue, target path and sensor range red, UAV
/// path black. The two reds are told apart by tone and line (issue 35): the target's path solid
/// dark red, the sensor range a lighter red dashed circle.
const OBSTACLE_GREEN: RGBColor = RGBColor(0, 100, 0);
const TARGET_BLUE: RGBColor = RGBColor(0, 60, 220);
const RED_PATH: RGBColor = RGBColor(190, 0, 0);
const SENSOR_RED: RGBColor = RGBColor(240, 110, 110);

/// The trajectory figures' legend, one row in pixel coordinates from (x, y), outside the arena
/// so that it hides nothing.
fn arena_legend(
    area: &DrawingArea<BitMapBackend, Shift>,
    (mut x, y): (i32, i32),
) -> Result<(), Box<dyn std::error::Error>> {
    let font = (FONT, 17);
    let items: [(&str, u8); 6] = [
        ("UAV path", 0),
        ("target path", 1),
        ("sensor range (200 m)", 2),
        ("UAV", 3),
        ("target", 4),
        ("obstacle", 5),
    ];
    for (label, kind) in items {
        match kind {
            0 => area.draw(&PathElement::new(
                vec![(x, y), (x + 26, y)],
                BLACK.stroke_width(3),
            ))?,
            1 => area.draw(&PathElement::new(
                vec![(x, y), (x + 26, y)],
                RED_PATH.stroke_width(3),
            ))?,
            2 => area.draw(&Circle::new((x + 13, y), 9, SENSOR_RED.stroke_width(2)))?,
            3 => area.draw(&Circle::new((x + 13, y), 6, BLACK.filled()))?,
            4 => area.draw(&TriangleMarker::new((x + 13, y), 8, TARGET_BLUE.filled()))?,
            _ => area.draw(&Circle::new((x + 13, y), 9, OBSTACLE_GREEN.filled()))?,
        }
        area.draw(&Text::new(label, (x + 32, y - 9), font))?;
        x += 32 + 9 * label.len() as i32 + 24;
    }
    Ok(())
}

/// The stretches of a closed curve `points` that lie inside the square arena of side `side`, so
/// that a circle cut by the arena's edge is drawn cut, not folded onto the edge (plotters clamps
/// points outside the chart to its border).
fn inside_stretches(points: &[(f64, f64)], side: f64) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: &(f64, f64)| (0.0..=side).contains(&p.0) && (0.0..=side).contains(&p.1);
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current = Vec::new();
    for p in points {
        if inside(p) {
            current.push(*p);
        } else if !current.is_empty() {
            out.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    // The curve is closed: a stretch through its first point joins the last one.
    if out.len() > 1 && points.first().is_some_and(inside) && points.last().is_some_and(inside) {
        let first = out.remove(0);
        out.last_mut().expect("more than one").extend(first);
    }
    out.retain(|s| s.len() > 1);
    out
}

fn disc(c: (f64, f64), r: f64) -> Vec<(f64, f64)> {
    (0..=72)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / 72.0;
            (c.0 + r * a.cos(), c.1 + r * a.sin())
        })
        .collect()
}

/// The arena at step `t` of `trace`: obstacles, both paths so far, the sensor range, the two
/// bodies.
fn arena_panel(
    area: &DrawingArea<BitMapBackend, Shift>,
    caption: &str,
    obstacles: &[(f64, f64)],
    trace: &Trajectory,
    t: usize,
    cfg: &EnvConfig,
) -> Result<(), Box<dyn std::error::Error>> {
    let side = cfg.arena;
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..side, 0.0..side)?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .disable_mesh()
        .draw()?;
    for &o in obstacles {
        chart.draw_series(std::iter::once(Polygon::new(
            disc(o, cfg.obstacle_radius),
            OBSTACLE_GREEN.filled(),
        )))?;
    }
    chart.draw_series(LineSeries::new(
        trace.target[..=t].iter().copied(),
        RED_PATH.stroke_width(2),
    ))?;
    chart.draw_series(LineSeries::new(
        trace.uav[..=t].iter().copied(),
        BLACK.stroke_width(2),
    ))?;
    for stretch in inside_stretches(&disc(trace.uav[t], cfg.sensor_range), side) {
        chart.draw_series(DashedLineSeries::new(
            stretch,
            8,
            5,
            SENSOR_RED.stroke_width(2),
        ))?;
    }
    chart.draw_series(std::iter::once(Circle::new(
        trace.uav[t],
        6,
        BLACK.filled(),
    )))?;
    chart.draw_series(std::iter::once(TriangleMarker::new(
        trace.target[t],
        8,
        TARGET_BLUE.filled(),
    )))?;
    Ok(())
}

/// One episode of `repro rollout --png`: the whole trace in one arena, its start (a hollow
/// circle, a triangle) and end, a collision marked with a cross, and what it did, drawn with
/// the report's arena code.
pub fn episode(
    trace_file: &Path,
    obstacles: &[(f64, f64)],
    cfg: &EnvConfig,
    title: &str,
    file: &Path,
) -> Result<(), DataError> {
    let trace = Trajectory::read(trace_file)?;
    let last = trace.uav.len() - 1;
    let outcome = trace.outcome(obstacles, cfg);
    atomic_draw(file, |tmp| {
        let root = BitMapBackend::new(tmp, (900, 1000)).into_drawing_area();
        root.fill(&WHITE)?;
        let (top, body) = root.split_vertically(100);
        top.draw(&Text::new(title.to_string(), (16, 8), (FONT, 20)))?;
        top.draw(&Text::new(
            format!(
                "{}; the hollow circle is the UAV's start{}",
                outcome.replace("**", ""),
                if trace.collided {
                    ", the cross the collision"
                } else {
                    ""
                }
            ),
            (16, 36),
            (FONT, 17),
        ))?;
        arena_legend(&top, (16, 80))?;
        arena_panel(&body, &format!("step {last}"), obstacles, &trace, last, cfg)?;
        // The starts, hollow, and a collision's cross, on the same axes as the panel.
        let side = cfg.arena;
        let mut chart = ChartBuilder::on(&body)
            .caption(format!("step {last}"), (FONT, 20))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..side, 0.0..side)?;
        chart.draw_series([Circle::new(trace.uav[0], 7, BLACK.stroke_width(2))])?;
        chart.draw_series([TriangleMarker::new(
            trace.target[0],
            9,
            TARGET_BLUE.stroke_width(2),
        )])?;
        if trace.collided {
            chart.draw_series([Cross::new(trace.uav[last], 10, RED_PATH.stroke_width(3))])?;
        }
        root.present()?;
        Ok(())
    })
}

/// The fixed starts of a figure and their two-stage traces (training seed: the first).
fn traces(
    item: &ItemData,
    profile_dir: &Path,
) -> Result<Vec<(String, Scenario, PathBuf, PathBuf)>, DataError> {
    let Some(seed) = item.runs.first().map(|r| r.spec.train.seed) else {
        return Ok(Vec::new());
    };
    let cfg = EnvConfig::default();
    let mut out = Vec::new();
    for s in &item.manifest.scenarios {
        let path = item.manifest_path.parent().unwrap_or(Path::new("")).join(s);
        let scenario = Scenario::load(&path, &cfg).map_err(|e| DataError {
            file: path.clone(),
            message: e.to_string(),
        })?;
        let trace = profile_dir.join(layout::trace_path(
            &item.manifest.reproduces.stem(),
            s,
            Method::TwoStage.name(),
            seed,
        ));
        if trace.exists() {
            let name = s
                .file_stem()
                .unwrap_or_default()
                .to_string_lossy()
                .into_owned();
            out.push((name, scenario, trace, s.clone()));
        }
    }
    Ok(out)
}

fn centres(s: &Scenario) -> Vec<(f64, f64)> {
    s.start.obstacles.iter().map(|o| (o.x, o.y)).collect()
}

/// Figures 9 and 10: per fixed start, one PNG of three snapshots. Returns the files written,
/// each with what its episode did (found, crashed, how far from the target it ended).
pub fn trajectories(
    item: &ItemData,
    profile_dir: &Path,
    out_dir: &Path,
) -> Result<Vec<(PathBuf, String)>, DataError> {
    let cfg = EnvConfig::default();
    let mut written = Vec::new();
    for (name, scenario, trace_file, scenario_file) in traces(item, profile_dir)? {
        let trace = Trajectory::read(&trace_file)?;
        let file = out_dir.join(format!("{name}.png"));
        let obstacles = centres(&scenario);
        atomic_draw(&file, |tmp| {
            let root = BitMapBackend::new(tmp, (1650, 640)).into_drawing_area();
            root.fill(&WHITE)?;
            let (top, body) = root.split_vertically(70);
            arena_legend(&top, (16, 52))?;
            top.draw(&Text::new(
                format!(
                    "{} ({name}): two-stage DDPG-3C from the fixed start, {} steps{}",
                    item.manifest.reproduces.paper,
                    trace.uav.len() - 1,
                    if trace.collided {
                        ", ended by a collision"
                    } else {
                        ""
                    }
                ),
                (16, 10),
                (FONT, 20),
            ))?;
            let panels = body.split_evenly((1, 3));
            for (panel, (t, title)) in panels.iter().zip(trace.snapshots()) {
                arena_panel(panel, &title, &obstacles, &trace, t, &cfg)?;
            }
            root.present()?;
            Ok(())
        })?;
        // What the controller of every seed did from this start (the figure draws the first).
        let mut outcomes = Vec::new();
        for seed in repro_experiment::runs::seeds(item.runs.iter().map(|r| &r.spec)) {
            let rel = layout::trace_path(
                &item.manifest.reproduces.stem(),
                &scenario_file,
                Method::TwoStage.name(),
                seed,
            );
            let path = profile_dir.join(rel);
            if path.exists() {
                outcomes.push(format!(
                    "seed {seed} {}",
                    Trajectory::read(&path)?.outcome(&obstacles, &cfg)
                ));
            }
        }
        let note = format!(
            "From start {name} ({}) the two-stage controller of {}.",
            repro_io::count_of(obstacles.len(), "obstacle"),
            outcomes.join("; of ")
        );
        written.push((file, note));
    }
    Ok(written)
}

/// One whole-period episode as an animated GIF (every 10th step), the first fixed start of
/// `item`. Returns the file if it drew one.
pub fn animation(
    item: &ItemData,
    profile_dir: &Path,
    file: &Path,
) -> Result<Option<PathBuf>, DataError> {
    let cfg = EnvConfig::default();
    let Some((name, scenario, trace_file, _)) = traces(item, profile_dir)?.into_iter().next()
    else {
        return Ok(None);
    };
    let trace = Trajectory::read(&trace_file)?;
    let obstacles = centres(&scenario);
    atomic_draw(file, |tmp| {
        let root = BitMapBackend::gif(tmp, (520, 520), 80)?.into_drawing_area();
        let last = trace.uav.len() - 1;
        for t in (0..=last).step_by(10).chain(std::iter::once(last)) {
            root.fill(&WHITE)?;
            let stage = if trace.sensed[t] {
                "tracking"
            } else {
                "searching"
            };
            arena_panel(
                &root,
                &format!("{name}: step {t}, {stage}"),
                &obstacles,
                &trace,
                t,
                &cfg,
            )?;
            root.present()?;
        }
        Ok(())
    })?;
    Ok(Some(file.to_path_buf()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 35: a sensor circle cut by the arena's edge is drawn as the arcs inside it, never
    /// folded onto the edge; a circle wholly inside is one closed stretch.
    #[test]
    fn a_circle_cut_by_the_edge_is_drawn_cut() {
        let inside = inside_stretches(&disc((400.0, 400.0), 200.0), 800.0);
        assert_eq!(inside.len(), 1);
        assert_eq!(inside[0].len(), 73);
        // Centred on the left wall: only the right half is inside, as one arc.
        let cut = inside_stretches(&disc((0.0, 400.0), 200.0), 800.0);
        assert_eq!(cut.len(), 1, "{cut:?}");
        assert!(cut[0].iter().all(|p| p.0 >= 0.0));
        // In a corner: one quarter arc.
        let corner = inside_stretches(&disc((0.0, 0.0), 200.0), 800.0);
        assert_eq!(corner.len(), 1);
        assert!(corner[0].iter().all(|p| p.0 >= 0.0 && p.1 >= 0.0));
    }

    #[test]
    fn a_crash_names_what_was_struck() {
        let crash = |end: (f64, f64)| Trajectory {
            uav: vec![(400.0, 400.0), end],
            target: vec![(0.0, 0.0); 2],
            sensed: vec![false, true],
            collided: true,
        };
        let cfg = EnvConfig::default();
        // 7.7 m from the disc at (400, 100), 42 m from the bottom wall: as figure 10b ends.
        let disc = crash((399.5, 42.3)).outcome(&[(400.0, 100.0)], &cfg);
        assert_eq!(
            disc,
            "senses the target at step 1 and **crashes into an obstacle at step 1**"
        );
        let wall = crash((5.0, 400.0)).outcome(&[(400.0, 100.0)], &cfg);
        assert!(
            wall.ends_with("**crashes into a wall at step 1**"),
            "{wall}"
        );
    }
}
