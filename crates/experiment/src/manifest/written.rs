//! A manifest as its file is written (`experiments/*.yaml`): what the item reproduces, needs,
//! checks and claims, parsed strictly. It names no profile, training, world or band (those are
//! the profiles'); `ManifestFile::compose` makes the `Manifest` downstream code takes.

use std::path::PathBuf;

use serde::Deserialize;

use super::{Claim, Evaluation, Fault, Metric, Need, Reproduces, Row, ScriptedRow, WholePeriod};

/// A manifest's file as written; an unknown field is an error naming it.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestFile {
    /// What of the paper this reproduces.
    pub reproduces: Reproduces,
    /// The training runs it needs: per task, the algorithms (times the seeds).
    pub needs: Vec<Need>,
    /// The item's own evaluation where it differs from the paper profile's.
    #[serde(default)]
    pub evaluation: Evaluation,
    /// The item's own training seeds, for every profile (Figures 9–10 draw one run); absent,
    /// each profile's own.
    #[serde(default)]
    pub seeds: Option<Vec<u64>>,
    /// The cells this manifest checks against the paper.
    #[serde(default)]
    pub checks: Vec<CheckFile>,
    /// Faults of the paper that bear on this table or figure, and what the project does.
    #[serde(default)]
    pub faults: Vec<Fault>,
    /// Fixed-start scenario files the figure runs, relative to the manifest.
    #[serde(default)]
    pub scenarios: Vec<PathBuf>,
    /// Whole-period evaluations of controllers built from the trained actors (Table 7).
    #[serde(default)]
    pub whole_period: Option<WholePeriod>,
    /// The paper's qualitative claims this item bears on.
    #[serde(default)]
    pub claims: Vec<Claim>,
    /// Scripted controllers evaluated on the same episodes, a yardstick row of the table.
    #[serde(default)]
    pub scripted: Vec<ScriptedRow>,
}

/// One checked cell as written: its row, metric and the paper's value (its bands are the
/// profiles', found by row and metric).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckFile {
    /// The row: an algorithm (`ddpg`, `td3`, `ddpg3c`) or a method (`two_stage`, `single_stage`).
    pub row: Row,
    /// The metric of the column (`collision_rate`, `coverage`, `tracking_success`, …).
    pub metric: Metric,
    /// The paper's value.
    pub paper: f64,
}
