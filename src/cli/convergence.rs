//! `repro convergence`: why a run is or is not converged by SPEC §5's rule (the report's
//! Tables 3 and 5 say only which), from the rule's own code (`stats::Convergence`).

use std::error::Error;
use std::path::PathBuf;

use super::*;

#[derive(clap::Args)]
pub struct Args {
    /// Run folders (RESULTS/PROFILE/runs/NAME, or a run `repro train --out` made), each with
    /// its spec.yaml and episodes.csv.
    #[arg(required = true)]
    pub runs: Vec<PathBuf>,
}

/// Prints a header and one tab-separated line per run (its folder as given): the convergence reward (the smoothed
/// reward's mean over the last 10 % of the budget), the band's half-width (5 % of the curve's
/// range) and the range, the mean over the 10 % before the last, the convergence step and the
/// budget, the share of the second half's points outside the band, and the verdict with its
/// reason.
pub fn run(args: Args) -> Result<(), Box<dyn Error>> {
    let mut text = String::from(
        "run_dir\treward\thalf_width\tlowest\thighest\tbefore_mean\tstep\tbudget\tlate_outside\tverdict\n",
    );
    for dir in &args.runs {
        // A folder that is not a finished run's is bad input, named by its file.
        let (budget, c) =
            repro_report::data::run_convergence(dir).map_err(|e| usage(e.to_string()))?;
        // The folder as given: two profiles' runs may share a name.
        let name = dir.display();
        let Some(c) = c else {
            text += &format!(
                "{name}\t\t\t\t\t\t\t{budget}\t\tno episode ended in the last 10 % of the budget\n"
            );
            continue;
        };
        let verdict = match (c.entered_late, c.rising()) {
            (false, false) => "converged".to_string(),
            (true, false) => "not converged: in its band only in the last 10 %".to_string(),
            (false, true) => "not converged: still rising".to_string(),
            (true, true) => {
                "not converged: in its band only in the last 10 %, and still rising".to_string()
            }
        };
        let before = c.before_mean.map(|m| format!("{m:.2}")).unwrap_or_default();
        text += &format!(
            "{name}\t{:.2}\t{:.2}\t{:.2}\t{:.2}\t{before}\t{}\t{budget}\t{:.3}\t{verdict}\n",
            c.reward, c.half_width, c.range.0, c.range.1, c.step, c.late_outside
        );
    }
    print_piped(&text)?;
    Ok(())
}
