//! Departures from SPEC's world: the one home of every world setting a study may change.
//!
//! [`WorldOverlay`] is at once a manifest's `world:` (serde), the world flags of `repro train`,
//! `evaluate` and `rollout` (declared here in [`WorldOverlay::SETTINGS`]: the binary builds its
//! flags from them), the keyword arguments of the Python environment, and what a trained
//! actor's file records of the world it saw. Each field is named as the [`EnvConfig`] field it
//! sets, and every operation here (applying, layering, reading the departures back out of a
//! config, writing flags) walks the fields through serde and the declarations rather than by
//! name, so adding a setting of an existing `EnvConfig` field is one field and one declaration
//! (a new one is an `EnvConfig` field too, and the env code that reads it); the tests below
//! fail for a field without its declaration or that does not reach the config or the spec's
//! bytes.

use serde::{Deserialize, Serialize};
use serde_yaml::{Mapping, Value};

use super::{EnvConfig, ObstacleReading};

/// Departures from SPEC's world; an absent field keeps SPEC's value (docs/SPEC.md §1–§3). Each
/// field's meaning, unit and flag are declared in [`WorldOverlay::SETTINGS`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldOverlay {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub proximity_unit: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target_offset_range: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacle_offset_range: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacle_reading: Option<ObstacleReading>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target_spawn_within: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub collision_reward: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub braking_reward: Option<f64>,
}

/// A setting in which two overlays differ: its flag and each side's value (absent: SPEC's).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Difference {
    pub flag: String,
    pub here: Option<String>,
    pub there: Option<String>,
}

/// One setting of the overlay: its field (the [`EnvConfig`] field it sets) and its flag.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Setting {
    pub field: String,
    pub flag: String,
    /// Its help.
    pub about: String,
}

/// A setting as declared: its field (its flag is the field with hyphens), its help (meaning,
/// unit, SPEC's value), and for a setting that names one of several readings, their names
/// (none: a number).
pub struct Declared {
    pub field: &'static str,
    pub about: &'static str,
    pub choices: &'static [&'static str],
}

impl Declared {
    /// Its flag's long name: the field with hyphens.
    pub fn long(&self) -> String {
        self.field.replace('_', "-")
    }
}

/// A world setting's value: a number, or the name of a reading (`obstacle_reading`).
#[derive(Clone, Debug, PartialEq)]
pub enum SettingValue {
    Number(f64),
    Word(String),
}

impl std::fmt::Display for SettingValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SettingValue::Number(x) => write!(f, "{x}"),
            SettingValue::Word(w) => f.write_str(w),
        }
    }
}

/// The names of the d_obs readings, as a world setting's choices.
const OBSTACLE_READINGS: [&str; 3] = [
    ObstacleReading::ALL[0].name(),
    ObstacleReading::ALL[1].name(),
    ObstacleReading::ALL[2].name(),
];

impl WorldOverlay {
    /// Every setting, in the fields' order (a test holds them to the struct's fields).
    pub const SETTINGS: [Declared; 8] = [
        Declared {
            field: "proximity_unit",
            about: "The unit of d in the proximity reward r_pro = 5/(d + 0.5), m (SPEC §3, an \
                    open reading: 1 reads metres, the default; 200 sensor ranges; 800 arena \
                    sides)",
            choices: &[],
        },
        Declared {
            field: "target_offset_range",
            about: "The range the target offset d_target is normalized by, m (SPEC §2: the \
                    sensor range)",
            choices: &[],
        },
        Declared {
            field: "obstacle_offset_range",
            about: "The range the obstacle offset d_obs is normalized by, m (SPEC §2: the \
                    sensor range)",
            choices: &[],
        },
        Declared {
            field: "obstacle_reading",
            about: "What the obstacle offset d_obs reads (SPEC §2, an open reading): nearest, \
                    the nearest point of the nearest disc or wall (SPEC's); per_axis, the \
                    nearest surface along each axis; discs, the nearest disc only (the walls \
                    left to p_UAV)",
            choices: &OBSTACLE_READINGS,
        },
        Declared {
            field: "dt",
            about: "The sampling interval Δt, s (SPEC §1: 0.1), of every task: the whole \
                    period runs the search and tracking actors in one world",
            choices: &[],
        },
        Declared {
            field: "target_spawn_within",
            about: "Spawn the target at most this far from the UAV at a random start, m (SPEC \
                    §1: anywhere)",
            choices: &[],
        },
        Declared {
            field: "collision_reward",
            about: "The reward of a collision, the terminal penalty of every task (paper: \
                    −200)",
            choices: &[],
        },
        Declared {
            field: "braking_reward",
            about: "A shaping reward for flying too fast towards a wall or disc to stop short \
                    of the safety distance, per step, scaled by the overshoot (not the paper's; \
                    SPEC: 0, off)",
            choices: &[],
        },
    ];

