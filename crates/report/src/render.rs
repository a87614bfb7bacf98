//! The report as text: `REPORT.md`'s layout, and the files it writes with the tables' CSVs
//! (`csv`). No timestamps: the same store gives the same bytes.

use std::fmt::Write as _;
use std::path::Path;

use super::format::{
    claim_order, claim_word, fmt_band, fmt_metric, fmt_value, link_target, pair_text, row_label,
};
use super::{Answer, ClaimVerdict, Figure, Report, Table, Verdict};

/// The profile's folder as the report names it: relative to the repository (the folder that
/// holds the manifests' folder) wherever it lies inside it, so that the report is the same bytes
/// from whatever folder it was made (issue 35); as given elsewhere.
fn repository_relative(report: &Report) -> String {
    let repo = std::fs::canonicalize(&report.experiments)
        .ok()
        .and_then(|e| e.parent().map(Path::to_path_buf));
    let dir = std::fs::canonicalize(&report.profile_dir).ok();
    match (repo, dir) {
        (Some(repo), Some(dir)) => match dir.strip_prefix(&repo) {
            Ok(rel) => rel.display().to_string(),
            Err(_) => report.profile_dir.display().to_string(),
        },
        _ => report.profile_dir.display().to_string(),
    }
}

/// How many of the report's claims have verdict `v`.
fn claims_with(report: &Report, v: ClaimVerdict) -> usize {
    report.claims.iter().filter(|c| c.verdict() == v).count()
}
use repro_experiment::manifest::{Metric, Row};

/// The markdown of table `t` of `report`; `beside` names the report it is shown in when that is
/// One cell of a table: the paper's value, ours, one run's interval, the profile's band and
/// whether ours agrees with the paper, a line each.
fn cell_text(report: &Report, c: &super::Cell) -> String {
    let mut parts = Vec::new();
    if let Some(p) = c.paper {
        parts.push(format!("paper {}", fmt_metric(c.metric, p)));
    }
    parts.push(match &c.ours {
        Some(v) => format!("ours {}", fmt_value(c.metric, v)),
        None => "ours: not run".to_string(),
    });
    if let (Some(_), Some(p)) = (c.paper, c.one_run()) {
        parts.push(format!("one run: {}", fmt_band(c.metric, [p.low, p.high])));
    }
    if let Some(b) = c.band {
        parts.push(format!(
            "{} band {}: {}",
            report.profile,
            fmt_band(c.metric, b),
            match c.verdict() {
                Verdict::Within => "within",
                Verdict::Outside => "**OUTSIDE**",
                v => v.word(),
            }
        ));
    }
    if let (Some(_), Some(_), false) = (c.paper, &c.ours, report.profile == "paper") {
        parts.push(match (c.incomparable, c.agreement()) {
            (Some(why), _) => format!("cannot agree: {why}"),
            (None, Verdict::Within) => {
                "agrees: the paper's value is inside one run's interval".to_string()
            }
            (None, Verdict::Outside) => {
                "disagrees: the paper's value is outside one run's interval".to_string()
            }
            (None, Verdict::NotConverged) => "not converged: no agreement to state".to_string(),
            _ => "one seed: no interval to hold the paper's value against".to_string(),
        });
    }
    parts.join("<br>")
}

