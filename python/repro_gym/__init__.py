"""The paper's world in Python: Gymnasium environments that are the repro simulator, bit for bit.

    import gymnasium, repro_gym
    env = gymnasium.make("repro/Tracking-v0", world="reference")   # the reference profile's world
    obs, info = env.reset(seed=0, options={"episode": 3})   # repro rollout --seed 0 --episode 3

The four tasks of Liu, Wei & Liu, Drones 2024, 8, 544 (docs/SPEC.md of the repository):
``repro/Search-v0`` (coverage, 6 observations), ``repro/Tracking-v0`` (holding a moving target,
10 observations, full perception as in the paper's tracking training),
``repro/SingleStage-v0`` (the single-stage baseline: find and hold the target, 10 observations,
sensor-limited) and ``repro/WholePeriod-v0`` (Table 7 and Figures 9-10: find, then hold the
target, 1000 steps, reward 0; the observation is a ``Dict`` of both stage states and
``target_sensed``, which ``TwoStage`` switches on, as the paper's Figure 4 does).

Observation: SPEC section 2, each component two entries (``observation_components``):
p_UAV = 2p/800 - 1 and v_UAV = v/v_max in [-1, 1]; d_target, v_target and d_obs in [0, 1]
(d_target and d_obs read (1, 1) when nothing is sensed, v_target (0, 0)). Action: the actor's tanh output a in [-1, 1]^2; the thrust is
a * 400 N. Rewards and ends: SPEC section 3 (terminated on a collision, and in search on 95 %
coverage; truncated at the step limit: 500 steps for search and tracking, 1000 for
single-stage).

Every world setting is a keyword argument named as ``repro world`` lists it
(``Simulator.world_settings()``): ``proximity_unit``, ``target_offset_range``,
``obstacle_offset_range``, ``obstacle_reading`` (``"nearest"``, ``"per_axis"`` or ``"discs"``),
``dt``, ``target_spawn_within``, ``collision_reward``, ``braking_reward``. ``world="reference"`` takes a profile's world by name (the repository's
``experiments/profiles/profiles.yaml``, ``Simulator.profile_worlds()``), the settings given
beside it over it. An unknown name or an out-of-range value is a ``ValueError``.

``reset(seed=S, options={"episode": E})`` gives the start of episode E of seed S's *training*
stream, the episodes ``repro train --seed S`` trains on; ``options={"stream": "evaluation"}``
plays the evaluation stream instead, the starts ``repro rollout --seed S --episode E``, ``repro
evaluate --seed S`` and ``evaluate`` below use. The two never share a start, so a learner trained
on the default episodes is scored on episodes it never saw. Without an episode, a seed restarts
at its episode 0 and each further reset takes the next one.
``reset(options={"scenario": PATH})`` starts the fixed scenario of a YAML file (``repro rollout
--scenario``'s format), validated against the world; its task must be the environment's.
``options={"scenario": DICT}`` starts one given by its values (the same fields: ``uav``
position and velocity, ``target`` position, heading and speed, ``obstacles``, ``max_steps``);
``scenario_of(env)`` reads the current episode's start, obstacles included, in that form.

A trained actor acts from Python: ``actor = Actor("results/reference/runs/…/actor.safetensors")``,
``actor.act(states)`` for a [n, obs] float32 batch gives its [n, 2] actions, ``evaluate(env,
lambda o: actor.act(o[None])[0], 1000)`` its metrics as ``repro evaluate`` gives them, and
``actor.world`` is the world its file records, the keyword arguments of an environment that runs
it (``repro evaluate`` adopts the same; a file written before issue 48 does not record the unit
of r_pro: give ``proximity_unit`` for its returns).
"""

import operator

import gymnasium
import numpy as np
from gymnasium import spaces

from ._repro import Actor as _Actor, BatchSimulator, Simulator, StepInfo

__all__ = [
    "Actor", "BatchSimulator", "ReproEnv", "ReproVectorEnv", "Simulator", "StepInfo", "TASKS", "TwoStage", "evaluate", "scenario_of", "world_kwargs",
]

# Gymnasium's ids, and the simulator's task names.
TASKS = {
    "repro/Search-v0": "search",
    "repro/Tracking-v0": "tracking",
    "repro/SingleStage-v0": "single_stage",
    "repro/WholePeriod-v0": "whole_period",
}


