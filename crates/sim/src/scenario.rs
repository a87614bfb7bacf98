//! Scenario files: a fixed episode start (SPEC §7) that replaces everything a random reset would
//! draw. Parsed strictly and validated before anything runs; every error names the file and the
//! field.
//!
//! ```yaml
//! task: tracking            # search | tracking | single_stage | whole_period
//! max_steps: 500            # optional; the task's own limit when absent
//! uav: {position: [700, 700], velocity: [0, 0]}
//! target: {position: [100, 100], heading: 0.3927, speed: 30}   # heading in radians
//! obstacles: [[200, 200], [400, 400]]                          # centres; radius 50 m
//! ```

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::env::{Body, EnvConfig, Start, Task, Vec2};

/// The largest step limit a scenario may ask for.
pub const MAX_STEPS_LIMIT: u32 = 100_000;

/// A scenario file as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Which task the episode runs.
    pub task: Task,
    /// Step limit of the episode; the task's default (500 or 1000) when absent.
    #[serde(default)]
    pub max_steps: Option<u32>,
    /// The UAV's start.
    pub uav: UavStart,
    /// The target's start.
    pub target: TargetStart,
    /// Obstacle centres, m; every obstacle is a disc of the configured radius (50 m).
    #[serde(default)]
    pub obstacles: Vec<[f64; 2]>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UavStart {
    /// Position, m.
    pub position: [f64; 2],
    /// Velocity, m/s; at rest when absent.
    #[serde(default)]
    pub velocity: [f64; 2],
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetStart {
    /// Position, m.
    pub position: [f64; 2],
    /// Direction of motion, radians from the x axis.
    pub heading: f64,
    /// Speed, m/s; the configured target speed (30) when absent.
    #[serde(default)]
    pub speed: Option<f64>,
}

/// A validated scenario: what `Env::reset_to` takes.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    pub task: Task,
    pub max_steps: u32,
    pub start: Start,
}

/// A scenario that cannot be read, parsed or validated.
pub type ScenarioError = repro_io::InputError;

impl Scenario {
    /// Reads, parses and validates the scenario file at `path`.
    pub fn load(path: &Path, cfg: &EnvConfig) -> Result<Self, ScenarioError> {
        let text = repro_io::read_regular_text(path, repro_io::MAX_YAML_BYTES as u64).map_err(
            |source| ScenarioError::Read {
                file: path.to_path_buf(),
                what: "scenario",
                source,
            },
        )?;
        Self::parse(&text, path, cfg)
    }

    /// Parses and validates `text`; `file` names it in errors.
    pub fn parse(text: &str, file: &Path, cfg: &EnvConfig) -> Result<Self, ScenarioError> {
        repro_io::check_yaml_text(text).map_err(|message| ScenarioError::Parse {
            file: file.to_path_buf(),
            message,
        })?;
        let raw: ScenarioFile = serde_yaml::from_str(text).map_err(|e| ScenarioError::Parse {
            file: file.to_path_buf(),
            message: e.to_string(),
        })?;
        raw.validate(cfg)
            .map_err(|(field, message)| ScenarioError::Invalid {
                file: file.to_path_buf(),
                field,
                message,
            })
    }
}

type Invalid = (String, String);

fn finite(field: &str, values: &[f64]) -> Result<(), Invalid> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err((
            field.to_string(),
            format!("must be a finite number, got {v}"),
        )),
        None => Ok(()),
    }
}

fn at(p: Vec2) -> String {
    format!("({}, {})", p.x, p.y)
}

impl ScenarioFile {
    /// Checks the start against the world: finite numbers, quantities in range, every obstacle
    /// wholly inside the arena and apart from the others, the UAV clear of every wall and
    /// obstacle by more than the safety distance, the target outside every obstacle.
    pub fn validate(&self, cfg: &EnvConfig) -> Result<Scenario, Invalid> {
        finite("uav.position", &self.uav.position)?;
        finite("uav.velocity", &self.uav.velocity)?;
        finite("target.position", &self.target.position)?;
        finite("target.heading", &[self.target.heading])?;
        let max_steps = self.max_steps.unwrap_or(self.task.default_max_steps());
        if !(1..=MAX_STEPS_LIMIT).contains(&max_steps) {
            return Err((
                "max_steps".into(),
                format!("must be from 1 to {MAX_STEPS_LIMIT}, got {max_steps}"),
            ));
        }
        let speed = self.target.speed.unwrap_or(cfg.target_speed);
        if !(speed.is_finite() && (0.0..=cfg.v_max).contains(&speed)) {
            return Err((
                "target.speed".into(),
                format!(
                    "must be from 0 to {} m/s (the UAV's per-axis limit), got {speed}",
                    cfg.v_max
                ),
            ));
        }
        if self.uav.velocity.iter().any(|v| v.abs() > cfg.v_max) {
            return Err((
                "uav.velocity".into(),
                format!("each component must be within ±{} m/s", cfg.v_max),
            ));
        }
        let (l, r) = (cfg.arena, cfg.obstacle_radius);
        let obstacles = self.obstacles_in(l, r)?;
        let uav = Vec2::new(self.uav.position[0], self.uav.position[1]);
        uav_clear(uav, &obstacles, cfg)?;
        let target = Vec2::new(self.target.position[0], self.target.position[1]);
        target_placed(target, &obstacles, l, r)?;
        Ok(Scenario {
            task: self.task,
            max_steps,
            start: Start {
                uav: Body {
                    position: uav,
                    velocity: Vec2::new(self.uav.velocity[0], self.uav.velocity[1]),
                },
                target: Body {
                    position: target,
                    velocity: Vec2::from_angle(self.target.heading) * speed,
                },
                obstacles,
            },
        })
    }
}

