//! The training settings a run may depart in from SPEC §4, each declared once (issue 51), in
//! `training_settings!`: its field, type, doc (a flag's help), where it lands in a `TrainSpec`,
//! whether a command always states it and what an error calls it. Every form of a setting
//! follows from that one list: [`Settings`] (one task's departures, what `repro train`'s flags
//! give and `repro plan --commands` writes back, `to_flags`, `set`), `apply` (the one place a
//! setting reaches a run's spec), `of` (a spec read back), `DECLARED` (the binary builds the
//! flags from it), and a manifest's `training:` (repro-experiment's `Training`, each setting
//! once or per task, made by its own macro from the same list). A test walks every setting
//! through all of them. Adding a setting: one line below and its use in the learner.

use serde::{Deserialize, Serialize};

use super::{Exploration, TrainSpec};
use crate::learn::agent::Algorithm;
use crate::learn::nn::Kernel;
use repro_sim::env::Task;

/// Every training setting, once: `$then!` is called with the list, each entry
/// `/// doc` `field: Type => spec.path, always|given, "what an error calls it";` (`always`: a
/// command states it even at SPEC's value, so a reader of a command sees it). A field is
/// named as the spec's field it sets (`gamma` is the agent's), and its flag is `--` and the
/// field with hyphens.
#[macro_export]
macro_rules! training_settings {
    ($then:ident) => {
        $then! {
            /// Budget in env steps.
            steps: u64 => steps, always, "budget";
            /// Mini-batch (Table 2: 1024).
            batch: usize => batch, always, "batch";
            /// Hidden widths of actor and critics, comma-separated, given once (Table 2: 400,300).
            hidden: Vec<usize> => agent.hidden, always, "hidden widths";
            /// Env steps of uniform random actions before learning starts.
            warmup: u64 => warmup, always, "warm-up";
            /// Replay capacity in transitions (SPEC §4: 1,000,000).
            replay_capacity: usize => replay_capacity, always, "replay capacity";
            /// The discount γ (SPEC §4: 0.99, the TD3 authors' default, not the paper's).
            gamma: f32 => agent.gamma, given, "γ";
            /// σ of the exploration noise on the tanh scale (SPEC §4: 0.1).
            exploration_sigma: f32 => exploration_sigma, given, "exploration σ";
            /// The exploration noise: gaussian (SPEC §4, afresh each step) or ou
            /// (Ornstein–Uhlenbeck, DDPG's, restarted at each episode).
            exploration: $crate::learn::train::Exploration => exploration, given, "exploration";
            /// θ of the OU noise per step (DDPG's 0.15; read only with exploration ou).
            ou_theta: f32 => ou_theta, given, "OU θ";
            /// Store rewards in the replay times this factor, so the critics learn Q in scaled
            /// units (SPEC: 1; a departure).
            reward_scale: f32 => reward_scale, given, "reward scale";
            /// The networks' matmul: portable (dfdx 0.13's bytes, the default) or native (gemm
            /// 0.19's AVX-512 kernel, AVX-512F CPUs only; its runs are named apart).
            kernel: $crate::learn::nn::Kernel => kernel, given, "kernel";
        }
    };
}

/// One declared setting, as the binary builds its flag from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Declared {
    pub field: &'static str,
    /// Its doc, the flag's help.
    pub help: &'static str,
    /// The values a word setting takes (none for a number or a list).
    pub choices: &'static [&'static str],
    /// What an error calls it ("budget", "γ").
    pub what: &'static str,
}

/// A setting's value as a flag's text and back (`400,300`, `ou`, `0.95`).
pub trait SettingText: Sized {
    /// The words it may be (none: a number or a list of them).
    const CHOICES: &'static [&'static str] = &[];
    fn to_text(&self) -> String;
    fn from_text(text: &str) -> Result<Self, String>;
}

macro_rules! number_text {
    ($($t:ty),*) => {$(
        impl SettingText for $t {
            fn to_text(&self) -> String {
                self.to_string()
            }
            fn from_text(text: &str) -> Result<Self, String> {
                text.trim()
                    .parse()
                    .map_err(|_| format!("`{text}` is not a {}", stringify!($t)))
            }
        }
    )*};
}
number_text!(u64, usize, f32);

