//! Renders the library's progress events: on a terminal one bar per running job (run name,
//! steps, steps/s, ETA as h:mm:ss), elsewhere (CI logs, pipes) plain lines, one per tenth of a
//! run's steps.

use std::collections::BTreeMap;
use std::io::IsTerminal as _;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use repro::make::estimate::fmt_duration;
use repro_store::progress::{Event, Sink};

/// h:mm:ss, as a person reads a countdown.
fn clock(d: Duration) -> String {
    let s = d.as_secs();
    format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

/// A sink that draws bars when stderr is a terminal and prints lines otherwise.
pub fn sink() -> Sink {
    if std::io::stderr().is_terminal() {
        let bars = Bars {
            multi: MultiProgress::with_draw_target(ProgressDrawTarget::stderr()),
            bars: Mutex::new(BTreeMap::new()),
        };
        Arc::new(move |e| bars.show(e))
    } else {
        let lines = Lines::default();
        Arc::new(move |e| lines.show(e))
    }
}

struct Bars {
    multi: MultiProgress,
    bars: Mutex<BTreeMap<String, ProgressBar>>,
}

impl Bars {
    fn style() -> ProgressStyle {
        ProgressStyle::with_template(
            "{prefix} [{bar:24}] {pos}/{len} steps {rate} ETA {eta_clock} {msg}",
        )
        .expect("a valid template")
        .with_key("rate", |s: &ProgressState, w: &mut dyn std::fmt::Write| {
            // Just after the warm-up the estimator has no training step yet (it read 0/s).
            let _ = match s.per_sec() {
                r if r >= 1.0 => write!(w, "{r:.0}/s"),
                _ => write!(w, "…/s"),
            };
        })
        .with_key(
            "eta_clock",
            |s: &ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{}", clock(s.eta()));
            },
        )
        .progress_chars("=> ")
    }

    /// The warm-up's bar: random actions without updates run far faster than training, so it
    /// shows no rate or time left (it read 2.8 M steps/s, then 0/s once training began; issue
    /// 48).
    fn warmup_style() -> ProgressStyle {
        ProgressStyle::with_template("{prefix} [{bar:24}] {pos}/{len} steps {msg}")
            .expect("a valid template")
            .progress_chars("=> ")
    }

    fn show(&self, e: &Event) {
        let mut bars = self.bars.lock().expect("bars");
        match e {
            Event::Started { run, from, total } => {
                let bar = self.multi.add(ProgressBar::new(*total));
                bar.set_style(Self::style());
                bar.set_prefix(run.clone());
                bar.set_position(*from);
                bar.reset_eta();
                bars.insert(run.clone(), bar);
            }
            Event::Trained {
                run,
                steps,
                recent_return,
                warmup,
                ..
            } => {
                if let Some(bar) = bars.get(run) {
                    if steps <= warmup {
                        bar.set_style(Self::warmup_style());
                        bar.set_message("warm-up: random actions, no updates yet");
                    } else if recent_return.is_finite() {
                        if bar.message().starts_with("warm-up") {
                            // The warm-up's rate says nothing of training's.
                            bar.set_style(Self::style());
                            bar.reset_eta();
                        }
                        bar.set_message(format!("return {recent_return:.1}"));
                    }
                    // After the style: the warm-up's first position draws without a rate.
                    bar.set_position(*steps);
                }
            }
            Event::Evaluating { run, episodes } => {
                if let Some(bar) = bars.get(run) {
                    bar.set_message(format!("evaluating on {episodes} episodes"));
                }
            }
            Event::Made { run, .. } => {
                if let Some(bar) = bars.remove(run) {
                    bar.finish_and_clear();
                    self.multi.remove(&bar);
                }
                let _ = self.multi.println(line(e));
            }
            Event::Snapshot { .. } | Event::Note(_) => {
                let _ = self.multi.println(line(e));
            }
        }
    }
}

/// The line an event prints as, where it prints one.
fn line(e: &Event) -> String {
    match e {
        Event::Started { run, from, total } if *from > 0 => {
            format!("{run}: resumes at step {from} of {total}")
        }
        Event::Started { run, total, .. } => format!("{run}: training, {total} steps"),
        Event::Trained {
            run, steps, total, ..
        } => format!("{run}: step {steps} of {total}"),
        Event::Snapshot { run, steps, file } => format!("{run}: actor of step {steps} in {file}"),
        Event::Evaluating { run, episodes } => format!("{run}: evaluating on {episodes} episodes"),
        Event::Made {
            run,
            done,
            of,
            left_seconds,
        } => format!(
            "made {run} ({done} of {of}; left: {})",
            fmt_duration(*left_seconds)
        ),
        Event::Note(text) => text.clone(),
    }
}

/// Plain lines: a run's start, each tenth of its steps (with steps/s and what is left), its
/// evaluation and its end.
#[derive(Default)]
struct Lines {
    /// Per run: when and at which step this process started it, and the last tenth printed.
    runs: Mutex<BTreeMap<String, (Instant, u64, u64)>>,
}

impl Lines {
    fn show(&self, e: &Event) {
        let mut runs = self.runs.lock().expect("runs");
        match e {
            Event::Started { run, from, total } => {
                runs.insert(
                    run.clone(),
                    (Instant::now(), *from, from * 10 / total.max(&1)),
                );
            }
            Event::Trained {
                run,
                steps,
                total,
                recent_return,
                warmup,
            } => {
                let Some((started, from, tenth)) = runs.get_mut(run) else {
                    return;
                };
                let now = steps * 10 / total.max(&1);
                if now <= *tenth || *steps == *total {
                    return;
                }
                *tenth = now;
                if steps <= warmup {
                    // Random actions without updates run far faster than training: no rate or
                    // time left from them (it read 1229974 steps/s).
                    say!(
                        "{run}: step {steps} of {total} ({} %), warm-up: random actions, no updates yet",
                        now * 10
                    );
                    return;
                }
                if *from < *warmup {
                    // The rate from the end of the warm-up: restart the clock at the first
                    // line after it.
                    *started = Instant::now();
                    *from = *steps;
                    say!(
                        "{run}: step {steps} of {total} ({} %), warm-up done, recent return {recent_return:.1}",
                        now * 10
                    );
                    return;
                }
                let rate = (steps - *from) as f64 / started.elapsed().as_secs_f64().max(1e-9);
                let left = Duration::from_secs_f64((total - steps) as f64 / rate.max(1e-9));
                say!(
                    "{run}: step {steps} of {total} ({} %), {rate:.0} steps/s, {} left, recent return {recent_return:.1}",
                    now * 10,
                    clock(left)
                );
                return;
            }
            Event::Made { run, .. } => {
                runs.remove(run);
            }
            _ => {}
        }
        drop(runs);
        say!("{}", line(e));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_countdown_reads_in_hours_minutes_and_seconds() {
        assert_eq!(clock(Duration::from_secs(0)), "0:00:00");
        assert_eq!(clock(Duration::from_secs(3 * 3600 + 5 * 60 + 9)), "3:05:09");
    }
}
