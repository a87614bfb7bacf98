//! Manifests: one YAML file per paper table or figure under `experiments/`, saying what it
//! reproduces, on which task, with which algorithms, seeds and budgets, the paper's values with
//! a tolerance band per profile, and the paper's faults and the choices made about them.
//!
//! A manifest is parsed strictly (`deny_unknown_fields`; errors name the file, the field, the
//! line and column) and expanded once, for one profile, into fully resolved runs that everything
//! downstream takes. A run is named by the sha256 of its canonical resolved training spec, so two
//! manifests that need the same training share one run.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::env::{EnvConfig, Task};
use crate::experiment::scenario::Scenario;
use crate::learn::agent::Algorithm;

/// A manifest as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// What of the paper this reproduces.
    pub reproduces: Reproduces,
    /// The training runs it needs: per task, the algorithms (times the seeds).
    pub needs: Vec<Need>,
    /// Training settings of the paper profile; other profiles overlay them.
    pub training: Training,
    /// Evaluation settings of the paper profile; other profiles overlay them.
    pub evaluation: Evaluation,
    /// Departures from SPEC's world of the paper profile (none by default); other profiles
    /// overlay them.
    #[serde(default)]
    pub world: World,
    /// Training seeds of the paper profile.
    pub seeds: Vec<u64>,
    /// Overlays by profile name: `paper`, `reference`, `smoke` (every manifest), `literal`
    /// (optional).
    pub profiles: BTreeMap<String, Profile>,
    /// The cells this manifest checks against the paper.
    #[serde(default)]
    pub checks: Vec<Check>,
    /// Faults of the paper that bear on this table or figure, and what the project does.
    #[serde(default)]
    pub faults: Vec<Fault>,
    /// Fixed-start scenario files the figure runs, relative to the manifest.
    #[serde(default)]
    pub scenarios: Vec<PathBuf>,
    /// Whole-period evaluations of controllers built from the trained actors (Table 7).
    #[serde(default)]
    pub whole_period: Option<WholePeriod>,
    /// The paper's qualitative claims this item bears on, each decided on our runs.
    #[serde(default)]
    pub claims: Vec<Claim>,
    /// Scripted controllers evaluated on the same episodes, a yardstick row of the table.
    #[serde(default)]
    pub scripted: Vec<ScriptedRow>,
}

/// A claim that orders rows by a metric: `metric(descending[0]) > metric(descending[1]) > …`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// The claim in the paper's words, with where it is made.
    pub says: String,
    /// The metric that decides it (one of `METRICS`).
    pub metric: String,
    /// Rows from the largest value to the smallest.
    pub descending: Vec<String>,
}

/// A scripted controller's row: evaluated once (it does not depend on a training seed) on
/// episodes `0..episodes` of the manifest's evaluation seed, a superset of the learned rows'.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScriptedRow {
    pub policy: Scripted,
    /// The task it is evaluated on.
    pub task: Task,
    /// Episodes (the paper's counts: 10,000, or 20,000 for the whole period).
    pub episodes: u64,
}

/// The scripted controllers of `scripted.rs`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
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

    pub fn spec(self) -> crate::policy::PolicySpec {
        use crate::policy::PolicySpec;
        match self {
            Scripted::Lawnmower => PolicySpec::Lawnmower,
            Scripted::Pursuit => PolicySpec::Pursuit,
            Scripted::TwoStageScripted => PolicySpec::TwoStageScripted,
        }
    }
}

/// Table 7's comparison: each method evaluated on the same whole-period episodes, per seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WholePeriod {
    /// The algorithm whose actors the methods use.
    pub algorithm: Algorithm,
    pub methods: Vec<Method>,
}

