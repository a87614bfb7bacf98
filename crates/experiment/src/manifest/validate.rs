//! A composed manifest checked as a whole before anything runs: every field that serde cannot
//! check alone (per-task budgets and seeds that cover `needs`, runs listed once, checks and
//! claims that name known rows and metrics, each cell checked once). Errors are (field path,
//! message); a path under `profiles.` is a field of the profiles file.

use super::*;

/// The most training seeds a profile may name.
pub const MAX_SEEDS: usize = 100;

impl Manifest {
    /// Checks what parsing cannot; the error names the field.
    pub(crate) fn validate(&self) -> Result<(), (String, String)> {
        let err = |f: &str, m: String| Err((f.to_string(), m));
        check_item(&self.reproduces.paper).map_err(|m| ("reproduces.paper".to_string(), m))?;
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
        // The item's own evaluation (each profile's was checked with its file).
        if let Some(episodes) = self.evaluation.episodes {
            repro_learn::eval::check_episodes(episodes)
                .map_err(|e| ("evaluation.episodes".to_string(), e.to_string()))?;
        }
        self.validate_profiles()?;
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
        self.validate_rows()
    }

    /// Each profile's runs of this item: per-task settings and seeds that cover `needs`, at
    /// most `MAX_SEEDS` seeds, valid training settings, no run listed twice.
    fn validate_profiles(&self) -> Result<(), (String, String)> {
        let err = |f: &str, m: String| Err((f.to_string(), m));
        for p in self.profiles.keys().map(String::as_str) {
            let training = self.training_of(p);
            for (name, what, tasks) in training.per_task() {
                if tasks.is_empty() {
                    continue;
                }
                let field = format!("profiles.{p}.training.{name}");
                // A profile serves every item: it may name tasks this one does not need.
                if let Some(n) = self.needs.iter().find(|n| !tasks.contains(&n.task)) {
                    return err(
                        &field,
                        format!("names no {what} for task {}", n.task.name()),
                    );
                }
            }
            if let Some(seeds) = &self.profiles[p].seeds {
                let field = format!("profiles.{p}.seeds");
                let named = seeds.algorithms();
                let needed: Vec<Algorithm> = self
                    .needs
                    .iter()
                    .flat_map(|n| n.algorithms.iter().copied())
                    .collect();
                if let Some(a) = needed
                    .iter()
                    .find(|a| !named.is_empty() && !named.contains(a))
                {
                    return err(&field, format!("names no seeds for algorithm {}", a.name()));
                }
                if seeds.all().len() > MAX_SEEDS {
                    return err(
                        &field,
                        format!("{} seeds; at most {MAX_SEEDS}", seeds.all().len()),
                    );
                }
            } else if self.seeds.len() > MAX_SEEDS {
                return err(
                    "seeds",
                    format!("{} seeds; at most {MAX_SEEDS}", self.seeds.len()),
                );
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
                repro_learn::eval::check_episodes(r.eval_episodes)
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
        Ok(())
    }

    /// The checks, claims, scripted rows and scenarios: each names what it may, once.
    fn validate_rows(&self) -> Result<(), (String, String)> {
        let err = |f: &str, m: String| Err((f.to_string(), m));
        for (i, c) in self.checks.iter().enumerate() {
            if c.row.is_scripted() {
                return err(
                    &format!("checks[{i}].row"),
                    format!("{}: a scripted row is a yardstick, never checked", c.row),
                );
            }
            if !c.paper.is_finite() {
                return err(
                    &format!("checks[{i}].paper"),
                    format!("must be finite, got {}", c.paper),
                );
            }
            // A cell's bands are found by its row and metric: a second check of it would have none.
            if let Some(j) = self.checks[..i]
                .iter()
                .position(|d| (d.row, d.metric) == (c.row, c.metric))
            {
                return err(
                    &format!("checks[{i}]"),
                    format!("{} {} again (first in checks[{j}])", c.row, c.metric.name()),
                );
            }
        }
        for (i, c) in self.claims.iter().enumerate() {
            if c.descending.len() < 2 {
                return err(
                    &format!("claims[{i}].descending"),
                    "an order needs at least two rows".into(),
                );
            }
            if let Some(r) = c.descending.iter().find(|r| r.is_scripted()) {
                return err(
                    &format!("claims[{i}].descending"),
                    format!("{r}: a scripted row is a yardstick, never part of a claim"),
                );
            }
        }
        for (i, s) in self.scripted.iter().enumerate() {
            repro_learn::eval::check_episodes(s.episodes)
                .map_err(|e| (format!("scripted[{i}].episodes"), e.to_string()))?;
            // One derived file a controller: a second row would overwrite the first's.
            if let Some(j) = self.scripted[..i].iter().position(|t| t.policy == s.policy) {
                return err(
                    &format!("scripted[{i}]"),
                    format!(
                        "{} again (first in scripted[{j}]): one row a controller",
                        s.policy.name()
                    ),
                );
            }
        }
        // One trace a scenario's file stem: two scenarios of one stem would write one trace.
        for (i, p) in self.scenarios.iter().enumerate() {
            let stem = p.file_stem();
            if let Some(j) = self.scenarios[..i]
                .iter()
                .position(|q| q.file_stem() == stem)
            {
                return err(
                    &format!("scenarios[{i}]"),
                    format!(
                        "{} has the file name of scenarios[{j}] ({}): their traces would be one \
                         file",
                        p.display(),
                        self.scenarios[j].display()
                    ),
                );
            }
        }
        Ok(())
    }
}
