//! The vocabulary of a manifest's tables: the rows a check or a claim names and the metrics it
//! names them by.

use serde::{Deserialize, Serialize};

use repro_learn::learn::agent::Algorithm;
use repro_sim::env::Task;

/// The scripted controllers of `scripted.rs`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scripted {
    Lawnmower,
    Pursuit,
    TwoStageScripted,
}

impl Scripted {
    pub fn name(self) -> &'static str {
        match self {
            Scripted::Lawnmower => "lawnmower",
            Scripted::Pursuit => "pursuit",
            Scripted::TwoStageScripted => "two_stage_scripted",
        }
    }

    pub fn spec(self) -> repro_learn::policy::PolicySpec {
        use repro_learn::policy::PolicySpec;
        match self {
            Scripted::Lawnmower => PolicySpec::Lawnmower,
            Scripted::Pursuit => PolicySpec::Pursuit,
            Scripted::TwoStageScripted => PolicySpec::TwoStageScripted,
        }
    }
}

/// A whole-period controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Figure 4: the search actor until the target is sensed, the tracking actor while it is.
    TwoStage,
    /// The single-stage actor throughout.
    SingleStage,
}

impl Method {
    pub fn name(self) -> &'static str {
        match self {
            Method::TwoStage => "two_stage",
            Method::SingleStage => "single_stage",
        }
    }

    /// The training tasks whose actors it needs.
    pub fn tasks(self) -> &'static [Task] {
        match self {
            Method::TwoStage => &[Task::Search, Task::Tracking],
            Method::SingleStage => &[Task::SingleStage],
        }
    }
}

/// Whether `item` is a paper item such as "Table 6" or "Figure 10": a kind and a number, which
/// becomes a folder name of the store (`derived/table7/`) and nothing that could leave it.
pub fn check_item(item: &str) -> Result<(), String> {
    let ok = item.split_once(' ').is_some_and(|(kind, number)| {
        matches!(kind, "Table" | "Figure")
            && !number.is_empty()
            && number.len() <= 4
            && number.bytes().all(|b| b.is_ascii_digit())
    });
    if ok {
        Ok(())
    } else {
        Err(format!(
            "{item:?} is not a paper item such as \"Table 6\" or \"Figure 10\""
        ))
    }
}

/// A row of a table: a learned algorithm, a whole-period method, or a scripted controller (a
/// yardstick, never checked). A manifest writes it by name (`ddpg3c`, `two_stage`, `pursuit`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum Row {
    Algorithm(Algorithm),
    Method(Method),
    Scripted(Scripted),
}

impl Row {
    /// The rows a check or a claim may name, in the order a table shows them.
    pub const CHECKED: [Row; 5] = [
        Row::Algorithm(Algorithm::Ddpg),
        Row::Algorithm(Algorithm::Td3),
        Row::Algorithm(Algorithm::Ddpg3c),
        Row::Method(Method::TwoStage),
        Row::Method(Method::SingleStage),
    ];

    pub fn name(self) -> &'static str {
        match self {
            Row::Algorithm(a) => a.name(),
            Row::Method(m) => m.name(),
            Row::Scripted(s) => s.name(),
        }
    }

    /// How a reader calls it: `DDPG-3C`, `two-stage`, `pursuit`.
    pub fn label(self) -> &'static str {
        match self {
            Row::Algorithm(a) => a.label(),
            Row::Method(Method::TwoStage) => "two-stage",
            Row::Method(Method::SingleStage) => "single-stage",
            Row::Scripted(s) => s.name(),
        }
    }

    pub fn is_scripted(self) -> bool {
        matches!(self, Row::Scripted(_))
    }
}

impl TryFrom<String> for Row {
    type Error = String;

    fn try_from(name: String) -> Result<Self, String> {
        let scripted = [
            Scripted::Lawnmower,
            Scripted::Pursuit,
            Scripted::TwoStageScripted,
        ];
        Row::CHECKED
            .into_iter()
            .chain(scripted.map(Row::Scripted))
            .find(|r| r.name() == name)
            .ok_or_else(|| {
                let names: Vec<&str> = Row::CHECKED.iter().map(|r| r.name()).collect();
                format!("unknown row `{name}`; expected one of {names:?}")
            })
    }
}

impl From<Row> for String {
    fn from(row: Row) -> String {
        row.name().to_string()
    }
}