/// A whole-period controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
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

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Need {
    pub task: Task,
    pub algorithms: Vec<Algorithm>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reproduces {
    /// "Table 6", "Figure 8", …
    pub paper: String,
    /// Section of the paper, e.g. "5.2".
    pub section: String,
    /// One line on what it shows.
    pub what: String,
}

/// Training settings; absent fields keep SPEC §4's values.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Training {
    /// Budget in env steps: one for every task, or one per task (`{search: 200000, tracking:
    /// 400000}`), which must then name every task the manifest needs.
    pub steps: Option<Budget>,
    /// Mini-batch size.
    pub batch: Option<usize>,
    /// Hidden widths of actor and critics.
    pub hidden: Option<Vec<usize>>,
    /// Env steps of uniform random actions before learning.
    pub warmup: Option<u64>,
    /// Replay capacity.
    pub replay_capacity: Option<usize>,
    /// The factor rewards are stored in the replay with (SPEC: 1; a departure).
    pub reward_scale: Option<f32>,
    /// The discount γ (SPEC §4: 0.99, the TD3 authors' default, not the paper's): one for every
    /// task or one per task, like `steps`.
    pub gamma: Option<PerTask<f32>>,
}

/// A setting for every task (`400000`), or one per task (`{search: 200000, tracking: 400000}`),
/// which must then name every task the manifest needs and no other.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PerTask<T> {
    All(T),
    ByTask(BTreeMap<Task, T>),
}

impl<T: Copy> PerTask<T> {
    /// The setting of a `task` run; `None` where a per-task setting does not name it.
    pub fn of(&self, task: Task) -> Option<T> {
        match self {
            PerTask::All(x) => Some(*x),
            PerTask::ByTask(by_task) => by_task.get(&task).copied(),
        }
    }

    /// The tasks a per-task setting names (none for one setting of every task).
    fn tasks(&self) -> Vec<Task> {
        match self {
            PerTask::All(_) => Vec::new(),
            PerTask::ByTask(by_task) => by_task.keys().copied().collect(),
        }
    }
}

/// A training budget in env steps.
pub type Budget = PerTask<u64>;

/// Departures from SPEC's world (docs/CHOICES.md says which profile takes which, and why);
/// absent fields keep SPEC's values. They are part of every run's spec (and so its name), and
/// the derived evaluations (Table 7, Figures 9–10, scripted rows) run in the same world.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct World {
    /// The unit of d in the proximity reward r_pro = 5/(d + 0.5), m (SPEC §3, an open reading:
    /// 1 reads metres, 200 sensor ranges, 800 arena sides).
    pub proximity_unit: Option<f64>,
    /// The range the target offset d_target is normalized by, m (SPEC §2: the sensor range).
    pub target_offset_range: Option<f64>,
    /// The range the obstacle offset d_obs is normalized by, m (SPEC §2: the sensor range).
    pub obstacle_offset_range: Option<f64>,
    /// The sampling interval Δt, s (SPEC §1: 0.1), of every task: the whole period runs the
    /// search and tracking actors in one world.
    pub dt: Option<f64>,
}

impl World {
    /// This overlay over `base`, field by field.
    pub(super) fn over(&self, base: &World) -> World {
        World {
            proximity_unit: self.proximity_unit.or(base.proximity_unit),
            target_offset_range: self.target_offset_range.or(base.target_offset_range),
            obstacle_offset_range: self.obstacle_offset_range.or(base.obstacle_offset_range),
            dt: self.dt.or(base.dt),
        }
    }

    /// SPEC's world with these departures.
    pub fn config(&self) -> EnvConfig {
        let mut cfg = EnvConfig::default();
        cfg.proximity_unit = self.proximity_unit.unwrap_or(cfg.proximity_unit);
        cfg.target_offset_range = self.target_offset_range.or(cfg.target_offset_range);
        cfg.obstacle_offset_range = self.obstacle_offset_range.or(cfg.obstacle_offset_range);
        cfg.dt = self.dt.unwrap_or(cfg.dt);
        cfg
    }
}

/// Evaluation settings.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Evaluation {
    /// Episodes per evaluated policy.
    pub episodes: Option<u64>,
    /// The evaluation seed: it fixes the episodes, the same for every algorithm.
    pub seed: Option<u64>,
}

/// What a profile changes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    #[serde(default)]
    pub training: Training,
    #[serde(default)]
    pub evaluation: Evaluation,
    /// Departures from SPEC's world.
    #[serde(default)]
    pub world: World,
    pub seeds: Option<Vec<u64>>,
    /// Why the profile departs from the paper, where it does.
    pub why: Option<String>,
}

