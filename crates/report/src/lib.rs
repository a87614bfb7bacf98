//! `repro report` and `repro check`: the paper's tables side by side with ours, the paper's
//! qualitative claims decided on our runs, its faults, provenance, and the figures.
//!
//! The report never trains or evaluates: it reads what `repro run` left in the store
//! (`data`), computes the cells (`Cell`: the paper's value, ours with a 95 % interval, the
//! profile's band, the paper's band), and writes markdown and CSV (`render`) and PNG/GIF
//! (`figures`). The same store gives the same bytes.

pub mod bands;
mod cells;
mod claims;
mod csv;
pub mod data;
pub mod figures;
mod format;
pub mod peers;
mod provenance;
pub mod readings;
pub mod render;
pub mod stats;
pub mod study;

use std::path::{Path, PathBuf};

use data::ItemData;
use repro_experiment::manifest::ItemKind;

pub use cells::{Cell, Interval, Row, Table, Value, Verdict};
pub use claims::{Answer, ClaimResult, ClaimVerdict, Pair};
pub use data::Error;

/// Everything the report shows for one profile.
#[derive(Clone, Debug)]
pub struct Report {
    pub profile: String,
    /// The folder the profile's results are read from and the report is written to.
    pub profile_dir: PathBuf,
    /// The folder of the manifests.
    pub experiments: PathBuf,
    pub items: Vec<ItemData>,
    pub tables: Vec<Table>,
    pub claims: Vec<ClaimResult>,
    /// The claims decided without the seeds the profile's settings were chosen on, where the
    /// profile names them (`chosen_on_seeds`).
    pub held_out: Option<HeldOut>,
    /// Each claim's stability (issue 49), in `claims`' order: how many of the leave-one-seed-out
    /// subsets of the training seeds keep its verdict, of how many (none under three seeds).
    pub stability: Vec<Option<(usize, usize)>>,
    /// The optional profiles' reports whose stores exist (a required profile's report shows
    /// their tables beside its own; an optional profile's report has none).
    pub beside: Vec<Report>,
    /// The field's learners evaluated beside this profile's items (`peers`), where their
    /// stores exist.
    pub peers: Vec<peers::PeerGroup>,
    /// The tracking-success claims under Table 7's criterion too.
    pub other_criterion: Vec<OtherCriterion>,
}

/// The claims decided on the seeds not used to choose the profile's settings.
#[derive(Clone, Debug)]
pub struct HeldOut {
    /// The seeds left out.
    pub chosen: Vec<u64>,
    /// The claims in `Report::claims`' order, decided on the other seeds.
    pub claims: Vec<ClaimResult>,
}

/// The claims of `item` (the report's item `index`), each decided pair by pair on its rows.
fn claims_of(index: usize, item: &ItemData, profile: &str) -> Vec<ClaimResult> {
    item.manifest
        .claims
        .iter()
        .map(|c| claim_of(index, item, profile, c))
        .collect()
}

/// Claim `c` of `item` decided on its rows under `profile`.
fn claim_of(
    index: usize,
    item: &ItemData,
    profile: &str,
    c: &repro_experiment::manifest::Claim,
) -> ClaimResult {
    // On another scale by design, the paper's values give no difference to compare.
    let comparable = cells::incomparable(&item.manifest, profile, c.metric).is_none();
    let paper = |row| {
        if !comparable {
            return None;
        }
        let mut checks = item.manifest.checks.iter();
        checks
            .find(|k| k.row == row && k.metric == c.metric)
            .map(|k| k.paper)
    };
    ClaimResult::decide(
        index,
        &item.manifest.reproduces.paper,
        c.says.clone(),
        c.metric,
        c.descending
            .iter()
            .map(|&row| (row, cells::value(item, row, c.metric), paper(row)))
            .collect(),
    )
}

/// A tracking-success claim decided again with Table 7's criterion (reached safely: within
/// 20 m for 10 steps at some point, no collision), the paper's only definition of tracking,
/// where its item checks that reading (issue 49: Table 6 never defines its success).
#[derive(Clone, Debug)]
pub struct OtherCriterion {
    /// The claim's index in `Report::claims`.
    pub claim: usize,
    pub decided: ClaimResult,
    /// Leave-one-seed-out: the subsets that keep its verdict, of how many.
    pub stability: Option<(usize, usize)>,
}