/// What follows a table: what our figures are, its figure of the seeds, its scripted rows,
/// how its rows end and what is missing (`beside`: an optional profile's table, shown under
/// the report's own, which has them).
fn table_notes(item: &super::data::ItemData, t: &Table, beside: bool, out: &mut String) {
    let m = &item.manifest;
    let stem = item.stem();
    let seeds = repro_experiment::runs::seeds(item.runs.iter().map(|r| &r.spec));
    let _ = writeln!(
        out,
        "\nOurs: training seeds {seeds:?}, {} per seed; every learned figure is the mean over \
         the training seeds with a 95 % Student's t interval over the seeds' values (a rate's \
         clipped to [0 %, 100 %]; none with one seed): the run is the sample, not the episode \
         (docs/CHOICES.md). *One run* is the 95 % prediction interval of a single new run \
         (mean ± t·s·√(1 + 1/n)): the paper states no seed count, so its value is most likely one \
         run, and it *agrees* when it lies there. Counts in parentheses are summed over seeds, \
         for scale only.",
        episodes_per_seed(item)
    );
    if !beside && crate::figures::has_seeds(t) {
        let file = crate::figures::per_seed_file(&stem);
        let _ = writeln!(
            out,
            "\n![{file}]({file})\n\n*{}: each training seed's value, our mean with its 95 % \
             interval over seeds, and the paper's value.*\n",
            m.reproduces.paper
        );
    }
    if let Some(s) = m.scripted.first() {
        let _ = writeln!(
            out,
            "Scripted rows: {} episodes of the same evaluation seed (a superset of the learned \
             rows' episodes), a yardstick of what a hand-written controller reaches; they are \
             not the paper's.",
            s.episodes
        );
    }
    if !beside && !item.endings.is_empty() {
        endings_markdown(item, out);
    }
    if !item.missing.is_empty() {
        let _ = writeln!(
            out,
            "\n**Missing runs** (`repro run {}` makes them): {}.",
            item.manifest_path.display(),
            item.missing.join(", ")
        );
    }
}

/// another profile's (its links then lead from that report's folder to this one's).
fn table_markdown(report: &Report, t: &Table, out: &mut String, beside: Option<&Report>) {
    let item = &report.items[t.item];
    let m = &item.manifest;
    let stem = item.stem();
    let from = beside.map_or(&report.profile_dir, |b| &b.profile_dir);
    let manifest_link = link_target(&repro_io::relative_path(from, &item.manifest_path));
    let tables = match beside {
        None => "tables".to_string(),
        Some(b) => format!(
            "{}/tables",
            link_target(&repro_io::relative_path(
                &b.profile_dir,
                &report.profile_dir
            ))
        ),
    };
    let title = match beside {
        None => format!(
            "## {} (§{}): {}",
            m.reproduces.paper, m.reproduces.section, m.reproduces.what
        ),
        Some(_) => format!(
            "### {} under profile `{}`",
            m.reproduces.paper, report.profile
        ),
    };
    let _ = writeln!(
        out,
        "\n{title}\n\nManifest [`experiments/{stem}.yaml`]({manifest_link}); \
         values as CSV in [`{tables}/{stem}.csv`]({tables}/{stem}.csv), per seed in \
         [`{tables}/{stem}.seeds.csv`]({tables}/{stem}.seeds.csv).\n"
    );
    let _ = write!(out, "| |");
    for c in &t.columns {
        let _ = write!(out, " {} |", c.heading());
    }
    let _ = write!(out, "\n|---|");
    for _ in &t.columns {
        let _ = write!(out, "---|");
    }
    out.push('\n');
    for row in &t.rows {
        let _ = write!(out, "| {} |", row_label(row.row));
        for c in &row.cells {
            let _ = write!(out, " {} |", cell_text(report, c));
        }
        out.push('\n');
    }
    table_notes(item, t, beside.is_some(), out);
}

/// Error control over the report (issue 49): the claims' verdicts with every tested pair of the
/// report adjusted together, by Holm (the family-wise error) and by Benjamini–Hochberg (the
/// false discovery rate), and the verdicts that do not survive Holm.
fn family_markdown(report: &Report, family: &super::claims::Family, out: &mut String) {
    if family.pairs == 0 {
        return;
    }
    let counts = |v: &[ClaimVerdict]| {
        let n = |x: ClaimVerdict| v.iter().filter(|y| **y == x).count();
        format!(
            "{} reproduced, {} contradicted, {} undecided",
            n(ClaimVerdict::Reproduced),
            n(ClaimVerdict::Contradicted),
            n(ClaimVerdict::Undecided)
        )
    };
    let changed: Vec<String> = report
        .claims
        .iter()
        .zip(&family.holm)
        .filter(|(c, h)| c.verdict() != **h)
        .map(|(c, h)| {
            format!(
                "{} \"{}\" ({} → {})",
                report.items[c.item].manifest.reproduces.paper,
                c.says,
                c.verdict().word(),
                h.word()
            )
        })
        .collect();
    let _ = write!(
        out,
        "- Error control over the whole report (each claim above adjusts by Holm over its own \
         pairs; here all {n} tested pairs are one family): with Holm over all {n} (family-wise \
         5 %), **{}** ({} pairs significant); with Benjamini–Hochberg (5 % false discovery \
         rate), **{}** ({} pairs significant).",
        counts(&family.holm),
        family.holm_significant,
        counts(&family.bh),
        family.bh_significant,
        n = family.pairs,
    );
    if changed.is_empty() {
        let _ = writeln!(out, " Every verdict survives Holm over the report.");
    } else {
        let _ = writeln!(
            out,
            " Verdicts that do not survive Holm over the report: {}.",
            changed.join("; ")
        );
    }
}

