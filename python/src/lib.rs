//! `repro_gym._repro`: the simulator of the `repro-sim` crate as a Python class, for the
//! Gymnasium environments of `repro_gym` (`python/repro_gym/__init__.py`). Every number comes
//! from the crate's code: the same starts as `repro rollout --seed S --episode E`, the same
//! physics, rewards and ends, the same observation encoding. Bad input is a `ValueError` (or a
//! `RuntimeError` for a step after the end), never a crash of the interpreter.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use repro_learn::eval::{EpisodeRecord, Metrics, Rate, Tally};
use repro_learn::policy::ActorPolicy;
use repro_sim::env::{
    obs, Env, EnvConfig, EpisodeStarts, SettingValue, StepOutcome, Task, WorldOverlay,
};

/// A world setting's value as Python gives and reads it: a number, or the name of a reading
/// (`obstacle_reading="per_axis"`).
#[derive(Clone, Debug, FromPyObject, IntoPyObject)]
enum Setting {
    Number(f64),
    Word(String),
}

impl From<Setting> for SettingValue {
    fn from(s: Setting) -> Self {
        match s {
            Setting::Number(x) => SettingValue::Number(x),
            Setting::Word(w) => SettingValue::Word(w),
        }
    }
}

impl From<SettingValue> for Setting {
    fn from(s: SettingValue) -> Self {
        match s {
            SettingValue::Number(x) => Setting::Number(x),
            SettingValue::Word(w) => Setting::Word(w),
        }
    }
}

/// The episodes of `seed` in the stream Python names.
fn starts_of(seed: u64, stream: &str) -> PyResult<EpisodeStarts> {
    EpisodeStarts::of(seed, stream).ok_or_else(|| {
        PyValueError::new_err(format!(
            "stream: \"training\" or \"evaluation\", got {:?}",
            repro_learn::io::clip_message(stream.to_string())
        ))
    })
}

/// Values by field, as Python reads them.
fn settings_of(
    values: Vec<(&'static str, SettingValue)>,
) -> std::collections::BTreeMap<&'static str, Setting> {
    values.into_iter().map(|(k, v)| (k, v.into())).collect()
}

/// One world of one task: `Simulator(task, **world)`, a world setting by the field name `repro
/// world` lists (`proximity_unit=200.0`, `dt=0.125`, …).
#[pyclass(module = "repro_gym._repro")]
struct Simulator {
    env: Env,
    task: Task,
    /// Whether the episode has ended (or none has begun): a step then is an error.
    done: bool,
    /// The episode's record so far, by SPEC §5's rules (`repro evaluate`'s).
    tally: Tally,
    /// The records of the episodes finished (`metrics`).
    records: Vec<EpisodeRecord>,
}

/// What a step returns: (observation, reward, terminated, truncated, info), Gymnasium's order.
type Step<'py> = (Bound<'py, PyArray1<f32>>, f64, bool, bool, StepInfo);

fn task_of(name: &str) -> PyResult<Task> {
    Task::ALL
        .into_iter()
        .find(|t| t.name() == name)
        .ok_or_else(|| {
            let names: Vec<&str> = Task::ALL.iter().map(|t| t.name()).collect();
            PyValueError::new_err(format!(
                "unknown task `{name}`: expected one of {}",
                names.join(", ")
            ))
        })
}

impl Simulator {
    fn observation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        PyArray1::from_slice(py, self.env.observe().for_task(self.task))
    }

    fn advance<'py>(&mut self, py: Python<'py>, force: [f64; 2]) -> PyResult<Step<'py>> {
        if self.done {
            return Err(PyRuntimeError::new_err(
                "step after the episode's end: reset first",
            ));
        }
        if !force.iter().all(|f| f.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "the action must be finite, got {force:?}"
            )));
        }
        let out: StepOutcome = self.env.step(force);
        self.tally.add(&out);
        self.done = out.done();
        if self.done {
            self.records.push(self.tally.record().clone());
        }
        let info = StepInfo {
            collided: out.collided,
            target_sensed: out.target_sensed,
            target_distance: out.target_distance,
            coverage: out.coverage,
            steps: self.env.steps(),
            force_x: out.force[0],
            force_y: out.force[1],
        };
        Ok((
            self.observation(py),
            out.reward,
            out.terminated,
            out.truncated,
            info,
        ))
    }
}