/// Every tracking-success claim of `claims` decided again on reached safely.
fn other_criterion(
    items: &[ItemData],
    claims: &[ClaimResult],
    profile: &str,
    seeds: &[u64],
) -> Vec<OtherCriterion> {
    use repro_experiment::manifest::Metric;
    let mut out = Vec::new();
    for (k, c) in claims.iter().enumerate() {
        let item = &items[c.item];
        let checks = |m: Metric| item.manifest.checks.iter().any(|x| x.metric == m);
        if c.metric != Metric::TrackingSuccess || !checks(Metric::ReachedSafely) {
            continue;
        }
        let Some(written) = item
            .manifest
            .claims
            .iter()
            .find(|w| w.says == c.says && w.metric == c.metric)
        else {
            continue;
        };
        let other = repro_experiment::manifest::Claim {
            metric: Metric::ReachedSafely,
            ..written.clone()
        };
        let decided = claim_of(c.item, item, profile, &other);
        let stability = (seeds.len() >= 3).then(|| {
            let kept = seeds
                .iter()
                .filter(|&&s| {
                    claim_of(c.item, &item.without_seeds(&[s]), profile, &other).verdict()
                        == decided.verdict()
                })
                .count();
            (kept, seeds.len())
        });
        out.push(OtherCriterion {
            claim: k,
            decided,
            stability,
        });
    }
    out
}

/// The manifests under `experiments`, in name order.
pub fn manifests(experiments: &Path) -> Result<Vec<PathBuf>, Error> {
    let read = std::fs::read_dir(experiments).map_err(|e| data::DataError {
        file: experiments.to_path_buf(),
        message: format!(
            "{e}: the folder of the manifests, {} here; run from the repository's root or pass \
             --experiments DIR",
            std::path::absolute(experiments)
                .unwrap_or_else(|_| experiments.to_path_buf())
                .display()
        ),
    })?;
    let mut paths: Vec<PathBuf> = read
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    paths.sort();
    Ok(paths)
}

/// The report reads only what the lock vouches for: a store that does not match its lock, or
/// runs without a lock, are refused (an empty store is fine: everything shows as missing).
fn check_store(profile_dir: &Path) -> Result<(), Error> {
    let lock = profile_dir.join(repro_store::layout::LOCK_FILE);
    let refuse = |message: String| {
        Err(Error::Data(data::DataError {
            file: lock.clone(),
            message,
        }))
    };
    if !lock.is_file() {
        let runs = profile_dir.join(repro_store::layout::RUNS_DIR);
        let any = std::fs::read_dir(&runs).is_ok_and(|mut l| l.next().is_some());
        if any {
            return refuse(format!(
                "{} holds runs but there is no lock; `repro run` locks them",
                runs.display()
            ));
        }
        return Ok(());
    }
    // A lock that lists nothing yet is a `repro run` stopped before its first run was locked:
    // say how to finish it (it said the lock's path twice, and no way on; issue 48).
    let unlisted = repro_store::lock::read_lock(&lock)
        .is_ok_and(|l| l.manifests.is_empty() || l.runs.is_empty());
    if unlisted {
        return refuse(
            "the lock lists no finished run yet (a `repro run` stopped before it locked one?): \
             run the same `repro run` again to finish, then report"
                .into(),
        );
    }
    let problems =
        repro_store::verify::verify_profile(profile_dir).map_err(|e| data::DataError {
            file: lock.clone(),
            message: e.to_string(),
        })?;
    match problems.first() {
        None => Ok(()),
        Some(first) => refuse(format!(
            "the store does not match its lock ({}, `repro verify` lists them), first {first}",
            repro_io::count_of(problems.len(), "problem")
        )),
    }
}

/// Tables before figures, each in the paper's numbering.
fn paper_order(item: &ItemData) -> (ItemKind, u32) {
    item.manifest.reproduces.item()
}

impl Report {
    /// Reads every manifest under `experiments` that defines `profile` and what
    /// `results/<profile>` holds for it; for a required profile, also the report of each
    /// optional profile whose store exists under `results`.
    pub fn build(experiments: &Path, results: &Path, profile: &str) -> Result<Self, Error> {
        let profile_dir = results.join(profile);
        check_store(&profile_dir)?;
        let items = items_of(experiments, &profile_dir, profile)?;
        let mut beside = Vec::new();
        let profiles = repro_experiment::profiles::Profiles::load(experiments)?;
        let optional: Vec<&str> = profiles.optional().collect();
        if !optional.contains(&profile) {
            for other in optional {
                if repro_store::layout::lock_path(results, other).is_file() {
                    beside.push(Self::build(experiments, results, other)?);
                }
            }
        }
        let mut tables = Vec::new();
        let mut claims = Vec::new();
        for (i, item) in items.iter().enumerate() {
            if item.manifest.reproduces.item().0 == ItemKind::Table {
                tables.push(cells::table(i, item, profile));
            }
            claims.extend(claims_of(i, item, profile));
        }
        // The claims again without the seeds the profile's settings were chosen on.
        let chosen_on = items
            .iter()
            .find_map(|i| i.manifest.profiles.get(profile)?.chosen_on_seeds.clone());
        let held_out = chosen_on.map(|chosen| {
            let claims = items
                .iter()
                .enumerate()
                .flat_map(|(i, item)| claims_of(i, &item.without_seeds(&chosen), profile))
                .collect();
            HeldOut { chosen, claims }
        });
        let seeds = repro_experiment::runs::seeds(
            items.iter().flat_map(|i| i.runs.iter().map(|r| &r.spec)),
        );
        let stability = stability(&items, &claims, profile, &seeds);
        let other_criterion = other_criterion(&items, &claims, profile, &seeds);
        Ok(Self {
            profile: profile.to_string(),
            profile_dir,
            experiments: experiments.to_path_buf(),
            items,
            tables,
            claims,
            held_out,
            stability,
            beside,
            peers: peers::load(experiments, results, profile)?,
            other_criterion,
        })
    }