impl ScenarioFile {
    /// The obstacles' centres: finite, each disc of radius `r` wholly inside the arena of side
    /// `l`, no two overlapping.
    fn obstacles_in(&self, l: f64, r: f64) -> Result<Vec<Vec2>, Invalid> {
        let obstacles: Vec<Vec2> = self
            .obstacles
            .iter()
            .map(|&[x, y]| Vec2::new(x, y))
            .collect();
        for (i, &c) in obstacles.iter().enumerate() {
            let field = format!("obstacles[{i}]");
            finite(&field, &[c.x, c.y])?;
            if c.x < r || c.x > l - r || c.y < r || c.y > l - r {
                return Err((
                    field,
                    format!(
                        "the disc of radius {r} m at {} is not wholly inside the arena [0, {l}]²",
                        at(c)
                    ),
                ));
            }
            if let Some(j) = obstacles[..i]
                .iter()
                .position(|&o| (o - c).norm() < 2.0 * r)
            {
                return Err((
                    field,
                    format!(
                        "the disc at {} overlaps obstacles[{j}] at {}",
                        at(c),
                        at(obstacles[j])
                    ),
                ));
            }
        }
        Ok(obstacles)
    }
}

/// The UAV at `uav` clear of every obstacle and wall by more than the safety distance.
fn uav_clear(uav: Vec2, obstacles: &[Vec2], cfg: &EnvConfig) -> Result<(), Invalid> {
    let (l, r) = (cfg.arena, cfg.obstacle_radius);
    if let Some((i, &c)) = obstacles
        .iter()
        .enumerate()
        .find(|(_, &c)| (uav - c).norm() - r < cfg.safety_distance)
    {
        let what = if (uav - c).norm() < r {
            "inside"
        } else {
            "within the safety distance of"
        };
        return Err((
            "uav.position".into(),
            format!(
                "{} is {what} obstacles[{i}] at {} (radius {r} m, safety distance {} m)",
                at(uav),
                at(c),
                cfg.safety_distance
            ),
        ));
    }
    let wall_gap = uav.x.min(l - uav.x).min(uav.y).min(l - uav.y);
    if wall_gap < cfg.safety_distance {
        return Err((
            "uav.position".into(),
            format!(
                "{} is outside the arena or within the safety distance {} m of a wall",
                at(uav),
                cfg.safety_distance
            ),
        ));
    }
    Ok(())
}