/// What one step did beyond its observation, reward and ends.
#[pyclass(module = "repro_gym._repro", get_all)]
#[derive(Clone)]
struct StepInfo {
    /// The UAV came within the safety distance of a wall or disc (the episode terminates).
    collided: bool,
    /// The target is within the sensor range after the move.
    target_sensed: bool,
    /// UAV–target distance after the move, m.
    target_distance: f64,
    /// Covered fraction of the arena's grid after the move.
    coverage: f64,
    /// Steps taken in the episode.
    steps: u32,
    /// The thrust applied, after clipping to ±F_max, N.
    force_x: f64,
    force_y: f64,
}

#[pymethods]
impl Simulator {
    #[new]
    #[pyo3(signature = (task, **world))]
    fn new(
        task: &str,
        world: Option<std::collections::HashMap<String, Setting>>,
    ) -> PyResult<Self> {
        let task = task_of(task)?;
        let mut values: Vec<(String, Setting)> = world.unwrap_or_default().into_iter().collect();
        values.sort_by(|a, b| a.0.cmp(&b.0));
        let named: Vec<(&str, SettingValue)> = values
            .iter()
            .map(|(k, v)| (k.as_str(), v.clone().into()))
            .collect();
        let overlay = WorldOverlay::from_values(&named)
            .map_err(|m| PyValueError::new_err(repro_learn::io::clip_message(m)))?;
        let cfg: EnvConfig = overlay.config();
        cfg.validate()
            .map_err(|(field, message)| PyValueError::new_err(format!("{field}: {message}")))?;
        let cfg = cfg.for_task(task);
        Ok(Self {
            env: Env::new(task, cfg, task.default_max_steps()),
            task,
            done: true,
            tally: Tally::new(0),
            records: Vec::new(),
        })
    }

