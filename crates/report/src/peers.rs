//! The field's learners beside ours (issue 50): the peer runs of each peers manifest whose
//! profile is the report's and whose store is locked (`make::peers`), their rows beside the
//! item they were evaluated beside, and each learner decided against ours by the rule of
//! docs/LEARNING.md ("The field's learners"): Welch's difference over runs with its 95 % and
//! 90 % intervals, *equivalent* when the 90 % interval lies inside ± the manifest's margin,
//! else *better* or *worse* when the 95 % interval excludes 0, else *undecided*.

use std::fmt::Write as _;
use std::path::Path;

use super::data::{data_error, read_yaml, ItemData, RunData};
use super::format::{fmt_metric, fmt_wall, link_target};
use super::Error;
use crate::stats::seeds::{equivalence, prediction_interval, t_interval, Equivalence};
use repro_experiment::manifest::Metric;
use repro_experiment::peers::{Made, PeerSpec, Peers};
use repro_learn::eval::Metrics;
use repro_store::layout::{self, MADE_FILE, METRICS_FILE, RUNS_DIR, SPEC_FILE};

/// One peer run, read back.
#[derive(Clone, Debug)]
pub struct PeerRunData {
    pub spec: PeerSpec,
    pub metrics: Metrics,
    pub made: Made,
}

/// A peers manifest's locked runs.
#[derive(Clone, Debug)]
pub struct PeerGroup {
    pub peers: Peers,
    /// The store's folder (`results/<store>/`).
    pub store_dir: std::path::PathBuf,
    /// By learner (the manifest's order), its runs in seed order.
    pub runs: Vec<(String, Vec<PeerRunData>)>,
}

/// The metrics each peer row shows, in order.
const SHOWN: [Metric; 3] = [
    Metric::CollisionRate,
    Metric::TrackingSuccess,
    Metric::ReachedSafely,
];

/// The peers manifests under `experiments/peers/` of `profile` whose store under `results` has
/// a lock, each store checked against its lock first (the report reads only what a lock
/// vouches for).
pub fn load(experiments: &Path, results: &Path, profile: &str) -> Result<Vec<PeerGroup>, Error> {
    let dir = experiments.join(repro_experiment::peers::DIR);
    let Ok(read) = std::fs::read_dir(&dir) else {
        return Ok(Vec::new());
    };
    let mut files: Vec<_> = read
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    let mut groups = Vec::new();
    for file in files {
        let peers = Peers::load(&file)?;
        let store_dir = results.join(&peers.store);
        if peers.profile != profile || !store_dir.join(layout::LOCK_FILE).is_file() {
            continue;
        }
        super::check_store(&store_dir)?;
        let lock_file = store_dir.join(layout::LOCK_FILE);
        let lock =
            repro_store::lock::read_lock(&lock_file).map_err(|e| data_error(&lock_file, e))?;
        let names = lock
            .manifests
            .get(&layout::manifest_key(&file, results))
            .cloned()
            .unwrap_or_default();
        let mut runs: Vec<(String, Vec<PeerRunData>)> = peers
            .learners
            .keys()
            .map(|l| (l.clone(), Vec::new()))
            .collect();
        for name in names {
            let run = store_dir.join(RUNS_DIR).join(&name);
            let spec: PeerSpec = read_yaml(&run.join(SPEC_FILE))?;
            let data = PeerRunData {
                metrics: read_yaml(&run.join(METRICS_FILE))?,
                made: read_yaml(&run.join(MADE_FILE))?,
                spec,
            };
            if let Some((_, list)) = runs.iter_mut().find(|(l, _)| *l == data.spec.learner) {
                list.push(data);
            }
        }
        for (_, list) in &mut runs {
            list.sort_by_key(|r| r.spec.seed);
        }
        groups.push(PeerGroup {
            peers,
            store_dir,
            runs,
        });
    }
    Ok(groups)
}

/// `n` with a comma every three digits (10,000), as the paper writes counts.
fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The value of a rate metric, or the mean return.
fn value(metric: Option<Metric>, m: &Metrics) -> f64 {
    match metric {
        Some(metric) => super::cells::rate(metric, m).expect("a shown metric is a rate"),
        None => m.mean_return,
    }
}

