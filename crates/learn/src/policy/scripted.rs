//! Hand-written controllers: a yardstick that does not depend on learning (issue 7). Each reads
//! only what its stage's observation holds (SPEC §2), decoded back to metres with the world's
//! configuration, and commands a velocity that a deadbeat loop turns into thrust.
//!
//! Shared pieces:
//! - **velocity loop**: F = m·(v_des − v)/Δt, clipped to ±F_max per axis (reach v_des in one
//!   step when the thrust allows: the derivative term of the chase).
//! - **guard**: a surface d metres away bounds the speed towards it to
//!   √(2·a·(d − d_safe − margin)) − a·Δt with a = ½·F_max/m, so the UAV can always brake in time.
//!   The nearest-obstacle reading (d_obs) gives one such surface, and the normal speed given up
//!   there is turned along it, so the UAV slides round an obstacle instead of stopping at it; the
//!   four walls, known from the UAV's own position and the arena's size, bound each axis. A
//!   reading that is a wall hides any obstacle beyond it; the lawnmower, which runs along walls
//!   at full speed, lets such a reading bound its speed in every direction (braking at the full
//!   F_max/m). The pursuit does not: it would lose a target that runs along a wall.

use crate::env::obs::{self, layout, Quantity};
use crate::env::{EnvConfig, Observation, ObstacleReading, StepContext, Vec2};
use crate::policy::Policy;

/// Extra clearance kept beyond the safety distance, m.
const MARGIN: f64 = 6.0;
/// Pursuit: proportional gain on the predicted target offset, 1/s.
const PURSUIT_GAIN: f64 = 1.2;
/// Pursuit: how far ahead the target's position is predicted, s.
const PURSUIT_LOOKAHEAD: f64 = 0.3;
/// Lawnmower: the lanes' spacing (the sensor's diameter, 400 m) and their distance from the
/// walls along the sweep (so that the corner cells come within the sensor).
const SWATH: f64 = 400.0;
const LANE_END: f64 = 40.0;
/// Lawnmower: gain pulling the UAV onto its lane, 1/s.
const LANE_GAIN: f64 = 2.0;

/// Decodes observations and encodes thrust for one world configuration.
#[derive(Clone, Copy, Debug)]
struct Decoder {
    cfg: EnvConfig,
}

impl Decoder {
    fn position(&self, o: &[f32]) -> Vec2 {
        Quantity::UavPosition
            .decode(&o[layout::POSITION], &self.cfg)
            .expect("a position always reads")
    }

    fn velocity(&self, o: &[f32]) -> Vec2 {
        Quantity::UavVelocity
            .decode(&o[layout::VELOCITY], &self.cfg)
            .expect("a velocity always reads")
    }

    /// The surface an obstacle offset reading shows, or `None` for nothing in range (the
    /// sentinel 1). Under the per-axis reading each axis is a surface of its own, straight
    /// along it: the nearer of the two is the one the guard heeds (the walls it reads from the
    /// UAV's position anyway). A reading at the range's far end in +x and +y looks like the
    /// sentinel; it is at least √2 ranges away (71 m at the reference's 50 m), farther than any
    /// speed the guard allows needs to stop, so taking it for nothing changes no command.
    fn offset(&self, pair: &[f32]) -> Option<Vec2> {
        match self.cfg.obstacle_reading {
            ObstacleReading::Nearest | ObstacleReading::Discs => {
                Quantity::ObstacleOffset.decode(pair, &self.cfg)
            }
            ObstacleReading::PerAxis => {
                let r = self.cfg.obstacle_offset_range();
                let axis = |a: f32| (a != 1.0).then(|| obs::offset_axis(a, r));
                match (axis(pair[0]), axis(pair[1])) {
                    (Some(x), Some(y)) if y.abs() < x.abs() => Some(Vec2::new(0.0, y)),
                    (Some(x), _) => Some(Vec2::new(x, 0.0)),
                    (None, y) => y.map(|y| Vec2::new(0.0, y)),
                }
            }
        }
    }

