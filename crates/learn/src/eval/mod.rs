//! Evaluation (SPEC §5): a policy over N seeded episodes on the vectorized simulator, split
//! across threads by episode index. Every policy evaluated with one evaluation seed sees the same
//! episodes; the records are sorted by episode, so the result does not depend on the number of
//! threads or worlds per thread.

use serde::{Deserialize, Serialize};

use crate::env::{EnvConfig, Observation, SpawnError, StepOutcome, Task, VecEnv};
use crate::policy::Policy;

pub mod metrics;
pub mod rollout;

pub use metrics::{Metrics, Rate};

/// Tracking counts as close within this distance, m (SPEC §5: 20).
pub const TRACK_DISTANCE: f64 = 20.0;
/// Tracking success: close at each of the episode's last this-many steps (SPEC §5: 50).
pub const SUCCESS_WINDOW: u32 = 50;
/// Steps to track: the first step from which the target stays close this long (SPEC §5: 10).
pub const TRACK_WINDOW: u32 = 10;

/// What one evaluation episode did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    pub episode: u64,
    pub steps: u32,
    #[serde(rename = "return")]
    pub episode_return: f64,
    pub collided: bool,
    /// Covered fraction at the end.
    pub coverage: f64,
    /// No collision and within 20 m at each of the last 50 steps (Table 6's success).
    pub tracking_success: bool,
    /// First step (counting actions from 1) at which the target is sensed.
    pub steps_to_find: Option<u32>,
    /// First step from which the target stays within 20 m for 10 consecutive steps.
    pub steps_to_track: Option<u32>,
    /// The distance to the target at the episode's end, m (single precision: it is shown, never
    /// averaged into a metric, and it halves its share of the outcomes file).
    pub final_distance: f32,
}

impl EpisodeRecord {
    /// Reached the target (within 20 m for 10 consecutive steps) and did not end in a
    /// collision: a collision after reaching is no tracking under any reading of the paper.
    pub fn reached_safely(&self) -> bool {
        self.steps_to_track.is_some() && !self.collided
    }

    /// How the episode ended, as a tracking episode (issue 46's failure anatomy).
    pub fn ending(&self) -> Ending {
        match (self.collided, self.steps_to_track.is_some()) {
            (true, false) => Ending::CollidedBeforeReaching,
            (true, true) => Ending::CollidedAfterReaching,
            (false, false) => Ending::NeverReached,
            (false, true) if self.tracking_success => Ending::Held,
            (false, true) => Ending::ReachedNotHeld,
        }
    }

    fn new(episode: u64) -> Self {
        Self {
            episode,
            steps: 0,
            episode_return: 0.0,
            collided: false,
            coverage: 0.0,
            tracking_success: false,
            steps_to_find: None,
            steps_to_track: None,
            final_distance: f32::NAN,
        }
    }
}

/// How a tracking episode ended: five endings that partition the episodes (SPEC §5's
/// criteria). *Reached* is within 20 m for 10 consecutive steps at some point; *held* is
/// Table 6's strict success (no collision, within 20 m at each of the last 50 steps).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Ending {
    Held,
    ReachedNotHeld,
    NeverReached,
    CollidedBeforeReaching,
    CollidedAfterReaching,
}

impl Ending {
    pub const ALL: [Ending; 5] = [
        Ending::Held,
        Ending::ReachedNotHeld,
        Ending::NeverReached,
        Ending::CollidedBeforeReaching,
        Ending::CollidedAfterReaching,
    ];

    /// A reader's words for it.
    pub fn label(self) -> &'static str {
        match self {
            Ending::Held => "held (strict success)",
            Ending::ReachedNotHeld => "reached, not held",
            Ending::NeverReached => "never reached",
            Ending::CollidedBeforeReaching => "collided before reaching",
            Ending::CollidedAfterReaching => "collided after reaching",
        }
    }

    /// The share of each ending among `records`, in `ALL`'s order (zeros for none).
    pub fn shares(records: &[EpisodeRecord]) -> [f64; 5] {
        let mut counts = [0u64; 5];
        for r in records {
            counts[Self::ALL.iter().position(|e| *e == r.ending()).unwrap_or(0)] += 1;
        }
        let n = records.len().max(1) as f64;
        counts.map(|c| c as f64 / n)
    }
}

