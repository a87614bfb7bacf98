//! How long runs take by a rough model of this machine, and durations as a person reads them.

use std::path::Path;

use crate::make::runner;
use repro_experiment::runs::RunSpec;

/// A rough time for a training run on one thread of this project's machine with a second job
/// beside it (as `repro run` makes runs). Per update: a fixed 0.8 ms plus 0.12 ms per critic
/// (the calls and passes whose cost does not grow with width, which dominate 64-wide networks)
/// plus the update's FLOPs at 24 GFLOP/s (what 128-128 and 400-300 updates reach with a second
/// job on the other core); per env step a batch-1 actor forward and the simulator, ~50 µs.
/// Fitted to `tests::MEASURED`: the 64-64 reference of session 7 and the learning study
/// (Intel, two runs side by side), the `wide128` runs and the 400-300 DDPG-3C run of the width
/// ladder (AMD EPYC, two runs side by side with builds and tests beside them): estimate over
/// measured 0.90 (400-300) to 1.06.
pub(super) fn estimate_seconds(spec: &repro_learn::learn::train::TrainSpec) -> f64 {
    let updates = spec.steps.saturating_sub(spec.warmup) as f64;
    let flops = spec.agent.update_flops(spec.task.obs_dim(), spec.batch);
    let fixed = 0.8e-3 + 0.12e-3 * spec.agent.critics as f64;
    updates * (fixed + flops / 24e9) + spec.steps as f64 * 5e-5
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
            if repro_store::layout::Status::of(&dir) == repro_store::layout::Status::Done {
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
    manifests: &[repro_experiment::manifest::Manifest],
    profile: &str,
    results: &Path,
    jobs: usize,
) -> (usize, f64) {
    let root = repro_store::layout::runs_dir(results, profile);
    let mut todo: Vec<RunSpec> = manifests
        .iter()
        .flat_map(|m| m.resolve(profile))
        .filter(|r| {
            repro_store::layout::Status::of(&root.join(&r.name))
                != repro_store::layout::Status::Done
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

    /// What the fit of `estimate_seconds` was made from: (task, algorithm, hidden widths,
    /// steps, wall seconds) at batch 256, two runs side by side. 64-64: the runs' `wall_seconds`
    /// (their provenance; DDPG and TD3 are the learning study's `trk-*-u200-r25-o50-g0.95-s0/s1`).
    /// 128-128: `results/wide128`'s runs (DDPG-3C the mean of seeds 0 and 1, 3,389 and 2,770 s).
    /// 400-300: DDPG-3C seed 0 of the width ladder made steps 102,157 to 120,000 in 946 s (18.9
    /// steps a second), scaled to 400k steps.
    const MEASURED: [(
        repro_sim::env::Task,
        repro_learn::learn::agent::Algorithm,
        [usize; 2],
        u64,
        f64,
    ); 8] = {
        use repro_learn::learn::agent::Algorithm::{Ddpg, Ddpg3c, Td3};
        use repro_sim::env::Task::{Search, Tracking};
        [
            (Tracking, Ddpg, [64, 64], 400_000, 814.4),
            (Tracking, Td3, [64, 64], 400_000, 883.5), // 967.5 and 799.6 s
            (Tracking, Ddpg3c, [64, 64], 400_000, 1163.9),
            (Search, Ddpg3c, [64, 64], 240_000, 640.8), // 670.3, 609.3 and 642.7 s
            (Tracking, Ddpg, [128, 128], 400_000, 1796.9),
            (Tracking, Td3, [128, 128], 400_000, 2080.0),
            (Tracking, Ddpg3c, [128, 128], 400_000, 3079.6),
            (Tracking, Ddpg3c, [400, 300], 400_000, 400_000.0 / 18.9),
        ]
    };

    #[test]
    fn the_estimate_fits_the_runs_it_was_fitted_to() {
        for (task, algorithm, hidden, steps, wall) in MEASURED {
            let mut spec =
                repro_learn::learn::train::TrainSpec::new(task, algorithm, steps, 256, 0);
            spec.agent.hidden = hidden.to_vec();
            let ratio = estimate_seconds(&spec) / wall;
            // `cargo test estimate -- --nocapture` prints the fit, run by run.
            eprintln!(
                "{} {} {hidden:?}: estimate / measured = {ratio:.2}",
                task.name(),
                algorithm.name()
            );
            assert!(
                (0.85..1.15).contains(&ratio),
                "{} {} {hidden:?}: estimate / measured = {ratio:.2}",
                task.name(),
                algorithm.name()
            );
        }
    }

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
