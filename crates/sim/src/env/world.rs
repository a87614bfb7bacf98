//! The physical world: arena, disc obstacles, the UAV (Eq. 1) and the bouncing target
//! (SPEC §1, "One step, in order", steps 1 and 2). It knows no task, reward or observation.

use super::config::{EnvConfig, ObstacleReading};
use super::geometry::Vec2;

/// A point mass: position (m) and velocity (m/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Body {
    pub position: Vec2,
    pub velocity: Vec2,
}

/// The state of one world.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct World {
    pub uav: Body,
    pub target: Body,
    /// Obstacle centres; every obstacle is a disc of radius `EnvConfig::obstacle_radius`.
    pub obstacles: Vec<Vec2>,
}

/// The nearest wall or obstacle surface point as seen from the UAV.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nearest {
    /// Nearest surface point − UAV position, m.
    pub offset: Vec2,
    /// Distance to that point, m (0 on the surface; a UAV inside a disc reads its depth).
    pub distance: f64,
}

impl World {
    /// SPEC §1 step 1: the target moves at constant speed and reflects elastically off the walls
    /// and the obstacle discs.
    pub fn move_target(&mut self, cfg: &EnvConfig) {
        let t = &mut self.target;
        // p_t ← p_t + v_t·Δt
        t.position += t.velocity * cfg.dt;
        // Walls: put it back on the wall it crossed and flip that velocity component.
        if t.position.x < 0.0 {
            t.position.x = 0.0;
            t.velocity.x = t.velocity.x.abs();
        } else if t.position.x > cfg.arena {
            t.position.x = cfg.arena;
            t.velocity.x = -t.velocity.x.abs();
        }
        if t.position.y < 0.0 {
            t.position.y = 0.0;
            t.velocity.y = t.velocity.y.abs();
        } else if t.position.y > cfg.arena {
            t.position.y = cfg.arena;
            t.velocity.y = -t.velocity.y.abs();
        }
        // Discs: move radially to the surface, mirror v_t about the normal n = (p_t − c)/|p_t − c|:
        // v_t ← v_t − 2(v_t·n)n. Discs lie wholly inside the arena and do not overlap, so the
        // surface point is free.
        let r = cfg.obstacle_radius;
        for &c in &self.obstacles {
            let d = t.position - c;
            let dist = d.norm();
            if dist < r {
                let n = if dist > 0.0 {
                    d * (1.0 / dist)
                } else {
                    // Exactly at the centre: leave the way it came.
                    t.velocity * (-1.0 / t.velocity.norm().max(f64::MIN_POSITIVE))
                };
                t.position = c + n * r;
                let vn = t.velocity.dot(n);
                if vn < 0.0 {
                    t.velocity = t.velocity - n * (2.0 * vn);
                }
            }
        }
    }

    /// Eq. 1, with the thrust clipped to ±F_max per axis:
    /// v(k+1) = clip(v(k) + F/m·Δt, −v_max, v_max), p(k+1) = p(k) + v(k+1)·Δt.
    /// Returns the clipped thrust.
    pub fn move_uav(&mut self, thrust: [f64; 2], cfg: &EnvConfig) -> [f64; 2] {
        debug_assert!(thrust.iter().all(|f| f.is_finite()), "thrust {thrust:?}");
        let f = thrust.map(|f| f.clamp(-cfg.thrust_max, cfg.thrust_max));
        let u = &mut self.uav;
        let dv = cfg.dt / cfg.mass;
        u.velocity = Vec2::new(
            (u.velocity.x + f[0] * dv).clamp(-cfg.v_max, cfg.v_max),
            (u.velocity.y + f[1] * dv).clamp(-cfg.v_max, cfg.v_max),
        );
        u.position += u.velocity * cfg.dt;
        f
    }

    /// The nearest point of any wall (the foot of the perpendicular) or obstacle surface
    /// (c + R·(p − c)/|p − c|) to `p`.
    pub fn nearest_surface(&self, p: Vec2, cfg: &EnvConfig) -> Nearest {
        let l = cfg.arena;
        let walls = [
            (p.x, Vec2::new(-p.x, 0.0)),
            (l - p.x, Vec2::new(l - p.x, 0.0)),
            (p.y, Vec2::new(0.0, -p.y)),
            (l - p.y, Vec2::new(0.0, l - p.y)),
        ];
        let mut best = Nearest {
            offset: walls[0].1,
            distance: walls[0].0,
        };
        for (distance, offset) in walls.into_iter().skip(1) {
            if distance < best.distance {
                best = Nearest { offset, distance };
            }
        }
        for &c in &self.obstacles {
            let d = p - c;
            let dist = d.norm();
            let gap = dist - cfg.obstacle_radius;
            if gap.abs() < best.distance && dist > 0.0 {
                best = Nearest {
                    offset: d * (-gap / dist),
                    distance: gap.abs(),
                };
            }
        }
        best
    }

