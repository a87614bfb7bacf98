//! The constants of the world and of the rewards (SPEC §1, §3). `Default` is SPEC's value for
//! every field. The few a study may change (a manifest's `world:`, the world flags of `repro
//! train`, `evaluate` and `rollout`) are the fields of `overlay::WorldOverlay`.

use serde::{Deserialize, Serialize};

/// Everything that fixes the world's physics, sensing, spawning and rewards.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvConfig {
    /// Side of the square arena, m (paper §5.1: 800).
    pub arena: f64,
    /// Radius R of every obstacle disc, m (paper §5.1: 50).
    pub obstacle_radius: f64,
    /// Number of obstacles drawn at a random reset (paper §5.1: 2).
    pub obstacles: usize,
    /// UAV mass m, kg (open; SPEC: 10).
    pub mass: f64,
    /// Sampling interval Δt, s (open; SPEC: 0.1).
    pub dt: f64,
    /// Bound of each thrust component, N (paper §5.1: 400).
    pub thrust_max: f64,
    /// Bound of each UAV velocity component, m/s (open; SPEC: 40).
    pub v_max: f64,
    /// Sensor range, m (paper §5.1: 200).
    pub sensor_range: f64,
    /// Safety distance d_safe to a wall or an obstacle surface, m (open; SPEC: 10).
    pub safety_distance: f64,
    /// Target speed, m/s (paper §5.3: 30).
    pub target_speed: f64,
    /// Clearance of a randomly spawned UAV from every wall and obstacle surface, m (SPEC: 50).
    pub spawn_clearance: f64,
    /// Upper bound of a randomly spawned UAV's initial speed, m/s (SPEC: 5).
    pub spawn_speed_max: f64,
    /// If set, a random start puts the target at most this far from the UAV, m (SPEC: unset, the
    /// target anywhere). Not applied where the target must start unseen.
    pub target_spawn_within: Option<f64>,
    /// Tracking and single-stage: the range d_target is normalized by, m, clip(Δ/range, −1, 1)
    /// per axis (SPEC §2: the sensor range). Unset: the sensor range. Left out of a spec's YAML
    /// when unset, so that runs made before the field existed keep their names.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_offset_range: Option<f64>,
    /// The range d_obs is normalized by, m, clip(Δ/range, −1, 1) per axis (SPEC §2: the sensor
    /// range); what is sensed does not change. Unset: the sensor range. Left out of a spec's
    /// YAML when unset, so that runs made before the field existed keep their names.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacle_offset_range: Option<f64>,
    /// What d_obs reads (SPEC §2, an open reading): the nearest point of the nearest disc or
    /// wall (the default), the nearest surface along each axis, or the nearest disc only. Left
    /// out of a spec's YAML at its default, so that runs made before the field existed keep
    /// their names.
    #[serde(default, skip_serializing_if = "ObstacleReading::is_nearest")]
    pub obstacle_reading: ObstacleReading,
    /// Side of a coverage cell, m (SPEC: 10, an 80 × 80 grid).
    pub cell: f64,
    /// Search: the per-step cost r_step (Eq. 15; the paper prints "0.1", meant as a cost).
    pub step_cost: f64,
    /// Search: the reward ratio p per m² newly covered (Eq. 16: 0.001).
    pub coverage_ratio: f64,
    /// Search: the covered fraction that completes the task (paper §4.1: 0.95).
    pub complete_fraction: f64,
    /// Search: r_complete (paper §4.1: 300).
    pub complete_reward: f64,
    /// Every training task: r_collision (paper: −200).
    pub collision_reward: f64,
    /// Tracking and single-stage: the numerator of r_pro = k / (d + 0.5) (Eq. 17: 5).
    pub proximity_gain: f64,
    /// Tracking and single-stage: the unit of d in r_pro, m (an open reading, SPEC §3): 1 reads
    /// d in metres (the literal reading, the default), 200 in sensor ranges, 800 in arena sides.
    /// Left out of a spec's YAML at its default, so that runs made before the field existed
    /// keep their names.
    #[serde(skip_serializing_if = "is_metres")]
    pub proximity_unit: f64,
    /// Tracking and single-stage: a shaping term that is not the paper's (issue 12's study; SPEC:
    /// 0, off). Each step it adds this reward times min(1, e / d_safe), where e > 0 is how far
    /// past the collision boundary a full stop would end (`World::braking_excess`): a cost of
    /// flying too fast towards a wall or disc to stop, before the collision. Left out of a
    /// spec's YAML at 0, so that runs made before the field existed keep their names.
    #[serde(skip_serializing_if = "is_zero")]
    pub braking_reward: f64,
    /// Single-stage: r_search, paid once on the first step the target is sensed (Eq. 20: 100).
    pub find_reward: f64,
}