def world_kwargs(world=None, **settings):
    """The world settings of an environment: a profile's world by name (``world="reference"``),
    the ``settings`` given beside it over it: numbers as floats, a reading's name as given."""
    merged = {}
    if world is not None:
        worlds = Simulator.profile_worlds()
        if not isinstance(world, str) or world not in worlds:
            raise ValueError(f"world={_clip(world)}: expected a profile's name, one of {', '.join(worlds)}")
        merged.update(worlds[world])
    merged.update(settings)
    return {k: v if isinstance(v, str) else float(v) for k, v in merged.items()}


def _clip(value, limit=200):
    """A value as an error message shows it: its repr, at most ``limit`` characters."""
    text = repr(value)
    return text if len(text) <= limit else f"{text[:limit]}… ({len(text)} characters)"


def _index(name, value):
    """``value`` as a whole number >= 0 (an int or a numpy integer; 1.5 is refused, not truncated)."""
    try:
        i = operator.index(value)
    except TypeError:
        raise TypeError(f"{name} must be a whole number, got {_clip(value)}") from None
    if i < 0:
        raise ValueError(f"{name} must be >= 0, got {i}")
    return i


class Actor:
    """A trained actor (an ``actor.safetensors`` of the store): ``act(states)`` gives the
    deterministic action of each state, ``task`` the task it was trained on, ``world`` the world
    settings its file records (the keyword arguments of an environment that runs it)."""

    def __init__(self, path):
        self._actor = _Actor(path)

    @property
    def task(self):
        return self._actor.task

    @property
    def world(self):
        return self._actor.world

    @property
    def obs_dim(self):
        return 6 if self.task == "search" else 10

    def act(self, states):
        """The actions, in [-1, 1]^2, for ``states``: one state (shape [obs]) gives one action
        (shape [2]), a batch (shape [n, obs], n >= 0) one row each; any real dtype is read as
        float32."""
        try:
            a = np.asarray(states, dtype=np.float32)
        except (TypeError, ValueError) as e:
            raise TypeError(f"states: an array of numbers, got {_clip(states)}") from e
        if a.ndim == 1:
            return self.act(a[None, :])[0]
        if a.ndim != 2 or a.shape[1] != self.obs_dim:
            raise ValueError(
                f"states: shape [n, {self.obs_dim}] or [{self.obs_dim}] ({self.task} task), got {list(a.shape)}"
            )
        return self._actor.act(np.ascontiguousarray(a))


def _box(task):
    low, high = Simulator.observation_bounds(task)
    return spaces.Box(low=np.array(low, dtype=np.float32), high=np.array(high, dtype=np.float32), dtype=np.float32)


class ReproEnv(gymnasium.Env):
    """One world of one task (``"search"``, ``"tracking"``, ``"single_stage"`` or
    ``"whole_period"``), with a profile's world by name and the world settings as keyword
    arguments."""

    metadata = {"render_modes": []}

    def __init__(self, task="tracking", world=None, **settings):
        self.task = task
        self.sim = Simulator(task, **world_kwargs(world, **settings))
        if task == "whole_period":
            self.observation_space = spaces.Dict(
                {"search": _box("search"), "tracking": _box("tracking"), "target_sensed": spaces.Discrete(2)}
            )
        else:
            self.observation_space = _box(task)
        self.action_space = spaces.Box(low=-1.0, high=1.0, shape=(2,), dtype=np.float32)
        self._seed = 0
        self._episode = 0

    OPTIONS = ("episode", "scenario", "stream")

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        options = options or {}
        unknown = sorted(set(options) - set(self.OPTIONS))
        if unknown:
            raise ValueError(f"options: {', '.join(map(_clip, unknown))}: not an option (the options are {', '.join(self.OPTIONS)})")
        if seed is not None:
            self._seed, self._episode = _index("seed", seed), 0
        if "scenario" in options:
            scenario = options["scenario"]
            if isinstance(scenario, dict):
                obs = self.sim.reset_to_start(**_start_kwargs(scenario))
                return self._observed(obs), {"scenario": scenario}
            obs = self.sim.reset_to_scenario(str(scenario))
            return self._observed(obs), {"scenario": str(scenario)}
        if "episode" in options:
            self._episode = _index("options['episode']", options["episode"])
        stream = options.get("stream", "training")
        obs = self.sim.reset(self._seed, self._episode, stream)
        info = {"seed": self._seed, "episode": self._episode, "stream": stream}
        self._episode += 1
        return self._observed(obs), info

    def step(self, action):
        a = np.asarray(action, dtype=np.float32)
        if a.shape != (2,):
            raise ValueError(f"action: shape [2], got {list(a.shape)}")
        obs, reward, terminated, truncated, info = self.sim.step(float(a[0]), float(a[1]))
        return self._observed(obs), reward, terminated, truncated, _info(info)

    def _observed(self, obs):
        """The task's observation: in the whole period, both stage states and the switch."""
        if self.task != "whole_period":
            return obs
        search, tracking, sensed = self.sim.observation_parts()
        return {"search": search, "tracking": tracking, "target_sensed": int(sensed)}