/// Accumulates one episode's record step by step: SPEC §5's rules, here only (the Python
/// environments keep one per episode too).
#[derive(Clone, Debug)]
pub struct Tally {
    record: EpisodeRecord,
    /// Consecutive steps so far within `TRACK_DISTANCE`.
    close_run: u32,
}

impl Tally {
    pub fn new(episode: u64) -> Self {
        Self {
            record: EpisodeRecord::new(episode),
            close_run: 0,
        }
    }

    /// The record of the steps added so far (final once a step that ends the episode is).
    pub fn record(&self) -> &EpisodeRecord {
        &self.record
    }

    pub fn add(&mut self, out: &StepOutcome) {
        let r = &mut self.record;
        r.steps += 1;
        r.episode_return += out.reward;
        r.collided |= out.collided;
        r.coverage = out.coverage;
        r.final_distance = out.target_distance as f32;
        if out.target_sensed && r.steps_to_find.is_none() {
            r.steps_to_find = Some(r.steps);
        }
        self.close_run = if out.target_distance <= TRACK_DISTANCE {
            self.close_run + 1
        } else {
            0
        };
        if self.close_run == TRACK_WINDOW && r.steps_to_track.is_none() {
            r.steps_to_track = Some(r.steps + 1 - TRACK_WINDOW);
        }
        if out.done() {
            r.tracking_success = !r.collided && self.close_run >= SUCCESS_WINDOW;
        }
    }
}

/// What to evaluate on.
#[derive(Clone, Copy, Debug)]
pub struct EvalSpec {
    pub task: Task,
    pub cfg: EnvConfig,
    pub max_steps: u32,
    /// The evaluation seed: it fixes the episodes, independent of any training seed.
    pub seed: u64,
    pub episodes: u64,
    pub threads: usize,
    /// Worlds stepped together per thread (the batch of a policy forward).
    pub batch: usize,
}

/// The most episodes one evaluation may run (the paper's largest count is 20,000).
pub const MAX_EPISODES: u64 = 10_000_000;

/// Why an evaluation gives no metrics.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    #[error(transparent)]
    Spawn(#[from] SpawnError),
    /// A thrust that is not a finite number: a non-finite weight or input, never a metric.
    #[error(
        "the policy's thrust in episode {episode} is not finite ({thrust:?}): \
         a non-finite weight or observation"
    )]
    NonFinite { episode: u64, thrust: [f64; 2] },
    #[error("{0} episodes: must be 1 to {MAX_EPISODES}")]
    Episodes(u64),
}

/// Whether `episodes` is a count an evaluation can run.
pub fn check_episodes(episodes: u64) -> Result<(), EvalError> {
    if (1..=MAX_EPISODES).contains(&episodes) {
        Ok(())
    } else {
        Err(EvalError::Episodes(episodes))
    }
}

