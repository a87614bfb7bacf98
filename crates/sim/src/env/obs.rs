//! Observation encodings (Eq. 2, Eq. 13, Table 1; SPEC §2). Every entry lies in [−1, 1] or
//! [0, 1]; offsets keep their sign and are scaled by the sensor range, or by the range a world
//! sets for d_target or d_obs (`EnvConfig::target_offset_range`, `obstacle_offset_range`).

use super::config::EnvConfig;
use super::geometry::Vec2;

/// A physical quantity an observation reads, and how it is encoded (Table 1, SPEC §2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// The UAV's position, m: 2p/L − 1 per axis, in [−1, 1].
    UavPosition,
    /// The UAV's velocity, m/s: v/v_max per axis, in [−1, 1].
    UavVelocity,
    /// The target's position minus the UAV's, m: (clip(Δ/r, −1, 1) + 1)/2 per axis, r the
    /// world's `target_offset_range`, in [0, 1]; (1, 1) when not sensed.
    TargetOffset,
    /// The target's velocity, m/s: (v/v_max + 1)/2 per axis, in [0, 1]; (0, 0) when not sensed.
    TargetVelocity,
    /// The obstacle offset the world's `obstacle_reading` defines (SPEC §2: by default the
    /// nearest point of the nearest disc or wall minus the UAV's position, m): as `TargetOffset`
    /// with r the world's `obstacle_offset_range`; 1 on an axis where nothing is in range.
    ObstacleOffset,
}

/// One two-entry component of a state vector: its name (Table 1's symbol), what it reads, and
/// how SPEC §2's table says it is scaled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Component {
    pub name: &'static str,
    pub what: &'static str,
    pub scaled: &'static str,
    pub quantity: Quantity,
}

pub const P_UAV: Component = Component {
    name: "p_UAV",
    what: "position",
    scaled: "2p/800 − 1, in [−1, 1]",
    quantity: Quantity::UavPosition,
};
pub const V_UAV: Component = Component {
    name: "v_UAV",
    what: "velocity",
    scaled: "v / v_max, in [−1, 1]",
    quantity: Quantity::UavVelocity,
};
pub const D_TARGET: Component = Component {
    name: "d_target",
    what: "target position minus UAV position",
    scaled: "(clip(Δ/r, −1, 1) + 1)/2 per axis, in [0, 1]; (1, 1) when not sensed",
    quantity: Quantity::TargetOffset,
};
pub const V_TARGET: Component = Component {
    name: "v_target",
    what: "target velocity",
    scaled: "(v/v_max + 1)/2, in [0, 1]; (0, 0) when not sensed",
    quantity: Quantity::TargetVelocity,
};
pub const D_OBS: Component = Component {
    name: "d_obs",
    what: "nearest point of the nearest disc or wall, minus UAV position (the default reading; \
           per axis or discs only where a world chooses, SPEC §2)",
    scaled: "(clip(Δ/r, −1, 1) + 1)/2 per axis; 1 on an axis where nothing is in range",
    quantity: Quantity::ObstacleOffset,
};

/// The search-stage state [p_UAV, v_UAV, d_obs] (Eq. 13), declared once: the encoder
/// (`Env::observe`), the scripted controllers' decoder, the Gymnasium space and SPEC §2's table
/// are made from it.
pub const SEARCH_STATE: [Component; 3] = [P_UAV, V_UAV, D_OBS];
/// The tracking and single-stage state [p_UAV, v_UAV, d_target, v_target, d_obs] (Eq. 2).
pub const TRACKING_STATE: [Component; 5] = [P_UAV, V_UAV, D_TARGET, V_TARGET, D_OBS];
/// Every component, in SPEC §2's order.
pub const COMPONENTS: [Component; 5] = TRACKING_STATE;

/// Length of the search-stage state.
pub const SEARCH_DIM: usize = 2 * SEARCH_STATE.len();
/// Length of the tracking and single-stage state.
pub const TRACKING_DIM: usize = 2 * TRACKING_STATE.len();