    /// The target offset, where the world says the tracking state holds the target (`read`):
    /// the encoding alone cannot tell a target beyond the d_target range in +x and +y, which
    /// reads (1, 1), from one not sensed.
    fn target_offset(&self, pair: &[f32], read: bool) -> Option<Vec2> {
        let r = self.cfg.target_offset_range();
        read.then(|| Vec2::new(obs::offset_axis(pair[0], r), obs::offset_axis(pair[1], r)))
    }

    fn target_velocity(&self, pair: &[f32]) -> Vec2 {
        Quantity::TargetVelocity
            .decode(pair, &self.cfg)
            .expect("a velocity always reads")
    }

    /// Clips `v` per axis to ±v_max.
    fn clip_velocity(&self, v: Vec2) -> Vec2 {
        let m = self.cfg.v_max;
        Vec2::new(v.x.clamp(-m, m), v.y.clamp(-m, m))
    }

    /// The highest safe speed towards a surface `d` metres away: one that braking at
    /// a = ½·F_max/m can still cancel before the safety distance (plus a margin).
    fn safe_speed(&self, d: f64) -> f64 {
        self.stop_speed(d, 0.5)
    }

    /// The speed from which braking at `share`·F_max/m stops before the safety distance and
    /// margin, `d` metres ahead.
    fn stop_speed(&self, d: f64, share: f64) -> f64 {
        let a = share * self.cfg.thrust_max / self.cfg.mass;
        let room = (d - self.cfg.safety_distance - MARGIN).max(0.0);
        (2.0 * a * room).sqrt() - a * self.cfg.dt
    }

    /// Whether an obstacle reading is a wall's (the foot of the perpendicular from `p`).
    fn is_wall(&self, offset: Vec2, p: Vec2) -> bool {
        let l = self.cfg.arena;
        let near = |a: f64, b: f64| (a - b).abs() < 0.01;
        (near(offset.y, 0.0) && (near(offset.x, -p.x) || near(offset.x, l - p.x)))
            || (near(offset.x, 0.0) && (near(offset.y, -p.y) || near(offset.y, l - p.y)))
    }

    /// The guard. An obstacle reading `nearest` bounds the speed towards it. With a `detour`,
    /// the normal speed given up is turned along the surface: the way round is chosen when the
    /// guard first engages (the way the UAV already moves, unless that side is too narrow to pass
    /// between the disc and a wall) and kept in `detour` until it lets go. The walls, known from
    /// the UAV's own position, bound each axis. With `wary`, a wall reading bounds the speed in
    /// every direction.
    fn guard(
        &self,
        v_des: Vec2,
        p: Vec2,
        v: Vec2,
        nearest: Option<Vec2>,
        mut detour: Option<&mut Option<f64>>,
        wary: bool,
    ) -> Vec2 {
        let (current, mut v) = (v, v_des);
        let disc = nearest.filter(|&o| o.norm() > 0.0 && !self.is_wall(o, p));
        let mut engaged = false;
        if let Some(offset) = disc {
            let d = offset.norm();
            let n = offset * (1.0 / d);
            let allowed = self.safe_speed(d);
            let toward = v.dot(n);
            engaged = toward > allowed;
            match detour.as_deref_mut() {
                Some(way) if engaged => {
                    let perpendicular = Vec2::new(-n.y, n.x);
                    let sign = *way.get_or_insert_with(|| {
                        let along = [current, v].map(|u| u.dot(perpendicular));
                        let sign = along
                            .into_iter()
                            .find(|a| a.abs() > 1.0)
                            .map_or(1.0, f64::signum);
                        // Never round the disc on a side too narrow to pass it by a wall.
                        let centre = p + offset + n * self.cfg.obstacle_radius;
                        let pass = self.cfg.obstacle_radius + self.cfg.safety_distance + MARGIN;
                        let l = self.cfg.arena;
                        let q = centre + perpendicular * (sign * pass);
                        let gap = q.x.min(l - q.x).min(q.y).min(l - q.y);
                        if gap < pass - self.cfg.obstacle_radius {
                            -sign
                        } else {
                            sign
                        }
                    });
                    let speed = v.norm();
                    let slide = (speed * speed - allowed.max(0.0).powi(2)).max(0.0).sqrt();
                    v = n * allowed + perpendicular * (sign * slide);
                }
                _ if engaged => v = v - n * (toward - allowed),
                _ => {}
            }
        }
        if let (false, Some(way)) = (engaged, detour) {
            *way = None;
        }
        // A wall reading hides any obstacle farther away than the wall: keep a speed that full
        // braking could still stop short of one there, in every direction.
        if let Some(wall) = nearest.filter(|&o| wary && self.is_wall(o, p)) {
            let limit = self.stop_speed(wall.norm(), 1.0).max(0.0);
            let speed = v.norm();
            if speed > limit {
                v = v * (limit / speed);
            }
        }
        let l = self.cfg.arena;
        Vec2::new(
            v.x.clamp(-self.safe_speed(p.x), self.safe_speed(l - p.x)),
            v.y.clamp(-self.safe_speed(p.y), self.safe_speed(l - p.y)),
        )
    }