/// How the item's tracking rows end (issue 46): a row per learned row and scripted row, the
/// share of its episodes in each of the five endings, with a 95 % t interval over the seeds.
fn endings_markdown(item: &super::data::ItemData, out: &mut String) {
    use repro_learn::eval::Ending;
    let _ = write!(
        out,
        "\n**How the rows end**, from the outcomes files (issue 46):\n\n| |"
    );
    for e in Ending::ALL {
        let _ = write!(out, " {} |", e.label());
    }
    let _ = write!(out, "\n|---|");
    for _ in Ending::ALL {
        let _ = write!(out, "---|");
    }
    out.push('\n');
    for (row, seeds) in &item.endings {
        let _ = write!(out, "| {} |", row_label(*row));
        for k in 0..Ending::ALL.len() {
            let values: Vec<f64> = seeds.iter().map(|s| s[k]).collect();
            let e = crate::stats::seeds::t_interval(&values, Some([0.0, 1.0]));
            let _ = if values.len() > 1 {
                write!(
                    out,
                    " {:.2} % [{:.2}, {:.2}] |",
                    100.0 * e.mean,
                    100.0 * e.low,
                    100.0 * e.high
                )
            } else {
                write!(out, " {:.2} % |", 100.0 * e.mean)
            };
        }
        out.push('\n');
    }
    let _ = writeln!(
        out,
        "\nEach episode ends one way: *held* is Table 6's strict success; *reached* is within \
         20 m for 10 consecutive steps at some point (Table 7's criterion), so held and reached, \
         not held make up reached safely, and the two collided endings the collisions. A learned \
         row's share is the mean over its seeds with a 95 % t interval over them; a scripted \
         row is one evaluation."
    );
}

/// How many evaluation episodes each run of `item` was evaluated on: the manifest's count, and
/// the algorithms whose runs carry another (a run shared with an item that asks more is
/// evaluated on that item's count).
fn episodes_per_seed(item: &super::data::ItemData) -> String {
    let Some(first) = item.runs.first() else {
        return "no evaluation episodes".to_string();
    };
    let asked = first.spec.eval_episodes;
    let mut other: Vec<(String, u64)> = item
        .runs
        .iter()
        .filter(|r| r.metrics.episodes != asked)
        .map(|r| {
            (
                row_label(Row::Algorithm(r.spec.train.algorithm)),
                r.metrics.episodes,
            )
        })
        .collect();
    other.dedup();
    if other.is_empty() {
        return format!("{asked} evaluation episodes");
    }
    let other: Vec<String> = other.iter().map(|(a, n)| format!("{a}'s {n}")).collect();
    format!(
        "{asked} evaluation episodes ({}, the count of another item that shares the runs)",
        other.join(", ")
    )
}