/// The entries of `component` in `state` (a panic at compile time if it is not there).
const fn slot(state: &[Component], component: Component) -> std::ops::Range<usize> {
    let mut i = 0;
    while i < state.len() {
        if state[i].quantity as u8 == component.quantity as u8 {
            return 2 * i..2 * i + 2;
        }
        i += 1;
    }
    panic!("the component is not in the state")
}

/// Where each entry lies in a state vector (Table 1), as Gymnasium declares its spaces: every
/// reader of an observation indexes through these ranges, never through bare numbers. Each is
/// found in the states above, so they cannot disagree.
pub mod layout {
    use super::{slot, D_OBS, D_TARGET, P_UAV, SEARCH_STATE, TRACKING_STATE, V_TARGET, V_UAV};
    use std::ops::Range;

    /// p_UAV, both states.
    pub const POSITION: Range<usize> = slot(&SEARCH_STATE, P_UAV);
    /// v_UAV, both states.
    pub const VELOCITY: Range<usize> = slot(&SEARCH_STATE, V_UAV);
    /// d_obs of the search state.
    pub const SEARCH_OBSTACLE: Range<usize> = slot(&SEARCH_STATE, D_OBS);
    /// d_target of the tracking state.
    pub const TARGET_OFFSET: Range<usize> = slot(&TRACKING_STATE, D_TARGET);
    /// v_target of the tracking state.
    pub const TARGET_VELOCITY: Range<usize> = slot(&TRACKING_STATE, V_TARGET);
    /// d_obs of the tracking state.
    pub const TRACKING_OBSTACLE: Range<usize> = slot(&TRACKING_STATE, D_OBS);
}

/// What the UAV reads at one instant, before encoding: each `Quantity`'s value (`None`: not
/// sensed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reading {
    pub uav_position: Vec2,
    pub uav_velocity: Vec2,
    pub target_offset: Option<Vec2>,
    pub target_velocity: Option<Vec2>,
    pub obstacle_offset: Option<Vec2>,
}

impl Quantity {
    /// The encoded entries' bounds (both axes alike).
    pub const fn bounds(self) -> (f32, f32) {
        match self {
            Quantity::UavPosition | Quantity::UavVelocity => (-1.0, 1.0),
            _ => (0.0, 1.0),
        }
    }

    /// This quantity's two entries for `reading` in world `cfg`.
    pub fn encode(self, reading: &Reading, cfg: &EnvConfig) -> [f32; 2] {
        match self {
            Quantity::UavPosition => position(reading.uav_position, cfg),
            Quantity::UavVelocity => velocity(reading.uav_velocity, cfg),
            Quantity::TargetOffset => offset(reading.target_offset, cfg.target_offset_range()),
            Quantity::TargetVelocity => target_velocity(reading.target_velocity, cfg),
            Quantity::ObstacleOffset => {
                offset(reading.obstacle_offset, cfg.obstacle_offset_range())
            }
        }
    }

    /// The value two entries encode in world `cfg` (an offset beyond its range reads at the
    /// range: the encoding clips it); `None` for a "not sensed" offset's (1, 1). The target's
    /// velocity has no sentinel of its own: (0, 0) reads as (−v_max, −v_max).
    pub fn decode(self, pair: &[f32], cfg: &EnvConfig) -> Option<Vec2> {
        let (a, b) = (f64::from(pair[0]), f64::from(pair[1]));
        match self {
            Quantity::UavPosition => Some(Vec2::new(
                (a + 1.0) * cfg.arena / 2.0,
                (b + 1.0) * cfg.arena / 2.0,
            )),
            Quantity::UavVelocity => Some(Vec2::new(a, b) * cfg.v_max),
            Quantity::TargetVelocity => Some(Vec2::new(2.0 * a - 1.0, 2.0 * b - 1.0) * cfg.v_max),
            Quantity::TargetOffset | Quantity::ObstacleOffset => {
                let r = match self {
                    Quantity::TargetOffset => cfg.target_offset_range(),
                    _ => cfg.obstacle_offset_range(),
                };
                (pair != [1.0, 1.0])
                    .then(|| Vec2::new(offset_axis(pair[0], r), offset_axis(pair[1], r)))
            }
        }
    }
}

