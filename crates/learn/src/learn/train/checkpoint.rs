//! A trainer's whole state as one safetensors file, and the trainer it resumes as. Every
//! tensor name is in one table below, which saving and resuming both walk: networks by prefix
//! (`NETWORKS`), Adam moments by optimizer (`adam_name`), the replay's columns (`REPLAY`) and the
//! curves' (`EPISODE_CURVE`, `Q_CURVE`).

use serde::{Deserialize, Serialize};

use super::{Curves, EpisodePoint, QPoint, Replay, TrainSpec, Trainer};
use crate::learn::agent::Agent;
use crate::learn::nn::Mlp;
use crate::learn::weights::{Loaded, TensorFile, WeightsError};

/// The replay's columns: observations, next observations, actions, rewards (f32) and the
/// terminated / truncated flags (u8).
const REPLAY: [&str; 6] = [
    "replay/obs",
    "replay/next_obs",
    "replay/action",
    "replay/reward",
    "replay/terminated",
    "replay/truncated",
];

/// One point per finished episode: step, return, length, collided, coverage, final distance.
const EPISODE_CURVE: [&str; 6] = [
    "curves/episode_step",
    "curves/episode_return",
    "curves/episode_length",
    "curves/episode_collided",
    "curves/episode_coverage",
    "curves/episode_distance",
];

/// One point per block of updates: step, updates, mean target y.
const Q_CURVE: [&str; 3] = ["curves/q_step", "curves/q_updates", "curves/q_mean_y"];

/// The networks of an agent by tensor prefix, in file order: the actor, its target, then per
/// critic the critic and its target.
fn network_prefixes(critics: usize) -> Vec<String> {
    let mut names = vec!["actor/".to_string(), "actor_target/".to_string()];
    for i in 0..critics {
        names.push(format!("critic{i}/"));
        names.push(format!("critic_target{i}/"));
    }
    names
}

/// The networks of `a` in the order of `network_prefixes`.
fn networks(a: &Agent) -> Vec<&Mlp> {
    let mut nets = vec![&a.actor, &a.actor_target];
    for (q, t) in a.critics.iter().zip(&a.critic_targets) {
        nets.extend([q, t]);
    }
    nets
}

/// The same, mutably.
fn networks_mut(a: &mut Agent) -> Vec<&mut Mlp> {
    let mut nets = vec![&mut a.actor, &mut a.actor_target];
    for (q, t) in a.critics.iter_mut().zip(&mut a.critic_targets) {
        nets.extend([q, t]);
    }
    nets
}

/// The name of Adam moment `moment` ("m" or "v") of parameter `param` of optimizer `k` (0 the
/// actor's, 1 + i critic i's).
fn adam_name(k: usize, moment: &str, param: &str) -> String {
    format!("adam{k}/{moment}/{param}")
}

/// The env steps done by the checkpoint at `path`, from its header; `None` without a readable one.
pub fn checkpoint_steps(path: &std::path::Path) -> Option<u64> {
    let text = crate::learn::weights::header_metadata(path)?;
    crate::io::check_yaml_bounds(&text).ok()?;
    let (_, c): (serde_yaml::Value, Counters) = serde_yaml::from_str(&text).ok()?;
    Some(c.step)
}

/// Counters and generator positions: with the networks, optimizers and replay, the whole state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Counters {
    step: u64,
    episode: u64,
    updates: u64,
    adam_t: Vec<u64>,
    replay_len: usize,
    replay_next: usize,
    q_sum: f64,
    q_count: u64,
    /// Word positions of the explore, replay and target-noise streams (decimal u128).
    rng_words: Vec<String>,
}