impl std::fmt::Display for Row {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A metric a check or a claim names: what manifests parse into and what the report computes,
/// formats and heads its columns with (`report::cells`, `report::render`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// Episodes ending in a collision (Tables 4, 6, 7).
    CollisionRate,
    /// The mean covered fraction at the end (Table 4).
    Coverage,
    /// No collision and within 20 m at each of the last 50 steps (Table 6).
    TrackingSuccess,
    /// Within 20 m for 10 consecutive steps at some point, and no collision (Table 6's second
    /// reading).
    ReachedSafely,
    /// SPEC §5's convergence reward (Tables 3, 5).
    ConvergenceReward,
    /// SPEC §5's convergence step (Tables 3, 5).
    ConvergenceStep,
    /// The mean first step the target is sensed (Table 7).
    StepsToFind,
    /// The mean first step of 10 within 20 m, over the episodes without a collision (Table 7).
    StepsToTrack,
    /// The mean target value y over the last 10 % of training steps (Figures 7b, 8b; claims).
    FinalQ,
}

/// What kind of number a metric is, which decides how it is bounded, pooled and written: a
/// metric's kind is a type, so a new metric without one does not compile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A share of episodes or of the arena, in [0, 1], written as a percentage.
    Rate,
    /// A mean step over the episodes where an event happened (none: no value).
    StepsTo,
    /// An env step count of training (SPEC §5's convergence step).
    TrainingStep,
    /// A return or a value, in the env's units.
    Value,
}

/// A metric's facets, declared once: the name manifests and CSVs write, the report's heading,
/// its kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Facets {
    pub name: &'static str,
    pub heading: &'static str,
    pub kind: Kind,
}

impl Metric {
    /// Every metric, in the order the report's tables put columns in.
    pub const ALL: [Metric; 9] = [
        Metric::CollisionRate,
        Metric::Coverage,
        Metric::TrackingSuccess,
        Metric::ReachedSafely,
        Metric::ConvergenceReward,
        Metric::ConvergenceStep,
        Metric::StepsToFind,
        Metric::StepsToTrack,
        Metric::FinalQ,
    ];

    /// Its facets.
    pub fn facets(self) -> Facets {
        let f = |name, heading, kind| Facets {
            name,
            heading,
            kind,
        };
        match self {
            Metric::CollisionRate => f("collision_rate", "collision rate", Kind::Rate),
            Metric::Coverage => f("coverage", "coverage rate", Kind::Rate),
            Metric::TrackingSuccess => f("tracking_success", "tracking success rate", Kind::Rate),
            Metric::ReachedSafely => f(
                "reached_safely",
                "reached, no collision (Table 7's criterion)",
                Kind::Rate,
            ),
            Metric::ConvergenceReward => f("convergence_reward", "convergence reward", Kind::Value),
            Metric::ConvergenceStep => {
                f("convergence_step", "convergence step", Kind::TrainingStep)
            }
            Metric::StepsToFind => f("steps_to_find", "steps to find", Kind::StepsTo),
            Metric::StepsToTrack => f(
                "steps_to_track",
                "steps to track (no collision)",
                Kind::StepsTo,
            ),
            Metric::FinalQ => f("final_q", "target Q, last 10 % of training", Kind::Value),
        }
    }

    /// The name manifests and CSVs write.
    pub fn name(self) -> &'static str {
        self.facets().name
    }

    /// The report's column heading.
    pub fn heading(self) -> &'static str {
        self.facets().heading
    }

    /// A share of episodes or of the arena, written as a percentage.
    pub fn is_rate(self) -> bool {
        self.facets().kind == Kind::Rate
    }

    /// A mean step over the episodes where an event happened.
    pub fn is_steps_to(self) -> bool {
        self.facets().kind == Kind::StepsTo
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The name a metric's facets give is the one manifests parse, for every metric, and no two
    /// metrics share a name or a heading.
    #[test]
    fn each_metric_is_named_once_as_manifests_write_it() {
        let mut names = std::collections::BTreeSet::new();
        let mut headings = std::collections::BTreeSet::new();
        for m in Metric::ALL {
            let parsed: Metric = serde_yaml::from_str(m.name()).unwrap();
            assert_eq!(parsed, m);
            assert_eq!(serde_yaml::to_string(&m).unwrap().trim(), m.name());
            assert!(
                names.insert(m.name()) && headings.insert(m.heading()),
                "{m:?}"
            );
        }
        assert!(Metric::CollisionRate.is_rate() && !Metric::FinalQ.is_rate());
        assert!(Metric::StepsToTrack.is_steps_to() && !Metric::Coverage.is_steps_to());
    }
}