/// The name of our learner a peer is held against: ours of the same name where the item needs
/// one, else the paper's DDPG-3C.
fn ours_for<'a>(item: &ItemData, learner: &'a str) -> &'a str {
    let ours = item
        .manifest
        .needs
        .iter()
        .flat_map(|n| &n.algorithms)
        .any(|a| a.name() == learner);
    if ours {
        learner
    } else {
        PAPERS
    }
}

/// The paper's learner.
const PAPERS: &str = "ddpg3c";

/// The item's runs of our learner `name` on `task`, and its label (`DDPG-3C`).
fn our_runs<'a>(
    item: &'a ItemData,
    task: repro_sim::env::Task,
    name: &str,
) -> (Vec<&'a RunData>, String) {
    let runs: Vec<&RunData> = item
        .runs
        .iter()
        .filter(|r| r.spec.train.task == task && r.spec.train.algorithm.name() == name)
        .collect();
    let label = runs.first().map_or_else(
        || name.to_string(),
        |r| r.spec.train.algorithm.label().to_string(),
    );
    (runs, label)
}

/// A peer's label in the report (`SB3 TD3`).
fn label(group: &PeerGroup, learner: &str) -> String {
    let l = &group.peers.learners[learner];
    let library = match l.library.as_str() {
        "stable-baselines3" => "SB3",
        other => other,
    };
    format!("{library} {}", l.class)
}

/// The verdict of ours against a peer on `metric` by the rule.
fn verdict(e: &Equivalence, metric: Metric) -> &'static str {
    let lower_is_better = metric == Metric::CollisionRate;
    if e.equivalent() {
        "**equivalent**"
    } else if e.difference.low > 0.0 {
        if lower_is_better {
            "**worse**"
        } else {
            "**better**"
        }
    } else if e.difference.high < 0.0 {
        if lower_is_better {
            "**better**"
        } else {
            "**worse**"
        }
    } else {
        "undecided"
    }
}

/// The section of `groups` beside `item` (the item they were evaluated beside), written after
/// its table.
pub fn markdown(groups: &[PeerGroup], item: &ItemData, profile_dir: &Path, out: &mut String) {
    for g in groups.iter().filter(|g| g.peers.beside == item.stem()) {
        group_markdown(g, item, profile_dir, out);
    }
}

fn group_markdown(g: &PeerGroup, item: &ItemData, profile_dir: &Path, out: &mut String) {
    intro_markdown(g, item, profile_dir, out);
    runs_markdown(g, item, out);
    verdicts_markdown(g, item, out);
    paper_markdown(g, item, out);
}

/// What the peers are, where they were made and the rule they are decided by, and the head of
/// the runs' table.
fn intro_markdown(g: &PeerGroup, item: &ItemData, profile_dir: &Path, out: &mut String) {
    let p = &g.peers;
    let made: usize = g.runs.iter().map(|(_, r)| r.len()).sum();
    let wanted = p.seeds.len() * p.learners.len();
    let store = link_target(&repro_io::relative_path(profile_dir, &g.store_dir));
    let manifest = link_target(&repro_io::relative_path(profile_dir, &p.file));
    let _ = writeln!(
        out,
        "\n### The field's learners beside {paper} (issue 50)\n\n\
         Learners of another library, not the paper's: trained outside repro on each seed's \
         training stream in this world ([`{manifest_name}`]({manifest}), \
         `python/peers/sb3_peers.py`; their training is not bit-exact across CPUs), each final \
         actor evaluated by repro on {paper}'s {episodes} episodes (bit-exact) and locked in \
         [`{store_name}/`]({store}/{lock}). **{made} of {wanted} runs** ({steps} steps each) are \
         trained. Decided by the rule written before their runs (docs/LEARNING.md, \"The \
         field's learners\"): ours − theirs over runs by Welch's t; *equivalent* when its 90 % \
         interval lies inside ± the margin, else *better* or *worse* when its 95 % interval \
         excludes 0, else *undecided*.\n\n\
         | row | runs | {} | mean return | wall time per run |\n|---|---|{}---|---|",
        SHOWN
            .iter()
            .map(|m| m.heading())
            .collect::<Vec<_>>()
            .join(" | "),
        "---|".repeat(SHOWN.len()),
        paper = item.manifest.reproduces.paper,
        manifest_name = p.file.display(),
        store_name = p.store,
        lock = layout::LOCK_FILE,
        episodes = thousands(p.reference.eval_episodes),
        steps = crate::format::fmt_steps(p.steps as f64),
    );
}