    /// d_obs before encoding, as the world's `obstacle_reading` defines it (SPEC §2), from `p`,
    /// reading only surfaces within `range` m (`f64::INFINITY`: any range). `None` when nothing
    /// is read; under the per-axis reading an axis with nothing within range reads +∞ (which
    /// the encoding clips to the "not sensed" 1).
    pub fn obstacle_offset(&self, p: Vec2, cfg: &EnvConfig, range: f64) -> Option<Vec2> {
        match cfg.obstacle_reading {
            ObstacleReading::Nearest => {
                let n = self.nearest_surface(p, cfg);
                (n.distance <= range).then_some(n.offset)
            }
            ObstacleReading::Discs => self
                .nearest_disc(p, cfg)
                .filter(|n| n.distance <= range)
                .map(|n| n.offset),
            ObstacleReading::PerAxis => {
                let [x, y] = [0, 1].map(|axis| {
                    let hit = self.nearest_along_axis(p, cfg, axis);
                    if hit.abs() <= range {
                        hit
                    } else {
                        f64::INFINITY
                    }
                });
                (x.is_finite() || y.is_finite()).then_some(Vec2::new(x, y))
            }
        }
    }

    /// The nearest point of the nearest disc surface to `p` (`None` without discs).
    pub fn nearest_disc(&self, p: Vec2, cfg: &EnvConfig) -> Option<Nearest> {
        let mut best: Option<Nearest> = None;
        for &c in &self.obstacles {
            let d = p - c;
            let dist = d.norm();
            let gap = dist - cfg.obstacle_radius;
            if dist > 0.0 && best.is_none_or(|b| gap.abs() < b.distance) {
                best = Some(Nearest {
                    offset: d * (-gap / dist),
                    distance: gap.abs(),
                });
            }
        }
        best
    }

    /// The signed offset along `axis` (0: x, 1: y) from `p` to the nearest surface that a ray
    /// from `p` along +axis or −axis meets: a wall, or a disc whose chord the ray crosses (the
    /// near side of the chord; 0 from inside a disc). Of the two directions the nearer wins;
    /// at a tie, the negative one.
    pub fn nearest_along_axis(&self, p: Vec2, cfg: &EnvConfig, axis: usize) -> f64 {
        let (along, across) = if axis == 0 { (p.x, p.y) } else { (p.y, p.x) };
        // Walls first: every ray meets one.
        let (mut minus, mut plus) = (along, cfg.arena - along);
        let r = cfg.obstacle_radius;
        for &c in &self.obstacles {
            let (c_along, c_across) = if axis == 0 { (c.x, c.y) } else { (c.y, c.x) };
            let off = c_across - across;
            if off.abs() >= r {
                continue;
            }
            let half = (r * r - off * off).sqrt();
            let (near, far) = (c_along - half - along, c_along + half - along);
            if near > 0.0 {
                plus = plus.min(near);
            } else if far < 0.0 {
                minus = minus.min(-far);
            } else {
                // Inside the disc's chord: the surface is here.
                return 0.0;
            }
        }
        if minus <= plus {
            -minus
        } else {
            plus
        }
    }

    /// The UAV's clearance: its distance to the nearest wall or obstacle surface, negative when
    /// it is inside a disc.
    pub fn clearance(&self, p: Vec2, cfg: &EnvConfig) -> f64 {
        let l = cfg.arena;
        let mut gap = p.x.min(l - p.x).min(p.y).min(l - p.y);
        for &c in &self.obstacles {
            gap = gap.min((p - c).norm() - cfg.obstacle_radius);
        }
        gap
    }

    /// How far past the collision boundary (d_safe from the nearest wall or obstacle surface)
    /// the UAV would stop if it braked now at full thrust straight away from that surface:
    /// v_n² / (2 F_max / m) − (distance − d_safe), with v_n its speed towards the surface; ≤ 0
    /// when it can still stop short. A conservative reading: it ignores steering around a disc.
    pub fn braking_excess(&self, cfg: &EnvConfig) -> f64 {
        let nearest = self.nearest_surface(self.uav.position, cfg);
        let towards = if nearest.distance > 0.0 {
            (self.uav.velocity.dot(nearest.offset) / nearest.distance).max(0.0)
        } else {
            0.0
        };
        let braking = towards * towards / (2.0 * cfg.thrust_max / cfg.mass);
        braking - (nearest.distance - cfg.safety_distance)
    }