    /// Start `episode` of seed `seed` in `stream`: "training" (the default), the episodes
    /// `repro train --seed S` trains on, or "evaluation", the start `repro rollout --seed S
    /// --episode E` and every evaluation of seed S use. Returns the first observation.
    #[pyo3(signature = (seed, episode, stream = "training"))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: u64,
        episode: u64,
        stream: &str,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let starts = starts_of(seed, stream)?;
        // A scenario's step limit is its own: the task's episodes keep the task's (issue 47).
        if self.env.max_steps() != self.task.default_max_steps() {
            self.env = Env::new(self.task, *self.env.config(), self.task.default_max_steps());
        }
        starts
            .reset(&mut self.env, episode)
            .map_err(|e| PyValueError::new_err(repro_learn::io::error_chain(&e)))?;
        self.done = false;
        self.tally = Tally::new(episode);
        Ok(self.observation(py))
    }

    /// Start the fixed scenario of the YAML file at `path` (`repro rollout --scenario`'s format:
    /// task, step limit, UAV, target, obstacles), validated against this world; its task must be
    /// this simulator's. Returns the first observation.
    fn reset_to_scenario<'py>(
        &mut self,
        py: Python<'py>,
        path: std::path::PathBuf,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let cfg = *self.env.config();
        let s = repro_sim::scenario::Scenario::load(&path, &cfg)
            .map_err(|e| PyValueError::new_err(repro_learn::io::error_chain(&e)))?;
        if s.task != self.task {
            return Err(PyValueError::new_err(format!(
                "{}: a {} scenario, and this is a {} environment",
                path.display(),
                s.task.name(),
                self.task.name()
            )));
        }
        self.env = Env::new(self.task, cfg, s.max_steps);
        self.env.reset_to(&s.start);
        self.done = false;
        self.tally = Tally::new(0);
        Ok(self.observation(py))
    }

    /// Start a scenario given by its values, the fields of a scenario file (issue 48: a start
    /// without a file): the UAV's position and velocity, the target's position, heading
    /// (radians from the x axis) and speed (the world's when absent), the obstacle centres (m)
    /// and the step limit (the task's when absent); validated against this world as a file's
    /// would be. Returns the first observation.
    #[pyo3(signature = (uav_position, target_position, target_heading, uav_velocity = [0.0, 0.0], target_speed = None, obstacles = Vec::new(), max_steps = None))]
    #[allow(clippy::too_many_arguments)]
    fn reset_to_start<'py>(
        &mut self,
        py: Python<'py>,
        uav_position: [f64; 2],
        target_position: [f64; 2],
        target_heading: f64,
        uav_velocity: [f64; 2],
        target_speed: Option<f64>,
        obstacles: Vec<[f64; 2]>,
        max_steps: Option<u32>,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        use repro_sim::scenario::{ScenarioFile, TargetStart, UavStart};
        let file = ScenarioFile {
            task: self.task,
            max_steps,
            uav: UavStart {
                position: uav_position,
                velocity: uav_velocity,
            },
            target: TargetStart {
                position: target_position,
                heading: target_heading,
                speed: target_speed,
            },
            obstacles,
        };
        let cfg = *self.env.config();
        let s = file
            .validate(&cfg)
            .map_err(|(field, message)| PyValueError::new_err(format!("{field}: {message}")))?;
        self.env = Env::new(self.task, cfg, s.max_steps);
        self.env.reset_to(&s.start);
        self.done = false;
        self.tally = Tally::new(0);
        Ok(self.observation(py))
    }

    /// The obstacle centres of the episode, m (each a disc of `obstacle_radius`).
    fn obstacles(&self) -> Vec<[f64; 2]> {
        self.env
            .world()
            .obstacles
            .iter()
            .map(|c| [c.x, c.y])
            .collect()
    }

    /// The obstacles' radius, m.
    #[getter]
    fn obstacle_radius(&self) -> f64 {
        self.env.config().obstacle_radius
    }

    /// One step with the action a in [−1, 1]² (an actor's tanh output; the thrust is a·F_max,
    /// SPEC §2). Returns (observation, reward, terminated, truncated, info).
    fn step<'py>(&mut self, py: Python<'py>, ax: f32, ay: f32) -> PyResult<Step<'py>> {
        let force = obs::thrust([ax, ay], self.env.config().thrust_max);
        self.advance(py, force)
    }

    /// One step with a thrust in newtons (clipped to ±F_max per axis), as `repro rollout`'s
    /// thrust files give it.
    fn step_force<'py>(&mut self, py: Python<'py>, fx: f64, fy: f64) -> PyResult<Step<'py>> {
        self.advance(py, [fx, fy])
    }

    /// Both stage states and whether the target is sensed (SPEC §2), as the two-stage
    /// controller reads them in the whole period: (search [6], tracking [10], target_sensed).
    fn observation_parts<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f32>>, Bound<'py, PyArray1<f32>>, bool) {
        let o = self.env.observe();
        (
            PyArray1::from_slice(py, &o.search),
            PyArray1::from_slice(py, &o.tracking),
            o.target_sensed,
        )
    }

    /// The world of every profile `experiments/profiles/profiles.yaml` declares, by name: the settings
    /// it departs from SPEC's world by (the paper profile's, then its own), as keyword
    /// arguments of an environment. The file is the one this module was built with.
    #[staticmethod]
    fn profile_worlds() -> PyResult<
        std::collections::BTreeMap<String, std::collections::BTreeMap<&'static str, Setting>>,
    > {
        profile_worlds().map_err(PyValueError::new_err)
    }

    /// SPEC §5's metrics of the episodes this simulator finished since it was made or its
    /// records cleared, by `repro evaluate`'s code (`Metrics::of` over each episode's record):
    /// a dict as metrics.yaml writes it (rates as {count, of, rate, low, high}).
    fn metrics<'py>(&self, py: Python<'py>, seed: u64) -> PyResult<Bound<'py, PyDict>> {
        metrics_dict(py, &Metrics::of(&self.records, seed))
    }

    /// Forgets the finished episodes' records (`metrics` then counts from here).
    fn clear_records(&mut self) {
        self.records.clear();
    }

    /// The observation's bounds, entry by entry (SPEC §2): (low, high).
    #[staticmethod]
    fn observation_bounds(task: &str) -> PyResult<(Vec<f32>, Vec<f32>)> {
        Ok(match task_of(task)? {
            Task::Search => obs::bounds(&obs::SEARCH_STATE),
            _ => obs::bounds(&obs::TRACKING_STATE),
        })
    }

    /// The observation's components in order: (name, what it reads, how it is scaled).
    #[staticmethod]
    fn observation_components(task: &str) -> PyResult<Vec<(String, String, String)>> {
        let state: &[obs::Component] = match task_of(task)? {
            Task::Search => &obs::SEARCH_STATE,
            _ => &obs::TRACKING_STATE,
        };
        Ok(state
            .iter()
            .map(|c| (c.name.into(), c.what.into(), c.scaled.into()))
            .collect())
    }

    /// Every world setting: (field, flag of `repro`, help).
    #[staticmethod]
    fn world_settings() -> Vec<(String, String, String)> {
        WorldOverlay::settings()
            .into_iter()
            .map(|s| (s.field, s.flag, s.about))
            .collect()
    }

    /// The task's step limit (SPEC §3).
    #[getter]
    fn max_steps(&self) -> u32 {
        self.env.max_steps()
    }

    /// F_max, N.
    #[getter]
    fn thrust_max(&self) -> f64 {
        self.env.config().thrust_max
    }

    /// The UAV's and the target's positions and velocities, m and m/s: (uav_x, uav_y, uav_vx,
    /// uav_vy, target_x, target_y, target_vx, target_vy), as `repro rollout`'s trace prints them.
    fn state(&self) -> [f64; 8] {
        let w = self.env.world();
        [
            w.uav.position.x,
            w.uav.position.y,
            w.uav.velocity.x,
            w.uav.velocity.y,
            w.target.position.x,
            w.target.position.y,
            w.target.velocity.x,
            w.target.velocity.y,
        ]
    }
}