    /// Every setting, in declaration order.
    pub fn settings() -> Vec<Setting> {
        Self::SETTINGS
            .iter()
            .map(|d| Setting {
                field: d.field.to_string(),
                flag: format!("--{}", d.long()),
                about: d.about.to_string(),
            })
            .collect()
    }

    /// The overlay that `values` give, each a setting's field and its value; an error names a
    /// field that is no setting, or a value of the wrong kind (a number for a reading, a name
    /// that is none of its readings).
    pub fn from_values(values: &[(&str, SettingValue)]) -> Result<Self, String> {
        let mut entries = Mapping::new();
        for (field, v) in values {
            let Some(d) = Self::SETTINGS.iter().find(|d| d.field == *field) else {
                return Err(format!("`{field}` is not a world setting"));
            };
            let value = match (v, d.choices.is_empty()) {
                (SettingValue::Number(x), true) => Value::from(*x),
                (SettingValue::Word(w), false) if d.choices.contains(&w.as_str()) => {
                    Value::String(w.clone())
                }
                (_, true) => return Err(format!("`{field}` must be a number, got {v}")),
                (_, false) => {
                    return Err(format!(
                        "`{field}` must be one of {}, got {v}",
                        d.choices.join(", ")
                    ))
                }
            };
            entries.insert(Value::String(field.to_string()), value);
        }
        Ok(Self::from_entries(entries))
    }

    /// The settings given, each by its field and value, in declaration order: the inverse of
    /// `from_values`.
    pub fn values(&self) -> Vec<(&'static str, SettingValue)> {
        let entries = self.entries();
        Self::SETTINGS
            .iter()
            .filter_map(|d| {
                let v = entries.get(Value::String(d.field.to_string()))?;
                Some((
                    d.field,
                    match v.as_f64() {
                        Some(x) => SettingValue::Number(x),
                        None => SettingValue::Word(
                            v.as_str().expect("a setting is a number or a name").into(),
                        ),
                    },
                ))
            })
            .collect()
    }

    /// The flag of `field`, if `field` is a world setting.
    pub fn flag_of(field: &str) -> Option<String> {
        Self::settings()
            .into_iter()
            .find(|s| s.field == field)
            .map(|s| s.flag)
    }

    /// Every setting's field with a value of its own that SPEC does not give (a number, or the
    /// last of its readings: SPEC's is the first), for tests that walk every setting.
    pub fn every_value() -> Vec<(&'static str, SettingValue)> {
        Self::SETTINGS
            .iter()
            .enumerate()
            .map(|(i, d)| match d.choices.last() {
                Some(w) => (d.field, SettingValue::Word(w.to_string())),
                None => (d.field, SettingValue::Number(0.125 + i as f64 / 1024.0)),
            })
            .collect()
    }

    /// The settings given, in declaration order, as YAML values.
    fn entries(&self) -> Mapping {
        mapping_of(self)
    }

    fn from_entries(entries: Mapping) -> Self {
        serde_yaml::from_value(Value::Mapping(entries))
            .expect("entries come from an overlay's own fields")
    }

    /// This overlay over `base`, field by field: a setting given here wins.
    pub fn over(&self, base: &WorldOverlay) -> WorldOverlay {
        let mut entries = base.entries();
        entries.extend(self.entries());
        Self::from_entries(entries)
    }