/// The claims decided again without the seeds the profile's settings were chosen on, beside
/// their verdicts on every seed, and whether any verdict changes.
/// Each tracking-success claim under both readings of Table 6's undefined success, side by
/// side, with each one's leave-one-seed-out stability (issue 49).
fn other_criterion_markdown(report: &Report, out: &mut String) {
    if report.other_criterion.is_empty() {
        return;
    }
    let _ = writeln!(
        out,
        "\n### Tracking success under both criteria\n\n\
         Table 6 never defines its success (SPEC §5): the strict reading (within 20 m at each of \
         the last 50 steps) decides its claim above; Table 7's criterion (within 20 m for 10 \
         steps at some point, no collision), the paper's only definition of tracking, decides \
         it here too, by the same tests.\n\n\
         | claim | item | criterion | verdict | leave-one-seed-out | pairs |\n|---|---|---|---|---|---|"
    );
    let stable = |s: Option<(usize, usize)>| match s {
        Some((kept, n)) if kept == n => format!("kept in all {n}"),
        Some((kept, n)) => format!("**fragile**: kept in {kept} of {n}"),
        None => "fewer than three seeds".to_string(),
    };
    for o in &report.other_criterion {
        let c = &report.claims[o.claim];
        let item = &report.items[c.item].manifest.reproduces.paper;
        for (name, decided, stability) in [
            (
                "strict (the claim's)",
                c,
                report.stability.get(o.claim).copied().flatten(),
            ),
            ("reached safely (Table 7's)", &o.decided, o.stability),
        ] {
            let pairs: Vec<String> = decided
                .pairs
                .iter()
                .map(|p| pair_text(p, decided.metric))
                .collect();
            let _ = writeln!(
                out,
                "| {} | {item} | {name} | {} | {} | {} |",
                c.says,
                claim_word(decided.verdict()),
                stable(stability),
                pairs.join("<br>")
            );
        }
    }
}

/// The paper's thesis, that DDPG-3C beats both baselines (issue 49): every pair of a claimed
/// order with DDPG-3C on one side, the pairs its verdict rests on and the others its order
/// implies, each by the claim's own test.
fn thesis_markdown(report: &Report, out: &mut String) {
    let is_3c = |r: Row| r.name() == "ddpg3c";
    let mut lines = Vec::new();
    let (mut wins, mut of) = (0, 0);
    for c in &report.claims {
        let item = &report.items[c.item].manifest.reproduces.paper;
        for (p, own) in c
            .pairs
            .iter()
            .map(|p| (p, true))
            .chain(c.beyond.iter().map(|p| (p, false)))
        {
            if !(is_3c(p.higher) || is_3c(p.lower)) {
                continue;
            }
            of += 1;
            wins += usize::from(p.answer == Answer::Reproduced);
            let role = if own {
                "decides the claim"
            } else {
                "implied by its order"
            };
            lines.push(format!(
                "| {} | {item} | {} ({role}) |",
                c.says,
                pair_text(p, c.metric)
            ));
        }
    }
    if lines.is_empty() {
        return;
    }
    let _ = writeln!(
        out,
        "\n## The paper's thesis: DDPG-3C against each baseline\n\n\
         The paper's main claim is that DDPG-3C beats both DDPG and TD3; a claimed order tests \
         its neighbouring pairs only, so DDPG-3C against the baseline at the other end of an \
         order is tested here too, by the same test (Holm over every pair of the order). \
         **{wins} of {of} of DDPG-3C's pairs are reproduced**: significantly in the paper's \
         direction (DDPG-3C ahead, or for the target Q below, as the paper says).\n\n\
         | claim | item | DDPG-3C's pair |\n|---|---|---|"
    );
    for l in lines {
        let _ = writeln!(out, "{l}");
    }
}