# A start's fields, as a scenario file writes them (repro rollout --scenario's format).
_START = {"uav": ("position", "velocity"), "target": ("position", "heading", "speed")}


def _start_kwargs(scenario):
    """``Simulator.reset_to_start``'s arguments from a scenario dict (a scenario file's fields)."""
    unknown = sorted(set(scenario) - {"uav", "target", "obstacles", "max_steps", "task"})
    if unknown:
        raise ValueError(f"scenario: {', '.join(map(_clip, unknown))}: not a field (the fields are uav, target, obstacles, max_steps)")
    kwargs = {}
    for body, fields in _START.items():
        part = scenario.get(body)
        if not isinstance(part, dict):
            raise ValueError(f"scenario: {body}: a dict of {', '.join(fields)}")
        bad = sorted(set(part) - set(fields))
        if bad:
            raise ValueError(f"scenario: {body}.{_clip(bad[0])}: not a field (its fields are {', '.join(fields)})")
        for field in fields:
            if field in part:
                value = part[field]
                kwargs[f"{body}_{field}"] = float(value) if field in ("heading", "speed") else [float(v) for v in value]
    for body, field in (("uav", "position"), ("target", "position"), ("target", "heading")):
        if f"{body}_{field}" not in kwargs:
            raise ValueError(f"scenario: {body}.{field}: missing")
    kwargs["obstacles"] = [[float(x), float(y)] for x, y in scenario.get("obstacles", [])]
    if "max_steps" in scenario:
        kwargs["max_steps"] = _index("scenario: max_steps", scenario["max_steps"])
    return kwargs


def scenario_of(env):
    """The environment's state as a scenario (the fields of a scenario file): the UAV's and the
    target's positions and velocities as they are now, and the episode's obstacle centres.
    Right after ``reset`` it is the episode's start: ``env.reset(options={"scenario":
    scenario_of(env)})`` plays it again, and a changed copy plays another start, no file needed."""
    sim = getattr(env, "unwrapped", env).sim
    ux, uy, uvx, uvy, tx, ty, tvx, tvy = sim.state()
    return {
        "uav": {"position": [ux, uy], "velocity": [uvx, uvy]},
        "target": {"position": [tx, ty], "heading": float(np.arctan2(tvy, tvx)), "speed": float(np.hypot(tvx, tvy))},
        "obstacles": [list(c) for c in sim.obstacles()],
    }


def evaluate(env, act, episodes, seed=0):
    """SPEC section 5's metrics of ``act`` over episodes 0..episodes of evaluation seed ``seed``
    of ``env``: the episodes every ``repro evaluate --seed`` policy is compared on, each episode
    recorded and the metrics made by repro's own code. A dict as metrics.yaml writes it (rates
    as {count, of, rate, low, high}).

    ``env`` a ``ReproEnv`` (or what ``gymnasium.make`` gives): ``act`` maps one observation to
    an action in [-1, 1]^2 (an ``Actor``'s, a ``TwoStage``'s, any learner's). ``env`` a
    ``ReproVectorEnv`` (``gymnasium.make_vec``): ``act`` maps a batch [m, obs] to actions
    [m, 2] (``actor.act``, ``lambda o: model.predict(o, deterministic=True)[0]``), one call a
    step for all its worlds at once, tens of times faster; the metrics are the same. The vector
    env is left mid-episode (reset it before stepping)."""
    episodes = _index("episodes", episodes)
    if episodes == 0:
        raise ValueError("episodes must be >= 1: the metrics of no episode are not defined")
    vector = getattr(env, "batch", None)
    if isinstance(vector, BatchSimulator):
        seed = _index("seed", seed)
        return vector.evaluate(lambda o: np.asarray(act(o), dtype=np.float32), episodes, seed)
    env = getattr(env, "unwrapped", env)
    if not hasattr(env, "sim"):
        raise TypeError(f"env: a ReproEnv (or what gymnasium.make gives for a repro id), got {type(env).__name__}")
    env.sim.clear_records()
    for e in range(episodes):
        obs, _ = env.reset(seed=seed, options={"episode": e, "stream": "evaluation"})
        done = False
        while not done:
            obs, _, terminated, truncated, _ = env.step(act(obs))
            done = terminated or truncated
    return env.sim.metrics(seed)


