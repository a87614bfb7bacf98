//! A trained actor as a policy.

use std::path::Path;

use super::Policy;
use crate::env::{EnvConfig, Observation, StepContext};
use crate::learn::nn::Mlp;
use crate::learn::weights::{load_actor, ActorInfo, WeightsError};

/// A trained actor acting deterministically: thrust = μ(s)·F_max, one batched forward for all
/// worlds. It reads the state of the task it was trained on (search: 6 values; otherwise 10).
#[derive(Clone)]
pub struct ActorPolicy {
    net: Mlp,
    info: ActorInfo,
    thrust_max: f64,
}

impl ActorPolicy {
    pub fn new(net: Mlp, info: ActorInfo, thrust_max: f64) -> Self {
        Self {
            net,
            info,
            thrust_max,
        }
    }

    /// What the actor was trained on, as its file records it.
    pub fn info(&self) -> &ActorInfo {
        &self.info
    }

    pub fn load(path: &Path) -> Result<Self, WeightsError> {
        let (net, info) = load_actor(path)?;
        Ok(Self::new(net, info, EnvConfig::default().thrust_max))
    }

    /// Whether the world `cfg` encodes the observation this actor was trained on: an error
    /// naming the setting where it does not.
    pub fn check_world(&self, cfg: &EnvConfig) -> Result<(), String> {
        let show = |r: Option<f64>| r.map_or("the sensor range".to_string(), |r| format!("{r} m"));
        let info = &self.info;
        let reads_target = info.task != crate::env::Task::Search;
        let ranges = [
            (
                "d_target",
                "--target-offset-range",
                reads_target,
                info.target_offset_range,
                cfg.target_offset_range,
            ),
            (
                "d_obs",
                "--obstacle-offset-range",
                true,
                info.obstacle_offset_range,
                cfg.obstacle_offset_range,
            ),
        ];
        for (input, flag, read, trained, here) in ranges {
            if read && trained != here {
                return Err(format!(
                    "the actor was trained with {input} normalized by {}, this world normalizes \
                     it by {} ({flag})",
                    show(trained),
                    show(here)
                ));
            }
        }
        let trained_dt = info.dt.unwrap_or(EnvConfig::default().dt);
        if trained_dt != cfg.dt {
            return Err(format!(
                "the actor was trained at a time step of {trained_dt} s, this world steps {} s \
                 (--dt)",
                cfg.dt
            ));
        }
        Ok(())
    }
}

impl Policy for ActorPolicy {
    fn act(&mut self, _: &[StepContext], obs: &[Observation], thrust: &mut [[f64; 2]]) {
        let d = self.info.obs_dim;
        let mut x = Vec::with_capacity(obs.len() * d);
        for o in obs {
            x.extend_from_slice(o.for_task(self.info.task));
        }
        let a = self.net.forward(&[&x], obs.len()); // [n, obs] → [n, 2]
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
        let info = ActorInfo {
            task,
            obs_dim: task.obs_dim(),
            hidden: vec![4],
            target_offset_range: Some(25.0),
            obstacle_offset_range,
            dt,
        };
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
        let err = trained.check_world(&spec).unwrap_err();
        assert!(
            err.contains("d_target normalized by 25 m")
                && err.contains("by the sensor range (--target-offset-range)"),
            "{err}"
        );
        let err = trained
            .check_world(&EnvConfig { dt: 0.1, ..world })
            .unwrap_err();
        assert_eq!(
            err,
            "the actor was trained at a time step of 0.125 s, this world steps 0.1 s (--dt)"
        );
        let err = actor(Task::Tracking, None, Some(0.125))
            .check_world(&world)
            .unwrap_err();
        assert!(
            err.contains("d_obs normalized by the sensor range")
                && err.contains("50 m (--obstacle-offset-range)"),
            "{err}"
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