fn held_out(report: &Report, h: &super::HeldOut, out: &mut String) {
    let seeds = repro_experiment::runs::seeds(
        report
            .items
            .iter()
            .flat_map(|i| i.runs.iter().map(|r| &r.spec)),
    );
    let among: Vec<u64> = seeds
        .iter()
        .copied()
        .filter(|s| h.chosen.contains(s))
        .collect();
    let rest: Vec<u64> = seeds
        .into_iter()
        .filter(|s| !h.chosen.contains(s))
        .collect();
    // Only the chosen seeds this report has runs of are left out (a `chosen_on_seeds: [99]`
    // with no seed 99 left nothing out, and the text said its runs were here; issue 47).
    let which = match among.len() {
        0 => "none of which has a run in this report, so the claims below are its own".to_string(),
        n if n == h.chosen.len() => "and those seeds' runs are among this report's".to_string(),
        _ => format!("of which this report has runs of seeds {among:?}"),
    };
    let _ = writeln!(
        out,
        "\n## The claims on the seeds not used to choose the settings\n\n\
         The `{p}` profile's settings were chosen on the learning study's training seeds \
         {chosen:?} (docs/LEARNING.md, docs/CHOICES.md), {which}. Every claim decided again \
         on seeds {rest:?} alone, by the same tests:\n\n\
         | claim | item | every seed | seeds {rest:?} |\n|---|---|---|---|",
        p = report.profile,
        chosen = h.chosen,
    );
    let mut changed = Vec::new();
    for (all, held) in report.claims.iter().zip(&h.claims) {
        let (a, b) = (all.verdict(), held.verdict());
        if a != b {
            changed.push(all.says.clone());
        }
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} |",
            all.says,
            report.items[all.item].manifest.reproduces.paper,
            super::readings::verdict_word(a),
            super::readings::verdict_word(b)
        );
    }
    let _ = if changed.is_empty() {
        writeln!(out, "\nNo verdict changes without seeds {:?}.", h.chosen)
    } else {
        writeln!(
            out,
            "\nWithout seeds {:?}, {} {}: {}.",
            h.chosen,
            repro_io::count_of(changed.len(), "verdict"),
            if changed.len() == 1 {
                "changes"
            } else {
                "change"
            },
            changed.join("; ")
        )
    };
}

/// REPORT.md: its sections in order.
pub fn markdown(report: &Report, figures: &[Figure]) -> String {
    let mut out = String::new();
    let family = super::claims::Family::of(&report.claims);
    headline_markdown(report, &family, &mut out);
    family_markdown(report, &family, &mut out);
    beside_markdown(report, &mut out);
    tables_markdown(report, &mut out);
    claims_markdown(report, &mut out);
    other_criterion_markdown(report, &mut out);
    thesis_markdown(report, &mut out);
    if let Some(h) = &report.held_out {
        held_out(report, h, &mut out);
    }
    if !report.beside.is_empty() {
        super::readings::markdown(report, &mut out);
    }
    figures_markdown(figures, &mut out);
    faults_markdown(report, &mut out);
    bands_markdown(report, &mut out);
    super::provenance::section(report, &mut out);
    out
}

/// The claims' verdicts with Benjamini–Hochberg over every pair of the report, for the
/// headline (nothing without a pair).
fn bh_text(family: &super::claims::Family) -> String {
    if family.pairs == 0 {
        return String::new();
    }
    let n = |x: ClaimVerdict| family.bh.iter().filter(|y| **y == x).count();
    format!(
        "; with Benjamini–Hochberg over all of them, claims {} / {} / {}",
        n(ClaimVerdict::Reproduced),
        n(ClaimVerdict::Contradicted),
        n(ClaimVerdict::Undecided)
    )
}