impl Default for EnvConfig {
    fn default() -> Self {
        Self {
            arena: 800.0,
            obstacle_radius: 50.0,
            obstacles: 2,
            mass: 10.0,
            dt: 0.1,
            thrust_max: 400.0,
            v_max: 40.0,
            sensor_range: 200.0,
            safety_distance: 10.0,
            target_speed: 30.0,
            spawn_clearance: 50.0,
            spawn_speed_max: 5.0,
            target_spawn_within: None,
            target_offset_range: None,
            obstacle_offset_range: None,
            obstacle_reading: ObstacleReading::Nearest,
            cell: 10.0,
            step_cost: 0.1,
            coverage_ratio: 0.001,
            complete_fraction: 0.95,
            complete_reward: 300.0,
            collision_reward: -200.0,
            proximity_gain: 5.0,
            proximity_unit: 1.0,
            find_reward: 100.0,
            braking_reward: 0.0,
        }
    }
}

/// What Table 1's d_obs, "the horizontal and vertical distances of obstacle detected by
/// sensors", reads (SPEC §2). Each is an offset from the UAV, encoded per axis as d_target is;
/// what is not read encodes as 1 (the paper's "distance 1 when nothing is sensed").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObstacleReading {
    /// The nearest point of the nearest disc or wall (SPEC's reading): one surface, so the
    /// second wall of a corner, or a wall behind a disc, is hidden.
    #[default]
    Nearest,
    /// Along each axis, the nearest surface (disc or wall) that a ray from the UAV along +axis
    /// or −axis meets, signed: x reads the horizontal distance, y the vertical one, each on its
    /// own. An axis whose nearest surface lies beyond the range that applies reads 1.
    PerAxis,
    /// The nearest point of the nearest disc only; the walls are left to p_UAV.
    Discs,
}

impl ObstacleReading {
    /// Every reading, in declaration order.
    pub const ALL: [ObstacleReading; 3] = [Self::Nearest, Self::PerAxis, Self::Discs];

    /// The name a manifest, a flag and a spec's YAML use.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Nearest => "nearest",
            Self::PerAxis => "per_axis",
            Self::Discs => "discs",
        }
    }

    /// Whether this is SPEC's reading (serde's `skip_serializing_if` takes a reference).
    pub fn is_nearest(&self) -> bool {
        *self == Self::Nearest
    }
}

/// Whether a proximity unit is the default, metres (serde's `skip_serializing_if` takes a reference).
fn is_metres(unit: &f64) -> bool {
    *unit == 1.0
}

/// Whether a reward term is off (serde's `skip_serializing_if` takes a reference).
fn is_zero(reward: &f64) -> bool {
    *reward == 0.0
}

/// The largest reward of one step or event, in either sign (SPEC's largest is 300): returns of
/// 1,000 steps stay far inside f32 even at the largest reward scale.
pub const MAX_REWARD: f64 = 1e4;
/// The smallest `target_spawn_within`, m: a smaller disc around the UAV is too rare a draw in
/// the arena for the spawner's rejection sampling.
pub const MIN_TARGET_SPAWN_WITHIN: f64 = 20.0;
/// The shortest time step, s.
pub const MIN_DT: f64 = 1e-3;
/// The distance one step at full speed may cover where the safety margin is smaller, m.
pub const MIN_STEP_REACH: f64 = 1.0;

impl EnvConfig {
    /// r_pro of Eq. 17 and 20 at a UAV–target distance of `d` m: k / (d / unit + 0.5).
    pub fn proximity_reward(&self, d: f64) -> f64 {
        self.proximity_gain / (d / self.proximity_unit + 0.5)
    }

    /// This world as a run of `task` sees it: the settings `task` never reads are put back to
    /// SPEC's values, so that a run's spec (and name) holds only what can change it. Search
    /// neither observes d_target nor earns r_pro, so a profile that departs in those trains
    /// the same search runs as one that does not (nor earns the braking term).
    pub fn for_task(&self, task: super::Task) -> EnvConfig {
        let mut cfg = *self;
        if task == super::Task::Search {
            let spec = EnvConfig::default();
            cfg.proximity_unit = spec.proximity_unit;
            cfg.target_offset_range = spec.target_offset_range;
            cfg.braking_reward = spec.braking_reward;
        }
        cfg
    }

