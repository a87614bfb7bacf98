//! How long work reports how far it is. Library code prints nothing about its progress: it
//! sends `Event`s to a `Sink` that the binary renders (a bar per job on a terminal, plain lines
//! otherwise). A sink sees events from several threads at once; the work never waits on it
//! beyond the call.

use std::sync::Arc;

/// What a run or a store reports.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// A run starts training at env step `from` (0, or where its checkpoint left it) of `total`.
    Started { run: String, from: u64, total: u64 },
    /// A run is at env step `steps` of `total` (about once a second while it trains), with the
    /// mean return of its last 20 episodes.
    Trained {
        run: String,
        steps: u64,
        total: u64,
        recent_return: f64,
        /// The run's warm-up steps (random actions, no updates): no rate to show before them.
        warmup: u64,
    },
    /// A run saved the actor of step `steps` to `file`.
    Snapshot {
        run: String,
        steps: u64,
        file: String,
    },
    /// A run's training is done; its final actor is being evaluated on `episodes` episodes.
    Evaluating { run: String, episodes: u64 },
    /// A run is done: `done` of the `of` runs to make, and what is left of the estimate, s.
    Made {
        run: String,
        done: usize,
        of: usize,
        left_seconds: f64,
    },
    /// Anything else worth a line ("remaking …", "made derived/…").
    Note(String),
}

impl Event {
    /// The run an event is about, if any.
    pub fn run(&self) -> Option<&str> {
        match self {
            Event::Started { run, .. }
            | Event::Trained { run, .. }
            | Event::Snapshot { run, .. }
            | Event::Evaluating { run, .. }
            | Event::Made { run, .. } => Some(run),
            Event::Note(_) => None,
        }
    }
}

/// Where events go.
pub type Sink = Arc<dyn Fn(&Event) + Send + Sync>;

/// A sink that drops everything (tests, and work nobody watches).
pub fn silent() -> Sink {
    Arc::new(|_| {})
}