    /// The velocity loop: the thrust that reaches `v_des` from `v` in one step, clipped to
    /// ±F_max per axis.
    fn thrust(&self, v_des: Vec2, v: Vec2) -> [f64; 2] {
        let k = self.cfg.mass / self.cfg.dt;
        let f = self.cfg.thrust_max;
        [
            ((v_des.x - v.x) * k).clamp(-f, f),
            ((v_des.y - v.y) * k).clamp(-f, f),
        ]
    }
}

/// Tracking: a proportional-derivative chase of the target's predicted position, guarded.
/// Reads the 10-value tracking state.
pub struct Pursuit {
    dec: Decoder,
}

impl Pursuit {
    pub fn new(cfg: EnvConfig) -> Self {
        Self {
            dec: Decoder { cfg },
        }
    }

    fn act_one(&self, observation: &Observation) -> [f64; 2] {
        let (dec, o) = (&self.dec, &observation.tracking);
        let v = dec.velocity(o);
        let v_des = match dec.target_offset(&o[layout::TARGET_OFFSET], observation.target_read) {
            // The target is not perceived: hold still.
            None => Vec2::ZERO,
            Some(delta) => {
                let v_t = dec.target_velocity(&o[layout::TARGET_VELOCITY]);
                // v_des = v_t + k·(Δ + v_t·τ)
                dec.clip_velocity(v_t + (delta + v_t * PURSUIT_LOOKAHEAD) * PURSUIT_GAIN)
            }
        };
        let safe = dec.guard(
            v_des,
            dec.position(o),
            v,
            dec.offset(&o[layout::TRACKING_OBSTACLE]),
            None,
            false,
        );
        dec.thrust(safe, v)
    }
}

impl Policy for Pursuit {
    fn act(&mut self, _: &[StepContext], obs: &[Observation], thrust: &mut [[f64; 2]]) {
        for (o, t) in obs.iter().zip(thrust) {
            *t = self.act_one(o);
        }
    }
}

/// Where a lawnmower is in its sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Sweep {
    /// Index of the current lane.
    lane: usize,
    /// Which way the next lane change goes: +1 or −1 (ping-pong over the lanes).
    lane_step: isize,
    /// Sweep direction along x: +1 or −1.
    dir: f64,
    /// Lane ends reached so far; the first (the nearer end of the first lane) starts the sweep.
    ends: u32,
    /// The way round the obstacle being passed (±1), while the guard holds on to it.
    detour: Option<f64>,
}

/// Search: a boustrophedon sweep along lanes one swath (400 m, the sensor's diameter) apart,
/// y = 200 and 600 in the paper's arena. It flies to the nearer end of the nearer lane, sweeps
/// the lane end to end, moves to the next lane and sweeps back, and so on; guarded. Reads the
/// 6-value search state only.
pub struct Lawnmower {
    dec: Decoder,
    lanes: Vec<f64>,
    sweeps: Vec<Sweep>,
}