/// `state`'s entries for `reading` in world `cfg`, component by component.
pub fn encode<const N: usize>(state: &[Component], reading: &Reading, cfg: &EnvConfig) -> [f32; N] {
    let mut out = [0.0f32; N];
    for (i, c) in state.iter().enumerate() {
        out[2 * i..2 * i + 2].copy_from_slice(&c.quantity.encode(reading, cfg));
    }
    out
}

/// The lower and upper bounds of every entry of `state` (Gymnasium's `Box(low, high)`).
pub fn bounds(state: &[Component]) -> (Vec<f32>, Vec<f32>) {
    state.iter().flat_map(|c| [c.quantity.bounds(); 2]).unzip()
}

/// SPEC §2's table of the components, as docs/SPEC.md prints it.
pub fn spec_table() -> String {
    let mut out = String::from("| entry | what | scaled to |\n|---|---|---|\n");
    for c in COMPONENTS {
        out.push_str(&format!("| {} | {} | {} |\n", c.name, c.what, c.scaled));
    }
    out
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
    /// The tracking state holds the target (full perception, or within the sensor): its
    /// d_target and v_target are readings, not the sentinels. The world says so, since a
    /// reading can look like a sentinel: under a d_target range r, a target more than r away
    /// in +x and +y reads (1, 1), the "not sensed" value (v_target then tells them apart: a
    /// target slower than v_max never reads (0, 0)).
    pub target_read: bool,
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

/// One axis of an encoded offset back in metres, at range `range` ((2a − 1)·range; an axis at
/// the range's end reads at the range: the encoding clipped it). No sentinel is decided here:
/// whether a reading was sensed is the world's to say (`Observation::target_read`).
pub fn offset_axis(a: f32, range: f64) -> f64 {
    (2.0 * f64::from(a) - 1.0) * range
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

    /// Each component's decoding inverts its encoding (to f32's precision, within the
    /// offsets' ranges), its sentinels decode as "not sensed", and its entries lie within the
    /// declared bounds; in SPEC's world and the reference's.
    #[test]
    fn every_component_decodes_what_it_encodes_within_its_bounds() {
        let reference = EnvConfig {
            target_offset_range: Some(25.0),
            obstacle_offset_range: Some(50.0),
            ..EnvConfig::default()
        };
        for cfg in [EnvConfig::default(), reference] {
            let reading = Reading {
                uav_position: Vec2::new(123.5, 700.25),
                uav_velocity: Vec2::new(-31.0, 12.5),
                target_offset: Some(Vec2::new(-20.0, 7.5)),
                target_velocity: Some(Vec2::new(4.0, -15.0)),
                obstacle_offset: Some(Vec2::new(30.0, -45.0)),
            };
            let truth = |q: Quantity| match q {
                Quantity::UavPosition => Some(reading.uav_position),
                Quantity::UavVelocity => Some(reading.uav_velocity),
                Quantity::TargetOffset => reading.target_offset,
                Quantity::TargetVelocity => reading.target_velocity,
                Quantity::ObstacleOffset => reading.obstacle_offset,
            };
            for c in COMPONENTS {
                let pair = c.quantity.encode(&reading, &cfg);
                let (low, high) = c.quantity.bounds();
                assert!(pair.iter().all(|x| (low..=high).contains(x)), "{}", c.name);
                let back = c.quantity.decode(&pair, &cfg).unwrap();
                let want = truth(c.quantity).unwrap();
                assert!(
                    (back - want).norm() < 1e-3,
                    "{}: {back:?} vs {want:?}",
                    c.name
                );
            }
            let unsensed = Reading {
                target_offset: None,
                target_velocity: None,
                obstacle_offset: None,
                ..reading
            };
            for q in [Quantity::TargetOffset, Quantity::ObstacleOffset] {
                assert_eq!(q.decode(&q.encode(&unsensed, &cfg), &cfg), None, "{q:?}");
            }
        }
        let (low, high) = bounds(&TRACKING_STATE);
        assert_eq!(low.len(), TRACKING_DIM);
        assert_eq!(&low[..4], &[-1.0; 4]);
        assert_eq!(&high[..], &[1.0; TRACKING_DIM]);
        assert_eq!(bounds(&SEARCH_STATE).0, [-1.0, -1.0, -1.0, -1.0, 0.0, 0.0]);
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
