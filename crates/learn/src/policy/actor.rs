//! A trained actor as a policy.

use std::path::{Path, PathBuf};

use super::Policy;
use crate::env::overlay::Difference;
use crate::env::{EnvConfig, Observation, StepContext, WorldOverlay};
use crate::learn::nn::{Kernel, Mlp};
use crate::learn::weights::{load_actor, ActorInfo, WeightsError};

/// A trained actor acting deterministically: thrust = μ(s)·F_max, one batched forward for all
/// worlds. It reads the state of the task it was trained on (search: 6 values; otherwise 10).
#[derive(Clone)]
pub struct ActorPolicy {
    net: Mlp,
    info: ActorInfo,
    thrust_max: f64,
    /// The file it was loaded from (`None` for one made in memory).
    source: Option<PathBuf>,
}

impl ActorPolicy {
    pub fn new(net: Mlp, info: ActorInfo, thrust_max: f64) -> Self {
        Self {
            net,
            info,
            thrust_max,
            source: None,
        }
    }

    /// The file it was loaded from, if it was.
    pub fn source(&self) -> Option<&Path> {
        self.source.as_deref()
    }

    /// The policy with its network on `kernel` (the caller refuses a kernel the CPU lacks).
    pub fn on(mut self, kernel: Kernel) -> Self {
        self.net.kernel = kernel;
        self
    }

    /// What the actor was trained on, as its file records it.
    pub fn info(&self) -> &ActorInfo {
        &self.info
    }

    pub fn load(path: &Path) -> Result<Self, WeightsError> {
        let (net, info) = load_actor(path)?;
        Ok(Self {
            source: Some(path.to_path_buf()),
            ..Self::new(net, info, EnvConfig::default().thrust_max)
        })
    }

    /// Whether the world `cfg` encodes the observation this actor was trained on and steps as
    /// it did (the settings of `WorldOverlay::inputs` its task reads): an error naming each
    /// setting that differs, with both values, where it does not.
    pub fn check_world(&self, cfg: &EnvConfig) -> Result<(), String> {
        let task = self.info.task;
        let trained = WorldOverlay::departures(&self.info.world.config().for_task(task)).inputs();
        let here = WorldOverlay::departures(&cfg.for_task(task)).inputs();
        let differences = trained.differences(&here);
        if differences.is_empty() {
            return Ok(());
        }
        let side = |pick: fn(&Difference) -> &Option<String>| {
            let words: Vec<String> = differences
                .iter()
                .map(|d| match pick(d) {
                    Some(v) => format!("{} {v}", d.flag),
                    None => format!("no {} (SPEC's value)", d.flag),
                })
                .collect();
            words.join(", ")
        };
        Err(format!(
            "the actor was trained with {}; this world has {}",
            side(|d| &d.here),
            side(|d| &d.there)
        ))
    }
}

impl ActorPolicy {
    /// The actions a in [−1, 1]² (tanh outputs) for `rows` states laid end to end in `states`
    /// (`rows` × its task's observation length), row-major: the forward every act makes.
    pub fn actions(&self, states: &[f32], rows: usize) -> Vec<f32> {
        self.net.forward(&[states], rows) // [n, obs] → [n, 2]
    }
}

impl Policy for ActorPolicy {
    fn act(&mut self, _: &[StepContext], obs: &[Observation], thrust: &mut [[f64; 2]]) {
        let d = self.info.obs_dim;
        let mut x = Vec::with_capacity(obs.len() * d);
        for o in obs {
            x.extend_from_slice(o.for_task(self.info.task));
        }
        let a = self.actions(&x, obs.len());
        for (t, a) in thrust.iter_mut().zip(a.chunks_exact(2)) {
            *t = crate::env::obs::thrust([a[0], a[1]], self.thrust_max);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::Task;
    use crate::learn::nn::{Arch, Output};

    fn actor(task: Task, obstacle_offset_range: Option<f64>, dt: Option<f64>) -> ActorPolicy {
        let arch = Arch {
            inputs: vec![task.obs_dim()],
            hidden: vec![4],
            output: 2,
        };
        let world = WorldOverlay {
            target_offset_range: Some(25.0),
            obstacle_offset_range,
            dt,
            ..Default::default()
        };
        let info = ActorInfo::new(task, vec![4], &world.config());
        ActorPolicy::new(Mlp::zeros(arch, Output::Tanh), info, 400.0)
    }

    #[test]
    fn an_actor_is_refused_by_a_world_that_encodes_or_steps_otherwise() {
        let spec = EnvConfig::default();
        let world = EnvConfig {
            target_offset_range: Some(25.0),
            obstacle_offset_range: Some(50.0),
            dt: 0.125,
            ..spec
        };
        let trained = actor(Task::Tracking, Some(50.0), Some(0.125));
        assert_eq!(trained.check_world(&world), Ok(()));
        // Rewards are not inputs: a world that pays otherwise runs the actor.
        let paid = EnvConfig {
            proximity_unit: 800.0,
            collision_reward: -1000.0,
            ..world
        };
        assert_eq!(trained.check_world(&paid), Ok(()));
        assert_eq!(
            trained.check_world(&spec).unwrap_err(),
            "the actor was trained with --target-offset-range 25, --obstacle-offset-range 50, \
             --dt 0.125; this world has no --target-offset-range (SPEC's value), no \
             --obstacle-offset-range (SPEC's value), no --dt (SPEC's value)"
        );
        assert_eq!(
            trained
                .check_world(&EnvConfig { dt: 0.1, ..world })
                .unwrap_err(),
            "the actor was trained with --dt 0.125; this world has no --dt (SPEC's value)"
        );
        let err = actor(Task::Tracking, None, Some(0.125))
            .check_world(&world)
            .unwrap_err();
        assert_eq!(
            err,
            "the actor was trained with no --obstacle-offset-range (SPEC's value); this world \
             has --obstacle-offset-range 50"
        );
        // A search actor reads no d_target; an actor without a recorded Δt was trained at SPEC's.
        let search = actor(Task::Search, None, None);
        assert_eq!(
            search.check_world(&EnvConfig {
                target_offset_range: Some(25.0),
                ..spec
            }),
            Ok(())
        );
        assert!(search
            .check_world(&EnvConfig { dt: 0.125, ..spec })
            .is_err());
    }
}
