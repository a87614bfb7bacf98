//! One episode, step by step, as a trace (the format of `repro rollout --trace`).

use std::fmt::Write as _;

use crate::env::{Body, Env, StepContext};
use crate::policy::Policy;

/// The trace's CSV header; one row per instant, row 0 the state after reset.
pub const TRACE_HEADER: &str = "step,uav_x,uav_y,uav_vx,uav_vy,target_x,target_y,target_vx,target_vy,force_x,force_y,reward,coverage,target_sensed,collided,done";

#[derive(Clone, Debug, PartialEq)]
pub struct TraceRow {
    pub step: u32,
    pub uav: Body,
    pub target: Body,
    /// Clipped thrust applied in this step, N (0 in row 0).
    pub force: [f64; 2],
    pub reward: f64,
    pub coverage: f64,
    pub target_sensed: bool,
    pub collided: bool,
    pub done: bool,
}

/// Runs the episode `env` was reset to, as episode `episode` of `policy`, to its end.
pub fn rollout(env: &mut Env, episode: u64, policy: &mut dyn Policy) -> Vec<TraceRow> {
    let row = |env: &Env, step, force, reward, collided, done| {
        let w = env.world();
        TraceRow {
            step,
            uav: w.uav,
            target: w.target,
            force,
            reward,
            coverage: env.coverage(),
            target_sensed: w.target_distance() <= env.config().sensor_range,
            collided,
            done,
        }
    };
    let mut rows = vec![row(env, 0, [0.0; 2], 0.0, false, false)];
    let mut thrust = [[0.0; 2]];
    loop {
        let ctx = [StepContext {
            episode: Some(episode),
            step: env.steps(),
        }];
        policy.act(&ctx, &[env.observe()], &mut thrust);
        let out = env.step(thrust[0]);
        rows.push(row(
            env,
            env.steps(),
            out.force,
            out.reward,
            out.collided,
            out.done(),
        ));
        if out.done() {
            return rows;
        }
    }
}

/// The trace as CSV. Numbers print in Rust's shortest round-trip form, so equal traces give
/// equal bytes.
pub fn trace_csv(rows: &[TraceRow]) -> String {
    let mut s = String::with_capacity(rows.len() * 160);
    s.push_str(TRACE_HEADER);
    s.push('\n');
    for r in rows {
        let (u, t) = (&r.uav, &r.target);
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.step,
            u.position.x,
            u.position.y,
            u.velocity.x,
            u.velocity.y,
            t.position.x,
            t.position.y,
            t.velocity.x,
            t.velocity.y,
            r.force[0],
            r.force[1],
            r.reward,
            r.coverage,
            u8::from(r.target_sensed),
            u8::from(r.collided),
            u8::from(r.done)
        );
    }
    s
}
