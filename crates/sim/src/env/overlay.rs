//! Departures from SPEC's world: the one home of every world setting a study may change.
//!
//! Each setting is declared once, in `world_settings!` below: its field (named as the
//! [`EnvConfig`] field it sets), its type and its help. Everything else follows from that list:
//! [`WorldOverlay`] (at once a manifest's `world:`, the world flags of `repro train`, `evaluate`
//! and `rollout`, the keyword arguments of the Python environment, and what a trained actor's
//! file records of the world it saw), [`WorldOverlay::SETTINGS`] (the binary builds its flags
//! from them), and every operation here (applying, layering, reading the departures back out of
//! a config, writing flags), each written field by field. Adding a setting of an existing
//! `EnvConfig` field is one entry in the list; a new one is an `EnvConfig` field too, and the env
//! code that reads it. The tests below walk every setting to the config and the spec's bytes.

use serde::{Deserialize, Serialize};

use super::{EnvConfig, ObstacleReading};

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
    pub role: Role,
}

/// What a world setting changes, which decides what a trained actor's file records of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// What the actor observes or how its actions move the UAV: recorded, and a world that runs
    /// the actor must match it.
    Input,
    /// A reward the actor was trained on: recorded, so that a world made from the file pays the
    /// returns its training saw.
    Reward,
    /// Only the episodes' starts: not recorded.
    Start,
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

/// The type of a world setting: how it is written as a [`SettingValue`] and read back.
pub trait WorldValue: Copy + PartialEq {
    /// The names it may take (none: a number).
    const CHOICES: &'static [&'static str] = &[];
    fn to_value(self) -> SettingValue;
    /// `None` for a value of the wrong kind.
    fn from_value(value: &SettingValue) -> Option<Self>;
}

impl WorldValue for f64 {
    fn to_value(self) -> SettingValue {
        SettingValue::Number(self)
    }
    fn from_value(value: &SettingValue) -> Option<Self> {
        match value {
            SettingValue::Number(x) => Some(*x),
            SettingValue::Word(_) => None,
        }
    }
}

/// The names of the d_obs readings, as a world setting's choices.
const OBSTACLE_READINGS: [&str; 3] = [
    ObstacleReading::ALL[0].name(),
    ObstacleReading::ALL[1].name(),
    ObstacleReading::ALL[2].name(),
];

impl WorldValue for ObstacleReading {
    const CHOICES: &'static [&'static str] = &OBSTACLE_READINGS;
    fn to_value(self) -> SettingValue {
        SettingValue::Word(self.name().to_string())
    }
    fn from_value(value: &SettingValue) -> Option<Self> {
        match value {
            SettingValue::Word(w) => ObstacleReading::ALL.into_iter().find(|r| r.name() == w),
            SettingValue::Number(_) => None,
        }
    }
}

/// An [`EnvConfig`] field a world setting sets: the value itself (`dt`), or an optional one
/// whose absence means a default the config computes (`target_spawn_within`: anywhere).
trait ConfigField<T> {
    fn put(&mut self, value: T);
    /// The value it holds (none for an optional field left unset).
    fn read(&self) -> Option<T>;
}

impl<T: Copy> ConfigField<T> for T {
    fn put(&mut self, value: T) {
        *self = value;
    }
    fn read(&self) -> Option<T> {
        Some(*self)
    }
}

impl<T: Copy> ConfigField<T> for Option<T> {
    fn put(&mut self, value: T) {
        *self = Some(value);
    }
    fn read(&self) -> Option<T> {
        *self
    }
}

