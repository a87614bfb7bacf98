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
    /// The evaluation seed that fixed the episodes (with `episodes`, what a metrics file must
    /// match to be reused).
    pub seed: u64,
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
    /// Episodes in which the UAV came within 20 m for 10 consecutive steps (reached the
    /// target, whether or not it stayed) and that did not end in a collision, and the mean first
    /// such step over those (Table 6's second reading, Table 7's steps to track).
    pub reached_safely: Rate,
    pub mean_steps_to_track: Option<f64>,
    /// Episodes that reached the target at some point, whatever came after, a collision
    /// included: what `reached` counted before issue 22. Shown, never checked.
    pub reached_any: Rate,
    pub mean_return: f64,
    pub mean_steps: f64,
}

fn mean(xs: impl Iterator<Item = f64>) -> Option<f64> {
    let (n, sum) = xs.fold((0u64, 0.0), |(n, s), x| (n + 1, s + x));
    (n > 0).then(|| sum / n as f64)
}

impl Metrics {
    /// The metrics of `records`, the episodes of evaluation seed `seed`.
    pub fn of(records: &[EpisodeRecord], seed: u64) -> Self {
        let n = records.len() as u64;
        let count =
            |f: &dyn Fn(&EpisodeRecord) -> bool| records.iter().filter(|r| f(r)).count() as u64;
        let find = records.iter().filter_map(|r| r.steps_to_find);
        let track = records
            .iter()
            .filter(|r| !r.collided)
            .filter_map(|r| r.steps_to_track);
        Self {
            episodes: n,
            seed,
            collisions: Rate::wilson(count(&|r| r.collided), n),
            coverage: mean(records.iter().map(|r| r.coverage)).unwrap_or(f64::NAN),
            tracking_success: Rate::wilson(count(&|r| r.tracking_success), n),
            found: Rate::wilson(count(&|r| r.steps_to_find.is_some()), n),
            mean_steps_to_find: mean(find.map(f64::from)),
            reached_safely: Rate::wilson(count(&|r| r.reached_safely()), n),
            mean_steps_to_track: mean(track.map(f64::from)),
            reached_any: Rate::wilson(count(&|r| r.steps_to_track.is_some()), n),
            mean_return: mean(records.iter().map(|r| r.episode_return)).unwrap_or(f64::NAN),
            mean_steps: mean(records.iter().map(|r| f64::from(r.steps))).unwrap_or(f64::NAN),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(episode: u64, collided: bool, steps_to_track: Option<u32>) -> EpisodeRecord {
        EpisodeRecord {
            episode,
            steps: 500,
            episode_return: 1.0,
            collided,
            coverage: 0.1,
            tracking_success: !collided && steps_to_track.is_some(),
            steps_to_find: Some(3),
            steps_to_track,
            final_distance: 5.0,
        }
    }

    /// Issue 22: an episode that reaches the target and then collides is reached, but not
    /// safely, and its step to track is not in the mean; the strict success needs no
    /// collision either (the record says so: `Tally` sets it).
    #[test]
    fn a_collision_after_reaching_is_not_reached_safely() {
        let records = [
            record(0, false, Some(100)),
            record(1, true, Some(20)),
            record(2, true, None),
            record(3, false, None),
        ];
        let m = Metrics::of(&records, 7);
        assert_eq!((m.episodes, m.seed), (4, 7));
        assert_eq!((m.reached_safely.count, m.reached_safely.of), (1, 4));
        assert_eq!((m.reached_any.count, m.reached_any.of), (2, 4));
        assert_eq!(m.mean_steps_to_track, Some(100.0));
        assert_eq!(m.collisions.count, 2);
        assert_eq!(m.tracking_success.count, 1);
        assert_eq!(m.found.count, 4);
    }
}