/// One checked cell: the paper's value and the band ours must fall in, per profile.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Check {
    /// The row: an algorithm (`ddpg`, `td3`, `ddpg3c`) or a method (`two_stage`, `single_stage`).
    pub row: String,
    /// The metric of the column (`collision_rate`, `coverage`, `tracking_success`, …).
    pub metric: String,
    /// The paper's value.
    pub paper: f64,
    /// `[low, high]` by profile; a profile without a band does not check the cell.
    pub bands: BTreeMap<String, [f64; 2]>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fault {
    /// What the paper says, and why it cannot be right.
    pub fault: String,
    /// What this project does about it.
    pub choice: String,
}

/// The profiles every manifest defines.
pub const PROFILES: [&str; 3] = ["paper", "reference", "smoke"];

/// The profiles a manifest may define: `literal` reads SPEC's world as the paper prints it (d in
/// r_pro in metres) for the tables where the reading matters, so that the report can show them
/// beside the reference's.
pub const OPTIONAL_PROFILES: [&str; 1] = ["literal"];

/// Whether some manifest may define `profile`.
pub fn is_known_profile(profile: &str) -> bool {
    PROFILES.contains(&profile) || OPTIONAL_PROFILES.contains(&profile)
}

/// Every profile name a manifest may define, for messages.
fn known_profiles() -> String {
    format!("{PROFILES:?} or the optional {OPTIONAL_PROFILES:?}")
}

/// Rows a check may name.
pub const ROWS: [&str; 5] = ["ddpg", "td3", "ddpg3c", "two_stage", "single_stage"];

/// Metrics a check or claim may name. `final_q` (claims only) is the mean target value y over
/// the last 10 % of training steps (Figures 7b, 8b).
pub const METRICS: [&str; 9] = [
    "collision_rate",
    "coverage",
    "tracking_success",
    "reached",
    "convergence_reward",
    "convergence_step",
    "steps_to_find",
    "steps_to_track",
    "final_q",
];

#[derive(Debug, thiserror::Error)]
pub enum ManifestError {
    #[error("{}: cannot read the manifest", file.display())]
    Read {
        file: PathBuf,
        source: std::io::Error,
    },
    /// serde_yaml's message names the field, line and column.
    #[error("{}: {message}", file.display())]
    Parse { file: PathBuf, message: String },
    #[error("{}: field `{field}`: {message}", file.display())]
    Invalid {
        file: PathBuf,
        field: String,
        message: String,
    },
}

impl Manifest {
    /// Whether the manifest defines `profile` (every manifest defines the required ones).
    pub fn defines(&self, profile: &str) -> bool {
        self.profiles.contains_key(profile)
    }

    /// Loads the manifest at `path` to run under `profile`, an error when it does not define
    /// it: without its overlay the runs would be the paper profile's (millions of steps).
    pub fn load_for(path: &Path, profile: &str) -> Result<Self, ManifestError> {
        let m = Self::load(path)?;
        if m.defines(profile) {
            return Ok(m);
        }
        Err(ManifestError::Invalid {
            file: path.to_path_buf(),
            field: "profiles".into(),
            message: format!(
                "defines no `{profile}` profile (an optional one: run it on the manifests that \
                 define it)"
            ),
        })
    }