/// Every world setting, once: each entry `field: Type, Role, "help";`, the field named as the
/// [`EnvConfig`] field it sets, its flag `--` and the field with hyphens, its type a
/// [`WorldValue`], its [`Role`] what an actor's file keeps of it.
macro_rules! world_settings {
    ($($field:ident: $ty:ty, $role:ident, $about:literal;)*) => {
        /// Departures from SPEC's world; an absent field keeps SPEC's value (docs/SPEC.md
        /// §1–§3). Each field's meaning and unit are its help in [`WorldOverlay::SETTINGS`].
        #[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct WorldOverlay {
            $(
                #[doc = $about]
                #[serde(default, skip_serializing_if = "Option::is_none")]
                pub $field: Option<$ty>,
            )*
        }

        impl WorldOverlay {
            /// Every setting, in the declaration's order.
            pub const SETTINGS: &'static [Declared] = &[$(Declared {
                field: stringify!($field),
                about: $about,
                choices: <$ty as WorldValue>::CHOICES,
                role: Role::$role,
            }),*];

            /// The settings given here whose role `keep` takes.
            fn only(&self, keep: impl Fn(Role) -> bool) -> WorldOverlay {
                WorldOverlay {$(
                    $field: if keep(Role::$role) { self.$field } else { None },
                )*}
            }

            /// The overlay that `values` give, each a setting's field and its value; an error
            /// names a field that is no setting, or a value of the wrong kind (a number for a
            /// reading, a name that is none of its readings).
            pub fn from_values(values: &[(&str, SettingValue)]) -> Result<Self, String> {
                let mut out = WorldOverlay::default();
                for (field, v) in values {
                    match *field {
                        $(stringify!($field) => {
                            out.$field = Some(<$ty as WorldValue>::from_value(v).ok_or_else(
                                || wrong_kind(field, <$ty as WorldValue>::CHOICES, v),
                            )?);
                        })*
                        _ => return Err(format!("`{field}` is not a world setting")),
                    }
                }
                Ok(out)
            }

            /// The settings given, each by its field and value, in declaration order: the
            /// inverse of `from_values`.
            pub fn values(&self) -> Vec<(&'static str, SettingValue)> {
                let mut out = Vec::new();
                $(if let Some(v) = self.$field {
                    out.push((stringify!($field), v.to_value()));
                })*
                out
            }

            /// This overlay over `base`, field by field: a setting given here wins.
            pub fn over(&self, base: &WorldOverlay) -> WorldOverlay {
                WorldOverlay {$($field: self.$field.or(base.$field),)*}
            }

            /// The settings given here that `other` does not give.
            pub fn without(&self, other: &WorldOverlay) -> WorldOverlay {
                WorldOverlay {$(
                    $field: if other.$field.is_some() { None } else { self.$field },
                )*}
            }

            /// Whether no setting is given.
            pub fn is_empty(&self) -> bool {
                true $(&& self.$field.is_none())*
            }

            /// `cfg` with these departures.
            pub fn apply(&self, cfg: &EnvConfig) -> EnvConfig {
                let mut cfg = *cfg;
                $(if let Some(v) = self.$field {
                    ConfigField::<$ty>::put(&mut cfg.$field, v);
                })*
                cfg
            }

            /// The settings in which `cfg` departs from SPEC's world: `departures(&o.config())
            /// == o` for an overlay `o` that gives no setting at SPEC's value.
            pub fn departures(cfg: &EnvConfig) -> WorldOverlay {
                let spec = EnvConfig::default();
                WorldOverlay {$(
                    $field: {
                        let here = ConfigField::<$ty>::read(&cfg.$field);
                        here.filter(|_| here != ConfigField::<$ty>::read(&spec.$field))
                    },
                )*}
            }

            /// The settings in which `self` (here) and `other` (there) differ.
            pub fn differences(&self, other: &WorldOverlay) -> Vec<Difference> {
                let mut out = Vec::new();
                $(if self.$field != other.$field {
                    out.push(Difference {
                        flag: concat!("--", stringify!($field)).replace('_', "-"),
                        here: self.$field.map(|v| v.to_value().to_string()),
                        there: other.$field.map(|v| v.to_value().to_string()),
                    });
                })*
                out
            }
        }
    };
}

world_settings! {
    proximity_unit: f64, Reward,
        "The unit of d in the proximity reward r_pro = 5/(d + 0.5), m (SPEC §3, an open \
         reading: 1 reads metres, the default; 200 sensor ranges; 800 arena sides)";
    target_offset_range: f64, Input,
        "The range the target offset d_target is normalized by, m (SPEC §2: the sensor range)";
    obstacle_offset_range: f64, Input,
        "The range the obstacle offset d_obs is normalized by, m (SPEC §2: the sensor range)";
    obstacle_reading: ObstacleReading, Input,
        "What the obstacle offset d_obs reads (SPEC §2, an open reading): nearest, the nearest \
         point of the nearest disc or wall (SPEC's); per_axis, the nearest surface along each \
         axis; discs, the nearest disc only (the walls left to p_UAV)";
    dt: f64, Input,
        "The sampling interval Δt, s (SPEC §1: 0.1), of every task: the whole period runs the \
         search and tracking actors in one world";
    target_spawn_within: f64, Start,
        "Spawn the target at most this far from the UAV at a random start, m (SPEC §1: \
         anywhere)";
    collision_reward: f64, Reward,
        "The reward of a collision, the terminal penalty of every task (paper: −200)";
    braking_reward: f64, Reward,
        "A shaping reward for flying too fast towards a wall or disc to stop short of the \
         safety distance, per step, scaled by the overshoot (not the paper's; SPEC: 0, off)";
}

