//! A parsed manifest checked as a whole before anything runs: every field that serde cannot
//! check alone (profiles defined, per-task budgets that match `needs`, runs listed once, checks
//! and claims that name known rows and metrics). Errors are (field path, message).

use super::*;

/// The most training seeds a profile may name.
pub const MAX_SEEDS: usize = 100;

impl Manifest {
    /// Checks what parsing cannot; the error names the field.
    pub(crate) fn validate(&self) -> Result<(), (String, String)> {
        let err = |f: &str, m: String| Err((f.to_string(), m));
        // The item becomes a folder name of the store (`derived/table7/`): a kind and a number,
        // nothing that could leave the store.
        let paper = &self.reproduces.paper;
        let item = paper.split_once(' ').filter(|(kind, number)| {
            matches!(*kind, "Table" | "Figure")
                && !number.is_empty()
                && number.len() <= 4
                && number.bytes().all(|b| b.is_ascii_digit())
        });
        if item.is_none() {
            return err(
                "reproduces.paper",
                format!("{paper:?} is not a paper item such as \"Table 6\" or \"Figure 10\""),
            );
        }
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
                if let Some(a) = named.iter().find(|a| !needed.contains(a)) {
                    return err(
                        &format!("{field}.{}", a.name()),
                        "an algorithm the manifest does not need".into(),
                    );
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
            crate::eval::check_episodes(s.episodes)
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