impl Lawnmower {
    pub fn new(cfg: EnvConfig) -> Self {
        let n = (cfg.arena / SWATH).ceil().max(1.0) as usize;
        let spacing = cfg.arena / n as f64;
        Self {
            dec: Decoder { cfg },
            lanes: (0..n).map(|i| (i as f64 + 0.5) * spacing).collect(),
            sweeps: Vec::new(),
        }
    }

    fn start(&self, p: Vec2) -> Sweep {
        let lane = (0..self.lanes.len())
            .min_by(|&a, &b| {
                (self.lanes[a] - p.y)
                    .abs()
                    .total_cmp(&(self.lanes[b] - p.y).abs())
            })
            .unwrap_or(0);
        let lane_step = if lane + 1 < self.lanes.len() { 1 } else { -1 };
        let dir = if p.x < self.dec.cfg.arena / 2.0 {
            -1.0
        } else {
            1.0
        };
        Sweep {
            lane,
            lane_step,
            dir,
            ends: 0,
            detour: None,
        }
    }

    fn act_one(&self, sweep: &mut Sweep, o: &[f32]) -> [f64; 2] {
        let dec = &self.dec;
        let (l, vmax) = (dec.cfg.arena, dec.cfg.v_max);
        let (p, v) = (dec.position(o), dec.velocity(o));
        let end = if sweep.dir > 0.0 {
            l - LANE_END
        } else {
            LANE_END
        };
        if (end - p.x) * sweep.dir <= 0.0 {
            // A lane end: turn round; after a full lane, change lanes first.
            if sweep.ends > 0 && self.lanes.len() > 1 {
                let next = sweep.lane as isize + sweep.lane_step;
                if next < 0 || next >= self.lanes.len() as isize {
                    sweep.lane_step = -sweep.lane_step;
                }
                sweep.lane = (sweep.lane as isize + sweep.lane_step) as usize;
            }
            sweep.ends += 1;
            sweep.dir = -sweep.dir;
        }
        let dy = self.lanes[sweep.lane] - p.y;
        // Change lanes before sweeping on: no x motion while far off the lane, except on the way
        // to the first lane end.
        let vx = if dy.abs() > 20.0 && sweep.ends > 0 {
            0.0
        } else {
            sweep.dir * vmax
        };
        let v_des = dec.clip_velocity(Vec2::new(vx, dy * LANE_GAIN));
        let safe = dec.guard(
            v_des,
            p,
            v,
            dec.offset(&o[layout::SEARCH_OBSTACLE]),
            Some(&mut sweep.detour),
            true,
        );
        dec.thrust(safe, v)
    }
}