/// The profiles file of the repository this module was built in.
const PROFILES: &str = include_str!("../../experiments/profiles/profiles.yaml");

/// Each declared profile's world (the paper profile's world under its own, and under the one
/// it extends), by field: the profiles read by repro-experiment, as the manifests compose them.
fn profile_worlds() -> Result<
    std::collections::BTreeMap<String, std::collections::BTreeMap<&'static str, Setting>>,
    String,
> {
    let file = std::path::Path::new("experiments/profiles/profiles.yaml");
    let profiles =
        repro_experiment::profiles::Profiles::parse(PROFILES, file).map_err(|e| e.to_string())?;
    let paper = profiles.get("paper").map(|p| p.world).unwrap_or_default();
    Ok(profiles
        .names()
        .filter_map(|name| profiles.get(name).map(|p| (name, p)))
        .map(|(name, p)| (name.to_string(), settings_of(p.world.over(&paper).values())))
        .collect())
}

/// Metrics as a dict, as metrics.yaml writes them (rates as {count, of, rate, low, high}).
fn metrics_dict<'py>(py: Python<'py>, m: &Metrics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let rate = |r: &Rate| -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("count", r.count)?;
        d.set_item("of", r.of)?;
        d.set_item("rate", r.rate)?;
        d.set_item("low", r.low)?;
        d.set_item("high", r.high)?;
        Ok(d)
    };
    d.set_item("episodes", m.episodes)?;
    d.set_item("seed", m.seed)?;
    d.set_item("collisions", rate(&m.collisions)?)?;
    d.set_item("coverage", m.coverage)?;
    d.set_item("tracking_success", rate(&m.tracking_success)?)?;
    d.set_item("found", rate(&m.found)?)?;
    d.set_item("mean_steps_to_find", m.mean_steps_to_find)?;
    d.set_item("reached_safely", rate(&m.reached_safely)?)?;
    d.set_item("mean_steps_to_track", m.mean_steps_to_track)?;
    d.set_item("reached_any", rate(&m.reached_any)?)?;
    d.set_item("mean_return", m.mean_return)?;
    d.set_item("mean_steps", m.mean_steps)?;
    Ok(d)
}

/// `n` worlds of one task stepped together (`BatchSimulator(task, n, **world)`): world `i`
/// runs episodes i, i + n, i + 2n, … of the seed it was reset with, each episode the start
/// `Simulator.reset(seed, episode)` gives, and one that ends restarts at its next episode on
/// the following step (Gymnasium's next-step autoreset). The batch is one call per step.
#[pyclass(module = "repro_gym._repro")]
struct BatchSimulator {
    envs: Vec<Env>,
    task: Task,
    seed: u64,
    /// The episode each world runs.
    episodes: Vec<u64>,
    /// Whether each world's episode ended at the last step (it restarts at the next).
    ended: Vec<bool>,
    /// Whether `reset` has run: a step before it is an error, not a panic (issue 47).
    started: bool,
    /// The stream of episodes the worlds play.
    stream: EpisodeStarts,
}