/// The headline: the claims decided, the cells within their bands and agreeing with the paper.
fn headline_markdown(report: &Report, family: &super::claims::Family, out: &mut String) {
    let cells: Vec<_> = report
        .tables
        .iter()
        .flat_map(|t| t.rows.iter().flat_map(|r| r.cells.iter()))
        .collect();
    let count = |f: &dyn Fn(&&super::Cell) -> bool| cells.iter().filter(|c| f(c)).count();
    let checked = count(&|c| c.band.is_some());
    let within = count(&|c| c.verdict() == Verdict::Within);
    let unconverged = match count(&|c| c.verdict() == Verdict::NotConverged) {
        0 => String::new(),
        n => format!(
            " ({n} not converged within the budget, so not held against a band: \
             docs/CHOICES.md)"
        ),
    };
    let compared = count(&|c| matches!(c.agreement(), Verdict::Within | Verdict::Outside));
    let bh = bh_text(family);
    let incomparable = count(&|c| c.paper.is_some() && c.incomparable.is_some());
    let left_out = match incomparable {
        0 => String::new(),
        n => format!(
            " ({} on another reward scale by design left out)",
            repro_io::count_of(n, "cell")
        ),
    };
    let agree = count(&|c| c.agreement() == Verdict::Within);
    let pairs: Vec<&super::Pair> = report.claims.iter().flat_map(|c| &c.pairs).collect();
    let answered = |a: Answer| pairs.iter().filter(|p| p.answer == a).count();
    let tested = report
        .claims
        .iter()
        .filter(|c| c.verdict().tested())
        .count();
    let seeds = repro_experiment::runs::seeds(
        report
            .items
            .iter()
            .flat_map(|i| i.runs.iter().map(|r| &r.spec)),
    );
    let _ = writeln!(
        out,
        "# Reproduction report: profile `{p}`\n\n\
         **Headline** (training seeds {seeds:?}; seed-level tests, α = 0.05): of the paper's \
         {tested} claims tested, **{} reproduced, {} contradicted, {} undecided** (their {} \
         pairs: {} reproduced, {} contradicted, {} undecided{bh}); the paper's value lies inside \
         the 95 % interval of one run of ours in **{agree} of {compared}** cells{left_out}.\n\n\
         Liu, Wei & Liu, \"A Two-Stage Target Search and Tracking Method for UAV Based on Deep \
         Reinforcement Learning\", *Drones* 2024, 8, 544. Written by `repro report --profile {p}` \
         from `{source}/` (it never trains); `repro check --profile {p}` gates on the bands \
         below.\n\n\
         - Cells checked against the `{p}` band: **{within} of {checked} within**{unconverged}.\n\
         - Cells that agree with the paper (its value inside the 95 % prediction interval of one \
         new run of ours, since the paper's value is most likely one run): **{agree} of \
         {compared}** with an interval{left_out}.\n\
         - The paper's qualitative claims: **{} reproduced, {} contradicted, {} undecided** of \
         {tested} tested ({} not measured: runs missing or a metric undefined).",
        claims_with(report, ClaimVerdict::Reproduced),
        claims_with(report, ClaimVerdict::Contradicted),
        claims_with(report, ClaimVerdict::Undecided),
        pairs.len(),
        answered(Answer::Reproduced),
        answered(Answer::Contradicted),
        answered(Answer::Undecided),
        claims_with(report, ClaimVerdict::Reproduced),
        claims_with(report, ClaimVerdict::Contradicted),
        claims_with(report, ClaimVerdict::Undecided),
        report.claims.len() - tested,
        p = report.profile,
        source = repository_relative(report),
    );
}

/// Why the profile departs from the paper, and the optional profiles shown beside it.
fn beside_markdown(report: &Report, out: &mut String) {
    if let Some(why) = report
        .items
        .first()
        .and_then(|i| i.manifest.profiles.get(&report.profile))
        .and_then(|p| p.why.clone())
    {
        let _ = writeln!(out, "\nWhy this profile departs from the paper: {why}");
    }
    for b in &report.beside {
        let why = b
            .items
            .first()
            .and_then(|i| i.manifest.profiles.get(&b.profile))
            .and_then(|p| p.why.clone())
            .unwrap_or_default();
        let link = link_target(&repro_io::relative_path(
            &report.profile_dir,
            &b.profile_dir,
        ));
        let _ = writeln!(
            out,
            "\nBeside {}: the same tables under the optional profile `{p}` ([its report]({link}/{})). {why}",
            b.tables
                .iter()
                .map(|t| b.items[t.item].manifest.reproduces.paper.clone())
                .collect::<Vec<_>>()
                .join(", "),
            repro_store::layout::REPORT_FILE,
            p = b.profile,
        );
    }
}

/// Each table, with the optional profiles' beside it and the field's learners after it.
fn tables_markdown(report: &Report, out: &mut String) {
    for t in &report.tables {
        table_markdown(report, t, out, None);
        let path = &report.items[t.item].manifest_path;
        for b in &report.beside {
            if let Some(bt) = b
                .tables
                .iter()
                .find(|bt| &b.items[bt.item].manifest_path == path)
            {
                table_markdown(b, bt, out, Some(report));
            }
        }
        super::peers::markdown(
            &report.peers,
            &report.items[t.item],
            &report.profile_dir,
            out,
        );
    }
}