    /// The settings given here that `other` does not give.
    pub fn without(&self, other: &WorldOverlay) -> WorldOverlay {
        let given = other.entries();
        let mut entries = self.entries();
        entries.retain(|k, _| !given.contains_key(k));
        Self::from_entries(entries)
    }

    /// Whether no setting is given.
    pub fn is_empty(&self) -> bool {
        self.entries().is_empty()
    }

    /// `cfg` with these departures.
    pub fn apply(&self, cfg: &EnvConfig) -> EnvConfig {
        let mut fields = mapping_of(cfg);
        fields.extend(self.entries());
        serde_yaml::from_value(Value::Mapping(fields))
            .expect("every world setting is an EnvConfig field of the same type")
    }

    /// SPEC's world with these departures.
    pub fn config(&self) -> EnvConfig {
        self.apply(&EnvConfig::default())
    }

    /// The settings in which `cfg` departs from SPEC's world: `departures(&o.config()) == o`
    /// for an overlay `o` that gives no setting at SPEC's value.
    pub fn departures(cfg: &EnvConfig) -> WorldOverlay {
        let (here, spec) = (mapping_of(cfg), mapping_of(&EnvConfig::default()));
        let mut entries = Mapping::new();
        for s in Self::settings() {
            let key = Value::String(s.field);
            match here.get(&key) {
                Some(v) if !v.is_null() && spec.get(&key) != Some(v) => {
                    entries.insert(key, v.clone());
                }
                _ => {}
            }
        }
        Self::from_entries(entries)
    }

    /// The settings that change what an actor observes or how its actions move the UAV: what
    /// its file records, and what a world that runs it must match. The others (rewards, the
    /// target's spawn) change only the returns and the starts.
    pub fn inputs(&self) -> WorldOverlay {
        WorldOverlay {
            target_offset_range: self.target_offset_range,
            obstacle_offset_range: self.obstacle_offset_range,
            obstacle_reading: self.obstacle_reading,
            dt: self.dt,
            ..WorldOverlay::default()
        }
    }

    /// What an actor's file records (issue 48): its inputs, and the settings of the rewards it
    /// was trained on (`proximity_unit`, `collision_reward`, `braking_reward`), so that a world
    /// made from the file alone pays the returns its training saw; the target's spawn, which
    /// changes only the starts, is left out.
    pub fn recorded(&self) -> WorldOverlay {
        WorldOverlay {
            proximity_unit: self.proximity_unit,
            collision_reward: self.collision_reward,
            braking_reward: self.braking_reward,
            ..self.inputs()
        }
    }

    /// The settings given, as the command-line words that set them (`--dt 0.125 …`).
    pub fn to_flags(&self) -> Vec<String> {
        let entries = self.entries();
        let mut words = Vec::new();
        for s in Self::settings() {
            if let Some(v) = entries.get(Value::String(s.field)) {
                words.push(s.flag);
                words.push(show(v));
            }
        }
        words
    }

    /// The settings in which `self` (here) and `other` (there) differ.
    pub fn differences(&self, other: &WorldOverlay) -> Vec<Difference> {
        let (a, b) = (self.entries(), other.entries());
        Self::settings()
            .into_iter()
            .filter_map(|s| {
                let key = Value::String(s.field);
                let (x, y) = (a.get(&key), b.get(&key));
                (x != y).then(|| Difference {
                    flag: s.flag,
                    here: x.map(show),
                    there: y.map(show),
                })
            })
            .collect()
    }
}

/// A struct's fields as a YAML mapping, in declaration order.
fn mapping_of(value: &impl Serialize) -> Mapping {
    match serde_yaml::to_value(value).expect("a struct serializes") {
        Value::Mapping(m) => m,
        other => unreachable!("a struct serializes to a mapping, not {other:?}"),
    }
}