impl BatchSimulator {
    fn observations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let flat: Vec<f32> = self
            .envs
            .iter()
            .flat_map(|env| env.observe().for_task(self.task).to_vec())
            .collect();
        matrix(py, flat, self.task.obs_dim())
    }

    fn start(&mut self, i: usize) -> PyResult<()> {
        self.stream
            .reset(&mut self.envs[i], self.episodes[i])
            .map_err(|e| PyValueError::new_err(repro_learn::io::error_chain(&e)))
    }
}

/// What a batch step returns: observations [n, obs], rewards, terminated, truncated, and the
/// worlds that restarted (their observation is the new episode's first).
type BatchStep<'py> = (
    Bound<'py, PyArray2<f32>>,
    Vec<f64>,
    Vec<bool>,
    Vec<bool>,
    Vec<bool>,
);

#[pymethods]
impl BatchSimulator {
    #[new]
    #[pyo3(signature = (task, n, **world))]
    fn new(
        task: &str,
        n: usize,
        world: Option<std::collections::HashMap<String, Setting>>,
    ) -> PyResult<Self> {
        if n == 0 || n > 4096 {
            return Err(PyValueError::new_err(format!(
                "n: 1 to 4096 worlds, got {n}"
            )));
        }
        let one = Simulator::new(task, world)?;
        let (cfg, max_steps) = (*one.env.config(), one.env.max_steps());
        Ok(Self {
            envs: (0..n).map(|_| Env::new(one.task, cfg, max_steps)).collect(),
            task: one.task,
            seed: 0,
            episodes: (0..n as u64).collect(),
            ended: vec![false; n],
            started: false,
            stream: EpisodeStarts::training(0),
        })
    }