    /// The checked cells against the profile's bands: those outside, those without a result
    /// (counted apart: a missing result is never "outside"), and how many were checked.
    pub fn gate(&self) -> Gate {
        let mut gate = Gate::default();
        for t in &self.tables {
            let item = &self.items[t.item];
            let mut missing_here = 0;
            for row in &t.rows {
                for c in &row.cells {
                    let Some([lo, hi]) = c.band else { continue };
                    let what = format!(
                        "{} ({}): {} {}",
                        item.manifest.reproduces.paper,
                        item.manifest_path.display(),
                        row.row,
                        c.metric.name()
                    );
                    match (c.verdict(), &c.ours) {
                        (Verdict::Outside, Some(v)) => gate.outside.push(format!(
                            "{what} = {} is outside the {} band [{lo}, {hi}]",
                            v.estimate.mean, self.profile
                        )),
                        (Verdict::Missing, _) => missing_here += 1,
                        (Verdict::NotConverged, _) => gate.not_converged.push(format!(
                            "{what}: not converged within the budget, so not held against \
                             the {} band [{lo}, {hi}]",
                            self.profile
                        )),
                        _ => gate.within += 1,
                    }
                }
            }
            if missing_here > 0 {
                gate.missing.push(format!(
                    "{} ({}): {missing_here} checked cells have no result; runs missing: {}",
                    item.manifest.reproduces.paper,
                    item.manifest_path.display(),
                    if item.missing.is_empty() {
                        "none (a derived result is missing)".to_string()
                    } else {
                        item.missing.join(", ")
                    }
                ));
                gate.missing_cells += missing_here;
            }
        }
        gate
    }
}

/// What `repro check` decides: it passes only when at least one cell was checked, none is
/// outside its band and none lacks its result.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Gate {
    /// Cells within their band.
    pub within: usize,
    /// One line per cell outside its band, naming the table, the cell, the value and the band.
    pub outside: Vec<String>,
    /// One line per table with checked cells that have no result, naming the missing runs.
    pub missing: Vec<String>,
    /// How many checked cells have no result.
    pub missing_cells: usize,
    /// One line per checked convergence step that some seed did not reach within its budget:
    /// neither within nor outside (it has no number), listed and never passed as within.
    pub not_converged: Vec<String>,
}

impl Gate {
    pub fn passed(&self) -> bool {
        self.within > 0 && self.outside.is_empty() && self.missing.is_empty()
    }
}

/// Draws the figures and writes REPORT.md and the tables' CSVs under `results/<profile>/`;
/// returns the files written, relative to that folder. Everything is made in a staging folder
/// first and moved into place only when all of it was made, so a failed report leaves the
/// previous one whole.
pub fn write(report: &Report, results: &Path) -> Result<Vec<String>, Error> {
    let profile_dir = results.join(&report.profile);
    let staging = profile_dir.join(".report-staging");
    let staged_error = |e: std::io::Error| data::DataError {
        file: staging.clone(),
        message: e.to_string(),
    };
    if staging.exists() {
        std::fs::remove_dir_all(&staging).map_err(staged_error)?;
    }
    let written = stage(report, &profile_dir, &staging);
    let written = match written {
        Ok(w) => w,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&staging);
            return Err(e);
        }
    };
    for rel in &written {
        let to = profile_dir.join(rel);
        if let Some(dir) = to.parent() {
            std::fs::create_dir_all(dir).map_err(staged_error)?;
        }
        std::fs::rename(staging.join(rel), &to).map_err(staged_error)?;
    }
    std::fs::remove_dir_all(&staging).map_err(staged_error)?;
    Ok(written)
}

/// A figure of the report: its file under the profile's folder, its caption, and what the
/// report says under it beyond the caption (a trajectory's outcome: found, tracked, crashed).
pub struct Figure {
    pub file: String,
    pub caption: String,
    pub note: Option<String>,
}