impl Trainer {
    /// The whole state as a safetensors checkpoint. Only at an episode start: the env is then
    /// a pure function of the episode index and needs no saving.
    pub fn checkpoint(&self) -> Vec<u8> {
        assert!(
            self.at_episode_start(),
            "checkpoints are taken at episode starts"
        );
        let mut f = TensorFile::default();
        let a = &self.agent;
        for (prefix, net) in network_prefixes(a.critics.len()).iter().zip(networks(a)) {
            f.network(prefix, net);
        }
        let opts =
            std::iter::once((&a.actor, &a.actor_opt)).chain(a.critics.iter().zip(&a.critic_opts));
        for (k, (net, opt)) in opts.enumerate() {
            for ((name, p), (m, v)) in net.params().iter().zip(opt.m.iter().zip(&opt.v)) {
                f.f32(adam_name(k, "m", name), p.dims.clone(), m);
                f.f32(adam_name(k, "v", name), p.dims.clone(), v);
            }
        }
        let r = &self.replay;
        let (n, d) = (r.len, r.obs_dim);
        let [obs, next_obs, action, reward, terminated, truncated] = REPLAY;
        f.f32(obs, vec![n, d], &r.obs[..n * d]);
        f.f32(next_obs, vec![n, d], &r.next_obs[..n * d]);
        f.f32(action, vec![n, 2], &r.action[..n * 2]);
        f.f32(reward, vec![n], &r.reward[..n]);
        f.u8(terminated, &r.terminated[..n]);
        f.u8(truncated, &r.truncated[..n]);
        let e = &self.curves.episodes;
        let [step, ret, length, collided, coverage, distance] = EPISODE_CURVE;
        f.u64(step, &e.iter().map(|p| p.step).collect::<Vec<_>>());
        f.f64(ret, &e.iter().map(|p| p.episode_return).collect::<Vec<_>>());
        f.u64(
            length,
            &e.iter().map(|p| u64::from(p.length)).collect::<Vec<_>>(),
        );
        f.u8(
            collided,
            &e.iter().map(|p| u8::from(p.collided)).collect::<Vec<_>>(),
        );
        f.f64(coverage, &e.iter().map(|p| p.coverage).collect::<Vec<_>>());
        f.f64(
            distance,
            &e.iter().map(|p| p.final_distance).collect::<Vec<_>>(),
        );
        let q = &self.curves.q;
        let [q_step, q_updates, q_mean_y] = Q_CURVE;
        f.u64(q_step, &q.iter().map(|p| p.step).collect::<Vec<_>>());
        f.u64(q_updates, &q.iter().map(|p| p.updates).collect::<Vec<_>>());
        f.f64(q_mean_y, &q.iter().map(|p| p.mean_y).collect::<Vec<_>>());
        let counters = Counters {
            step: self.step,
            episode: self.episode,
            updates: a.updates,
            adam_t: std::iter::once(a.actor_opt.t)
                .chain(a.critic_opts.iter().map(|o| o.t))
                .collect(),
            replay_len: r.len,
            replay_next: r.next,
            q_sum: self.q_sum,
            q_count: self.q_count,
            rng_words: [&self.explore, &self.sample, &self.noise]
                .iter()
                .map(|g| g.get_word_pos().to_string())
                .collect(),
        };
        let meta = serde_yaml::to_string(&(&self.spec, &counters)).expect("serializable");
        f.to_bytes(&meta)
    }

    /// Continues from `bytes`, a checkpoint of a run of `spec`; `file` names it in errors.
    pub fn resume(
        spec: TrainSpec,
        file: &std::path::Path,
        bytes: &[u8],
    ) -> Result<Self, WeightsError> {
        let loaded = Loaded::parse(file, bytes)?;
        let (saved, c): (TrainSpec, Counters) = serde_yaml::from_str(loaded.metadata()?)
            .map_err(|e| WeightsError::invalid(file, format!("checkpoint metadata: {e}")))?;
        if saved != spec {
            return Err(WeightsError::invalid(
                file,
                "the checkpoint belongs to another training spec",
            ));
        }
        let bad = |m: &str| WeightsError::invalid(file, m.to_string());
        // Every counter and number is checked before it is used: a hand-edited checkpoint is
        // refused by what is wrong, never trained on (issue 38).
        if c.step > spec.steps {
            return Err(bad(&format!(
                "step {} is past the run's budget of {} steps",
                c.step, spec.steps
            )));
        }
        if !c.q_sum.is_finite() {
            return Err(bad("the Q curve's running sum is not a finite number"));
        }
        let mut t = Trainer::new(spec);
        restore_agent(&mut t.agent, &loaded, &c, &bad)?;
        restore_replay(&mut t.replay, &loaded, &c, &bad)?;
        let max_steps = u64::from(t.spec.max_steps);
        t.curves = restore_curves(&loaded, c.step, max_steps, &bad)?;
        for (g, w) in [&mut t.explore, &mut t.sample, &mut t.noise]
            .into_iter()
            .zip(&c.rng_words)
        {
            g.set_word_pos(w.parse().map_err(|_| bad("bad generator position"))?);
        }
        t.step = c.step;
        t.episode = c.episode;
        t.q_sum = c.q_sum;
        t.q_count = c.q_count;
        t.starts
            .reset(&mut t.env, t.episode)
            .map_err(|e| bad(&e.to_string()))?;
        t.obs = t.env.observe().for_task(t.spec.task).to_vec();
        Ok(t)
    }
}