/// A row a learner, ours and theirs: each metric's mean over runs with its 95 % interval, the
/// A metric's mean over runs with its 95 % t interval (a rate's clipped to [0, 1]; `None`:
/// the mean return, one decimal), the mean alone for one run.
fn mean_cell(metric: Option<Metric>, xs: &[f64]) -> String {
    let bounds = metric.map(|_| [0.0, 1.0]);
    let e = t_interval(xs, bounds);
    let f = |x: f64| match metric {
        Some(m) => fmt_metric(m, x),
        None => format!("{x:.1}"),
    };
    if xs.len() < 2 {
        return f(e.mean);
    }
    format!("{} [{}, {}]", f(e.mean), f(e.low), f(e.high))
}

/// A row of the runs' table: the runs' count, each metric, the mean return, the wall time per
/// run (a range) and a note.
fn run_row(name: String, metrics: &[&Metrics], wall: &[f64], note: String) -> String {
    let mut cells: Vec<String> = SHOWN
        .iter()
        .map(|&m| {
            let xs: Vec<f64> = metrics.iter().map(|r| value(Some(m), r)).collect();
            mean_cell(Some(m), &xs)
        })
        .collect();
    let returns: Vec<f64> = metrics.iter().map(|r| value(None, r)).collect();
    cells.push(mean_cell(None, &returns));
    let (low, high) = (
        wall.iter().copied().fold(f64::INFINITY, f64::min),
        wall.iter().copied().fold(0.0, f64::max),
    );
    let wall = match (wall.is_empty(), low == high) {
        (true, _) => String::new(),
        (false, true) => fmt_wall(low),
        (false, false) => format!("{}–{}", fmt_wall(low), fmt_wall(high)),
    };
    format!(
        "| {name} | {} | {} | {wall}{note} |",
        metrics.len(),
        cells.join(" | ")
    )
}

/// mean return, the wall time per run.
fn runs_markdown(g: &PeerGroup, item: &ItemData, out: &mut String) {
    let p = &g.peers;
    let mut ours_shown = Vec::new();
    for (learner, runs) in &g.runs {
        let ours = ours_for(item, learner);
        if !ours_shown.contains(&ours) {
            ours_shown.push(ours);
            let (mine, ours_label) = our_runs(item, p.task, ours);
            let metrics: Vec<&Metrics> = mine.iter().map(|r| &r.metrics).collect();
            let wall: Vec<f64> = mine
                .iter()
                .filter_map(|r| r.provenance.as_ref().map(|p| p.wall_seconds))
                .collect();
            let _ = writeln!(
                out,
                "{}",
                run_row(
                    format!("{ours_label} (ours)"),
                    &metrics,
                    &wall,
                    String::new()
                )
            );
        }
        if runs.is_empty() {
            continue;
        }
        let metrics: Vec<&Metrics> = runs.iter().map(|r| &r.metrics).collect();
        let wall: Vec<f64> = runs.iter().map(|r| r.made.wall_seconds).collect();
        let note = match runs
            .iter()
            .filter(|r| !r.made.resumed_at.is_empty())
            .count()
        {
            0 => String::new(),
            n => format!(" ({n} resumed from a checkpoint)"),
        };
        let _ = writeln!(
            out,
            "{}",
            run_row(
                format!("*{}* (the field's)", label(g, learner)),
                &metrics,
                &wall,
                note
            )
        );
    }
}

