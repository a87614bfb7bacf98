//! The report of a profile, its gate, and the study's curves.

use std::error::Error;
use std::path::PathBuf;

use repro_sim::env::Task;

use super::*;

/// Where a report reads from.
#[derive(clap::Args)]
pub struct StoreArgs {
    /// The results folder: profile P lives in RESULTS/P/ [default: results/ here, or of the
    /// repository above]
    #[arg(long)]
    results: Option<PathBuf>,
    /// The profile: paper, reference or smoke (every item), or an optional one on the items it
    /// names (experiments/profiles/profiles.yaml declares them all).
    #[arg(long, default_value = "reference")]
    profile: String,
    /// The folder of the manifests [default: experiments/ here, or of the repository above]
    #[arg(long)]
    experiments: Option<PathBuf>,
}

impl StoreArgs {
    /// The report of the profile, and the results folder it read.
    fn report(&self) -> Result<(repro_report::Report, PathBuf), Box<dyn Error>> {
        let experiments = repo_folder(self.experiments.clone(), "experiments")?;
        check_profile(&self.profile, &experiments)?;
        let results = repo_folder(self.results.clone(), "results")?;
        let p = &self.profile;
        if !repro_store::layout::lock_path(&results, p).is_file() {
            // Nothing made for this profile: no report or check of nothing (issue 35).
            let held: Vec<String> = std::fs::read_dir(&results)
                .map(|l| {
                    let mut names: Vec<String> = l
                        .filter_map(|e| e.ok())
                        .filter(|e| e.path().join(repro_store::layout::LOCK_FILE).is_file())
                        .map(|e| e.file_name().to_string_lossy().into_owned())
                        .collect();
                    names.sort();
                    names
                })
                .unwrap_or_default();
            let holds = if held.is_empty() {
                "it holds no profile".to_string()
            } else {
                format!("it holds {} (--profile)", held.join(", "))
            };
            return Err(format!(
                "{}: no runs of profile {p} ({holds}); `repro run experiments/*.yaml --profile {p} \
                 --results {}` makes them",
                results.join(p).display(),
                results.display()
            )
            .into());
        }
        let report = repro_report::Report::build(&experiments, &results, p)?;
        Ok((report, results))
    }
}

/// `repro check`: every failing cell on stdout (those outside their band, then the tables whose
/// results are missing), and an error unless cells were checked and all are within.
pub(super) fn gate(report: &repro_report::Report) -> Result<(), Box<dyn std::error::Error>> {
    let gate = report.gate();
    let lines: String = gate
        .outside
        .iter()
        .chain(&gate.missing)
        .chain(&gate.not_converged)
        .map(|l| format!("{l}\n"))
        .collect();
    print_piped(&lines)?;
    let p = &report.profile;
    if gate.passed() {
        let unconverged = match gate.not_converged.len() {
            0 => String::new(),
            n => format!("; {n} not converged, so not held against a band"),
        };
        say!(
            "every checked cell of profile {p} is within its band ({} cells{unconverged})",
            gate.within
        );
        return Ok(());
    }
    if gate.within + gate.outside.len() + gate.missing_cells + gate.not_converged.len() == 0 {
        return Err(format!("profile {p}: no manifest has a band for it, nothing to check").into());
    }
    Err(format!(
        "profile {p}: {} checked cells outside their bands, {} without a result (missing), {} within",
        gate.outside.len(),
        gate.missing_cells,
        gate.within
    )
    .into())
}

#[derive(clap::Args)]
pub struct ReportArgs {
    #[command(flatten)]
    pub store: StoreArgs,
    /// Also gate as `repro check` does: exit status 1 when a checked cell leaves its band.
    #[arg(long)]
    pub check: bool,
}

/// `repro report`.
pub fn report(args: ReportArgs) -> Result<(), Box<dyn Error>> {
    let ReportArgs { store, check } = args;
    let (report, results) = store.report()?;
    let written = repro_report::write(&report, &results)?;
    say!(
        "wrote {} files under {}",
        written.len(),
        results.join(&store.profile).display()
    );
    if check {
        gate(&report)?;
    }
    Ok(())
}

#[derive(clap::Args)]
pub struct CheckArgs {
    #[command(flatten)]
    pub store: StoreArgs,
}

/// `repro check`.
pub fn check(args: CheckArgs) -> Result<(), Box<dyn Error>> {
    gate(&args.store.report()?.0)
}