/// An error of a checkpoint's content, naming its file.
type Bad<'a> = dyn Fn(&str) -> WeightsError + 'a;

/// The networks and their Adam state from `loaded`, each moment checked finite.
fn restore_agent(
    a: &mut Agent,
    loaded: &Loaded,
    c: &Counters,
    bad: &Bad,
) -> Result<(), WeightsError> {
    let prefixes = network_prefixes(a.critics.len());
    for (prefix, net) in prefixes.iter().zip(networks_mut(a)) {
        loaded.load_network(prefix, net)?;
    }
    if c.adam_t.len() != 1 + a.critic_opts.len() || c.rng_words.len() != 3 {
        return Err(bad("checkpoint counters do not match the agent"));
    }
    let opts = std::iter::once((&a.actor, &mut a.actor_opt))
        .chain(a.critics.iter().zip(a.critic_opts.iter_mut()));
    for (k, (net, opt)) in opts.enumerate() {
        opt.t = c.adam_t[k];
        for (j, (name, p)) in net.params().into_iter().enumerate() {
            opt.m[j] = loaded.f32(&adam_name(k, "m", &name))?;
            opt.v[j] = loaded.f32(&adam_name(k, "v", &name))?;
            if opt.m[j].len() != p.len() || opt.v[j].len() != p.len() {
                return Err(bad("Adam moments of the wrong size"));
            }
            let finite = opt.m[j].iter().all(|x| x.is_finite());
            if !finite || !opt.v[j].iter().all(|x| x.is_finite() && *x >= 0.0) {
                return Err(bad(&format!(
                    "Adam moments `{}` or `{}`: not finite (or a negative second moment)",
                    adam_name(k, "m", &name),
                    adam_name(k, "v", &name)
                )));
            }
        }
    }
    a.updates = c.updates;
    Ok(())
}

/// The replay from `loaded`: within its capacity, every column of its length and finite.
fn restore_replay(
    r: &mut Replay,
    loaded: &Loaded,
    c: &Counters,
    bad: &Bad,
) -> Result<(), WeightsError> {
    let (n, d) = (c.replay_len, r.obs_dim);
    if n > r.capacity || c.replay_next >= r.capacity.max(1) {
        return Err(bad("replay larger than its capacity"));
    }
    let put = |dst: &mut [f32], src: Vec<f32>| -> Result<(), WeightsError> {
        if src.len() != dst.len() {
            return Err(bad("replay column of the wrong length"));
        }
        dst.copy_from_slice(&src);
        Ok(())
    };
    let [obs, next_obs, action, reward, terminated, truncated] = REPLAY;
    put(&mut r.obs[..n * d], loaded.f32(obs)?)?;
    put(&mut r.next_obs[..n * d], loaded.f32(next_obs)?)?;
    put(&mut r.action[..n * 2], loaded.f32(action)?)?;
    put(&mut r.reward[..n], loaded.f32(reward)?)?;
    let term = loaded.u8(terminated)?;
    let trunc = loaded.u8(truncated)?;
    if term.len() != n || trunc.len() != n {
        return Err(bad("replay flags of the wrong length"));
    }
    let replay_finite = [
        &r.obs[..n * d],
        &r.next_obs[..n * d],
        &r.action[..n * 2],
        &r.reward[..n],
    ]
    .iter()
    .all(|col| col.iter().all(|x| x.is_finite()));
    if !replay_finite {
        return Err(bad("the replay holds a non-finite number"));
    }
    r.terminated[..n].copy_from_slice(&term);
    r.truncated[..n].copy_from_slice(&trunc);
    r.len = n;
    r.next = c.replay_next;
    Ok(())
}