    pub fn load(path: &Path) -> Result<Self, ManifestError> {
        let text = std::fs::read_to_string(path).map_err(|source| ManifestError::Read {
            file: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses and validates `text`; `file` names it in errors, and scenario paths are relative
    /// to its directory.
    pub fn parse(text: &str, file: &Path) -> Result<Self, ManifestError> {
        crate::io::check_yaml_size(text).map_err(|message| ManifestError::Parse {
            file: file.to_path_buf(),
            message,
        })?;
        let m: Manifest = serde_yaml::from_str(text).map_err(|e| ManifestError::Parse {
            file: file.to_path_buf(),
            message: e.to_string(),
        })?;
        m.validate()
            .map_err(|(field, message)| ManifestError::Invalid {
                file: file.to_path_buf(),
                field,
                message,
            })?;
        for (i, s) in m.scenarios.iter().enumerate() {
            let path = file.parent().unwrap_or(Path::new("")).join(s);
            Scenario::load(&path, &EnvConfig::default()).map_err(|e| ManifestError::Invalid {
                file: file.to_path_buf(),
                field: format!("scenarios[{i}]"),
                message: crate::io::error_chain(&e),
            })?;
        }
        Ok(m)
    }

    fn validate(&self) -> Result<(), (String, String)> {
        let err = |f: &str, m: String| Err((f.to_string(), m));
        if self.needs.is_empty() {
            return err("needs", "names no training run".into());
        }
        for (i, n) in self.needs.iter().enumerate() {
            if n.algorithms.is_empty() {
                return err(
                    &format!("needs[{i}].algorithms"),
                    "names no algorithm".into(),
                );
            }
            if n.task == Task::WholePeriod {
                return err(
                    &format!("needs[{i}].task"),
                    "whole_period is evaluation only".into(),
                );
            }
        }
        for name in self.profiles.keys() {
            if !is_known_profile(name) {
                return err(
                    &format!("profiles.{name}"),
                    format!("unknown profile; expected one of {}", known_profiles()),
                );
            }
        }
        if let Some(p) = PROFILES.iter().find(|p| !self.profiles.contains_key(**p)) {
            return err("profiles", format!("defines no `{p}` profile"));
        }
        for p in self.profiles.keys().map(String::as_str) {
            let training = self.training_of(p);
            let per_task = [
                (
                    "steps",
                    "budget",
                    training.steps.as_ref().map(PerTask::tasks),
                ),
                ("gamma", "γ", training.gamma.as_ref().map(PerTask::tasks)),
            ];
            for (name, what, tasks) in per_task {
                let Some(tasks) = tasks.filter(|t| !t.is_empty()) else {
                    continue;
                };
                let field = format!("profiles.{p}.training.{name}");
                if let Some(n) = self.needs.iter().find(|n| !tasks.contains(&n.task)) {
                    return err(
                        &field,
                        format!("names no {what} for task {}", n.task.name()),
                    );
                }
                if let Some(t) = tasks
                    .iter()
                    .find(|t| self.needs.iter().all(|n| n.task != **t))
                {
                    return err(&field, format!("task {} is not in `needs`", t.name()));
                }
            }
            let runs = self.resolve(p);
            if runs.is_empty() {
                return err(
                    &format!("profiles.{p}.seeds"),
                    "no seeds: nothing to run".into(),
                );
            }
            self.world_config(p)
                .validate()
                .map_err(|(f, m)| (format!("profiles.{p}.world.{f}"), m))?;
            for r in &runs {
                r.train
                    .validate()
                    .map_err(|(f, m)| (format!("profiles.{p}.training.{f}"), m))?;
                crate::eval::check_episodes(r.eval_episodes)
                    .map_err(|e| (format!("profiles.{p}.evaluation.episodes"), e.to_string()))?;
            }
            let mut names: Vec<&str> = runs.iter().map(|r| r.name.as_str()).collect();
            names.sort_unstable();
            if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
                return err(
                    &format!("profiles.{p}"),
                    format!(
                        "run {} is listed twice (a seed or an algorithm repeated)",
                        w[0]
                    ),
                );
            }
        }
        if let Some(wp) = &self.whole_period {
            for (i, m) in wp.methods.iter().enumerate() {
                for task in m.tasks() {
                    let needed = self
                        .needs
                        .iter()
                        .any(|n| n.task == *task && n.algorithms.contains(&wp.algorithm));
                    if !needed {
                        return err(
                            &format!("whole_period.methods[{i}]"),
                            format!(
                                "{} needs a {} run of {}, which `needs` does not list",
                                m.name(),
                                task.name(),
                                wp.algorithm.name()
                            ),
                        );
                    }
                }
            }
        }
        for (i, c) in self.checks.iter().enumerate() {
            if !METRICS.contains(&c.metric.as_str()) {
                return err(
                    &format!("checks[{i}].metric"),
                    format!("unknown metric `{}`; expected one of {METRICS:?}", c.metric),
                );
            }
            if !ROWS.contains(&c.row.as_str()) {
                return err(
                    &format!("checks[{i}].row"),
                    format!("unknown row `{}`; expected one of {ROWS:?}", c.row),
                );
            }
            if !c.paper.is_finite() {
                return err(
                    &format!("checks[{i}].paper"),
                    format!("must be finite, got {}", c.paper),
                );
            }
            for (p, [lo, hi]) in &c.bands {
                if !self.profiles.contains_key(p) {
                    return err(
                        &format!("checks[{i}].bands.{p}"),
                        "a band of a profile the manifest does not define".into(),
                    );
                }
                if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                    return err(
                        &format!("checks[{i}].bands.{p}"),
                        format!("[{lo}, {hi}] is not a band"),
                    );
                }
            }
        }
        for (i, c) in self.claims.iter().enumerate() {
            if !METRICS.contains(&c.metric.as_str()) {
                return err(
                    &format!("claims[{i}].metric"),
                    format!("unknown metric `{}`; expected one of {METRICS:?}", c.metric),
                );
            }
            if c.descending.len() < 2 {
                return err(
                    &format!("claims[{i}].descending"),
                    "an order needs at least two rows".into(),
                );
            }
            if let Some(r) = c.descending.iter().find(|r| !ROWS.contains(&r.as_str())) {
                return err(
                    &format!("claims[{i}].descending"),
                    format!("unknown row `{r}`; expected one of {ROWS:?}"),
                );
            }
        }
        for (i, s) in self.scripted.iter().enumerate() {
            crate::eval::check_episodes(s.episodes)
                .map_err(|e| (format!("scripted[{i}].episodes"), e.to_string()))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::runs::{run_id, sh_quote};

    const GOOD: &str = "reproduces: {paper: Table 6, section: '5.2', what: tracking evaluation}
needs: [{task: tracking, algorithms: [ddpg, td3, ddpg3c]}]
training: {steps: 7000000, batch: 1024, hidden: [400, 300]}
evaluation: {episodes: 10000, seed: 0}
seeds: [0, 1, 2]
profiles:
  paper: {}
  reference: {training: {steps: 200000, batch: 256, hidden: [64, 64]}, evaluation: {episodes: 1000}}
  smoke: {training: {steps: 2000, batch: 32, hidden: [16, 16], warmup: 500}, evaluation: {episodes: 50}, seeds: [0]}
checks:
  - {row: ddpg3c, metric: collision_rate, paper: 0.0189, bands: {paper: [0.0089, 0.0289]}}
";

    /// GOOD with a search run of TD3 before its tracking runs.
    fn search_and_tracking() -> String {
        GOOD.replace(
            "needs: [{task: tracking,",
            "needs: [{task: search, algorithms: [td3]}, {task: tracking,",
        )
    }

    fn check(text: &str) -> String {
        match Manifest::parse(text, Path::new("m.yaml")) {
            Ok(_) => "ok".into(),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn profiles_overlay_and_runs_are_named_by_their_spec() {
        let m = Manifest::parse(GOOD, Path::new("m.yaml")).unwrap();
        let paper = m.resolve("paper");
        assert_eq!(paper.len(), 9);
        assert_eq!(
            (paper[0].train.steps, paper[0].train.batch),
            (7_000_000, 1024)
        );
        let smoke = m.resolve("smoke");
        assert_eq!(smoke.len(), 3);
        assert_eq!(smoke[0].train.agent.hidden, vec![16, 16]);
        assert_eq!((smoke[0].train.warmup, smoke[0].eval_episodes), (500, 50));
        assert!(smoke[2].name.starts_with("tracking-ddpg3c-s0-"));
        assert_eq!(smoke[2].name.len(), "tracking-ddpg3c-s0-".len() + 12);
        // The same training in another manifest is the same run.
        assert_eq!(run_id(&smoke[0].train), smoke[0].id);
        assert_ne!(smoke[0].id, smoke[1].id);
    }

    #[test]
    fn shell_words_are_quoted_only_where_needed() {
        for (word, want) in [
            ("results/smoke/runs/x-1", "results/smoke/runs/x-1"),
            ("my results", "'my results'"),
            ("out;touch PWNED #", "'out;touch PWNED #'"),
            ("it's", "'it'\\''s'"),
            ("", "''"),
        ] {
            assert_eq!(sh_quote(word), want, "{word}");
        }
    }

    #[test]
    fn a_world_overlay_reaches_every_run_and_its_name() {
        let text = GOOD.replace(
            "seeds: [0]}",
            "seeds: [0], world: {proximity_unit: 200, obstacle_offset_range: 50, dt: 0.125}}",
        );
        let m = Manifest::parse(&text, Path::new("m.yaml")).unwrap();
        let base = Manifest::parse(GOOD, Path::new("m.yaml")).unwrap();
        let (runs, before) = (m.resolve("smoke"), base.resolve("smoke"));
        assert!(runs.iter().all(|r| r.train.env.proximity_unit == 200.0
            && r.train.env.obstacle_offset_range == Some(50.0)
            && r.train.env.dt == 0.125));
        assert!(runs.iter().zip(&before).all(|(a, b)| a.name != b.name));
        assert_eq!(
            m.resolve("reference"),
            base.resolve("reference"),
            "only smoke departs"
        );
        let command = runs[0].command(Path::new("d"));
        for flag in [
            " --proximity-unit 200 ",
            " --obstacle-offset-range 50 ",
            " --dt 0.125 ",
        ] {
            assert!(command.contains(flag), "{flag} not in {command}");
        }
    }

    #[test]
    fn a_budget_per_task_gives_each_task_its_steps_and_search_ignores_tracking_settings() {
        let two_tasks = search_and_tracking();
        let by_task = two_tasks.replace(
            "seeds: [0]}",
            "seeds: [0], world: {proximity_unit: 200, target_offset_range: 50}}",
        );
        let by_task = by_task.replace(
            "training: {steps: 2000,",
            "training: {steps: {search: 2000, tracking: 3000},",
        );
        let m = Manifest::parse(&by_task, Path::new("m.yaml")).unwrap();
        let base = Manifest::parse(&two_tasks, Path::new("m.yaml")).unwrap();
        let (runs, before) = (m.resolve("smoke"), base.resolve("smoke"));
        let steps: Vec<(Task, u64)> = runs.iter().map(|r| (r.train.task, r.train.steps)).collect();
        assert_eq!(steps[0], (Task::Search, 2000));
        assert!(steps[1..].iter().all(|s| *s == (Task::Tracking, 3000)));
        // Search reads neither departure: its run is the one of SPEC's world, name and all.
        assert_eq!(runs[0], before[0]);
        assert_eq!(runs[1].train.env.target_offset_range, Some(50.0));
        assert_ne!(runs[1].name, before[1].name);
        let missing = by_task.replace("{search: 2000, tracking: 3000}", "{search: 2000}");
        assert!(check(&missing).contains(
            "m.yaml: field `profiles.smoke.training.steps`: names no budget for task tracking"
        ));
        let extra = by_task.replace("tracking: 3000}", "tracking: 3000, single_stage: 9}");
        assert!(check(&extra).contains(
            "m.yaml: field `profiles.smoke.training.steps`: task single_stage is not in `needs`"
        ));
    }

    #[test]
    fn an_optional_profile_runs_only_where_a_manifest_defines_it() {
        let dir = crate::io::TempDir::new();
        let (with, without) = (
            dir.path().join("with.yaml"),
            dir.path().join("without.yaml"),
        );
        std::fs::write(&without, GOOD).unwrap();
        let literal =
            "  literal: {training: {steps: 3000, batch: 32, hidden: [16, 16], warmup: 500}}\n";
        std::fs::write(
            &with,
            GOOD.replace("  smoke:", &format!("{literal}  smoke:")),
        )
        .unwrap();
        let m = Manifest::load_for(&with, "literal").unwrap();
        assert!(m.defines("literal") && m.resolve("literal")[0].train.steps == 3000);
        let e = Manifest::load_for(&without, "literal")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("without.yaml: field `profiles`: defines no `literal` profile"),
            "{e}"
        );
        assert!(is_known_profile("literal") && !is_known_profile("literl"));
    }

    #[test]
    fn a_discount_per_task_reaches_each_run_its_name_and_its_command() {
        let two_tasks = search_and_tracking();
        let by_task = two_tasks.replace(
            "training: {steps: 2000,",
            "training: {gamma: {search: 0.99, tracking: 0.95}, steps: 2000,",
        );
        let m = Manifest::parse(&by_task, Path::new("m.yaml")).unwrap();
        let base = Manifest::parse(&two_tasks, Path::new("m.yaml")).unwrap();
        let (runs, before) = (m.resolve("smoke"), base.resolve("smoke"));
        assert_eq!(runs[0], before[0], "search keeps SPEC's 0.99: the same run");
        assert!(runs[1..].iter().all(|r| r.train.agent.gamma == 0.95));
        assert_ne!(runs[1].name, before[1].name);
        assert!(runs[1].command(Path::new("d")).contains(" --gamma 0.95 "));
        assert!(!runs[0].command(Path::new("d")).contains("--gamma"));
        let all = two_tasks.replace(
            "training: {steps: 2000,",
            "training: {gamma: 0.9, steps: 2000,",
        );
        let m = Manifest::parse(&all, Path::new("m.yaml")).unwrap();
        assert!(m
            .resolve("smoke")
            .iter()
            .all(|r| r.train.agent.gamma == 0.9));
        let missing = by_task.replace("{search: 0.99, tracking: 0.95}", "{tracking: 0.95}");
        assert!(check(&missing)
            .contains("m.yaml: field `profiles.smoke.training.gamma`: names no γ for task search"));
        let bad = two_tasks.replace(
            "training: {steps: 2000,",
            "training: {gamma: 1.5, steps: 2000,",
        );
        assert!(
            check(&bad).contains("m.yaml: field `profiles.smoke.training.gamma`"),
            "{}",
            check(&bad)
        );
    }

    #[test]
    fn bad_manifests_name_the_field() {
        let cases = [
            (GOOD.replace("seeds: [0, 1, 2]", "seeds: [0, 1, 2]\nseed: 3"), "m.yaml: unknown field `seed`"),
            (GOOD.replace("episodes: 10000", "episodes: many"), "m.yaml: evaluation.episodes: invalid type: string \"many\", expected u64 at line 4"),
            (GOOD.replace("ddpg, td3, ddpg3c", "ddpg, sac"), "m.yaml: needs[0].algorithms[1]: unknown variant `sac`"),
            (GOOD.replace("  smoke:", "  quick:"), "m.yaml: field `profiles.quick`: unknown profile"),
            (GOOD.replace("metric: collision_rate", "metric: colision_rate"), "m.yaml: field `checks[0].metric`: unknown metric `colision_rate`"),
            (GOOD.replace("[0.0089, 0.0289]", "[0.3, 0.1]"), "m.yaml: field `checks[0].bands.paper`: [0.3, 0.1] is not a band"),
            (GOOD.replace("warmup: 500", "warmup: 5000"), "m.yaml: field `profiles.smoke.training.warmup`: 5000 warm-up steps leave none of the 2000 to learn in"),
            (GOOD.replace("hidden: [16, 16]", "hidden: []"), "m.yaml: field `profiles.smoke.training.hidden`"),
            (GOOD.replace("task: tracking", "task: whole_period"), "m.yaml: field `needs[0].task`: whole_period is evaluation only"),
            (format!("{GOOD}whole_period: {{algorithm: ddpg3c, methods: [two_stage]}}\n"), "m.yaml: field `whole_period.methods[0]`: two_stage needs a search run of ddpg3c"),
            (format!("{GOOD}claims: [{{says: x, metric: speed, descending: [ddpg, td3]}}]\n"), "m.yaml: field `claims[0].metric`: unknown metric `speed`"),
            (format!("{GOOD}claims: [{{says: x, metric: final_q, descending: [ddpg]}}]\n"), "m.yaml: field `claims[0].descending`: an order needs at least two rows"),
            (format!("{GOOD}claims: [{{says: x, metric: final_q, descending: [ddpg, sac]}}]\n"), "m.yaml: field `claims[0].descending`: unknown row `sac`"),
            (format!("{GOOD}scripted: [{{policy: lawnmower, task: search, episodes: 0}}]\n"), "m.yaml: field `scripted[0].episodes`: 0 episodes: must be 1 to 10000000"),
            (GOOD.replace("seeds: [0, 1, 2]", "seeds: [0, 1, 0]"), "m.yaml: field `profiles.paper`: run tracking-ddpg-s0-"),
            (GOOD.replace("seeds: [0]}", "seeds: [0], world: {proximity_unit: 0}}"), "m.yaml: field `profiles.smoke.world.proximity_unit`: must be a finite number > 0"),
            (format!("{GOOD}scripted: [{{policy: spiral, task: search, episodes: 10}}]\n"), "m.yaml: scripted[0].policy: unknown variant `spiral`"),
            (GOOD.replace("  reference:", "  literal: {}\n  referense:"), "m.yaml: field `profiles.referense`: unknown profile; expected one of [\"paper\", \"reference\", \"smoke\"] or the optional [\"literal\"]"),
            (GOOD.replace("  smoke: {", "  literal: {seeds: []}\n  smoke: {"), "m.yaml: field `profiles.literal.seeds`: no seeds"),
            (GOOD.replace("bands: {paper:", "bands: {literal: [0.0, 1.0], paper:"), "m.yaml: field `checks[0].bands.literal`: a band of a profile the manifest does not define"),
        ];
        for (text, expected) in cases {
            let got = check(&text);
            assert!(got.contains(expected), "expected {expected:?} in {got:?}");
        }
        assert_eq!(check(GOOD), "ok");
    }

    #[test]
    fn an_impossible_scenario_is_refused_with_its_field() {
        let dir = crate::io::TempDir::new();
        std::fs::write(
            dir.path().join("bad.yaml"),
            "task: whole_period\nuav: {position: [700, 700]}\ntarget: {position: [1, 1], heading: 0}\nobstacles: [[700, 700]]\n",
        )
        .unwrap();
        let file = dir.path().join("fig.yaml");
        let text = format!("{GOOD}scenarios: [bad.yaml]\n");
        let err = Manifest::parse(&text, &file).unwrap_err().to_string();
        assert!(
            err.contains("field `scenarios[0]`") && err.contains("field `uav.position`"),
            "{err}"
        );
    }

    /// Mangled manifests never panic the parser and always say where.
    #[test]
    fn mangled_manifests_are_errors_not_panics() {
        let mut cases: Vec<String> = (0..GOOD.len())
            .step_by(7)
            .map(|n| GOOD[..n].to_string())
            .collect();
        cases.push(GOOD.replace("7000000", "1e400"));
        cases.push(GOOD.replace("0.0189", ".nan"));
        cases.push(GOOD.replace("7000000", "99999999999999999999999"));
        cases.push(format!("{}{}", "[".repeat(200), "]".repeat(200)));
        cases.push("{a: {b: {c: {d: {e: {f: [[[[1]]]]}}}}}}".into());
        let mut refused = 0;
        for text in &cases {
            if let Err(e) = Manifest::parse(text, Path::new("m.yaml")) {
                // Beyond the file: a field, a position, or what is wrong with the whole text.
                let e = e.to_string();
                let says_where = crate::io::names_a_place(&e);
                assert!(says_where, "{e}");
                refused += 1;
            } else {
                // Only a text that still names every profile parses (`smoke:` with nothing after
                // it is an empty overlay, as `smoke: {}`).
                assert!(text.contains("  smoke:"), "accepted: {text}");
            }
        }
        assert!(
            refused > cases.len() * 9 / 10,
            "{refused} of {} refused",
            cases.len()
        );
    }
}
