//! How long runs take by a rough model of this machine, and durations as a person reads them.

use std::path::Path;

use crate::experiment::runs::RunSpec;
use crate::store::runner;

/// A rough time for a training run on one thread of this project's machine with a second job
/// beside it (as `repro run` makes runs). Per update: a fixed 1.6 ms plus 0.6 ms per critic (the
/// calls and passes whose cost does not grow with width, which dominate 64-wide networks) plus
/// the update's FLOPs at 38 GFLOP/s (what a 400-300 update reaches, docs/PERFORMANCE.md); per
/// env step a batch-1 actor forward and the simulator, ~50 µs. Fitted to the reference's
/// 400k-step runs made two at a time (their provenance: DDPG 11.5–16.7 min, TD3 22.9,
/// DDPG-3C 37–38 beside a compile); it says 19, 23 and 30.
pub(super) fn estimate_seconds(spec: &crate::learn::train::TrainSpec) -> f64 {
    let updates = spec.steps.saturating_sub(spec.warmup) as f64;
    let flops = spec.agent.update_flops(spec.task.obs_dim(), spec.batch);
    let fixed = 1.6e-3 + 0.6e-3 * spec.agent.critics as f64;
    updates * (fixed + flops / 38e9) + spec.steps as f64 * 5e-5
}

/// A duration as a person reads it: "under a minute", "about 12 min", "3 h 05 min", "64 days".
pub fn fmt_duration(seconds: f64) -> String {
    let minutes = (seconds.max(0.0) / 60.0).round() as u64;
    match minutes {
        0 => "under a minute".to_string(),
        1..=59 => format!("about {minutes} min"),
        60..=2879 => format!("{} h {:02} min", minutes / 60, minutes % 60),
        _ => format!("{:.0} days", minutes as f64 / 1440.0),
    }
}

/// What is left of `estimate_seconds` over `runs` (their folders under `root`): a run resumes
/// from its checkpoint, so only the steps after it count, and a done run (at most evaluated
/// again) counts nothing. 0.0 for none (an empty float `sum`
/// is −0.0, which prints as "-0.0 min").
pub fn estimate_left(runs: &[&RunSpec], root: &Path) -> f64 {
    runs.iter()
        .map(|r| {
            let dir = root.join(&r.name);
            if crate::store::layout::Status::of(&dir) == crate::store::layout::Status::Done {
                return 0.0;
            }
            let done = runner::checkpoint_steps(&dir).unwrap_or(0);
            let share = 1.0 - done.min(r.train.steps) as f64 / r.train.steps.max(1) as f64;
            estimate_seconds(&r.train) * share
        })
        .fold(0.0, |a, b| a + b)
}

/// The distinct runs `manifests` need under `profile` that are not done in `results`, and what
/// is left of their estimate on `jobs` jobs, s.
pub fn work_left(
    manifests: &[crate::experiment::manifest::Manifest],
    profile: &str,
    results: &Path,
    jobs: usize,
) -> (usize, f64) {
    let root = crate::store::layout::runs_dir(results, profile);
    let mut todo: Vec<RunSpec> = manifests
        .iter()
        .flat_map(|m| m.resolve(profile))
        .filter(|r| {
            crate::store::layout::Status::of(&root.join(&r.name))
                != crate::store::layout::Status::Done
        })
        .collect();
    todo.sort_by(|a, b| a.name.cmp(&b.name));
    todo.dedup_by(|a, b| a.name == b.name);
    let refs: Vec<&RunSpec> = todo.iter().collect();
    let seconds = estimate_left(&refs, &root) / jobs.clamp(1, todo.len().max(1)) as f64;
    (todo.len(), seconds)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_a_person_would() {
        for (seconds, want) in [
            (-0.0, "under a minute"),
            (29.0, "under a minute"),
            (754.0, "about 13 min"),
            (3600.0 * 3.0 + 300.0, "3 h 05 min"),
            (92427.1 * 60.0, "64 days"),
        ] {
            assert_eq!(fmt_duration(seconds), want, "{seconds} s");
        }
    }
}