/// The episode and Q curves from `loaded`: columns of equal length, episodes 1 to `max_steps`
/// long, finite, their steps in order and not past `run_step`.
fn restore_curves(
    loaded: &Loaded,
    run_step: u64,
    max_steps: u64,
    bad: &Bad,
) -> Result<Curves, WeightsError> {
    let [step, ret, length, collided, coverage, distance] = EPISODE_CURVE;
    let steps = loaded.u64(step)?;
    let returns = loaded.f64(ret)?;
    let lengths = loaded.u64(length)?;
    let collided = loaded.u8(collided)?;
    let coverage = loaded.f64(coverage)?;
    let distance = loaded.f64(distance)?;
    let k = steps.len();
    let lens = [
        returns.len(),
        lengths.len(),
        collided.len(),
        coverage.len(),
        distance.len(),
    ];
    if lens.iter().any(|&l| l != k) {
        return Err(bad("episode curve columns of unequal length"));
    }
    if let Some(i) = (0..k).find(|&i| lengths[i] == 0 || lengths[i] > max_steps) {
        return Err(bad(&format!(
            "episode {i} of the curve is {} steps long: 1 to {max_steps}",
            lengths[i]
        )));
    }
    let numbers = [&returns, &coverage, &distance];
    if let Some(i) = (0..k).find(|&i| numbers.iter().any(|c| !c[i].is_finite())) {
        return Err(bad(&format!(
            "episode {i} of the curve holds a non-finite number"
        )));
    }
    if (1..k).any(|i| steps[i] < steps[i - 1]) || steps.last().is_some_and(|&s| s > run_step) {
        return Err(bad(
            "the episode curve's steps run backwards or past the run's step",
        ));
    }
    let episodes = (0..k)
        .map(|i| EpisodePoint {
            step: steps[i],
            episode_return: returns[i],
            length: lengths[i] as u32,
            collided: collided[i] != 0,
            coverage: coverage[i],
            final_distance: distance[i],
        })
        .collect();
    let [q_step, q_updates, q_mean_y] = Q_CURVE;
    let (qs, qu, qy) = (
        loaded.u64(q_step)?,
        loaded.u64(q_updates)?,
        loaded.f64(q_mean_y)?,
    );
    if qu.len() != qs.len() || qy.len() != qs.len() {
        return Err(bad("Q curve columns of unequal length"));
    }
    let q = (0..qs.len())
        .map(|i| QPoint {
            step: qs[i],
            updates: qu[i],
            mean_y: qy[i],
        })
        .collect();
    Ok(Curves { episodes, q })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 38: a hand-edited checkpoint is refused by what is wrong, never trained on: a step
    /// past the budget (it ended the run early), a non-finite Adam moment (it reached the
    /// critics), an episode longer than the step limit (2^32 + 5 was written as 5).
    #[test]
    fn a_hand_edited_checkpoint_is_refused_by_what_is_wrong() {
        use crate::env::Task;
        use crate::learn::agent::Algorithm;
        let mut spec = TrainSpec::new(Task::Search, Algorithm::Td3, 1500, 32, 7);
        spec.agent.hidden = vec![8, 8];
        spec.warmup = 300;
        spec.replay_capacity = 10_000;
        let mut t = Trainer::new(spec.clone());
        while !(t.steps() > 700 && t.at_episode_start()) {
            t.step();
        }
        assert!(!t.curves.episodes.is_empty(), "an episode ended");
        let file = std::path::Path::new("checkpoint.safetensors");
        let refused = |t: &Trainer, says: &str| {
            let e = Trainer::resume(spec.clone(), file, &t.checkpoint()).err();
            let e = e.map(|e| e.to_string()).unwrap_or_default();
            assert!(e.contains(says), "{says}: {e}");
        };
        assert!(Trainer::resume(spec.clone(), file, &t.checkpoint()).is_ok());
        let step = t.step;
        t.step = 1501;
        refused(&t, "past the run's budget of 1500 steps");
        t.step = step;
        let m = t.agent.critic_opts[0].m[0][0];
        t.agent.critic_opts[0].m[0][0] = f32::NAN;
        refused(&t, "Adam moments");
        t.agent.critic_opts[0].m[0][0] = m;
        t.curves.episodes[0].length = 501;
        refused(&t, "episode 0 of the curve is 501 steps long: 1 to 500");
    }

    #[test]
    fn the_name_table_lists_every_network_once() {
        assert_eq!(
            network_prefixes(2),
            [
                "actor/",
                "actor_target/",
                "critic0/",
                "critic_target0/",
                "critic1/",
                "critic_target1/"
            ]
        );
        let mut all: Vec<&str> = REPLAY
            .iter()
            .chain(&EPISODE_CURVE)
            .chain(&Q_CURVE)
            .copied()
            .collect();
        all.sort_unstable();
        all.dedup();
        assert_eq!(
            all.len(),
            REPLAY.len() + EPISODE_CURVE.len() + Q_CURVE.len()
        );
    }
}
