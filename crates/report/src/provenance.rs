//! REPORT.md's provenance section: per item, its runs' budgets, seeds, commits, machines and
//! summed wall time, and the runs adopted from elsewhere.

use std::fmt::Write as _;

use super::format::{fmt_steps, fmt_wall};
use super::Report;

/// Writes the section.
pub(super) fn section(report: &Report, out: &mut String) {
    let _ = writeln!(
        out,
        "\n## Provenance\n\n\
         Per item: its runs' budgets, seeds, the commits and machines that made them, and the \
         summed training wall time of its runs (a run shared by several items counts in each).\n\n\
         | item | runs | steps | batch | hidden | warm-up | eval episodes | seeds | commits | CPU / kernel | wall |\n\
         |---|---|---|---|---|---|---|---|---|---|---|"
    );
    for item in &report.items {
        let runs = &item.runs;
        let uniq = |f: &dyn Fn(&super::data::RunData) -> String| {
            let mut v: Vec<String> = runs.iter().map(f).collect();
            v.sort();
            v.dedup();
            v.join(", ")
        };
        let wall: f64 = runs
            .iter()
            .filter_map(|r| r.provenance.as_ref().map(|p| p.wall_seconds))
            .sum();
        let _ = writeln!(
            out,
            "| {} | {} of {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            item.manifest.reproduces.paper,
            runs.len(),
            runs.len() + item.missing.len(),
            uniq(&|r| fmt_steps(r.spec.train.steps as f64)),
            uniq(&|r| r.spec.train.batch.to_string()),
            uniq(&|r| format!("{:?}", r.spec.train.agent.hidden)),
            uniq(&|r| r.spec.train.warmup.to_string()),
            uniq(&|r| r.metrics.episodes.to_string()),
            uniq(&|r| r.spec.train.seed.to_string()),
            uniq(&|r| r
                .provenance
                .as_ref()
                .and_then(|p| p.git_commit.clone())
                .unwrap_or_else(|| "?".into())),
            uniq(&|r| r
                .provenance
                .as_ref()
                .map_or("?".into(), |p| format!("{} / {}", p.cpu_model, p.kernel))),
            fmt_wall(wall),
        );
    }
    // Said only where there are any, so that a store made here reads as before.
    for item in &report.items {
        let adopted: Vec<&str> = item
            .runs
            .iter()
            .filter(|r| r.adopted)
            .map(|r| r.spec.name.as_str())
            .collect();
        if !adopted.is_empty() {
            let _ = writeln!(
                out,
                "\n{}: {} adopted (`repro run --adopt`, made elsewhere): each actor checked by \
                 evaluating it again; the curves and critics are as they came: {}.",
                item.manifest.reproduces.paper,
                repro_io::count_of(adopted.len(), "run"),
                adopted.join(", ")
            );
        }
    }
}