/// Runs `spec.episodes` episodes; `make_policy` builds one policy per thread.
pub fn evaluate(
    spec: &EvalSpec,
    make_policy: &(dyn Fn() -> Box<dyn Policy> + Sync),
) -> Result<Vec<EpisodeRecord>, EvalError> {
    check_episodes(spec.episodes)?;
    let threads = spec.threads.max(1) as u64;
    let per = spec.episodes.div_ceil(threads);
    let ranges: Vec<_> = (0..threads)
        .map(|t| (t * per).min(spec.episodes)..((t + 1) * per).min(spec.episodes))
        .filter(|r| !r.is_empty())
        .collect();
    let mut parts = std::thread::scope(|s| {
        let handles: Vec<_> = ranges
            .into_iter()
            .map(|range| {
                s.spawn(move || {
                    // Each thread is a whole core's worth of work: its policy's matmuls run on
                    // a one-thread pool of their own rather than queueing on the shared one.
                    let pool = rayon::ThreadPoolBuilder::new()
                        .num_threads(1)
                        .build()
                        .expect("a one-thread pool");
                    let mut policy = make_policy();
                    pool.install(|| run_range(spec, range, policy.as_mut()))
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("evaluation thread panicked"))
            .collect::<Result<Vec<_>, _>>()
    })?;
    let mut records: Vec<EpisodeRecord> = parts.drain(..).flatten().collect();
    records.sort_by_key(|r| r.episode);
    Ok(records)
}

fn run_range(
    spec: &EvalSpec,
    range: std::ops::Range<u64>,
    policy: &mut dyn Policy,
) -> Result<Vec<EpisodeRecord>, EvalError> {
    let slots = spec.batch.clamp(1, (range.end - range.start) as usize);
    let first = range.start;
    let mut venv = VecEnv::new(
        spec.task,
        spec.cfg,
        spec.max_steps,
        spec.seed,
        range.clone(),
        slots,
    )?;
    let mut tallies: Vec<Option<Tally>> = vec![None; (range.end - first) as usize];
    let mut records = Vec::with_capacity(tallies.len());
    let mut obs = vec![Observation::default(); slots];
    let mut thrust = vec![[0.0; 2]; slots];
    while !venv.finished() {
        venv.observe(&mut obs);
        policy.act(venv.contexts(), &obs, &mut thrust);
        let bad = venv
            .contexts()
            .iter()
            .zip(&thrust)
            .find(|(c, t)| c.episode.is_some() && !(t[0].is_finite() && t[1].is_finite()));
        if let Some((c, t)) = bad {
            let episode = c.episode.unwrap_or(first);
            return Err(EvalError::NonFinite {
                episode,
                thrust: *t,
            });
        }
        venv.step(&thrust, |episode, out, _| {
            let slot = &mut tallies[(episode - first) as usize];
            let tally = slot.get_or_insert_with(|| Tally::new(episode));
            tally.add(out);
            if out.done() {
                records.push(slot.take().map(|t| t.record).expect("tally"));
            }
        })?;
    }
    Ok(records)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::StepContext;
    use crate::policy::Random;

    #[test]
    fn wilson_matches_worked_values() {
        // 189 of 10 000 (Table 6, DDPG-3C): p = 1.89 %, interval ≈ [1.64 %, 2.18 %].
        let r = Rate::wilson(189, 10_000);
        assert!((r.rate - 0.0189).abs() < 1e-12);
        assert!(
            (r.low - 0.01640).abs() < 5e-5 && (r.high - 0.02177).abs() < 5e-5,
            "{r:?}"
        );
        let zero = Rate::wilson(0, 100);
        assert_eq!(zero.low, 0.0);
        assert!((zero.high - 0.0370).abs() < 1e-3);
    }

    #[test]
    fn tally_finds_tracks_and_succeeds() {
        let out = |d: f64, done: bool| StepOutcome {
            force: [0.0; 2],
            reward: 1.0,
            terminated: false,
            truncated: done,
            collided: false,
            target_sensed: d <= 200.0,
            target_distance: d,
            coverage: 0.5,
        };
        let mut t = Tally::new(3);
        // Steps 1–4 far, 5 sensed, 6–7 near, 8 away, then near from step 9 to the end (60).
        for step in 1..=60 {
            let d = match step {
                1..=4 => 300.0,
                5 => 150.0,
                6 | 7 => 10.0,
                8 => 30.0,
                _ => 5.0,
            };
            t.add(&out(d, step == 60));
        }
        let r = t.record;
        assert_eq!(r.steps_to_find, Some(5));
        assert_eq!(r.steps_to_track, Some(9));
        assert!(r.tracking_success, "close over the last 50 steps");
        assert_eq!(r.steps, 60);
        assert_eq!(r.episode_return, 60.0);
    }

    /// A policy whose thrust is not a number from the third step of episode 4 on.
    struct NanFrom;

    impl Policy for NanFrom {
        fn act(&mut self, ctx: &[StepContext], _: &[Observation], thrust: &mut [[f64; 2]]) {
            for (c, t) in ctx.iter().zip(thrust) {
                let bad = c.episode == Some(4) && c.step >= 2;
                *t = if bad { [f64::NAN, 0.0] } else { [10.0, -10.0] };
            }
        }
    }

    #[test]
    fn a_non_finite_thrust_is_an_error_not_a_metric() {
        let spec = EvalSpec {
            task: Task::Tracking,
            cfg: EnvConfig::default(),
            max_steps: 20,
            seed: 0,
            episodes: 8,
            threads: 2,
            batch: 3,
        };
        match evaluate(&spec, &|| Box::new(NanFrom) as Box<dyn Policy>) {
            Err(EvalError::NonFinite { episode: 4, .. }) => {}
            other => panic!("{other:?}"),
        }
        for episodes in [0, MAX_EPISODES + 1, u64::MAX] {
            let r = evaluate(&EvalSpec { episodes, ..spec }, &|| {
                Box::new(Random::new(1, 400.0)) as Box<dyn Policy>
            });
            assert!(matches!(r, Err(EvalError::Episodes(e)) if e == episodes));
        }
    }

    #[test]
    fn records_do_not_depend_on_threads_or_batch() {
        let base = EvalSpec {
            task: Task::Tracking,
            cfg: EnvConfig::default(),
            max_steps: 60,
            seed: 3,
            episodes: 23,
            threads: 1,
            batch: 1,
        };
        let make = || Box::new(Random::new(1, 400.0)) as Box<dyn Policy>;
        let one = evaluate(&base, &make).unwrap();
        assert_eq!(one.len(), 23);
        assert!(one.iter().enumerate().all(|(i, r)| r.episode == i as u64));
        for (threads, batch) in [(2, 1), (1, 7), (2, 64)] {
            let other = evaluate(
                &EvalSpec {
                    threads,
                    batch,
                    ..base
                },
                &make,
            )
            .unwrap();
            assert_eq!(one, other, "threads {threads}, batch {batch}");
        }
    }

    /// The five endings partition the episodes and agree with SPEC §5's metrics: held is the
    /// strict success, held or reached-not-held is reached safely, the two collided endings
    /// are the collisions. On pursuit's episodes, where all five occur.
    #[test]
    fn endings_partition_the_episodes_as_the_metrics_count_them() {
        let cfg = EnvConfig {
            target_offset_range: Some(25.0),
            obstacle_offset_range: Some(50.0),
            ..EnvConfig::default()
        };
        let spec = EvalSpec {
            task: Task::Tracking,
            cfg,
            max_steps: 500,
            seed: 0,
            episodes: 400,
            threads: 2,
            batch: 64,
        };
        let make = || Box::new(Random::new(1, 400.0)) as Box<dyn Policy>;
        let mut records = evaluate(&spec, &make).unwrap();
        let pursuit = crate::policy::PolicySpec::parse("pursuit").unwrap();
        records.extend(evaluate(&spec, &|| pursuit.build(&cfg, 0)).unwrap());
        let shares = Ending::shares(&records);
        assert!((shares.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        let m = Metrics::of(&records, 0);
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        assert!(
            close(shares[0], m.tracking_success.rate),
            "{shares:?} {m:?}"
        );
        assert!(close(shares[0] + shares[1], m.reached_safely.rate));
        assert!(close(shares[3] + shares[4], m.collisions.rate));
        assert!(
            shares.iter().all(|&s| s > 0.0),
            "every ending occurs: {shares:?}"
        );
    }
}
