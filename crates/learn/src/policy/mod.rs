//! Policies: what turns observations into thrust. The simulator never sees a policy; the
//! rollout and evaluation loops hand each policy a batch of observations and their contexts.
//!
//! Invariant: a policy's action for a world depends only on that world's episode (its
//! observations so far and its (episode, step) context), never on the other rows of the batch,
//! so that results do not depend on how many worlds run together.

use std::path::{Path, PathBuf};

use rand::Rng as _;

use crate::env::{Observation, StepContext};
use crate::rng::{purpose, Rng, Streams};

pub mod actor;
pub mod scripted;
pub mod spec;

pub use actor::ActorPolicy;
pub use spec::PolicySpec;

pub trait Policy: Send {
    /// Writes one thrust row (N) per world into `thrust`. Rows whose context has no episode are
    /// idle worlds; their thrust is ignored.
    fn act(&mut self, ctx: &[StepContext], obs: &[Observation], thrust: &mut [[f64; 2]]);
}

/// No thrust at all: the UAV drifts with its initial velocity.
pub struct Zero;

impl Policy for Zero {
    fn act(&mut self, _: &[StepContext], _: &[Observation], thrust: &mut [[f64; 2]]) {
        thrust.iter_mut().for_each(|t| *t = [0.0, 0.0]);
    }
}

/// Uniform thrust in [−F_max, F_max]² from the stream (seed, "policy.random", episode), so an
/// episode's thrusts depend only on (seed, episode, step).
pub struct Random {
    streams: Streams,
    thrust_max: f64,
    rngs: Vec<Rng>,
}

impl Random {
    pub fn new(seed: u64, thrust_max: f64) -> Self {
        Self {
            streams: Streams::new(seed, purpose::POLICY_RANDOM),
            thrust_max,
            rngs: Vec::new(),
        }
    }
}

impl Policy for Random {
    fn act(&mut self, ctx: &[StepContext], _: &[Observation], thrust: &mut [[f64; 2]]) {
        if self.rngs.len() != ctx.len() {
            self.rngs = vec![self.streams.get(0); ctx.len()];
        }
        let f = self.thrust_max;
        for ((c, rng), t) in ctx.iter().zip(&mut self.rngs).zip(thrust) {
            let Some(episode) = c.episode else { continue };
            if c.step == 0 {
                *rng = self.streams.get(episode);
            }
            *t = [rng.gen_range(-f..=f), rng.gen_range(-f..=f)];
        }
    }
}

/// Thrusts read from a CSV file with the header `force_x,force_y` (N), one row per step, used in
/// order and repeated from the first row when they run out.
#[derive(Clone)]
pub struct Thrusts {
    rows: Vec<[f64; 2]>,
}

#[derive(Debug, thiserror::Error)]
pub enum ThrustsError {
    #[error("{}: cannot read the thrust file", file.display())]
    Read {
        file: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: line {line}: {message}", file.display())]
    Format {
        file: PathBuf,
        line: usize,
        message: String,
    },
}

impl Thrusts {
    pub fn load(path: &Path) -> Result<Self, ThrustsError> {
        let text =
            crate::io::read_regular_text(path, crate::io::MAX_INPUT_BYTES).map_err(|source| {
                ThrustsError::Read {
                    file: path.to_path_buf(),
                    source,
                }
            })?;
        Self::parse(&text, path)
    }