impl SettingText for Vec<usize> {
    fn to_text(&self) -> String {
        self.iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(",")
    }
    fn from_text(text: &str) -> Result<Self, String> {
        text.split(',').map(usize::from_text).collect()
    }
}

impl SettingText for Exploration {
    const CHOICES: &'static [&'static str] = &["gaussian", "ou"];
    fn to_text(&self) -> String {
        self.name().to_string()
    }
    fn from_text(text: &str) -> Result<Self, String> {
        named(&Exploration::ALL, Exploration::name, text)
    }
}

impl SettingText for Kernel {
    const CHOICES: &'static [&'static str] = &["portable", "native"];
    fn to_text(&self) -> String {
        self.name().to_string()
    }
    fn from_text(text: &str) -> Result<Self, String> {
        named(&Kernel::ALL, Kernel::name, text)
    }
}

/// The one of `all` whose name is `text`.
fn named<T: Copy>(all: &[T], name: fn(T) -> &'static str, text: &str) -> Result<T, String> {
    all.iter()
        .copied()
        .find(|&v| name(v) == text)
        .ok_or_else(|| {
            let names: Vec<&str> = all.iter().map(|&v| name(v)).collect();
            format!("`{text}`: expected one of {}", names.join(", "))
        })
}

macro_rules! define_settings {
    ($($(#[doc = $doc:literal])* $field:ident: $ty:ty => $($path:ident).+, $when:ident, $what:literal;)*) => {
        /// Departures from SPEC §4's training for one task; an absent field keeps the value
        /// `TrainSpec::new` gives.
        #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct Settings {
            $(
                $(#[doc = $doc])*
                #[serde(default, skip_serializing_if = "Option::is_none")]
                pub $field: Option<$ty>,
            )*
        }

        /// Every training setting, in the declaration's order.
        pub const DECLARED: &[Declared] = &[$(Declared {
            field: stringify!($field),
            help: concat!($($doc, "\n"),*),
            choices: <$ty as SettingText>::CHOICES,
            what: $what,
        }),*];

        impl Settings {
            /// `spec` with these departures.
            pub fn apply(&self, spec: &mut TrainSpec) {
                $(if let Some(v) = &self.$field {
                    spec.$($path).+ = v.clone();
                })*
            }

            /// The settings that give `spec`'s training on a fresh spec of its task, algorithm
            /// and seed: the `always` ones always, the others where they depart from SPEC §4.
            pub fn of(spec: &TrainSpec) -> Settings {
                let base =
                    TrainSpec::new(spec.task, spec.algorithm, spec.steps, spec.batch, spec.seed);
                Settings {$(
                    $field: (stringify!($when) == "always" || spec.$($path).+ != base.$($path).+)
                        .then(|| spec.$($path).+.clone()),
                )*}
            }

            /// The settings of `spec` that depart from a fresh spec of its task, algorithm,
            /// seed, budget and batch (what a study's table writes as a run's flags).
            pub fn departures(spec: &TrainSpec) -> Settings {
                let base =
                    TrainSpec::new(spec.task, spec.algorithm, spec.steps, spec.batch, spec.seed);
                Settings {$(
                    $field: (spec.$($path).+ != base.$($path).+).then(|| spec.$($path).+.clone()),
                )*}
            }

            /// These settings over `base`'s, field by field.
            pub fn over(&self, base: &Settings) -> Settings {
                Settings {$(
                    $field: self.$field.clone().or_else(|| base.$field.clone()),
                )*}
            }

            /// The settings given, as the command-line words of `repro train` that set them, in
            /// the declaration's order (`--steps 400000 --gamma 0.95 …`).
            pub fn to_flags(&self) -> Vec<String> {
                let mut out = Vec::new();
                $(if let Some(v) = &self.$field {
                    out.push(flag_of(stringify!($field)).expect("a declared field"));
                    out.push(SettingText::to_text(v));
                })*
                out
            }

            /// Sets `field` from a flag's text.
            pub fn set(&mut self, field: &str, text: &str) -> Result<(), String> {
                $(if field == stringify!($field) {
                    self.$field = Some(SettingText::from_text(text)?);
                    return Ok(());
                })*
                Err(format!("no training setting `{field}`"))
            }
        }
    };
}

training_settings!(define_settings);

impl Settings {
    /// A fresh spec of `task`, `algorithm` and `seed` with these settings (SPEC §4's budget and
    /// batch where they give none): what a manifest's run and `repro train`'s flags make.
    pub fn spec(&self, task: Task, algorithm: Algorithm, seed: u64) -> TrainSpec {
        let steps = self.steps.unwrap_or(super::defaults::STEPS);
        let batch = self.batch.unwrap_or(super::defaults::BATCH);
        let mut spec = TrainSpec::new(task, algorithm, steps, batch, seed);
        self.apply(&mut spec);
        spec
    }
}

/// Every training setting's field, in the declaration's order.
pub fn fields() -> impl Iterator<Item = &'static str> {
    DECLARED.iter().map(|d| d.field)
}

/// The flag of a training setting's field.
pub fn flag_of(field: &str) -> Option<String> {
    fields()
        .any(|f| f == field)
        .then(|| format!("--{}", field.replace('_', "-")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::agent::Algorithm;
    use repro_sim::env::Task;

    /// Every setting given, each at a value of its own that SPEC does not give.
    pub(crate) fn every_setting() -> Settings {
        let mut s = Settings::default();
        for (field, text) in [
            ("steps", "12345"),
            ("batch", "96"),
            ("hidden", "48,24"),
            ("warmup", "777"),
            ("replay_capacity", "54321"),
            ("gamma", "0.93"),
            ("exploration_sigma", "0.27"),
            ("exploration", "ou"),
            ("ou_theta", "0.3"),
            ("reward_scale", "0.5"),
            ("kernel", "native"),
        ] {
            s.set(field, text).unwrap();
        }
        s
    }

    #[test]
    fn every_setting_is_declared_reaches_the_spec_and_reads_back() {
        let s = every_setting();
        let yaml: serde_yaml::Mapping =
            serde_yaml::from_value(serde_yaml::to_value(&s).unwrap()).unwrap();
        let keys: Vec<&str> = yaml.keys().map(|k| k.as_str().unwrap()).collect();
        assert_eq!(
            keys,
            fields().collect::<Vec<_>>(),
            "every field declared, in order"
        );
        let mut spec = TrainSpec::new(Task::Tracking, Algorithm::Ddpg3c, 1, 1, 3);
        s.apply(&mut spec);
        assert_eq!(Settings::of(&spec), s);
        // Each reaches the spec's field of its name (the agent's for `hidden` and `gamma`).
        let spec_yaml = serde_yaml::to_value(&spec).unwrap();
        for d in DECLARED {
            let at = spec_yaml
                .get(d.field)
                .or_else(|| spec_yaml.get("agent").and_then(|a| a.get(d.field)));
            assert!(at.is_some(), "`{}` is no field of the spec", d.field);
            assert!(
                !d.help.trim().is_empty() && !d.what.is_empty(),
                "{}",
                d.field
            );
        }
        // The flags' words read back to the same settings.
        let flags = s.to_flags();
        assert_eq!(flags.len(), 2 * DECLARED.len());
        let mut back = Settings::default();
        for pair in flags.chunks(2) {
            let field = pair[0].trim_start_matches("--").replace('-', "_");
            back.set(&field, &pair[1]).unwrap();
        }
        assert_eq!(back, s);
        assert_eq!(
            Settings::default().set("colour", "red"),
            Err("no training setting `colour`".into())
        );
        assert!(Settings::default()
            .set("exploration", "brownian")
            .unwrap_err()
            .contains("expected one of gaussian, ou"));
        // A word setting's choices are its enum's names.
        let names = |all: &[&str]| all.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(
            names(Exploration::CHOICES),
            Exploration::ALL.map(|e| e.name().to_string())
        );
        assert_eq!(
            names(Kernel::CHOICES),
            Kernel::ALL.map(|k| k.name().to_string())
        );
        // A spec at SPEC's values gives the settings every command states, and no other.
        let plain = TrainSpec::new(Task::Search, Algorithm::Td3, 5000, 64, 0);
        assert_eq!(
            Settings::of(&plain).to_flags().join(" "),
            "--steps 5000 --batch 64 --hidden 400,300 --warmup 10000 --replay-capacity 1000000"
        );
    }
}