impl Policy for Lawnmower {
    fn act(&mut self, ctx: &[StepContext], obs: &[Observation], thrust: &mut [[f64; 2]]) {
        if self.sweeps.len() != ctx.len() {
            self.sweeps = obs
                .iter()
                .map(|o| self.start(self.dec.position(&o.search)))
                .collect();
        }
        for i in 0..ctx.len() {
            if ctx[i].episode.is_none() {
                continue;
            }
            if ctx[i].step == 0 {
                self.sweeps[i] = self.start(self.dec.position(&obs[i].search));
            }
            let mut sweep = self.sweeps[i];
            thrust[i] = self.act_one(&mut sweep, &obs[i].search);
            self.sweeps[i] = sweep;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::Task;
    use crate::eval::{evaluate, EvalSpec, Metrics};
    use crate::policy::PolicySpec;

    fn metrics(task: Task, policy: &str, episodes: u64) -> Metrics {
        let cfg = EnvConfig::default();
        let spec = EvalSpec {
            task,
            cfg,
            max_steps: task.default_max_steps(),
            seed: 0,
            episodes,
            threads: 2,
            batch: 64,
        };
        let policy = PolicySpec::parse(policy).unwrap();
        Metrics::of(&evaluate(&spec, &|| policy.build(&cfg, 0)).unwrap(), 0)
    }

    /// The world is trackable and coverable: a plain controller reaches the bars of issue 7
    /// (collisions under 5 %, tracking success over 90 %, coverage over 85 %).
    #[test]
    fn scripted_controllers_reach_the_yardstick() {
        let pursuit = metrics(Task::Tracking, "pursuit", 1000);
        assert!(pursuit.collisions.rate < 0.05, "{pursuit:?}");
        assert!(pursuit.tracking_success.rate > 0.90, "{pursuit:?}");
        let lawnmower = metrics(Task::Search, "lawnmower", 1000);
        assert!(lawnmower.collisions.rate < 0.05, "{lawnmower:?}");
        assert!(lawnmower.coverage > 0.85, "{lawnmower:?}");
        let two_stage = metrics(Task::WholePeriod, "two_stage_scripted", 400);
        assert!(
            two_stage.found.rate > 0.8 && two_stage.reached_safely.rate > 0.8,
            "{two_stage:?}"
        );
    }

    #[test]
    fn decoder_inverts_the_encodings() {
        let cfg = EnvConfig::default();
        let dec = Decoder { cfg };
        let p = dec.position(&[-0.5, 0.25]);
        assert_eq!(p, Vec2::new(200.0, 500.0));
        assert_eq!(dec.offset(&[1.0, 1.0]), None);
        assert_eq!(dec.offset(&[0.25, 0.5]), Some(Vec2::new(-100.0, 0.0)));
        assert_eq!(dec.target_velocity(&[0.875, 0.5]), Vec2::new(30.0, 0.0));
        // A wall reading from (30, 500) is the foot of the perpendicular on x = 0.
        assert!(dec.is_wall(Vec2::new(-30.0, 0.0), Vec2::new(30.0, 500.0)));
        assert!(!dec.is_wall(Vec2::new(-30.0, 0.0), Vec2::new(300.0, 500.0)));
    }

    proptest::proptest! {
        /// Encoding a state with `env::obs` and decoding it gives it back (to f32 precision),
        /// for any reading within the ranges the encodings do not clip.
        #[test]
        fn decoding_inverts_encoding(
            x in 0.0f64..800.0, y in 0.0f64..800.0,
            vx in -40.0f64..40.0, vy in -40.0f64..40.0,
            dx in -199.0f64..199.0, dy in -199.0f64..199.0,
            tx in -40.0f64..40.0, ty in -40.0f64..40.0,
            range in proptest::sample::select(vec![None, Some(50.0), Some(120.0)]),
            obstacle_range in proptest::sample::select(vec![None, Some(50.0)]),
            ox in -0.99f64..0.99, oy in -0.99f64..0.99,
        ) {
            use crate::env::obs;
            let cfg = EnvConfig {
                target_offset_range: range,
                obstacle_offset_range: obstacle_range,
                ..EnvConfig::default()
            };
            let dec = Decoder { cfg };
            let mut o = [0.0f32; crate::env::obs::TRACKING_DIM];
            let r = cfg.target_offset_range();
            let (dx, dy) = (dx * r / 200.0, dy * r / 200.0);
            o[layout::POSITION].copy_from_slice(&obs::position(Vec2::new(x, y), &cfg));
            o[layout::VELOCITY].copy_from_slice(&obs::velocity(Vec2::new(vx, vy), &cfg));
            o[layout::TARGET_OFFSET].copy_from_slice(&obs::offset(Some(Vec2::new(dx, dy)), r));
            o[layout::TARGET_VELOCITY]
                .copy_from_slice(&obs::target_velocity(Some(Vec2::new(tx, ty)), &cfg));
            let close = |a: Vec2, b: Vec2, scale: f64| (a - b).norm() <= 1e-6 * scale;
            proptest::prop_assert!(close(dec.position(&o), Vec2::new(x, y), 800.0));
            proptest::prop_assert!(close(dec.velocity(&o), Vec2::new(vx, vy), 40.0));
            let back = dec.target_offset(&o[layout::TARGET_OFFSET], true).unwrap();
            proptest::prop_assert!(close(back, Vec2::new(dx, dy), r), "{back:?}");
            let v_t = dec.target_velocity(&o[layout::TARGET_VELOCITY]);
            proptest::prop_assert!(close(v_t, Vec2::new(tx, ty), 40.0));
            let ro = cfg.obstacle_offset_range();
            let d_obs = Vec2::new(ox * ro, oy * ro);
            let back = dec.offset(&obs::offset(Some(d_obs), ro)).unwrap();
            proptest::prop_assert!(close(back, d_obs, ro), "{back:?}");
        }
    }

    /// Issue 46's blind spot: under the reference's 25 m d_target range a target 30 m away in
    /// +x and +y reads (1, 1), the "not sensed" value; the pursuit decided "not perceived"
    /// from it and held still. It now takes the world's word and chases.
    #[test]
    fn pursuit_chases_a_target_that_reads_like_the_sentinel() {
        use crate::env::obs::{self, Reading, TRACKING_STATE};
        let cfg = EnvConfig {
            target_offset_range: Some(25.0),
            obstacle_offset_range: Some(50.0),
            ..EnvConfig::default()
        };
        let reading = Reading {
            uav_position: Vec2::new(400.0, 400.0),
            uav_velocity: Vec2::ZERO,
            target_offset: Some(Vec2::new(30.0, 30.0)),
            target_velocity: Some(Vec2::new(0.0, 30.0)),
            obstacle_offset: None,
        };
        let tracking = obs::encode(&TRACKING_STATE, &reading, &cfg);
        assert_eq!(&tracking[layout::TARGET_OFFSET], &[1.0, 1.0]);
        let seen = Observation {
            tracking,
            target_sensed: true,
            target_read: true,
            ..Observation::default()
        };
        let thrust = Pursuit::new(cfg).act_one(&seen);
        assert!(thrust[0] > 0.0 && thrust[1] > 0.0, "{thrust:?}");
        let unseen = Observation {
            target_read: false,
            ..seen
        };
        assert_eq!(
            Pursuit::new(cfg).act_one(&unseen),
            [0.0, 0.0],
            "holds still"
        );
    }

    /// Under the per-axis reading the guard heeds the nearer axis's surface, straight along it.
    #[test]
    fn per_axis_readings_decode_to_the_nearer_axis() {
        let cfg = EnvConfig {
            obstacle_reading: ObstacleReading::PerAxis,
            obstacle_offset_range: Some(50.0),
            ..EnvConfig::default()
        };
        let dec = Decoder { cfg };
        // x: −30 m (0.2), y: +20 m (0.7): the y surface is nearer.
        let near = |got: Option<Vec2>, want: Vec2| got.is_some_and(|g| (g - want).norm() < 1e-4);
        assert!(near(dec.offset(&[0.2, 0.7]), Vec2::new(0.0, 20.0)));
        assert!(near(dec.offset(&[0.2, 1.0]), Vec2::new(-30.0, 0.0)));
        assert_eq!(dec.offset(&[1.0, 1.0]), None);
    }

    #[test]
    fn guard_brakes_before_a_wall() {
        let dec = Decoder {
            cfg: EnvConfig::default(),
        };
        // 20 m from the right wall, asked for +40 m/s: the guard allows at most
        // √(2·20·(20 − 16)) − 2 ≈ 10.6 m/s towards it.
        let p = Vec2::new(780.0, 400.0);
        let v = dec.guard(Vec2::new(40.0, 0.0), p, Vec2::ZERO, None, None, false);
        assert!(
            (v.x - ((2.0f64 * 20.0 * 4.0).sqrt() - 2.0)).abs() < 1e-9,
            "{v:?}"
        );
        // Away from the wall it is not limited.
        let v = dec.guard(Vec2::new(-40.0, 0.0), p, Vec2::ZERO, None, None, false);
        assert_eq!(v.x, -40.0);
    }
}