/// Makes the report of `profile_dir`'s store under `staging`.
fn stage(report: &Report, profile_dir: &Path, staging: &Path) -> Result<Vec<String>, Error> {
    let figures_dir = staging.join(repro_store::layout::FIGURES_DIR);
    let mut figures: Vec<Figure> = Vec::new();
    let mut animated = false;
    let figure_file = |name: &str| format!("{}/{name}", repro_store::layout::FIGURES_DIR);
    for item in &report.items {
        let reproduces = &item.manifest.reproduces;
        if reproduces.item().0 != ItemKind::Figure {
            continue;
        }
        if item.manifest.scenarios.is_empty() {
            let name = format!("{}.png", reproduces.stem());
            if figures::training_curves(item, &figures_dir.join(&name))? {
                let task = item.manifest.needs.first().map_or("", |n| n.task.name());
                figures.push(Figure {
                    file: figure_file(&name),
                    caption: format::curves_caption(&reproduces.paper, task),
                    note: None,
                });
            }
            continue;
        }
        for (file, outcome) in figures::trajectories(item, profile_dir, &figures_dir)? {
            let name = file.file_name().unwrap_or_default().to_string_lossy();
            let scenario = file.file_stem().unwrap_or_default().to_string_lossy();
            figures.push(Figure {
                file: figure_file(&name),
                caption: format::trajectory_caption(&reproduces.paper, &scenario),
                note: Some(outcome),
            });
        }
        if !animated {
            let name = "whole-period.gif";
            if figures::animation(item, profile_dir, &figures_dir.join(name))?.is_some() {
                figures.push(Figure {
                    file: figure_file(name),
                    caption: format::ANIMATION_CAPTION.to_string(),
                    note: None,
                });
                animated = true;
            }
        }
    }
    // Each table's seeds, drawn under the table (render links them on the same condition).
    let mut per_seed = Vec::new();
    for t in report.tables.iter().filter(|t| figures::has_seeds(t)) {
        let item = &report.items[t.item];
        let name = figures::per_seed_file(&item.stem());
        figures::per_seed(t, &item.manifest.reproduces.paper, &staging.join(&name))?;
        per_seed.push(name);
    }
    let mut written = render::write(report, staging, &figures)?;
    written.extend(per_seed);
    written.extend(figures.into_iter().map(|f| f.file));
    Ok(written)
}

/// The items of the manifests in `experiments` that run under `profile`, read from its store,
/// in the paper's order, one manifest an item.
fn items_of(experiments: &Path, profile_dir: &Path, profile: &str) -> Result<Vec<ItemData>, Error> {
    let lock_file = profile_dir.join(repro_store::layout::LOCK_FILE);
    let lock = repro_store::lock::read_lock(&lock_file).map_err(|e| data::DataError {
        file: lock_file.clone(),
        message: e.to_string(),
    })?;
    let mut items = manifests(experiments)?
        .iter()
        .map(|p| ItemData::load(p, profile_dir, profile, &lock))
        .collect::<Result<Vec<_>, _>>()?;
    items.retain(|i| i.manifest.defines(profile));
    items.sort_by_key(paper_order);
    // One manifest a paper item: a copy beside the original would be reported twice.
    if let Some(w) = items
        .windows(2)
        .find(|w| w[0].manifest.reproduces.paper == w[1].manifest.reproduces.paper)
    {
        return Err(Error::Data(data::DataError {
            file: w[1].manifest_path.clone(),
            message: format!(
                "reproduces {} as {} does: one manifest an item under {} (move a copy out \
                 of the folder, or pass --experiments)",
                w[0].manifest.reproduces.paper,
                w[0].manifest_path.display(),
                experiments.display()
            ),
        }));
    }
    Ok(items)
}

/// Each claim decided again with one training seed left out, each seed in turn: how many of
/// the subsets keep its verdict (none with fewer than three seeds).
fn stability(
    items: &[ItemData],
    claims: &[ClaimResult],
    profile: &str,
    seeds: &[u64],
) -> Vec<Option<(usize, usize)>> {
    let subsets: Vec<Vec<ClaimResult>> = if seeds.len() >= 3 {
        seeds
            .iter()
            .map(|&s| {
                items
                    .iter()
                    .enumerate()
                    .flat_map(|(i, item)| claims_of(i, &item.without_seeds(&[s]), profile))
                    .collect()
            })
            .collect()
    } else {
        Vec::new()
    };
    (0..claims.len())
        .map(|k| {
            (!subsets.is_empty()).then(|| {
                let kept = subsets
                    .iter()
                    .filter(|sub| sub[k].verdict() == claims[k].verdict())
                    .count();
                (kept, subsets.len())
            })
        })
        .collect()
}