/// The paper's claims, decided pair by pair.
fn claims_markdown(report: &Report, out: &mut String) {
    let _ = writeln!(
        out,
        "\n## The paper's claims, decided on our runs\n\n\
         A claim orders rows by a metric; each neighbouring pair of its order is tested on the \
         rows' per-seed values (Welch's t on seed means; a paired t by seed where both rows share \
         their seeds and episodes, as Table 7's two controllers do), two-sided at α = 0.05, Holm's \
         adjustment over the pairs of one claim. *Reproduced*: the claimed order, significant; \
         *contradicted*: the reverse, significant; *undecided*: neither. A verdict is about the \
         direction only: each tested pair gives our difference (higher − lower, rates in \
         percentage points) with its 95 % interval beside the paper's difference, and whether \
         the paper's lies inside ours, and beside Welch's p the exact permutation p over the runs' \
         relabellings (a check that needs no normality). Each pair also gives rliable's probability of improvement over runs with its 95 % stratified-bootstrap \
         interval and, when undecided, the seeds per arm that would decide at power 0.8 our \
         observed difference and the paper's (with our seeds' spread).\n\n\
         | claim | item | ours, in the claimed order (largest first) | verdict | pairs |\n\
         |---|---|---|---|---|"
    );
    for (k, c) in report.claims.iter().enumerate() {
        let item = &report.items[c.item];
        let stability = match report.stability.get(k).copied().flatten() {
            Some((kept, n)) if kept == n => {
                format!("<br>kept in all {n} leave-one-seed-out subsets")
            }
            Some((kept, n)) => {
                format!("<br>**fragile**: kept in {kept} of {n} leave-one-seed-out subsets")
            }
            None => String::new(),
        };
        let pairs: Vec<String> = c.pairs.iter().map(|p| pair_text(p, c.metric)).collect();
        let _ = writeln!(
            out,
            "| {} | {} | {} ({}) | {}{stability} | {} |",
            c.says,
            item.manifest.reproduces.paper,
            claim_order(c),
            c.metric.heading(),
            claim_word(c.verdict()),
            pairs.join("<br>")
        );
    }
}

/// The figures, each with its caption and note.
fn figures_markdown(figures: &[Figure], out: &mut String) {
    if !figures.is_empty() {
        let _ = writeln!(out, "\n## Figures\n");
        for f in figures {
            let file = &f.file;
            let _ = writeln!(out, "![{file}]({file})\n\n*{}*\n", f.caption);
            if let Some(note) = &f.note {
                let _ = writeln!(out, "{note}\n");
            }
        }
    }
}

/// The paper's faults bearing on each item, and the choice made.
fn faults_markdown(report: &Report, out: &mut String) {
    let _ = writeln!(
        out,
        "## The paper's faults, and the choices made\n\n\
         Where the paper is silent, [`docs/SPEC.md`]({spec}) fixes the constant; the \
         project's own choices are in [`docs/CHOICES.md`]({choices}).\n",
        spec = link_target(&repro_io::relative_path(
            &report.profile_dir,
            &docs_file(report, "SPEC.md")
        )),
        choices = link_target(&repro_io::relative_path(
            &report.profile_dir,
            &docs_file(report, "CHOICES.md")
        )),
    );
    for item in &report.items {
        for f in &item.manifest.faults {
            let _ = writeln!(
                out,
                "- **{}** — {}\n  *Choice:* {}",
                item.manifest.reproduces.paper,
                f.fault.trim(),
                f.choice.trim()
            );
        }
    }
}

