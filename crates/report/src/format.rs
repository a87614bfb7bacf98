//! How the report writes a number, a cell, a band, a claim's verdict, a row's name and a
//! figure's caption: the pure text of REPORT.md, apart from its layout (`render`).

use std::fmt::Write as _;

use super::{Answer, ClaimResult, ClaimVerdict, Pair, Value};
use crate::stats::seeds::{TestKind, MAX_SEEDS};
use repro_experiment::manifest::{Kind, Metric, Row};

/// A path as a markdown link's target: every byte but letters, digits and `/._~-`
/// percent-encoded, so that a folder's name (`md)[x](javascript:…)`) can never close the link or
/// start another (issue 38).
pub(super) fn link_target(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    for b in path.bytes() {
        if b.is_ascii_alphanumeric() || b"/._~-".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// How a metric's number is written.
pub(super) fn fmt_metric(metric: Metric, x: f64) -> String {
    match metric.facets().kind {
        Kind::Rate => format!("{:.2} %", 100.0 * x),
        Kind::TrainingStep => fmt_steps(x),
        Kind::Value if metric == Metric::ConvergenceReward => format!("{x:.1}"),
        Kind::Value | Kind::StepsTo => format!("{x:.2}"),
    }
}

/// Env steps as the paper writes them (~2.8 M).
pub(super) fn fmt_steps(x: f64) -> String {
    if x.abs() >= 1e6 {
        format!("{:.2} M", x / 1e6)
    } else if x.abs() >= 1e3 {
        format!("{:.1} k", x / 1e3)
    } else {
        format!("{x:.0}")
    }
}

pub(super) fn fmt_value(metric: Metric, v: &Value) -> String {
    let e = &v.estimate;
    let steps = metric.is_steps_to();
    if let Some((seeds, budget)) = v.not_converged {
        let of = seeds + v.per_seed.len();
        let mut s = format!(
            "**not converged** within {} steps ({seeds} of {of} seeds)",
            fmt_steps(budget as f64)
        );
        if !v.per_seed.is_empty() {
            let _ = write!(
                s,
                "; the others at {}",
                v.per_seed
                    .iter()
                    .map(|(_, x)| fmt_steps(*x))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        return s;
    }
    if e.mean.is_nan() {
        let (count, of) = v.counts.unwrap_or_default();
        return format!("**never** (in {count} / {of} episodes)");
    }
    let mut s = format!("**{}**", fmt_metric(metric, e.mean));
    if v.interval.shown() {
        let _ = write!(
            s,
            " [{}, {}]",
            fmt_metric(metric, e.low),
            fmt_metric(metric, e.high)
        );
    }
    match v.counts {
        Some((count, of)) if steps => {
            let _ = write!(s, " (in {count} / {of} episodes)");
        }
        Some((count, of)) => {
            let _ = write!(s, " ({count} / {of})");
        }
        None => {}
    }
    s
}

pub(super) fn fmt_wall(seconds: f64) -> String {
    if seconds < 60.0 {
        format!("{seconds:.1} s")
    } else if seconds < 3600.0 {
        format!("{:.1} min", seconds / 60.0)
    } else {
        format!("{:.2} h", seconds / 3600.0)
    }
}

/// The caption of a training-curves figure (Figures 7, 8) of `task`'s stage.
pub(super) fn curves_caption(paper: &str, task: &str) -> String {
    format!(
        "{paper}, {task} stage: (a) episode reward and (b) target Q of DDPG, TD3 and DDPG-3C \
         against env steps, EMA-smoothed (s = 0.95), mean over seeds with the min–max band."
    )
}

/// The caption of a trajectory figure (Figures 9, 10) from the fixed start `scenario`.
pub(super) fn trajectory_caption(paper: &str, scenario: &str) -> String {
    format!(
        "{paper} ({scenario}): the two-stage DDPG-3C controller from the fixed start, at three \
         instants (each panel's title says which: searching, after detection and tracking, or \
         evenly spread when the target is never sensed)."
    )
}

/// The caption of the whole-period animation.
pub(super) const ANIMATION_CAPTION: &str =
    "One whole-period episode of the two-stage controller, every 10th step (the paper shows videos).";

/// A claim's rows with our means, in the claimed order: "DDPG 12.51 % > TD3 3.46 %".
pub(super) fn claim_order(c: &ClaimResult) -> String {
    let order: Vec<String> = c
        .order
        .iter()
        .map(|(row, v, _)| {
            // A mean over no episode is "never", not NaN (issue 48).
            let x = v
                .as_ref()
                .map_or("—".to_string(), |v| match v.estimate.mean.is_nan() {
                    true => "never".to_string(),
                    false => fmt_metric(c.metric, v.estimate.mean),
                });
            format!("{} {x}", row_label(*row))
        })
        .collect();
    order.join(" > ")
}

pub(super) fn fmt_band(metric: Metric, [lo, hi]: [f64; 2]) -> String {
    format!("[{}, {}]", fmt_metric(metric, lo), fmt_metric(metric, hi))
}

pub(super) fn claim_word(v: ClaimVerdict) -> &'static str {
    match v {
        ClaimVerdict::Reproduced => "**reproduced** (every pair in the claimed order, significant)",
        ClaimVerdict::Contradicted => "**contradicted** (a pair significantly reversed)",
        ClaimVerdict::Undecided => "**undecided** (the seeds cannot tell)",
        ClaimVerdict::NotMeasured => "not measured (runs missing)",
        ClaimVerdict::NotConverged => "not measured (a row did not converge within its budget)",
        ClaimVerdict::Undefined => {
            "not measured (undefined: a row's metric never happened in any episode)"
        }
    }
}

/// A pair's test, as the report states it: "DDPG > TD3: undecided (Welch's t on seed means,
/// t = 1.10, df 2.0, p = 0.39, Holm p = 0.77; P(DDPG > TD3) = 0.67 [0.22, 1.00]; seeds per arm
/// to decide: 14 for ours, 230 for the paper's)".
pub(super) fn pair_text(p: &Pair, metric: Metric) -> String {
    let (hi, lo) = (p.higher.label(), p.lower.label());
    let mut s = format!("{hi} > {lo}: {}", p.answer.word());
    match (p.test, p.p_holm) {
        (Some(t), Some(holm)) => {
            let permutation = p
                .permutation_p
                .map(|q| format!(", permutation {}", fmt_p(q)))
                .unwrap_or_default();
            let _ = write!(
                s,
                " ({}, t = {:.2}, df {:.1}, {}{permutation}, Holm {}",
                t.kind.name(),
                t.t,
                t.df,
                fmt_p(t.p),
                fmt_p(holm)
            );
        }
        // One seed a row: nothing to test, and a probability of improvement over one run
        // each is 0 or 1, an interval of nothing (issue 49).
        _ => {
            s.push_str(" (not testable: fewer than two seeds a row)");
            return s;
        }
    }
    if let Some(d) = &p.difference {
        let (scale, unit) = if metric.is_rate() {
            (100.0, " points")
        } else {
            (1.0, "")
        };
        let _ = write!(
            s,
            "; difference {:+.2} [{:+.2}, {:+.2}]{unit}",
            scale * d.mean,
            scale * d.low,
            scale * d.high
        );
        if let Some(pd) = p.paper_difference {
            let inside = (d.low..=d.high).contains(&pd);
            let _ = write!(
                s,
                ", the paper's {:+.2} {}",
                scale * pd,
                if inside { "inside it" } else { "outside it" }
            );
        }
    }
    let e = &p.improvement;
    let _ = write!(
        s,
        "; P({hi} > {lo}) = {:.2} [{:.2}, {:.2}]",
        e.mean, e.low, e.high
    );
    if p.answer == Answer::Undecided {
        s += &seeds_to_decide(p);
    }
    s.push(')');
    s
}

/// An undecided pair's seeds to decide at power 0.8: for our difference (and over its
/// interval), and for the paper's.
fn seeds_to_decide(p: &Pair) -> String {
    let mut out = String::new();
    let seeds = |n: Option<u64>| match n {
        // No difference, or no spread, to size it from (issue 48: "none" read as zero).
        None => "no number (nothing to size it from)".to_string(),
        Some(n) if n > MAX_SEEDS => format!("more than {MAX_SEEDS}"),
        Some(n) => n.to_string(),
    };
    let _ = write!(
        out,
        "; seeds {} to decide at power 0.8: {} for our difference",
        if p.test.is_some_and(|t| t.kind == TestKind::Paired) {
            "(pairs)"
        } else {
            "per arm"
        },
        seeds(p.seeds_observed)
    );
    if let Some((far, near)) = p.seeds_range {
        let near = match near {
            Some(n) => seeds(Some(n)),
            None => "no finite number, since it reaches no difference".to_string(),
        };
        let _ = write!(
            out,
            " (over its 95 % interval, {} to {near})",
            seeds(Some(far))
        );
    }
    if p.seeds_paper.is_some() {
        let _ = write!(out, ", {} for the paper's", seeds(p.seeds_paper));
    }
    out
}

/// A p-value as stated: "p = 0.012" to three decimals, or "p < 0.001".
pub(super) fn fmt_p(p: f64) -> String {
    if p < 0.001 {
        "p < 0.001".to_string()
    } else {
        format!("p = {p:.3}")
    }
}

pub(super) fn row_label(row: Row) -> String {
    if row.is_scripted() {
        format!("*{}* (scripted)", row.label())
    } else {
        row.label().to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::seeds::TTest;
    use crate::stats::Estimate;
    use crate::Interval;

    fn value(mean: f64, interval: Interval, counts: Option<(u64, u64)>) -> Value {
        Value {
            estimate: Estimate {
                mean,
                low: mean - 0.01,
                high: mean + 0.01,
            },
            interval,
            counts,
            per_seed: vec![(Some(0), mean)],
            not_converged: None,
        }
    }

    #[test]
    fn a_link_target_never_closes_the_link() {
        assert_eq!(
            link_target("../../experiments/table6.yaml"),
            "../../experiments/table6.yaml"
        );
        assert_eq!(
            link_target("md)[x](javascript:alert(1))/e"),
            "md%29%5Bx%5D%28javascript%3Aalert%281%29%29/e"
        );
        assert_eq!(link_target("a b/é"), "a%20b/%C3%A9");
    }

    #[test]
    fn numbers_are_written_as_the_paper_writes_them() {
        assert_eq!(fmt_metric(Metric::CollisionRate, 0.0951), "9.51 %");
        assert_eq!(fmt_metric(Metric::ConvergenceStep, 2_800_000.0), "2.80 M");
        assert_eq!(fmt_metric(Metric::ConvergenceReward, 1234.56), "1234.6");
        assert_eq!(fmt_metric(Metric::StepsToTrack, 61.234), "61.23");
        assert_eq!(
            (fmt_steps(400_000.0), fmt_steps(999.0)),
            ("400.0 k".into(), "999".into())
        );
        assert_eq!(fmt_band(Metric::Coverage, [0.8, 0.9]), "[80.00 %, 90.00 %]");
        assert_eq!(
            (fmt_wall(5.0), fmt_wall(90.0), fmt_wall(7200.0)),
            ("5.0 s".into(), "1.5 min".into(), "2.00 h".into())
        );
    }

    #[test]
    fn a_cell_says_its_interval_counts_and_what_never_happened_or_converged() {
        let rate = value(0.5, Interval::Wilson, Some((50, 100)));
        assert_eq!(
            fmt_value(Metric::TrackingSuccess, &rate),
            "**50.00 %** [49.00 %, 51.00 %] (50 / 100)"
        );
        let steps = value(61.0, Interval::Seeds(3), Some((90, 100)));
        assert_eq!(
            fmt_value(Metric::StepsToTrack, &steps),
            "**61.00** [60.99, 61.01] (in 90 / 100 episodes)"
        );
        // One seed: no interval to show.
        let one_seed = value(3.0, Interval::Seeds(1), None);
        assert_eq!(fmt_value(Metric::FinalQ, &one_seed), "**3.00**");
        let never = Value {
            estimate: Estimate {
                mean: f64::NAN,
                low: f64::NAN,
                high: f64::NAN,
            },
            ..value(0.0, Interval::Wilson, Some((0, 100)))
        };
        assert_eq!(
            fmt_value(Metric::StepsToFind, &never),
            "**never** (in 0 / 100 episodes)"
        );
        let late = Value {
            not_converged: Some((2, 400_000)),
            per_seed: vec![(Some(1), 206_000.0)],
            ..value(206_000.0, Interval::Seeds(1), None)
        };
        assert_eq!(
            fmt_value(Metric::ConvergenceStep, &late),
            "**not converged** within 400.0 k steps (2 of 3 seeds); the others at 206.0 k"
        );
    }

    #[test]
    fn rows_and_figures_are_named_for_a_reader() {
        let row = |name: &str| Row::try_from(name.to_string()).unwrap();
        assert_eq!(row_label(row("ddpg3c")), "DDPG-3C");
        assert_eq!(row_label(row("pursuit")), "*pursuit* (scripted)");
        assert!(
            curves_caption("Figure 8", "tracking").starts_with("Figure 8, tracking stage: (a) ")
        );
        assert!(trajectory_caption("Figure 10", "fig10b").starts_with("Figure 10 (fig10b): the "));
        assert!(claim_word(ClaimVerdict::Contradicted).contains("contradicted"));
    }

    #[test]
    fn a_pair_states_its_test_improvement_and_seeds_needed() {
        let row = |name: &str| Row::try_from(name.to_string()).unwrap();
        let mut pair = Pair {
            higher: row("ddpg"),
            lower: row("td3"),
            test: Some(TTest {
                kind: TestKind::Welch,
                t: 1.0958,
                df: 2.0413,
                p: 0.38553,
            }),
            p_holm: Some(0.77106),
            answer: Answer::Undecided,
            improvement: Estimate {
                mean: 2.0 / 3.0,
                low: 0.25,
                high: 1.0,
            },
            seeds_observed: Some(14),
            seeds_paper: Some(MAX_SEEDS + 1),
            // scipy: 0.05 ± stats.t.ppf(0.975, 2.0413) · 0.05 / 1.0958.
            difference: Some(crate::stats::seeds::difference_interval(
                0.05,
                &TTest {
                    kind: TestKind::Welch,
                    t: 1.0958,
                    df: 2.0413,
                    p: 0.38553,
                },
            )),
            paper_difference: Some(0.004),
            permutation_p: Some(0.4),
            seeds_range: Some((3, None)),
        };
        assert_eq!(
            pair_text(&pair, Metric::CollisionRate),
            "DDPG > TD3: undecided (Welch's t on seed means, t = 1.10, df 2.0, p = 0.386, \
             permutation p = 0.400, Holm p = 0.771; difference +5.00 [-14.26, +24.26] points, the paper's +0.40 inside \
             it; P(DDPG > TD3) = 0.67 [0.25, 1.00]; seeds per arm to decide at power 0.8: 14 for \
             our difference (over its 95 % interval, 3 to no finite number, since it reaches no \
             difference), more than 100000 for the paper's)"
        );
        pair.answer = Answer::Reproduced;
        pair.p_holm = Some(0.0004);
        pair.test = None;
        pair.difference = None;
        assert_eq!(
            pair_text(&pair, Metric::CollisionRate),
            "DDPG > TD3: reproduced (not testable: fewer than two seeds a row)"
        );
        assert_eq!(
            (fmt_p(0.0004), fmt_p(0.0123)),
            ("p < 0.001".into(), "p = 0.012".into())
        );
    }
}