/// A setting's value as a flag's word: a number as Rust prints it (`200`, `0.125`).
fn show(v: &Value) -> String {
    match v.as_f64() {
        Some(x) => x.to_string(),
        None => serde_yaml::to_string(v)
            .expect("a value serializes")
            .trim()
            .to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every setting given, each a value of its own that no field holds at SPEC's.
    fn every_setting() -> WorldOverlay {
        WorldOverlay::from_values(&WorldOverlay::every_value()).unwrap()
    }

    #[test]
    fn every_setting_goes_round_trip_through_the_config_and_the_spec_bytes() {
        let overlay = every_setting();
        let settings = WorldOverlay::settings();
        // The declarations are the struct's fields, in its order.
        let fields: Vec<String> = overlay
            .entries()
            .keys()
            .map(|k| k.as_str().unwrap().to_string())
            .collect();
        let declared: Vec<String> = settings.iter().map(|s| s.field.clone()).collect();
        assert_eq!(fields, declared, "every field declared, in order");
        assert_eq!(
            WorldOverlay::from_values(&overlay.values()).unwrap(),
            overlay
        );
        assert!(
            WorldOverlay::from_values(&[("mass", SettingValue::Number(1.0))])
                .unwrap_err()
                .contains("`mass` is not a world setting")
        );
        let bad = [
            ("obstacle_reading", SettingValue::Number(1.0)),
            ("obstacle_reading", SettingValue::Word("nearst".into())),
            ("dt", SettingValue::Word("fast".into())),
        ];
        for (field, v) in bad {
            let e = WorldOverlay::from_values(&[(field, v)]).unwrap_err();
            assert!(e.contains(&format!("`{field}` must be")), "{e}");
        }

        // → the config: every setting reaches its field, and reads back out as a departure.
        let cfg = overlay.config();
        assert_eq!(WorldOverlay::departures(&cfg), overlay);
        let spec = EnvConfig::default();
        for s in &settings {
            let one = WorldOverlay::from_entries(
                [(
                    Value::String(s.field.clone()),
                    overlay.entries()[s.field.as_str()].clone(),
                )]
                .into_iter()
                .collect(),
            );
            assert_ne!(one.config(), spec, "{} changes the config", s.field);
        }

        // → the spec's bytes, and back as a manifest's `world:`.
        let yaml = serde_yaml::to_string(&cfg).unwrap();
        for s in &settings {
            let value = show(&overlay.entries()[s.field.as_str()]);
            assert!(
                yaml.contains(&format!("{}: {value}", s.field)),
                "{} in\n{yaml}",
                s.field
            );
        }
        let manifest_world: WorldOverlay =
            serde_yaml::from_str(&serde_yaml::to_string(&overlay).unwrap()).unwrap();
        assert_eq!(manifest_world, overlay);
    }

    #[test]
    fn layering_keeps_the_upper_setting_and_spec_values_are_no_departure() {
        let base = WorldOverlay {
            dt: Some(0.125),
            proximity_unit: Some(200.0),
            ..Default::default()
        };
        let upper = WorldOverlay {
            proximity_unit: Some(800.0),
            ..Default::default()
        };
        let both = upper.over(&base);
        assert_eq!((both.dt, both.proximity_unit), (Some(0.125), Some(800.0)));
        assert_eq!(
            both.without(&upper),
            WorldOverlay {
                dt: Some(0.125),
                ..Default::default()
            }
        );
        // A setting given at SPEC's value changes nothing, so it is no departure.
        let at_spec = WorldOverlay {
            dt: Some(EnvConfig::default().dt),
            ..Default::default()
        };
        assert!(WorldOverlay::departures(&at_spec.config()).is_empty());
        assert_eq!(
            base.differences(&upper),
            vec![
                Difference {
                    flag: "--proximity-unit".into(),
                    here: Some("200".into()),
                    there: Some("800".into()),
                },
                Difference {
                    flag: "--dt".into(),
                    here: Some("0.125".into()),
                    there: None,
                },
            ]
        );
    }

    #[test]
    fn an_unknown_manifest_setting_is_refused() {
        let e = serde_yaml::from_str::<WorldOverlay>("mass: 12").unwrap_err();
        assert!(e.to_string().contains("unknown field `mass`"), "{e}");
    }
}