    /// Collision (SPEC §1): the UAV is closer than d_safe to a wall or an obstacle surface.
    pub fn collided(&self, cfg: &EnvConfig) -> bool {
        self.clearance(self.uav.position, cfg) < cfg.safety_distance
    }

    /// UAV–target distance, m.
    pub fn target_distance(&self) -> f64 {
        (self.target.position - self.uav.position).norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg() -> EnvConfig {
        EnvConfig::default()
    }

    fn world_with_target(p: Vec2, v: Vec2, obstacles: Vec<Vec2>) -> World {
        World {
            uav: Body {
                position: Vec2::new(400.0, 400.0),
                velocity: Vec2::ZERO,
            },
            target: Body {
                position: p,
                velocity: v,
            },
            obstacles,
        }
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn thrust_step_follows_eq1() {
        // F = (400, −200) N on 10 kg for 0.1 s: Δv = (4, −2) m/s; p += v·Δt.
        let mut w = world_with_target(Vec2::ZERO, Vec2::ZERO, vec![]);
        w.uav.velocity = Vec2::new(1.0, 1.0);
        let f = w.move_uav([400.0, -200.0], &cfg());
        assert_eq!(f, [400.0, -200.0]);
        assert!(close(w.uav.velocity.x, 5.0) && close(w.uav.velocity.y, -1.0));
        assert!(close(w.uav.position.x, 400.5) && close(w.uav.position.y, 399.9));
    }

    #[test]
    fn thrust_and_velocity_are_clipped_per_axis() {
        let mut w = world_with_target(Vec2::ZERO, Vec2::ZERO, vec![]);
        w.uav.velocity = Vec2::new(38.0, -39.0);
        let f = w.move_uav([1000.0, -1e6], &cfg());
        assert_eq!(f, [400.0, -400.0]);
        assert_eq!(w.uav.velocity, Vec2::new(40.0, -40.0));
        assert!(close(w.uav.position.x, 404.0) && close(w.uav.position.y, 396.0));
    }

    #[test]
    fn target_reflects_off_a_wall() {
        // From x = 799 at +30 m/s the step would reach 802: clamp to 800, flip v_x.
        let mut w = world_with_target(Vec2::new(799.0, 300.0), Vec2::new(30.0, 10.0), vec![]);
        w.move_target(&cfg());
        assert_eq!(w.target.position, Vec2::new(800.0, 301.0));
        assert_eq!(w.target.velocity, Vec2::new(-30.0, 10.0));
    }

    #[test]
    fn target_reflects_obliquely_off_a_disc() {
        // Disc at (400, 400), R = 50. The target ends the move at (440, 430), 50 m from the centre
        // exactly, so put it 1 m deeper: start such that the move lands at (439.2, 429.4)
        // (distance 49 m along n = (0.8, 0.6)); it goes back to (440, 430) and v = (−30, 0)
        // mirrors about n: v·n = −24, v − 2(v·n)n = (−30 + 38.4, 28.8) = (8.4, 28.8).
        let c = Vec2::new(400.0, 400.0);
        let landing = c + Vec2::new(0.8, 0.6) * 49.0;
        let v = Vec2::new(-30.0, 0.0);
        let mut w = world_with_target(landing - v * 0.1, v, vec![c]);
        w.move_target(&cfg());
        assert!(close(w.target.position.x, 440.0) && close(w.target.position.y, 430.0));
        assert!(close(w.target.velocity.x, 8.4) && close(w.target.velocity.y, 28.8));
        assert!(close(w.target.velocity.norm(), 30.0), "speed is kept");
    }

    #[test]
    fn collision_starts_at_the_safety_distance() {
        let c = Vec2::new(400.0, 400.0);
        let mut w = world_with_target(Vec2::ZERO, Vec2::ZERO, vec![c]);
        for (p, expected) in [
            (Vec2::new(460.0, 400.0), false), // 10 m from the surface: safe
            (Vec2::new(459.9, 400.0), true),
            (Vec2::new(10.0, 200.0), false), // 10 m from the left wall
            (Vec2::new(9.99, 200.0), true),
            (Vec2::new(200.0, 790.5), true),
        ] {
            w.uav.position = p;
            assert_eq!(w.collided(&cfg()), expected, "at {p:?}");
        }
    }

    #[test]
    fn braking_excess_is_the_overshoot_of_a_full_stop() {
        // 30 m from the left wall (20 m to the boundary), 40 m/s towards it: a stop at 40 m/s²
        // takes 20 m, so it stops on the boundary; at 20 m/s it stops 15 m short.
        let mut w = world_with_target(Vec2::ZERO, Vec2::ZERO, vec![]);
        w.uav.position = Vec2::new(30.0, 400.0);
        for (vx, expected) in [(-40.0, 0.0), (-20.0, -15.0), (20.0, -20.0), (0.0, -20.0)] {
            w.uav.velocity = Vec2::new(vx, 10.0);
            assert!(close(w.braking_excess(&cfg()), expected), "at {vx} m/s");
        }
    }

    #[test]
    fn nearest_surface_is_the_nearest_wall_or_disc_point() {
        let w = world_with_target(Vec2::ZERO, Vec2::ZERO, vec![Vec2::new(200.0, 200.0)]);
        let n = w.nearest_surface(Vec2::new(30.0, 500.0), &cfg());
        assert_eq!(n.offset, Vec2::new(-30.0, 0.0));
        // From (200, 300) the disc's top point (200, 250) is 50 m away, nearer than any wall.
        let n = w.nearest_surface(Vec2::new(200.0, 300.0), &cfg());
        assert!(close(n.offset.x, 0.0) && close(n.offset.y, -50.0) && close(n.distance, 50.0));
    }

    /// SPEC §2's readings of d_obs held to hand-computed cases: a corner, where the nearest
    /// reading shows one wall and the per-axis reading both; a wall behind a disc; discs only.
    #[test]
    fn obstacle_readings_of_a_corner_and_of_a_wall_behind_a_disc() {
        let at = |reading| EnvConfig {
            obstacle_reading: reading,
            ..cfg()
        };
        let inf = f64::INFINITY;
        // A corner: 30 m from the left wall, 40 m from the bottom one, a disc far away.
        let w = world_with_target(Vec2::ZERO, Vec2::ZERO, vec![Vec2::new(600.0, 600.0)]);
        let p = Vec2::new(30.0, 40.0);
        assert_eq!(
            w.obstacle_offset(p, &at(ObstacleReading::Nearest), inf),
            Some(Vec2::new(-30.0, 0.0)),
            "the nearest reading shows the left wall only"
        );
        assert_eq!(
            w.obstacle_offset(p, &at(ObstacleReading::PerAxis), inf),
            Some(Vec2::new(-30.0, -40.0)),
            "per axis: both walls of the corner"
        );
        // Within a 35 m range the bottom wall is out of range on its axis: +∞ (encodes as 1).
        assert_eq!(
            w.obstacle_offset(p, &at(ObstacleReading::PerAxis), 35.0),
            Some(Vec2::new(-30.0, inf))
        );
        assert_eq!(
            w.obstacle_offset(p, &at(ObstacleReading::PerAxis), 20.0),
            None
        );
        // Discs only: the disc's nearest point, 770.4 m away, at any range; none within 200 m.
        let d = w
            .obstacle_offset(p, &at(ObstacleReading::Discs), inf)
            .unwrap();
        let want = (Vec2::new(600.0, 600.0) - p) * (1.0 - 50.0 / (570.0f64.hypot(560.0)));
        assert!(close(d.x, want.x) && close(d.y, want.y), "{d:?}");
        assert_eq!(
            w.obstacle_offset(p, &at(ObstacleReading::Discs), 200.0),
            None
        );

        // A wall behind a disc: the UAV at (100, 130), a disc at (100, 60) below it (surface
        // 20 m down), the left wall 100 m away, the disc's chord on y = 130 not crossed.
        let w = world_with_target(Vec2::ZERO, Vec2::ZERO, vec![Vec2::new(100.0, 60.0)]);
        let p = Vec2::new(100.0, 130.0);
        assert_eq!(
            w.obstacle_offset(p, &at(ObstacleReading::Nearest), inf),
            Some(Vec2::new(0.0, -20.0)),
            "the nearest reading shows the disc, hiding the wall"
        );
        assert_eq!(
            w.obstacle_offset(p, &at(ObstacleReading::PerAxis), inf),
            Some(Vec2::new(-100.0, -20.0)),
            "per axis: the disc below and the wall to the left"
        );
        // A ray that crosses a disc's chord off its centre: from (30, 100) along +x the disc at
        // (100, 70) is met where its surface crosses y = 100: x = 100 − √(50² − 30²) = 60, 30 m
        // on; the left wall is 30 m the other way, and a tie goes to the negative side.
        let w = world_with_target(Vec2::ZERO, Vec2::ZERO, vec![Vec2::new(100.0, 70.0)]);
        assert_eq!(
            w.nearest_along_axis(Vec2::new(30.0, 100.0), &cfg(), 0),
            -30.0
        );
        assert_eq!(
            w.nearest_along_axis(Vec2::new(31.0, 100.0), &cfg(), 0),
            29.0
        );
        // Inside a chord (inside the disc) the surface is here.
        assert_eq!(w.nearest_along_axis(Vec2::new(100.0, 70.0), &cfg(), 1), 0.0);
    }
}