/// The bands measured (`bands::measure`): how often they would fail an unchanged rerun, and
/// what shift they catch.
fn bands_markdown(report: &Report, out: &mut String) {
    let m = super::bands::measure(report);
    if m.cells.is_empty() {
        return;
    }
    let pct = |x: f64| format!("{:.1} %", 100.0 * x);
    let summary = match m.family_false_alarm {
        Some(f) => {
            let rates: Vec<f64> = m.cells.iter().filter_map(|c| c.false_alarm).collect();
            let measured = rates.len();
            let mean = rates.iter().sum::<f64>() / rates.len().max(1) as f64;
            format!(
                "Over all {} splits of the seeds into two halves, a band blessed on one half \
                 (`repro bands --bless`'s rule, α = {:.5} a cell: 0.05 over the {measured} \
                 checked cells with a mean) fails the other half's mean in **{}** of cells on \
                 average ({} nominal) and some cell fails in **{}** of splits (5 % intended).",
                m.splits,
                m.alpha,
                pct(mean),
                pct(m.alpha),
                pct(f)
            )
        }
        None => "Fewer than four seeds: no split of them to measure a false-alarm rate on.".into(),
    };
    let _ = writeln!(
        out,
        "\n## The bands, measured (`repro bands --profile {p}`)\n\n{summary} The shifts are \
         the smallest change of a cell's mean, in its units, that a rerun of as many seeds \
         leaves the committed band with probability 0.8 (normal approximation); a band with no \
         such shift on a side cannot fail there.\n\n\
         | item | row | metric | band | false alarm over the splits | shift caught down / up | |\n\
         |---|---|---|---|---|---|---|",
        p = report.profile
    );
    let f = |metric: Metric, x: Option<f64>| match x {
        Some(x) if metric.is_rate() => format!("{:.2} points", 100.0 * x),
        Some(x) => format!("{x:.1}"),
        None => "none".into(),
    };
    for c in &m.cells {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} / {} | {} |",
            c.item,
            row_label(c.row),
            c.metric.heading(),
            fmt_band(c.metric, c.band),
            c.false_alarm.map(pct).unwrap_or_else(|| "—".into()),
            f(c.metric, c.shift_down),
            f(c.metric, c.shift_up),
            c.blind_side()
                .map(|b| format!("**{b}**"))
                .unwrap_or_default()
        );
    }
}

/// `docs/<name>` of the project whose manifests the report read.
fn docs_file(report: &Report, name: &str) -> std::path::PathBuf {
    let experiments = std::path::absolute(&report.experiments).unwrap_or_default();
    experiments
        .parent()
        .unwrap_or(Path::new("/"))
        .join("docs")
        .join(name)
}

/// Writes `REPORT.md` and `tables/*.csv` under `profile_dir`, atomically, and returns the
/// paths written, relative to it.
pub fn write(
    report: &Report,
    profile_dir: &Path,
    figures: &[Figure],
) -> Result<Vec<String>, super::data::DataError> {
    let mut written = Vec::new();
    let put = |rel: &str, text: &str, written: &mut Vec<String>| {
        let file = profile_dir.join(rel);
        repro_io::write_atomic(&file, text.as_bytes()).map_err(|e| super::data::DataError {
            file: file.clone(),
            message: e.to_string(),
        })?;
        written.push(rel.to_string());
        Ok::<(), super::data::DataError>(())
    };
    for t in &report.tables {
        let item = &report.items[t.item];
        let stem = item.stem();
        let (cells, seeds) = super::csv::table(t).map_err(|e| super::data::DataError {
            file: profile_dir.join(repro_store::layout::TABLES_DIR),
            message: e.to_string(),
        })?;
        put(&format!("tables/{stem}.csv"), &cells, &mut written)?;
        put(&format!("tables/{stem}.seeds.csv"), &seeds, &mut written)?;
    }
    if !report.beside.is_empty() {
        let claims = super::readings::csv(report).map_err(|e| super::data::DataError {
            file: profile_dir.join(repro_store::layout::TABLES_DIR),
            message: e.to_string(),
        })?;
        put("tables/claims-by-reading.csv", &claims, &mut written)?;
    }
    put(
        repro_store::layout::REPORT_FILE,
        &markdown(report, figures),
        &mut written,
    )?;
    Ok(written)
}