/// The error of a value of the wrong kind for `field`.
fn wrong_kind(field: &str, choices: &[&str], v: &SettingValue) -> String {
    if choices.is_empty() {
        format!("`{field}` must be a number, got {v}")
    } else {
        format!("`{field}` must be one of {}, got {v}", choices.join(", "))
    }
}

impl WorldOverlay {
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

    /// SPEC's world with these departures.
    pub fn config(&self) -> EnvConfig {
        self.apply(&EnvConfig::default())
    }

    /// The settings that change what an actor observes or how its actions move the UAV (each
    /// declared [`Role::Input`]): what its file records, and what a world that runs it must
    /// match. The others change only the returns and the starts.
    pub fn inputs(&self) -> WorldOverlay {
        self.only(|role| role == Role::Input)
    }

    /// What an actor's file records (issue 48): its inputs, and the settings of the rewards it
    /// was trained on ([`Role::Reward`]), so that a world made from the file alone pays the
    /// returns its training saw; the target's spawn ([`Role::Start`]), which changes only the
    /// starts, is left out.
    pub fn recorded(&self) -> WorldOverlay {
        self.only(|role| role != Role::Start)
    }

    /// The settings given, as the command-line words that set them (`--dt 0.125 …`).
    pub fn to_flags(&self) -> Vec<String> {
        self.values()
            .into_iter()
            .flat_map(|(field, v)| [format!("--{}", field.replace('_', "-")), v.to_string()])
            .collect()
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
        // The declarations are the struct's fields, in its order, each given.
        let yaml = serde_yaml::to_value(overlay).unwrap();
        let fields: Vec<&str> = yaml
            .as_mapping()
            .unwrap()
            .keys()
            .map(|k| k.as_str().unwrap())
            .collect();
        let declared: Vec<&str> = settings.iter().map(|s| s.field.as_str()).collect();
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
        for one in overlay.values() {
            let alone = WorldOverlay::from_values(std::slice::from_ref(&one)).unwrap();
            assert_ne!(alone.config(), spec, "{} changes the config", one.0);
            assert_eq!(
                WorldOverlay::departures(&alone.config()),
                alone,
                "{}",
                one.0
            );
        }

        // → the spec's bytes, the flags, and back as a manifest's `world:`.
        let yaml = serde_yaml::to_string(&cfg).unwrap();
        for (field, value) in overlay.values() {
            assert!(
                yaml.contains(&format!("{field}: {value}")),
                "{field} in\n{yaml}"
            );
        }
        let flags = overlay.to_flags();
        assert_eq!(flags.len(), 2 * settings.len());
        for (pair, s) in flags.chunks(2).zip(&settings) {
            assert_eq!(pair[0], s.flag);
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

    /// An actor's file records its inputs and its rewards, never the target's spawn; a world
    /// that runs it must match its inputs.
    #[test]
    fn what_an_actor_records_follows_each_settings_role() {
        let every = every_setting();
        let fields =
            |o: WorldOverlay| -> Vec<&str> { o.values().iter().map(|(f, _)| *f).collect() };
        assert_eq!(
            fields(every.inputs()),
            [
                "target_offset_range",
                "obstacle_offset_range",
                "obstacle_reading",
                "dt"
            ]
        );
        assert_eq!(
            fields(every.recorded()),
            [
                "proximity_unit",
                "target_offset_range",
                "obstacle_offset_range",
                "obstacle_reading",
                "dt",
                "collision_reward",
                "braking_reward"
            ]
        );
    }

    #[test]
    fn an_unknown_manifest_setting_is_refused() {
        let e = serde_yaml::from_str::<WorldOverlay>("mass: 12").unwrap_err();
        assert!(e.to_string().contains("unknown field `mass`"), "{e}");
    }
}
