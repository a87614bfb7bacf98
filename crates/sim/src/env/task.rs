//! One world run as one of the paper's four tasks: spawning, the step in SPEC §1's order,
//! rewards (Eq. 15–18, 20), observations and episode ends.

use rand::Rng as _;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

use super::config::EnvConfig;
use super::coverage::Coverage;
use super::geometry::Vec2;
use super::obs::{self, Observation};
use super::world::{Body, World};

/// The four tasks of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Task {
    /// Search stage (§4.1): cover the arena; 6-value state, Eq. 15–16, 500 steps.
    Search,
    /// Tracking stage (§4.2): stay close to the moving target under full perception; 10-value
    /// state, Eq. 17–18, 500 steps.
    Tracking,
    /// Single-stage baseline (§5.3): find and track with the sensor range; 10-value state,
    /// Eq. 20, 1000 steps.
    SingleStage,
    /// Whole period (§5.3): evaluation only; both stage states are observed, reward 0, 1000 steps.
    WholePeriod,
}

impl Task {
    pub const ALL: [Task; 4] = [
        Task::Search,
        Task::Tracking,
        Task::SingleStage,
        Task::WholePeriod,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Task::Search => "search",
            Task::Tracking => "tracking",
            Task::SingleStage => "single_stage",
            Task::WholePeriod => "whole_period",
        }
    }

    /// The episode length of SPEC §3.
    pub fn default_max_steps(self) -> u32 {
        match self {
            Task::Search | Task::Tracking => 500,
            Task::SingleStage | Task::WholePeriod => 1000,
        }
    }

    /// Length of the state a learner of this task sees: 6 for search, 10 otherwise.
    pub fn obs_dim(self) -> usize {
        match self {
            Task::Search => obs::SEARCH_DIM,
            _ => obs::TRACKING_DIM,
        }
    }

    /// Tracking-stage training perceives target and obstacles at any range (§4.2).
    pub fn full_perception(self) -> bool {
        self == Task::Tracking
    }

    /// In single-stage and whole-period episodes the target starts beyond the sensor range.
    fn target_starts_unseen(self) -> bool {
        matches!(self, Task::SingleStage | Task::WholePeriod)
    }
}

impl Observation {
    /// The state a learner of `task` sees.
    pub fn for_task(&self, task: Task) -> &[f32] {
        match task {
            Task::Search => &self.search,
            _ => &self.tracking,
        }
    }
}

/// A fully specified episode start: what a random reset draws, or what a scenario file fixes.
#[derive(Clone, Debug, PartialEq)]
pub struct Start {
    pub uav: Body,
    pub target: Body,
    pub obstacles: Vec<Vec2>,
}

/// What one step did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOutcome {
    /// The thrust applied, after clipping to ±F_max, N.
    pub force: [f64; 2],
    /// The sum of every reward term that applied this step (0 in whole_period).
    pub reward: f64,
    /// The episode reached a terminal state: collision, or (search) the coverage goal.
    pub terminated: bool,
    /// The episode hit its step limit without terminating; a learner bootstraps here.
    pub truncated: bool,
    pub collided: bool,
    /// The target is within the sensor range after the move.
    pub target_sensed: bool,
    /// UAV–target distance after the move, m.
    pub target_distance: f64,
    /// Covered fraction of the grid after the move.
    pub coverage: f64,
}

impl StepOutcome {
    pub fn done(&self) -> bool {
        self.terminated || self.truncated
    }
}

/// A random reset could not place the objects: the configuration leaves no free space.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("could not place the {what} after {tries} random draws: the world is too crowded")]
pub struct SpawnError {
    pub what: &'static str,
    pub tries: u32,
}

const SPAWN_TRIES: u32 = 100_000;

/// One world and its task's bookkeeping.
#[derive(Clone, Debug)]
pub struct Env {
    cfg: EnvConfig,
    task: Task,
    max_steps: u32,
    world: World,
    coverage: Coverage,
    step: u32,
    found: bool,
    done: bool,
}