    /// Every world to its first episode of `seed` in `stream` ("training", the default, or
    /// "evaluation"; world i: episode i).
    #[pyo3(signature = (seed, stream = "training"))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: u64,
        stream: &str,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        self.stream = starts_of(seed, stream)?;
        self.seed = seed;
        let n = self.envs.len();
        for i in 0..n {
            self.episodes[i] = i as u64;
            self.ended[i] = false;
            self.start(i)?;
        }
        self.started = true;
        self.observations(py)
    }

    /// One step of every world with its action ([n, 2] in [−1, 1]); a world whose episode
    /// ended at the last step restarts instead (its reward 0, not terminated nor truncated).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f32>,
    ) -> PyResult<BatchStep<'py>> {
        if !self.started {
            return Err(PyRuntimeError::new_err("step before reset: reset first"));
        }
        let a = actions.as_array();
        let n = self.envs.len();
        if a.dim() != (n, 2) {
            return Err(PyValueError::new_err(format!(
                "actions: shape ({n}, 2), got {:?}",
                a.dim()
            )));
        }
        if !a.iter().all(|x| x.is_finite()) {
            return Err(PyValueError::new_err("the actions must be finite"));
        }
        let (mut rewards, mut terminated, mut truncated, mut restarted) =
            (vec![0.0; n], vec![false; n], vec![false; n], vec![false; n]);
        for i in 0..n {
            if self.ended[i] {
                self.episodes[i] += n as u64;
                self.ended[i] = false;
                self.start(i)?;
                restarted[i] = true;
                continue;
            }
            let thrust_max = self.envs[i].config().thrust_max;
            let out = self.envs[i].step(obs::thrust([a[(i, 0)], a[(i, 1)]], thrust_max));
            rewards[i] = out.reward;
            terminated[i] = out.terminated;
            truncated[i] = out.truncated;
            self.ended[i] = out.done();
        }
        Ok((
            self.observations(py)?,
            rewards,
            terminated,
            truncated,
            restarted,
        ))
    }

    /// One step of every world with its action ([n, 2] in [−1, 1]), a world whose episode ends
    /// restarting at once at its next episode (same-step autoreset, Stable-Baselines3's
    /// `VecEnv`): returns the observations (a restarted world's is its new episode's first),
    /// rewards, terminated, truncated, each ended world's last observation (`None` for the
    /// others), whether each collided, and its distance to the target after the move.
    #[allow(clippy::type_complexity)]
    fn step_autoreset<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f32>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f32>>,
        Vec<f64>,
        Vec<bool>,
        Vec<bool>,
        Vec<Option<Bound<'py, PyArray1<f32>>>>,
        Vec<bool>,
        Vec<f64>,
    )> {
        if !self.started {
            return Err(PyRuntimeError::new_err("step before reset: reset first"));
        }
        let a = actions.as_array();
        let n = self.envs.len();
        if a.dim() != (n, 2) || !a.iter().all(|x| x.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "actions: finite, shape ({n}, 2), got {:?}",
                a.dim()
            )));
        }
        let (mut rewards, mut terminated, mut truncated) =
            (vec![0.0; n], vec![false; n], vec![false; n]);
        let (mut last, mut collided, mut distance) =
            (Vec::with_capacity(n), vec![false; n], vec![0.0; n]);
        for i in 0..n {
            let thrust_max = self.envs[i].config().thrust_max;
            let out = self.envs[i].step(obs::thrust([a[(i, 0)], a[(i, 1)]], thrust_max));
            (rewards[i], terminated[i], truncated[i]) = (out.reward, out.terminated, out.truncated);
            (collided[i], distance[i]) = (out.collided, out.target_distance);
            if out.done() {
                last.push(Some(PyArray1::from_slice(
                    py,
                    self.envs[i].observe().for_task(self.task),
                )));
                self.episodes[i] += n as u64;
                self.start(i)?;
            } else {
                last.push(None);
            }
        }
        Ok((
            self.observations(py)?,
            rewards,
            terminated,
            truncated,
            last,
            collided,
            distance,
        ))
    }

    /// The episode each world runs.
    #[getter]
    fn episodes(&self) -> Vec<u64> {
        self.episodes.clone()
    }

    /// SPEC §5's metrics of `act` over episodes 0..episodes of evaluation seed `seed`, the
    /// worlds playing them side by side (world i: episodes i, i + n, …), one call of `act` a
    /// step for every world still playing: `act` takes a float32 batch [m, obs] and gives its
    /// actions [m, 2] in [−1, 1] (an `Actor`'s `act`, a learner's batched policy). Each episode
    /// is recorded and the metrics made by `repro evaluate`'s code (the dict `Simulator.metrics`
    /// gives); an episode's outcome depends on its index alone, so the metrics are those of one
    /// world playing every episode in turn. The worlds are left mid-episode: reset before
    /// stepping them again.
    #[pyo3(signature = (act, episodes, seed = 0))]
    fn evaluate<'py>(
        &mut self,
        py: Python<'py>,
        act: Bound<'py, PyAny>,
        episodes: u64,
        seed: u64,
    ) -> PyResult<Bound<'py, PyDict>> {
        repro_learn::eval::check_episodes(episodes)
            .map_err(|e| PyValueError::new_err(format!("episodes: {e}")))?;
        self.stream = starts_of(seed, "evaluation")?;
        self.seed = seed;
        self.started = false;
        let n = self.envs.len() as u64;
        let mut playing: Vec<(usize, Tally)> = Vec::new();
        for i in 0..n.min(episodes) as usize {
            self.episodes[i] = i as u64;
            self.start(i)?;
            playing.push((i, Tally::new(i as u64)));
        }
        let mut records = Vec::with_capacity(episodes as usize);
        let dim = self.task.obs_dim();
        while !playing.is_empty() {
            let flat: Vec<f32> = playing
                .iter()
                .flat_map(|(i, _)| self.envs[*i].observe().for_task(self.task).to_vec())
                .collect();
            let states = matrix(py, flat, dim)?;
            let out = act.call1((states,))?;
            let actions: PyReadonlyArray2<'py, f32> = out.extract().map_err(|_| {
                // Say what it gave: a shape where it has one, else its type.
                let shape = out
                    .getattr("shape")
                    .and_then(|s| s.str().map(|s| format!("shape {s}")))
                    .unwrap_or_else(|_| {
                        out.get_type()
                            .name()
                            .map(|n| n.to_string())
                            .unwrap_or_default()
                    });
                PyValueError::new_err(format!(
                    "act: finite actions of shape ({}, 2), float32, got {shape}",
                    playing.len()
                ))
            })?;
            let a = actions.as_array();
            if a.dim() != (playing.len(), 2) || !a.iter().all(|x| x.is_finite()) {
                return Err(PyValueError::new_err(format!(
                    "act: finite actions of shape ({}, 2), got shape {:?}",
                    playing.len(),
                    a.dim()
                )));
            }
            let mut still = Vec::with_capacity(playing.len());
            for (row, (i, mut tally)) in playing.into_iter().enumerate() {
                let thrust_max = self.envs[i].config().thrust_max;
                let step = self.envs[i].step(obs::thrust([a[(row, 0)], a[(row, 1)]], thrust_max));
                tally.add(&step);
                if !step.done() {
                    still.push((i, tally));
                    continue;
                }
                records.push(tally.record().clone());
                let next = self.episodes[i] + n;
                if next < episodes {
                    self.episodes[i] = next;
                    self.start(i)?;
                    still.push((i, Tally::new(next)));
                }
            }
            playing = still;
        }
        records.sort_by_key(|r| r.episode);
        metrics_dict(py, &Metrics::of(&records, seed))
    }
}