/// Each of ours against the field's by the rule: the difference per metric, its intervals, the
/// margin and the verdict, then a sentence a pair.
fn verdicts_markdown(g: &PeerGroup, item: &ItemData, out: &mut String) {
    let p = &g.peers;
    let _ = writeln!(
        out,
        "\n| ours against the field's | metric | ours − theirs, points (95 %) | 90 % interval | \
         margin | verdict |\n|---|---|---|---|---|---|"
    );
    let mut summaries = Vec::new();
    for (learner, runs) in &g.runs {
        let (mine, ours_label) = our_runs(item, p.task, ours_for(item, learner));
        let our_runs: Vec<&Metrics> = mine.into_iter().map(|r| &r.metrics).collect();
        let mut words = Vec::new();
        for (&metric, &margin) in &p.margins {
            let a: Vec<f64> = our_runs.iter().map(|m| value(Some(metric), m)).collect();
            let b: Vec<f64> = runs
                .iter()
                .map(|r| value(Some(metric), &r.metrics))
                .collect();
            let pair = format!(
                "{ours_label} ({}) vs {} ({})",
                a.len(),
                label(g, learner),
                b.len()
            );
            let Some(e) = equivalence(&a, &b, margin) else {
                let _ = writeln!(
                    out,
                    "| {pair} | {} | | | ±{:.0} | not testable: fewer than two runs a side |",
                    metric.heading(),
                    100.0 * margin
                );
                words.push("not testable");
                continue;
            };
            let word = verdict(&e, metric);
            let pts = |x: f64| format!("{:+.2}", 100.0 * x);
            let _ = writeln!(
                out,
                "| {pair} | {} | {} [{}, {}] ({}) | [{}, {}] | ±{:.0} | {word} |",
                metric.heading(),
                pts(e.difference.mean),
                pts(e.difference.low),
                pts(e.difference.high),
                super::format::fmt_p(e.test.p),
                pts(e.tost.low),
                pts(e.tost.high),
                100.0 * margin,
            );
            words.push(word);
        }
        let plain: Vec<&str> = words.iter().map(|w| w.trim_matches('*')).collect();
        let overall = if plain.contains(&"not testable") {
            "not testable yet"
        } else if plain.contains(&"worse") {
            "worse than the field's"
        } else if plain.iter().all(|w| *w == "equivalent" || *w == "better") {
            "as good as the field's"
        } else {
            "undecided"
        };
        summaries.push(format!(
            "our {ours_label} against {}: **{overall}**",
            label(g, learner)
        ));
    }
    let _ = writeln!(out, "\n{}.", summaries.join("; "));
}

/// Where each peer that has no learner of ours by its name lands against the paper's values
/// for DDPG-3C: the 95 % prediction interval of one of its runs, as the paper's cells are
/// judged.
fn paper_markdown(g: &PeerGroup, item: &ItemData, out: &mut String) {
    for (learner, runs) in &g.runs {
        if runs.len() < 2 || ours_for(item, learner) == learner {
            continue;
        }
        let mut parts = Vec::new();
        for &metric in g.peers.margins.keys() {
            let Some(paper) = item
                .manifest
                .checks
                .iter()
                .find(|c| c.row.name() == PAPERS && c.metric == metric)
                .map(|c| c.paper)
            else {
                continue;
            };
            let xs: Vec<f64> = runs
                .iter()
                .map(|r| value(Some(metric), &r.metrics))
                .collect();
            let e = prediction_interval(&xs, Some([0.0, 1.0]));
            let inside = (e.low..=e.high).contains(&paper);
            parts.push(format!(
                "{} one run in [{}, {}] against the paper's DDPG-3C {} ({})",
                metric.heading(),
                fmt_metric(metric, e.low),
                fmt_metric(metric, e.high),
                fmt_metric(metric, paper),
                if inside { "inside" } else { "outside" }
            ));
        }
        if !parts.is_empty() {
            let _ = writeln!(
                out,
                "\n{} against the paper: {}.",
                label(g, learner),
                parts.join("; ")
            );
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn counts_are_written_with_thousands_commas() {
        let t: Vec<String> = [0, 50, 999, 1000, 10_000, 1_234_567]
            .map(super::thousands)
            .into();
        assert_eq!(t, ["0", "50", "999", "1,000", "10,000", "1,234,567"]);
    }
}