/// The target at `target` inside the arena of side `l`, outside every obstacle of radius `r`.
fn target_placed(target: Vec2, obstacles: &[Vec2], l: f64, r: f64) -> Result<(), Invalid> {
    if target.x < 0.0 || target.x > l || target.y < 0.0 || target.y > l {
        return Err((
            "target.position".into(),
            format!("{} is outside the arena [0, {l}]²", at(target)),
        ));
    }
    if let Some(i) = obstacles.iter().position(|&c| (target - c).norm() < r) {
        return Err((
            "target.position".into(),
            format!(
                "{} is inside obstacles[{i}] at {}",
                at(target),
                at(obstacles[i])
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const FIG9A: &str = "task: whole_period
max_steps: 1000
uav: {position: [700, 700], velocity: [0, 0]}
target: {position: [100, 100], heading: 0.3927, speed: 30}
obstacles: [[200, 200], [400, 400]]
";

    /// Parses `text` and returns the error message, or "ok".
    fn check(text: &str) -> String {
        match Scenario::parse(text, Path::new("s.yaml"), &EnvConfig::default()) {
            Ok(_) => "ok".to_string(),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn figure_9_parses() {
        let s = Scenario::parse(FIG9A, Path::new("fig9a.yaml"), &EnvConfig::default()).unwrap();
        assert_eq!(s.task, Task::WholePeriod);
        assert_eq!(s.start.obstacles.len(), 2);
        assert!((s.start.target.velocity.norm() - 30.0).abs() < 1e-12);
    }

    #[test]
    fn bad_scenarios_name_file_and_field() {
        let cases: &[(&str, &str)] = &[
            (
                "task: tracking\nuav: {position: [700, 700]}\ntarget: {position: [1, 1], heading: 0}\nobstacles: [[700, 700]]\n",
                "s.yaml: field `uav.position`: (700, 700) is inside obstacles[0] at (700, 700)",
            ),
            (
                "task: tracking\nuav: {position: [455, 400]}\ntarget: {position: [1, 1], heading: 0}\nobstacles: [[400, 400]]\n",
                "field `uav.position`: (455, 400) is within the safety distance of obstacles[0]",
            ),
            (
                "task: tracking\nuav: {position: [5, 400]}\ntarget: {position: [1, 1], heading: 0}\n",
                "field `uav.position`: (5, 400) is outside the arena or within the safety distance",
            ),
            (
                "task: tracking\nuav: {position: [600, 600]}\ntarget: {position: [410, 400], heading: 0}\nobstacles: [[400, 400]]\n",
                "field `target.position`: (410, 400) is inside obstacles[0]",
            ),
            (
                "task: tracking\nuav: {position: [600, 600]}\ntarget: {position: [1, 1], heading: 0}\nobstacles: [[30, 400]]\n",
                "field `obstacles[0]`: the disc of radius 50 m at (30, 400) is not wholly inside",
            ),
            (
                "task: tracking\nuav: {position: [600, 600]}\ntarget: {position: [1, 1], heading: 0}\nobstacles: [[200, 200], [260, 200]]\n",
                "field `obstacles[1]`: the disc at (260, 200) overlaps obstacles[0]",
            ),
            (
                "task: tracking\nuav: {position: [600, .nan]}\ntarget: {position: [1, 1], heading: 0}\n",
                "field `uav.position`: must be a finite number, got NaN",
            ),
            (
                "task: tracking\nuav: {position: [600, 600]}\ntarget: {position: [1, 1], heading: 0, speed: 90}\n",
                "field `target.speed`: must be from 0 to 40 m/s",
            ),
            (
                "task: tracking\nmax_steps: 0\nuav: {position: [600, 600]}\ntarget: {position: [1, 1], heading: 0}\n",
                "field `max_steps`: must be from 1 to 100000, got 0",
            ),
            (
                "task: tracking\nuav: {position: [600, 600], velcity: [0, 0]}\ntarget: {position: [1, 1], heading: 0}\n",
                "s.yaml: uav: unknown field `velcity`, expected `position` or `velocity` at line 2",
            ),
            (
                "task: hover\nuav: {position: [600, 600]}\ntarget: {position: [1, 1], heading: 0}\n",
                "s.yaml: task: unknown variant `hover`",
            ),
            (
                "task: tracking\nmax_steps: ten\nuav: {position: [600, 600]}\ntarget: {position: [1, 1], heading: 0}\n",
                "s.yaml: max_steps: invalid type: string \"ten\", expected u32 at line 2",
            ),
            (
                "task: tracking\nuav: {position: [600, 600]}\n",
                "s.yaml: missing field `target`",
            ),
        ];
        for (text, expected) in cases {
            let got = check(text);
            assert!(got.contains(expected), "expected {expected:?} in {got:?}");
        }
        assert_eq!(check(FIG9A), "ok");
    }

    /// Mangled scenarios never panic the parser and always say where.
    #[test]
    fn mangled_scenarios_are_errors_not_panics() {
        let mut cases: Vec<String> = (0..FIG9A.len()).map(|n| FIG9A[..n].to_string()).collect();
        for (from, to) in [
            ("700, 700", "1e400, 700"),
            ("700, 700", ".inf, -.inf"),
            ("1000", "99999999999999999999"),
            ("1000", "-1"),
            ("0.3927", "[0.3927]"),
            ("[[200, 200], [400, 400]]", "[[200], [400, 400, 1]]"),
            ("speed: 30", "speed: ~"),
        ] {
            cases.push(FIG9A.replacen(from, to, 1));
        }
        cases.push(format!("{}{}", "[".repeat(500), "]".repeat(500)));
        cases.push("obstacles: {a: {b: {c: {d: [[[[[[1]]]]]]}}}}".into());
        let mut refused = 0;
        for text in &cases {
            if let Err(e) = Scenario::parse(text, Path::new("s.yaml"), &EnvConfig::default()) {
                let e = e.to_string();
                let says_where = repro_io::names_a_place(&e);
                assert!(e.starts_with("s.yaml: ") && says_where, "{e}");
                refused += 1;
            }
        }
        assert!(
            refused > cases.len() / 2,
            "{refused} of {} refused",
            cases.len()
        );
    }
}