impl Env {
    /// A world for `task`, episodes cut at `max_steps`. Call a reset before the first step.
    /// `cfg` must have passed `EnvConfig::validate`.
    pub fn new(task: Task, cfg: EnvConfig, max_steps: u32) -> Self {
        Self {
            coverage: Coverage::new(cfg.grid_side(), cfg.cell),
            cfg,
            task,
            max_steps,
            world: World::default(),
            step: 0,
            found: false,
            done: true,
        }
    }

    pub fn task(&self) -> Task {
        self.task
    }

    pub fn config(&self) -> &EnvConfig {
        &self.cfg
    }

    pub fn world(&self) -> &World {
        &self.world
    }

    /// Steps taken in the current episode.
    pub fn steps(&self) -> u32 {
        self.step
    }

    pub fn max_steps(&self) -> u32 {
        self.max_steps
    }

    pub fn coverage(&self) -> f64 {
        self.coverage.fraction()
    }

    /// Draws an episode start by SPEC §1 "spawning" from `rng` and resets to it. Obstacle
    /// centres uniform with the disc inside the arena and no two discs overlapping; UAV uniform
    /// with `spawn_clearance` from every wall and disc surface, uniform heading, speed uniform in
    /// [0, spawn_speed_max]; target uniform outside every disc (beyond the sensor range in
    /// single_stage and whole_period), uniform heading, speed `target_speed`.
    pub fn reset_random(&mut self, rng: &mut crate::rng::Rng) -> Result<(), SpawnError> {
        let start = self.draw_start(rng)?;
        self.reset_to(&start);
        Ok(())
    }

    fn draw_start(&self, rng: &mut crate::rng::Rng) -> Result<Start, SpawnError> {
        let cfg = &self.cfg;
        let (l, r) = (cfg.arena, cfg.obstacle_radius);
        let mut obstacles: Vec<Vec2> = Vec::with_capacity(cfg.obstacles);
        for _ in 0..cfg.obstacles {
            let c = draw_until(rng, "obstacles", |rng| {
                let c = Vec2::new(rng.gen_range(r..=l - r), rng.gen_range(r..=l - r));
                obstacles
                    .iter()
                    .all(|&o| (c - o).norm() > 2.0 * r)
                    .then_some(c)
            })?;
            obstacles.push(c);
        }
        let clear = cfg.spawn_clearance;
        let world = World {
            obstacles,
            ..World::default()
        };
        let uav_position = draw_until(rng, "UAV", |rng| {
            let p = Vec2::new(
                rng.gen_range(clear..=l - clear),
                rng.gen_range(clear..=l - clear),
            );
            (world.clearance(p, cfg) >= clear).then_some(p)
        })?;
        let uav_velocity =
            Vec2::from_angle(rng.gen_range(0.0..TAU)) * rng.gen_range(0.0..=cfg.spawn_speed_max);
        let unseen = self.task.target_starts_unseen();
        let target_position = draw_until(rng, "target", |rng| {
            let p = Vec2::new(rng.gen_range(0.0..=l), rng.gen_range(0.0..=l));
            let outside = world.obstacles.iter().all(|&c| (p - c).norm() > r);
            let d = (p - uav_position).norm();
            let far = !unseen || d > cfg.sensor_range;
            let near = unseen || cfg.target_spawn_within.is_none_or(|r| d <= r);
            (outside && far && near).then_some(p)
        })?;
        let target_velocity = Vec2::from_angle(rng.gen_range(0.0..TAU)) * cfg.target_speed;
        Ok(Start {
            uav: Body {
                position: uav_position,
                velocity: uav_velocity,
            },
            target: Body {
                position: target_position,
                velocity: target_velocity,
            },
            obstacles: world.obstacles,
        })
    }

    /// Resets to a fixed start. The cells under the sensor at the start count toward coverage,
    /// not toward reward.
    pub fn reset_to(&mut self, start: &Start) {
        self.world = World {
            uav: start.uav,
            target: start.target,
            obstacles: start.obstacles.clone(),
        };
        self.coverage.clear();
        self.coverage
            .mark(self.world.uav.position, self.cfg.sensor_range);
        self.step = 0;
        self.found = self.world.target_distance() <= self.cfg.sensor_range;
        self.done = false;
    }