    pub fn parse(text: &str, file: &Path) -> Result<Self, ThrustsError> {
        let err = |line: usize, message: String| ThrustsError::Format {
            file: file.to_path_buf(),
            line,
            message,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        match lines.next() {
            Some((_, header)) if header.trim() == "force_x,force_y" => {}
            Some((i, header)) => {
                return Err(err(
                    i + 1,
                    format!("the header must be `force_x,force_y`, got `{header}`"),
                ))
            }
            None => return Err(err(1, "the file is empty".into())),
        }
        let mut rows = Vec::new();
        for (i, line) in lines {
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            let [x, y] = fields[..] else {
                return Err(err(
                    i + 1,
                    format!("expected 2 values, got {}", fields.len()),
                ));
            };
            let parse = |s: &str, name: &str| match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(err(i + 1, format!("{name} `{s}` is not a finite number"))),
            };
            rows.push([parse(x, "force_x")?, parse(y, "force_y")?]);
        }
        if rows.is_empty() {
            return Err(err(2, "no thrust rows after the header".into()));
        }
        Ok(Self { rows })
    }
}

impl Policy for Thrusts {
    fn act(&mut self, ctx: &[StepContext], _: &[Observation], thrust: &mut [[f64; 2]]) {
        for (c, t) in ctx.iter().zip(thrust) {
            *t = self.rows[c.step as usize % self.rows.len()];
        }
    }
}

/// The two-stage controller of §4 / Figure 4: per step, the search policy acts while the target is
/// not sensed and the tracking policy once it is. Both see every step, so that a stateful search
/// policy keeps its place while the tracking policy acts.
pub struct TwoStage {
    pub search: Box<dyn Policy>,
    pub tracking: Box<dyn Policy>,
    scratch: Vec<[f64; 2]>,
}

impl TwoStage {
    pub fn new(search: Box<dyn Policy>, tracking: Box<dyn Policy>) -> Self {
        Self {
            search,
            tracking,
            scratch: Vec::new(),
        }
    }
}

impl Policy for TwoStage {
    fn act(&mut self, ctx: &[StepContext], obs: &[Observation], thrust: &mut [[f64; 2]]) {
        self.scratch.resize(thrust.len(), [0.0; 2]);
        self.search.act(ctx, obs, thrust);
        self.tracking.act(ctx, obs, &mut self.scratch);
        for ((t, s), o) in thrust.iter_mut().zip(&self.scratch).zip(obs) {
            if o.target_sensed {
                *t = *s;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx(episode: u64, step: u32) -> StepContext {
        StepContext {
            episode: Some(episode),
            step,
        }
    }

    #[test]
    fn random_thrust_depends_only_on_episode_and_step() {
        let obs = [Observation::default(); 3];
        let mut alone = Random::new(5, 400.0);
        let mut t1 = [[0.0; 2]; 1];
        let mut seq = Vec::new();
        for step in 0..3 {
            alone.act(&[ctx(9, step)], &obs[..1], &mut t1);
            seq.push(t1[0]);
        }
        // The same episode in the middle of a batch of three, beside other episodes.
        let mut batch = Random::new(5, 400.0);
        let mut t3 = [[0.0; 2]; 3];
        for (step, expected) in seq.iter().enumerate() {
            let s = step as u32;
            batch.act(&[ctx(2, s + 4), ctx(9, s), ctx(4, s)], &obs, &mut t3);
            assert_eq!(t3[1], *expected);
            assert!(t3.iter().flatten().all(|f| f.abs() <= 400.0));
        }
    }

    #[test]
    fn thrusts_repeat_rows_and_report_bad_lines() {
        let mut p = Thrusts::parse("force_x,force_y\n1,2\n-3,4.5\n", Path::new("f.csv")).unwrap();
        let mut t = [[0.0; 2]; 1];
        let obs = [Observation::default()];
        p.act(&[ctx(0, 2)], &obs, &mut t);
        assert_eq!(t[0], [1.0, 2.0]);
        p.act(&[ctx(0, 3)], &obs, &mut t);
        assert_eq!(t[0], [-3.0, 4.5]);
        for (text, expected) in [
            (
                "fx,fy\n1,2\n",
                "f.csv: line 1: the header must be `force_x,force_y`",
            ),
            (
                "force_x,force_y\n1,2\n3\n",
                "f.csv: line 3: expected 2 values, got 1",
            ),
            (
                "force_x,force_y\n1,NaN\n",
                "f.csv: line 2: force_y `NaN` is not a finite number",
            ),
            (
                "force_x,force_y\n",
                "f.csv: line 2: no thrust rows after the header",
            ),
        ] {
            let got = Thrusts::parse(text, Path::new("f.csv"))
                .err()
                .unwrap()
                .to_string();
            assert!(got.contains(expected), "{got}");
        }
    }
}
