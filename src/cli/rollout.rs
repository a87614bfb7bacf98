//! One episode with its trace as CSV.

use std::error::Error;
use std::path::PathBuf;

use repro_learn::eval::rollout::{rollout, trace_csv};
use repro_learn::policy::PolicySpec;
use repro_sim::env::{Env, EpisodeStarts, Task};
use repro_sim::scenario::Scenario;

use super::*;

#[derive(clap::Args)]
pub struct Args {
    /// A scenario file fixing the start (task, UAV, target, obstacles).
    #[arg(long, conflicts_with_all = ["task", "episode"])]
    pub scenario: Option<PathBuf>,
    /// Without a scenario: the task of a random start.
    #[arg(long, value_parser = parse_task, required_unless_present = "scenario")]
    pub task: Option<Task>,
    /// Without a scenario: which random start (episode index under --seed).
    #[arg(long)]
    pub episode: Option<u64>,
    /// zero, random, pursuit, lawnmower, two_stage_scripted, a CSV of thrusts (header
    /// `force_x,force_y`, N), or a trained actor (a run's `actor.safetensors`).
    #[arg(long, value_parser = PolicySpec::parse)]
    pub policy: PolicySpec,
    /// Seed of the random start and of the random policy.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Where the trace goes; the episode's obstacles go beside it, in TRACE's stem with
    /// `.obstacles.csv` (x, y, radius in m), so that a trace stands alone.
    #[arg(long)]
    pub trace: PathBuf,
    /// Also draw the episode as a PNG: the arena, obstacles, sensor range, both paths, the
    /// starts and the end, a collision marked (the report's arena figure).
    #[arg(long)]
    pub png: Option<PathBuf>,
    #[command(flatten)]
    pub world: WorldArgs,
}

/// The episode's world at its start: a fixed start's, or episode `episode` (0 when not given)
/// of `seed`'s evaluation stream of `task`.
fn start(
    scenario: Option<&std::path::Path>,
    task: Option<Task>,
    episode: Option<u64>,
    seed: u64,
    cfg: EnvConfig,
) -> Result<(Env, u64), Box<dyn Error>> {
    Ok(match scenario {
        Some(path) => {
            let s = Scenario::load(path, &cfg)?;
            let mut env = Env::new(s.task, cfg, s.max_steps);
            env.reset_to(&s.start);
            (env, 0)
        }
        None => {
            let task = task.expect("clap requires --task without --scenario");
            let episode = episode.unwrap_or(0);
            let mut env = Env::new(task, cfg, task.default_max_steps());
            EpisodeStarts::new(seed).reset(&mut env, episode)?;
            (env, episode)
        }
    })
}

/// `repro rollout`.
pub fn run(args: Args) -> Result<(), Box<dyn Error>> {
    let Args {
        scenario,
        task,
        episode,
        policy,
        seed,
        trace,
        png,
        world,
    } = args;
    super::guard_output("--trace", &trace, super::Output::File)?;
    let obstacles_file = trace.with_extension("obstacles.csv");
    super::guard_output("--trace", &obstacles_file, super::Output::File)?;
    if let Some(png) = &png {
        super::guard_output("--png", png, super::Output::Png)?;
    }
    let cfg = world.config_for(&policy)?;
    let scenario_name = scenario.as_ref().map(|p| p.display().to_string());
    let (mut env, episode) = start(scenario.as_deref(), task, episode, seed, cfg)?;
    policy
        .check(env.task(), &cfg)
        .map_err(|e| usage(format!("--policy: {e}")))?;
    let rows = rollout(&mut env, episode, policy.build(&cfg, seed).as_mut());
    if env.task() == Task::WholePeriod {
        say!("whole_period has no reward: the trace's reward column is 0 throughout");
    }
    repro_io::write_atomic(&trace, trace_csv(&rows).as_bytes())
        .map_err(|e| format!("{}: {e}", trace.display()))?;
    let last = rows.last().expect("a trace has its start row");
    let discs = &env.world().obstacles;
    let mut sidecar = String::from("x,y,radius\n");
    for c in discs {
        sidecar += &format!("{},{},{}\n", c.x, c.y, cfg.obstacle_radius);
    }
    repro_io::write_atomic(&obstacles_file, sidecar.as_bytes())
        .map_err(|e| format!("{}: {e}", obstacles_file.display()))?;
    if let Some(png) = &png {
        let centres: Vec<(f64, f64)> = discs.iter().map(|c| (c.x, c.y)).collect();
        let title = format!(
            "{}: {}",
            env.task().name(),
            match &scenario_name {
                Some(s) => s.clone(),
                None => format!("episode {episode} of seed {seed}"),
            }
        );
        repro_report::figures::episode(&trace, &centres, &cfg, &title, png)?;
    }
    let obstacles: Vec<String> = discs
        .iter()
        .map(|c| format!("({:.1}, {:.1})", c.x, c.y))
        .collect();
    say!(
        "{} steps, return {:.2}, coverage {:.1} %, collided {}, obstacles [{}]: {}",
        last.step,
        rows.iter().map(|r| r.reward).sum::<f64>(),
        100.0 * last.coverage,
        last.collided,
        obstacles.join(", "),
        trace.display()
    );
    say!("obstacles: {}", obstacles_file.display());
    if let Some(png) = &png {
        say!("picture: {}", png.display());
    }
    Ok(())
}