    /// One step in SPEC §1's order: the target moves, the UAV moves by Eq. 1, then collision,
    /// sensing, coverage and the reward are evaluated at the new positions.
    pub fn step(&mut self, thrust: [f64; 2]) -> StepOutcome {
        assert!(!self.done, "step() on a finished episode: reset first");
        let cfg = self.cfg;
        // 1. The target moves and bounces.
        self.world.move_target(&cfg);
        // 2. The UAV moves (Eq. 1).
        let force = self.world.move_uav(thrust, &cfg);
        self.step += 1;
        // 3. Collision, sensing, coverage, reward.
        let collided = self.world.collided(&cfg);
        let d = self.world.target_distance();
        let sensed = d <= cfg.sensor_range;
        let new_cells = self
            .coverage
            .mark(self.world.uav.position, cfg.sensor_range);
        let coverage = self.coverage.fraction();
        let complete = self.task == Task::Search && coverage >= cfg.complete_fraction;
        let collision = if collided { cfg.collision_reward } else { 0.0 };
        let braking = if cfg.braking_reward != 0.0 && !collided {
            let excess = self.world.braking_excess(&cfg);
            cfg.braking_reward * (excess / cfg.safety_distance.max(1e-9)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let reward = match self.task {
            // Eq. 15–16: R = r_step + p·r_coverage + r_complete + r_collision, with r_coverage
            // the area newly covered this step (m²).
            Task::Search => {
                let area = f64::from(new_cells) * cfg.cell * cfg.cell;
                let r_complete = if complete { cfg.complete_reward } else { 0.0 };
                -cfg.step_cost + cfg.coverage_ratio * area + r_complete + collision
            }
            // Eq. 17–18: R = r_pro + r_collision, r_pro = 5/(d + 0.5), d in `proximity_unit`s.
            // (+ the braking term, 0 unless a study sets it.)
            Task::Tracking => cfg.proximity_reward(d) + collision + braking,
            // Eq. 20: R = r_pro + r_search + r_collision; r_search once, on first detection.
            Task::SingleStage => {
                let r_search = if sensed && !self.found {
                    cfg.find_reward
                } else {
                    0.0
                };
                cfg.proximity_reward(d) + r_search + collision + braking
            }
            Task::WholePeriod => 0.0,
        };
        self.found |= sensed;
        let terminated = collided || complete;
        let truncated = !terminated && self.step >= self.max_steps;
        self.done = terminated || truncated;
        StepOutcome {
            force,
            reward,
            terminated,
            truncated,
            collided,
            target_sensed: sensed,
            target_distance: d,
            coverage,
        }
    }

    /// Both stage states at the current instant (SPEC §2).
    pub fn observe(&self) -> Observation {
        let cfg = &self.cfg;
        let w = &self.world;
        let (p, v) = (w.uav.position, w.uav.velocity);
        let full = self.task.full_perception();
        let delta = w.target.position - p;
        let sensed = delta.norm() <= cfg.sensor_range;
        let seen = full || sensed;
        let sensor_limited = obs::Reading {
            uav_position: p,
            uav_velocity: v,
            target_offset: sensed.then_some(delta),
            target_velocity: sensed.then_some(w.target.velocity),
            obstacle_offset: w.obstacle_offset(p, cfg, cfg.sensor_range),
        };
        // Under full perception (tracking training) the target and the obstacles are read at
        // any range; search always reads through the sensor.
        let tracking = obs::Reading {
            target_offset: seen.then_some(delta),
            target_velocity: seen.then_some(w.target.velocity),
            obstacle_offset: if full {
                w.obstacle_offset(p, cfg, f64::INFINITY)
            } else {
                sensor_limited.obstacle_offset
            },
            ..sensor_limited
        };
        Observation {
            search: obs::encode(&obs::SEARCH_STATE, &sensor_limited, cfg),
            tracking: obs::encode(&obs::TRACKING_STATE, &tracking, cfg),
            target_sensed: sensed,
            target_read: seen,
        }
    }
}

/// Rejection sampling with a bound, so that an impossible configuration is an error, not a hang.
fn draw_until<T>(
    rng: &mut crate::rng::Rng,
    what: &'static str,
    mut draw: impl FnMut(&mut crate::rng::Rng) -> Option<T>,
) -> Result<T, SpawnError> {
    for _ in 0..SPAWN_TRIES {
        if let Some(x) = draw(rng) {
            return Ok(x);
        }
    }
    Err(SpawnError {
        what,
        tries: SPAWN_TRIES,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::vec::EpisodeStarts;

    fn body(x: f64, y: f64, vx: f64, vy: f64) -> Body {
        Body {
            position: Vec2::new(x, y),
            velocity: Vec2::new(vx, vy),
        }
    }

    fn env_at(task: Task, uav: Body, target: Body, obstacles: Vec<Vec2>) -> Env {
        let mut env = Env::new(task, EnvConfig::default(), task.default_max_steps());
        env.reset_to(&Start {
            uav,
            target,
            obstacles,
        });
        env
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn search_reward_is_step_cost_plus_new_area() {
        let mut env = env_at(
            Task::Search,
            body(400.0, 400.0, 0.0, 0.0),
            body(0.0, 0.0, 0.0, 0.0),
            vec![],
        );
        let before = env.coverage.covered();
        let out = env.step([400.0, 0.0]); // Δv = 4 m/s, moves 0.4 m
        let new = env.coverage.covered() - before;
        // −0.1 + 0.001·(new cells × 100 m²)
        assert!(close(out.reward, -0.1 + 0.1 * f64::from(new)), "{out:?}");
        // Staying put covers nothing: the reward is the bare cost.
        let mut still = env_at(
            Task::Search,
            body(400.0, 400.0, 0.0, 0.0),
            body(0.0, 0.0, 0.0, 0.0),
            vec![],
        );
        assert!(close(still.step([0.0, 0.0]).reward, -0.1));
    }

    #[test]
    fn search_ends_with_300_at_95_percent() {
        let mut env = env_at(
            Task::Search,
            body(400.0, 400.0, 0.0, 0.0),
            body(0.0, 0.0, 0.0, 0.0),
            vec![],
        );
        // Cover the whole grid but six columns (x in [600, 660]: 7.5 %), then fly towards them.
        for j in 0..80 {
            for i in 0..80 {
                let c = Vec2::new(i as f64 * 10.0 + 5.0, j as f64 * 10.0 + 5.0);
                if !(60..66).contains(&i) {
                    env.coverage.mark(c, 0.1);
                }
            }
        }
        assert!(env.coverage() < 0.95);
        let mut last = None;
        for _ in 0..500 {
            let out = env.step([400.0, 0.0]);
            if out.done() {
                last = Some(out);
                break;
            }
        }
        let out = last.expect("episode ended");
        assert!(out.terminated && !out.truncated && !out.collided);
        assert!(out.coverage >= 0.95);
        assert!(out.reward > 300.0 - 0.1, "{}", out.reward);
    }

    #[test]
    fn tracking_reward_is_proximity_and_collision() {
        // Target 99.5 m to the right, moving away at 30 m/s: after the step it is 102.5 m away.
        let mut env = env_at(
            Task::Tracking,
            body(300.0, 400.0, 0.0, 0.0),
            body(399.5, 400.0, 30.0, 0.0),
            vec![],
        );
        let out = env.step([0.0, 0.0]);
        assert!(close(out.target_distance, 102.5));
        assert!(close(out.reward, 5.0 / 103.0));
        assert!(!out.done());
        // A UAV at 10.5 m from the left wall moving left at 10 m/s collides: −200 and terminal.
        let mut env = env_at(
            Task::Tracking,
            body(10.5, 400.0, -10.0, 0.0),
            body(60.0, 400.0, 0.0, 0.0),
            vec![],
        );
        let out = env.step([0.0, 0.0]);
        assert!(out.collided && out.terminated && !out.truncated);
        assert!(close(out.reward, 5.0 / (50.5 + 0.5) - 200.0));
    }

    #[test]
    fn the_braking_term_costs_a_stop_past_the_boundary_only() {
        // After the step the UAV is 26 m from the left wall (16 m to the boundary) at 40 m/s
        // towards it: a full stop takes 20 m, 4 m past it, so 0.4 of the term; at 30 m/s it
        // stops short (11.25 m) and pays nothing.
        let cfg = EnvConfig {
            braking_reward: -10.0,
            ..EnvConfig::default()
        };
        for (vx, term) in [(-40.0, -4.0), (-30.0, 0.0)] {
            let mut env = Env::new(Task::Tracking, cfg, Task::Tracking.default_max_steps());
            let x = 26.0 - vx * cfg.dt;
            env.reset_to(&Start {
                uav: body(x, 400.0, vx, 0.0),
                target: body(x + 20.0, 400.0, 0.0, 0.0),
                obstacles: vec![],
            });
            let out = env.step([0.0, 0.0]);
            let pro = cfg.proximity_reward(out.target_distance);
            assert!(close(out.reward, pro + term), "{vx} m/s: {}", out.reward);
        }
    }

    #[test]
    fn single_stage_pays_the_find_bonus_once() {
        // Target 201 m away, approaching at 30 m/s: sensed after the first step (198 m).
        let mut env = env_at(
            Task::SingleStage,
            body(300.0, 400.0, 0.0, 0.0),
            body(501.0, 400.0, -30.0, 0.0),
            vec![],
        );
        let first = env.step([0.0, 0.0]);
        assert!(first.target_sensed);
        assert!(close(first.reward, 5.0 / 198.5 + 100.0));
        let second = env.step([0.0, 0.0]);
        assert!(close(second.reward, 5.0 / 195.5), "no second bonus");
    }

    #[test]
    fn truncation_is_not_termination() {
        let mut env = Env::new(Task::WholePeriod, EnvConfig::default(), 3);
        env.reset_to(&Start {
            uav: body(400.0, 400.0, 0.0, 0.0),
            target: body(100.0, 100.0, 0.0, 0.0),
            obstacles: vec![],
        });
        let outs: Vec<_> = (0..3).map(|_| env.step([0.0, 0.0])).collect();
        assert!(outs[..2].iter().all(|o| !o.done()));
        assert!(outs[2].truncated && !outs[2].terminated);
        assert!(outs.iter().all(|o| o.reward == 0.0));
    }

    #[test]
    fn observation_under_full_perception_and_sensor_range() {
        let uav = body(400.0, 400.0, 20.0, -40.0);
        let target = body(100.0, 450.0, 10.0, 0.0); // 304 m away
        let far_obstacle = vec![Vec2::new(700.0, 700.0)];
        let tracking = env_at(Task::Tracking, uav, target, far_obstacle.clone()).observe();
        // p = (0, 0), v = (0.5, −1); target Δ = (−300, 50) → (0, 0.625); v_t = (0.625, 0.5);
        // nearest surface: the walls and the disc are all beyond 200 m.
        assert_eq!(
            tracking.tracking[..8],
            [0.0, 0.0, 0.5, -1.0, 0.0, 0.625, 0.625, 0.5]
        );
        assert!(!tracking.target_sensed);
        let single = env_at(Task::SingleStage, uav, target, far_obstacle).observe();
        assert_eq!(
            single.tracking[4..],
            [1.0, 1.0, 0.0, 0.0, 1.0, 1.0],
            "sentinels"
        );
        assert_eq!(single.search, [0.0, 0.0, 0.5, -1.0, 1.0, 1.0]);
    }

    #[test]
    fn obstacle_offsets_read_at_their_own_range() {
        let uav = body(400.0, 400.0, 0.0, 0.0);
        let target = body(420.0, 400.0, 0.0, 0.0);
        // The disc's nearest surface point is 25 m east, 0 north; the walls are 400 m away.
        let obstacles = vec![Vec2::new(475.0, 400.0)];
        let mut env = env_at(Task::Search, uav, target, obstacles.clone());
        assert_eq!(
            env.observe().search[4..],
            [0.5625, 0.5],
            "by the sensor's 200 m"
        );
        env.cfg.obstacle_offset_range = Some(50.0);
        assert_eq!(env.observe().search[4..], [0.75, 0.5], "by 50 m");
        let mut tracking = env_at(Task::Tracking, uav, target, obstacles);
        tracking.cfg.obstacle_offset_range = Some(50.0);
        let o = tracking.observe().tracking;
        assert_eq!(
            (o[4], o[8]),
            (0.55, 0.75),
            "d_target by 200 m, d_obs by 50 m"
        );
    }

    #[test]
    fn random_starts_follow_the_spawning_rules() {
        let cfg = EnvConfig::default();
        for task in Task::ALL {
            let starts = EpisodeStarts::new(11);
            let mut env = Env::new(task, cfg, task.default_max_steps());
            for episode in 0..300 {
                starts.reset(&mut env, episode).unwrap();
                let w = env.world();
                assert!(w.clearance(w.uav.position, &cfg) >= cfg.spawn_clearance);
                assert!(w.uav.velocity.norm() <= cfg.spawn_speed_max + 1e-12);
                assert!(close(w.target.velocity.norm(), cfg.target_speed));
                for (i, &c) in w.obstacles.iter().enumerate() {
                    assert!(c.x >= 50.0 && c.x <= 750.0 && c.y >= 50.0 && c.y <= 750.0);
                    assert!((w.target.position - c).norm() > 50.0);
                    assert!(w.obstacles[..i].iter().all(|&o| (o - c).norm() > 100.0));
                }
                if matches!(task, Task::SingleStage | Task::WholePeriod) {
                    assert!(w.target_distance() > 200.0);
                }
            }
        }
    }

    #[test]
    fn a_crowded_world_is_an_error_not_a_hang() {
        let cfg = EnvConfig {
            obstacles: 100,
            ..EnvConfig::default()
        };
        let mut env = Env::new(Task::Search, cfg, 500);
        let err = EpisodeStarts::new(0).reset(&mut env, 0).unwrap_err();
        assert_eq!(err.what, "obstacles");
    }
}

#[cfg(test)]
mod properties {
    use super::*;
    use crate::env::vec::EpisodeStarts;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// The target never ends a step inside a disc or outside the arena, and coverage never
        /// decreases, whatever the thrust.
        #[test]
        fn target_stays_free_and_coverage_grows(
            seed in any::<u64>(),
            episode in 0u64..1_000_000,
            obstacles in 0usize..8,
            thrusts in proptest::collection::vec([-600.0f64..600.0, -600.0f64..600.0], 1..300),
        ) {
            let cfg = EnvConfig { obstacles, ..EnvConfig::default() };
            let mut env = Env::new(Task::Tracking, cfg, 1000);
            EpisodeStarts::new(seed).reset(&mut env, episode).unwrap();
            let mut coverage = env.coverage();
            for t in thrusts {
                let out = env.step(t);
                let w = env.world();
                let p = w.target.position;
                prop_assert!((0.0..=800.0).contains(&p.x) && (0.0..=800.0).contains(&p.y), "{p:?}");
                for &c in &w.obstacles {
                    prop_assert!((p - c).norm() >= 50.0 - 1e-9, "target {p:?} inside {c:?}");
                }
                prop_assert!((w.target.velocity.norm() - 30.0).abs() < 1e-9);
                prop_assert!(out.coverage >= coverage);
                coverage = out.coverage;
                if out.done() {
                    break;
                }
            }
        }

        /// A reset is a pure function of (seed, episode index).
        #[test]
        fn same_seed_same_episode(seed in any::<u64>(), episode in any::<u64>()) {
            let starts = EpisodeStarts::new(seed);
            let mut a = Env::new(Task::SingleStage, EnvConfig::default(), 1000);
            let mut b = a.clone();
            starts.reset(&mut a, episode).unwrap();
            starts.reset(&mut b, episode.wrapping_add(1)).unwrap();
            starts.reset(&mut b, episode).unwrap();
            prop_assert_eq!(a.world(), b.world());
            for _ in 0..20 {
                prop_assert_eq!(a.step([100.0, -50.0]), b.step([100.0, -50.0]));
            }
        }
    }
}