/// A trained actor (`actor.safetensors`, as `repro train` and `repro run` write it), acting
/// deterministically: `Actor(path).act(states)` gives the actions in [−1, 1]² (tanh outputs;
/// the thrust is a·F_max) of a batch of observations, the forward `repro evaluate` makes.
#[pyclass(module = "repro_gym._repro")]
struct Actor {
    policy: ActorPolicy,
}

#[pymethods]
impl Actor {
    #[new]
    fn new(path: std::path::PathBuf) -> PyResult<Self> {
        let policy = ActorPolicy::load(&path).map_err(|e| {
            // The file and its cause once each (it said "PATH: PATH"); a missing file is
            // Python's FileNotFoundError.
            let message = repro_learn::io::error_chain(&e);
            match &e {
                repro_learn::learn::weights::WeightsError::Io { source, .. }
                    if source.kind() == std::io::ErrorKind::NotFound =>
                {
                    pyo3::exceptions::PyFileNotFoundError::new_err(message)
                }
                _ => PyValueError::new_err(message),
            }
        })?;
        Ok(Self { policy })
    }

    /// The task it was trained on (its observation decides the input).
    #[getter]
    fn task(&self) -> &'static str {
        self.policy.info().task.name()
    }

    /// The world settings its file records (those that change its inputs or how its actions
    /// move the UAV), by field: the keyword arguments of an environment that runs it, as
    /// `repro evaluate` adopts them.
    #[getter]
    fn world(&self) -> std::collections::BTreeMap<&'static str, Setting> {
        settings_of(self.policy.info().world.values())
    }

    /// The actions for `states`, one row each ([n, obs] float32 → [n, 2] float32).
    fn act<'py>(
        &self,
        py: Python<'py>,
        states: PyReadonlyArray2<'py, f32>,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let view = states.as_array();
        let (rows, width) = view.dim();
        let want = self.policy.info().obs_dim;
        if width != want {
            return Err(PyValueError::new_err(format!(
                "the actor reads {want} entries a state ({} task), got {width}",
                self.task()
            )));
        }
        if !view.iter().all(|x| x.is_finite()) {
            return Err(PyValueError::new_err("states must be finite"));
        }
        if rows == 0 {
            return matrix(py, Vec::new(), 2);
        }
        let flat: Vec<f32> = view.iter().copied().collect();
        matrix(py, self.policy.actions(&flat, rows), 2)
    }
}

/// `flat`, row-major, as a numpy array of `cols` columns.
fn matrix(py: Python<'_>, flat: Vec<f32>, cols: usize) -> PyResult<Bound<'_, PyArray2<f32>>> {
    let rows = flat.len() / cols;
    PyArray1::from_vec(py, flat)
        .reshape([rows, cols])
        .map_err(|e| PyValueError::new_err(repro_learn::io::error_chain(&e)))
}

#[pymodule]
fn _repro(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Simulator>()?;
    m.add_class::<Actor>()?;
    m.add_class::<BatchSimulator>()?;
    m.add_class::<StepInfo>()?;
    Ok(())
}