    /// The range d_target is normalized by, m (the sensor range unless set).
    pub fn target_offset_range(&self) -> f64 {
        self.target_offset_range.unwrap_or(self.sensor_range)
    }

    /// The range d_obs is normalized by, m (the sensor range unless set).
    pub fn obstacle_offset_range(&self) -> f64 {
        self.obstacle_offset_range.unwrap_or(self.sensor_range)
    }

    /// Cells per side of the coverage grid.
    pub fn grid_side(&self) -> usize {
        (self.arena / self.cell).round() as usize
    }

    /// Checks that the numbers describe a world this simulator can run; the error names the
    /// field. The coverage grid keeps a row in one 128-bit word, so at most 128 cells a side;
    /// rewards are bounded so that returns stay finite, and Δt so that one step at full speed
    /// stays within the safety margin.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        self.check_signs()?;
        if let Some(r) = self
            .target_spawn_within
            .filter(|r| *r < MIN_TARGET_SPAWN_WITHIN)
        {
            return Err((
                "target_spawn_within",
                format!("{r} m is too close to draw; at least {MIN_TARGET_SPAWN_WITHIN} m"),
            ));
        }
        let side = self.arena / self.cell;
        if (side - side.round()).abs() > 1e-9 || !(1.0..=128.0).contains(&side.round()) {
            return Err((
                "cell",
                format!("arena / cell must be a whole number from 1 to 128, got {side}"),
            ));
        }
        if !(self.complete_fraction > 0.0 && self.complete_fraction <= 1.0) {
            return Err(("complete_fraction", "must be in (0, 1]".to_string()));
        }
        let rewards = [
            ("step_cost", self.step_cost),
            ("coverage_ratio", self.coverage_ratio),
            ("complete_reward", self.complete_reward),
            ("collision_reward", self.collision_reward),
            ("proximity_gain", self.proximity_gain),
            ("find_reward", self.find_reward),
            ("braking_reward", self.braking_reward),
        ];
        for (field, value) in rewards {
            if !(value.is_finite() && value.abs() <= MAX_REWARD) {
                return Err((
                    field,
                    format!("must be a number from -{MAX_REWARD} to {MAX_REWARD}, got {value}"),
                ));
            }
        }
        // One step at full speed must stay within the safety margin, or a collision is decided
        // by the step's size rather than by the flight (SPEC: 40 m/s x 0.1 s = 4 m of 10 m).
        let reach = self.safety_distance.max(MIN_STEP_REACH);
        if !(MIN_DT..=reach / self.v_max).contains(&self.dt) {
            return Err((
                "dt",
                format!(
                    "must be from {MIN_DT} s to {} s (one step at v_max {} m/s within the {reach} m \
                     safety margin), got {}",
                    reach / self.v_max,
                    self.v_max,
                    self.dt
                ),
            ));
        }
        Ok(())
    }

    /// Every quantity that must be positive (or absent) or non-negative, and finite.
    fn check_signs(&self) -> Result<(), (&'static str, String)> {
        let positive = [
            ("arena", self.arena),
            ("obstacle_radius", self.obstacle_radius),
            ("mass", self.mass),
            ("dt", self.dt),
            ("thrust_max", self.thrust_max),
            ("v_max", self.v_max),
            ("sensor_range", self.sensor_range),
            ("cell", self.cell),
            ("proximity_unit", self.proximity_unit),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err((field, format!("must be a finite number > 0, got {value}")));
            }
        }
        let non_negative = [
            ("safety_distance", self.safety_distance),
            ("target_speed", self.target_speed),
            ("spawn_clearance", self.spawn_clearance),
            ("spawn_speed_max", self.spawn_speed_max),
        ];
        for (field, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err((field, format!("must be a finite number >= 0, got {value}")));
            }
        }
        for (field, value) in [
            ("target_spawn_within", self.target_spawn_within),
            ("target_offset_range", self.target_offset_range),
            ("obstacle_offset_range", self.obstacle_offset_range),
        ] {
            if let Some(d) = value.filter(|d| !(d.is_finite() && *d > 0.0)) {
                return Err((field, format!("must be a finite number > 0, got {d}")));
            }
        }
        Ok(())
    }
}