class TwoStage:
    """The two-stage controller of the paper's Figure 4 (repro's ``policy::TwoStage``) over a
    ``repro/WholePeriod-v0`` observation: the search actor acts while the target is not sensed,
    the tracking actor once it is. ``act(obs)`` gives the action in [-1, 1]^2."""

    def __init__(self, search, tracking):
        if (search.task, tracking.task) != ("search", "tracking"):
            raise ValueError(f"a search actor and a tracking actor, got {search.task} and {tracking.task}")
        self.search, self.tracking = search, tracking

    def act(self, obs):
        if obs["target_sensed"]:
            return self.tracking.act(obs["tracking"][None, :])[0]
        return self.search.act(obs["search"][None, :])[0]


class ReproVectorEnv(gymnasium.vector.VectorEnv):
    """``num_envs`` worlds of one task stepped in one call to the simulator (Gymnasium's
    ``VectorEnv``, next-step autoreset): world i runs episodes i, i + n, i + 2n, ... of the seed
    it was reset with, each the start ``ReproEnv`` gives that (seed, episode)."""

    metadata = {"autoreset_mode": gymnasium.vector.AutoresetMode.NEXT_STEP}

    def __init__(self, task="tracking", num_envs=8, world=None, **settings):
        if task == "whole_period":
            raise ValueError("the whole period has no vector form: step ReproEnv('whole_period')")
        self.task = task
        self.num_envs = int(num_envs)
        self.batch = BatchSimulator(task, self.num_envs, **world_kwargs(world, **settings))
        one = ReproEnv(task, world, **settings)
        self.single_observation_space = one.observation_space
        self.single_action_space = one.action_space
        self.observation_space = gymnasium.vector.utils.batch_space(one.observation_space, self.num_envs)
        self.action_space = gymnasium.vector.utils.batch_space(one.action_space, self.num_envs)
        self._seed = 0

    def reset(self, *, seed=None, options=None):
        options = dict(options or {})
        stream = options.pop("stream", "training")
        if options:
            raise ValueError(
                f"options: the vector form takes only 'stream' (got {', '.join(map(_clip, options))}): "
                "world i plays episodes i, i + n, ... of the seed; step ReproEnv for a given episode or scenario"
            )
        if seed is not None:
            self._seed = _index("seed", seed)
        obs = self.batch.reset(self._seed, stream)
        return obs, {"episode": np.array(self.batch.episodes)}

    def step(self, actions):
        a = np.asarray(actions, dtype=np.float32)
        if a.shape != (self.num_envs, 2):
            raise ValueError(f"actions: shape [{self.num_envs}, 2], one row a world, got {list(a.shape)}")
        obs, rewards, terminated, truncated, restarted = self.batch.step(a)
        info = {"episode": np.array(self.batch.episodes), "restarted": np.array(restarted)}
        return obs, np.array(rewards), np.array(terminated), np.array(truncated), info


def _info(info):
    return {
        "collided": info.collided,
        "target_sensed": info.target_sensed,
        "target_distance": info.target_distance,
        "coverage": info.coverage,
        "steps": info.steps,
        "force": (info.force_x, info.force_y),
    }


# The whole period is evaluation (a ``Dict`` observation for a two-stage controller): no vector
# form; the three training tasks have one.
def _fixed_task(cls, task):
    """An entry point whose id fixes the task: ``gymnasium.make("repro/Tracking-v0",
    task="search")`` is an error, not a search environment."""

    def make(*args, **kwargs):
        given = kwargs.pop("task", task)
        if given != task:
            raise ValueError(f"task={_clip(given)}: this id's task is {task!r}")
        # gymnasium.make_vec hands the spec's step limit on; the simulator applies its own.
        limit = kwargs.pop("max_episode_steps", None)
        if limit not in (None, MAX_EPISODE_STEPS[task]):
            raise ValueError(f"max_episode_steps={_clip(limit)}: a {task} episode is {MAX_EPISODE_STEPS[task]} steps")
        return cls(task, *args, **kwargs)

    return make


# Each task's step limit (SPEC section 3), which the environment applies itself.
MAX_EPISODE_STEPS = {"search": 500, "tracking": 500, "single_stage": 1000, "whole_period": 1000}

for _id, _task in TASKS.items():
    gymnasium.register(
        id=_id,
        entry_point=_fixed_task(ReproEnv, _task),
        vector_entry_point=None if _task == "whole_period" else _fixed_task(ReproVectorEnv, _task),
        max_episode_steps=MAX_EPISODE_STEPS[_task],
    )