#[derive(clap::Args)]
pub struct BandsArgs {
    #[command(flatten)]
    pub store: StoreArgs,
    /// Bless the profile's bands afresh from its store instead, and write them to
    /// experiments/profiles/bands/PROFILE.yaml (the rule of docs/CHOICES.md); say why in the
    /// commit that does.
    #[arg(long)]
    pub bless: bool,
    /// With --bless: only these metrics' bands (comma-separated), the rest kept.
    #[arg(long, value_delimiter = ',', value_parser = parse_metric, requires = "bless")]
    pub metric: Vec<repro_experiment::manifest::Metric>,
}

fn parse_metric(s: &str) -> Result<repro_experiment::manifest::Metric, String> {
    use repro_experiment::manifest::Metric;
    super::parse_named(&Metric::ALL, Metric::name, "metric", s)
}

/// `repro bands --bless`: the bands blessed afresh, checked as the profiles read them, then
/// written atomically over the profile's bands file.
fn bless(
    report: &repro_report::Report,
    metrics: &[repro_experiment::manifest::Metric],
) -> Result<(), Box<dyn Error>> {
    let profiles = repro_experiment::profiles::Profiles::load(&report.experiments)?;
    let file = profiles.bands_file(&report.profile);
    let existing = match file.is_file() {
        true => repro_io::read_regular_text(&file, repro_io::MAX_YAML_BYTES as u64)
            .map_err(|e| usage(format!("{}: {e}", file.display())))?,
        false => String::new(),
    };
    let none = repro_experiment::profiles::ProfileBands::new();
    let bands = profiles.bands.get(&report.profile).unwrap_or(&none);
    let b = repro_report::bands::bless(report, &existing, bands, metrics);
    // What the profiles and every manifest will read: refused before anything is written.
    let mut check = profiles.clone();
    check.add_bands(report.profile.clone(), &b.text, &file)?;
    repro_io::write_atomic(&file, b.text.as_bytes())?;
    say!(
        "{}: {} bands blessed\n{} cells, {} by prediction interval at a = {:.5} each",
        file.display(),
        b.blessed,
        b.cells,
        b.by_prediction,
        b.alpha
    );
    Ok(())
}

/// `repro bands`: each checked cell's band measured on the store's per-seed values (the
/// report's section "The bands, measured"), a tab-separated line a cell; with `--bless`, the
/// bands blessed afresh.
pub fn bands(args: BandsArgs) -> Result<(), Box<dyn Error>> {
    let report = args.store.report()?.0;
    if args.bless {
        return bless(&report, &args.metric);
    }
    let m = repro_report::bands::measure(&report);
    let mut text = format!(
        "# {} splits; alpha per cell {:.6}; share of splits with a cell out: {}\n\
         item\trow\tmetric\tlow\thigh\tseeds\tfalse_alarm\tshift_down\tshift_up\tnote\n",
        m.splits,
        m.alpha,
        m.family_false_alarm
            .map_or("-".to_string(), |f| format!("{f:.4}"))
    );
    let opt = |x: Option<f64>| x.map_or(String::new(), |x| format!("{x}"));
    for c in &m.cells {
        text += &format!(
            "{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\n",
            c.item,
            c.row.name(),
            c.metric.name(),
            c.band[0],
            c.band[1],
            c.seeds,
            opt(c.false_alarm),
            opt(c.shift_down),
            opt(c.shift_up),
            c.blind_side().unwrap_or_default()
        );
    }
    print_piped(&text)?;
    Ok(())
}

#[derive(clap::Args)]
pub struct PlotStudyArgs {
    /// The study's CSV (results/study/study.csv, or work/study/study.csv while it runs).
    pub csv: PathBuf,
    /// The task whose variants to draw: search, tracking or single_stage.
    #[arg(long, value_parser = parse_task)]
    pub task: Task,
    /// The PNG to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Only the variants whose names start with one of these prefixes (comma-separated).
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// The variants whose names start with one of these prefixes in colour, the rest in grey
    /// (comma-separated).
    #[arg(long, value_delimiter = ',')]
    pub highlight: Vec<String>,
}

/// `repro plot-study`.
pub fn plot_study(args: PlotStudyArgs) -> Result<(), Box<dyn Error>> {
    let PlotStudyArgs {
        csv,
        task,
        out,
        only,
        highlight,
    } = args;
    super::guard_output("--out", &out, super::Output::Png)?;
    // The study's CSV is the command's input: what is wrong with it is bad input.
    let n = repro_report::study::study_curves(&csv, task.name(), &only, &highlight, &out).map_err(
        |e| -> Box<dyn Error> {
            if e.file == csv {
                usage(e.to_string())
            } else {
                Box::new(e)
            }
        },
    )?;
    say!(
        "drew {n} variants of {} into {}",
        task.name(),
        out.display()
    );
    Ok(())
}
