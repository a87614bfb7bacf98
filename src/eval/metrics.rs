//! SPEC §5's metrics of a set of episodes, each rate with its Wilson 95 % interval.

use serde::{Deserialize, Serialize};

use super::EpisodeRecord;

/// A rate over episodes with its Wilson 95 % interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rate {
    pub count: u64,
    pub of: u64,
    pub rate: f64,
    pub low: f64,
    pub high: f64,
}

impl Rate {
    /// Wilson score interval at z = 1.96.
    pub fn wilson(count: u64, of: u64) -> Self {
        if of == 0 {
            return Self {
                count,
                of,
                rate: f64::NAN,
                low: f64::NAN,
                high: f64::NAN,
            };
        }
        let z = 1.959_963_984_540_054_f64;
        let n = of as f64;
        let p = count as f64 / n;
        let denom = 1.0 + z * z / n;
        let centre = (p + z * z / (2.0 * n)) / denom;
        let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / denom;
        Self {
            count,
            of,
            rate: p,
            // Exact at the ends, where rounding would leave a hair off 0 or 1.
            low: if count == 0 { 0.0 } else { centre - half },
            high: if count == of { 1.0 } else { centre + half },
        }
    }
}

/// The SPEC §5 metrics of a set of episodes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    pub episodes: u64,
    /// Episodes ending in collision (Tables 4, 6, 7).
    pub collisions: Rate,
    /// Mean final covered fraction (Table 4).
    pub coverage: f64,
    /// No collision and within 20 m over the last 50 steps (Table 6).
    pub tracking_success: Rate,
    /// Episodes in which the target was sensed at all, and the mean step of first detection
    /// over those (Table 7).
    pub found: Rate,
    pub mean_steps_to_find: Option<f64>,
    /// Episodes in which the UAV came within 20 m for 10 steps (reached the target, whether or
    /// not it stayed), and the mean first such step over those (Table 7).
    pub reached: Rate,
    pub mean_steps_to_track: Option<f64>,
    pub mean_return: f64,
    pub mean_steps: f64,
}

fn mean(xs: impl Iterator<Item = f64>) -> Option<f64> {
    let (n, sum) = xs.fold((0u64, 0.0), |(n, s), x| (n + 1, s + x));
    (n > 0).then(|| sum / n as f64)
}

impl Metrics {
    pub fn of(records: &[EpisodeRecord]) -> Self {
        let n = records.len() as u64;
        let count =
            |f: &dyn Fn(&EpisodeRecord) -> bool| records.iter().filter(|r| f(r)).count() as u64;
        let find = records.iter().filter_map(|r| r.steps_to_find);
        let track = records.iter().filter_map(|r| r.steps_to_track);
        Self {
            episodes: n,
            collisions: Rate::wilson(count(&|r| r.collided), n),
            coverage: mean(records.iter().map(|r| r.coverage)).unwrap_or(f64::NAN),
            tracking_success: Rate::wilson(count(&|r| r.tracking_success), n),
            found: Rate::wilson(count(&|r| r.steps_to_find.is_some()), n),
            mean_steps_to_find: mean(find.map(f64::from)),
            reached: Rate::wilson(count(&|r| r.steps_to_track.is_some()), n),
            mean_steps_to_track: mean(track.map(f64::from)),
            mean_return: mean(records.iter().map(|r| r.episode_return)).unwrap_or(f64::NAN),
            mean_steps: mean(records.iter().map(|r| f64::from(r.steps))).unwrap_or(f64::NAN),
        }
    }
}
