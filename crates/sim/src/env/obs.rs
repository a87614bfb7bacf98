//! Observation encodings (Eq. 2, Eq. 13, Table 1; SPEC §2). Every entry lies in [−1, 1] or
//! [0, 1]; offsets keep their sign and are scaled by the sensor range, or by the range a world
//! sets for d_target or d_obs (`EnvConfig::target_offset_range`, `obstacle_offset_range`).

use super::config::EnvConfig;
use super::geometry::Vec2;

/// Length of the search-stage state [p_UAV, v_UAV, d_obs] (Eq. 13).
pub const SEARCH_DIM: usize = 6;
/// Length of the tracking and single-stage state [p_UAV, v_UAV, d_target, v_target, d_obs] (Eq. 2).
pub const TRACKING_DIM: usize = 10;

/// Where each entry lies in a state vector (Table 1), as Gymnasium declares its spaces: every
/// reader of an observation indexes through these ranges, never through bare numbers.
pub mod layout {
    use std::ops::Range;

    /// p_UAV, both states.
    pub const POSITION: Range<usize> = 0..2;
    /// v_UAV, both states.
    pub const VELOCITY: Range<usize> = 2..4;
    /// d_obs of the search state.
    pub const SEARCH_OBSTACLE: Range<usize> = 4..6;
    /// d_target of the tracking state.
    pub const TARGET_OFFSET: Range<usize> = 4..6;
    /// v_target of the tracking state.
    pub const TARGET_VELOCITY: Range<usize> = 6..8;
    /// d_obs of the tracking state.
    pub const TRACKING_OBSTACLE: Range<usize> = 8..10;
}

/// Both stage states of one world at one instant, so that a controller can switch per step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Observation {
    /// [p_UAV, v_UAV, d_obs], sensor-limited.
    pub search: [f32; SEARCH_DIM],
    /// [p_UAV, v_UAV, d_target, v_target, d_obs]; under full perception (tracking training) the
    /// target and the nearest obstacle are read at any range, otherwise only within the sensor.
    pub tracking: [f32; TRACKING_DIM],
    /// The target is within the sensor range (the two-stage controller's switch, Figure 4).
    pub target_sensed: bool,
}

/// p_UAV: 2p/L − 1 per axis, in [−1, 1].
pub fn position(p: Vec2, cfg: &EnvConfig) -> [f32; 2] {
    [
        (2.0 * p.x / cfg.arena - 1.0) as f32,
        (2.0 * p.y / cfg.arena - 1.0) as f32,
    ]
}

/// v_UAV: v / v_max per axis, in [−1, 1].
pub fn velocity(v: Vec2, cfg: &EnvConfig) -> [f32; 2] {
    [(v.x / cfg.v_max) as f32, (v.y / cfg.v_max) as f32]
}

/// d_target and d_obs: (clip(Δ/range, −1, 1) + 1)/2 per axis, in [0, 1]; nothing sensed: (1, 1).
/// `range` is `EnvConfig::obstacle_offset_range` for d_obs and `EnvConfig::target_offset_range`
/// for d_target (each the sensor range unless set).
pub fn offset(delta: Option<Vec2>, range: f64) -> [f32; 2] {
    match delta {
        None => [1.0, 1.0],
        Some(d) => {
            let enc = |x: f64| (((x / range).clamp(-1.0, 1.0) + 1.0) / 2.0) as f32;
            [enc(d.x), enc(d.y)]
        }
    }
}

/// The action space (SPEC §2): an actor's tanh output a in [−1, 1]² is the thrust a·F_max, N.
pub fn thrust(action: [f32; 2], thrust_max: f64) -> [f64; 2] {
    [
        f64::from(action[0]) * thrust_max,
        f64::from(action[1]) * thrust_max,
    ]
}

/// v_target: (v/v_max + 1)/2 per axis, in [0, 1]; nothing sensed: (0, 0).
pub fn target_velocity(v: Option<Vec2>, cfg: &EnvConfig) -> [f32; 2] {
    match v {
        None => [0.0, 0.0],
        Some(v) => [
            ((v.x / cfg.v_max + 1.0) / 2.0) as f32,
            ((v.y / cfg.v_max + 1.0) / 2.0) as f32,
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encodings_match_table_1_and_spec_2() {
        let cfg = EnvConfig::default();
        assert_eq!(position(Vec2::new(0.0, 800.0), &cfg), [-1.0, 1.0]);
        assert_eq!(position(Vec2::new(200.0, 400.0), &cfg), [-0.5, 0.0]);
        assert_eq!(velocity(Vec2::new(-40.0, 10.0), &cfg), [-1.0, 0.25]);
        // A target 100 m to the left and 50 m above reads (0.25, 0.625).
        let r = cfg.sensor_range;
        assert_eq!(offset(Some(Vec2::new(-100.0, 50.0)), r), [0.25, 0.625]);
        // Beyond the range an axis saturates (full perception).
        assert_eq!(offset(Some(Vec2::new(500.0, -300.0)), r), [1.0, 0.0]);
        // A finer target range: 25 m to the right reads 0.75 at a 50 m range.
        assert_eq!(offset(Some(Vec2::new(25.0, 0.0)), 50.0), [0.75, 0.5]);
        assert_eq!(
            target_velocity(Some(Vec2::new(30.0, -20.0)), &cfg),
            [0.875, 0.25]
        );
    }

    #[test]
    fn the_layout_covers_each_state_once() {
        use layout::*;
        let search = [POSITION, VELOCITY, SEARCH_OBSTACLE];
        let tracking = [
            POSITION,
            VELOCITY,
            TARGET_OFFSET,
            TARGET_VELOCITY,
            TRACKING_OBSTACLE,
        ];
        for (ranges, dim) in [(&search[..], SEARCH_DIM), (&tracking[..], TRACKING_DIM)] {
            let mut next = 0;
            for r in ranges {
                assert_eq!(r.start, next, "{r:?}");
                next = r.end;
            }
            assert_eq!(next, dim);
        }
    }

    #[test]
    fn sentinels_are_the_papers() {
        let cfg = EnvConfig::default();
        assert_eq!(
            offset(None, cfg.sensor_range),
            [1.0, 1.0],
            "distance 1 when nothing is sensed"
        );
        assert_eq!(
            target_velocity(None, &cfg),
            [0.0, 0.0],
            "velocity 0 when nothing is sensed"
        );
    }
}
