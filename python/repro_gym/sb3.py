"""Stable-Baselines3 on the batched simulator: ``ReproSB3VecEnv`` is SB3's ``VecEnv`` over
``BatchSimulator``, so ``TD3("MlpPolicy", ReproSB3VecEnv("tracking", 8, world="reference"))``
trains on ``n`` worlds stepped in one call.

    from repro_gym.sb3 import ReproSB3VecEnv      # needs stable-baselines3 (and torch)
    env = ReproSB3VecEnv("tracking", num_envs=8, world="reference")

SB3's conventions, which Gymnasium's vector env (``ReproVectorEnv``) does not follow: a world
whose episode ends restarts in the same step (its returned observation is the new episode's
first; ``info["terminal_observation"]`` is the ended one's last, for the bootstrap), a
time-limit end is ``info["TimeLimit.truncated"]``, and each ended episode's return and length
are ``info["episode"]`` as SB3's ``Monitor`` writes them (its logger reads them). Each info also
has ``collided`` and ``target_distance``. The worlds play the *training* stream of the seed SB3
gives (``model.set_random_seed`` / ``env.seed``; 0 until then): world i plays episodes i, i + n,
i + 2n, ... of it, as ``repro train --seed`` numbers them, so no evaluation episode is trained
on. SB3 seeds each of its envs with seed + i; here one seed names the whole stream.
"""

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from . import BatchSimulator, ReproEnv, world_kwargs


class ReproSB3VecEnv(VecEnv):
    """``num_envs`` worlds of ``task`` (``"search"``, ``"tracking"``, ``"single_stage"``) in a
    profile's world by name and the world settings as keyword arguments, as ``ReproEnv``."""

    def __init__(self, task="tracking", num_envs=8, world=None, **settings):
        if task == "whole_period":
            raise ValueError("the whole period has no vector form: step ReproEnv('whole_period')")
        self.task = task
        self.batch = BatchSimulator(task, int(num_envs), **world_kwargs(world, **settings))
        one = ReproEnv(task, world, **settings)
        self.render_mode = None  # nothing renders; SB3 asks
        super().__init__(int(num_envs), one.observation_space, one.action_space)
        self._stream_seed = 0
        self._actions = None
        self._returns = np.zeros(self.num_envs)
        self._lengths = np.zeros(self.num_envs, dtype=np.int64)

    def reset(self):
        # `seed()` leaves one seed a world (seed + i): the first names the stream.
        if self._seeds[0] is not None:
            self._stream_seed = int(self._seeds[0])
        self._reset_seeds()
        self._reset_options()
        self._returns[:] = 0.0
        self._lengths[:] = 0
        return self.batch.reset(self._stream_seed, "training")

    def step_async(self, actions):
        self._actions = np.asarray(actions, dtype=np.float32).reshape(self.num_envs, 2)

    def step_wait(self):
        obs, rewards, terminated, truncated, last, collided, distance = self.batch.step_autoreset(self._actions)
        rewards = np.asarray(rewards, dtype=np.float32)
        self._returns += rewards
        self._lengths += 1
        dones = np.logical_or(terminated, truncated)
        infos = []
        for i in range(self.num_envs):
            info = {"collided": bool(collided[i]), "target_distance": float(distance[i])}
            if dones[i]:
                info["terminal_observation"] = last[i]
                info["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
                info["episode"] = {"r": float(self._returns[i]), "l": int(self._lengths[i])}
                self._returns[i], self._lengths[i] = 0.0, 0
            infos.append(info)
        return obs, rewards, dones, infos

    def close(self):
        pass

    def get_attr(self, attr_name, indices=None):
        return [getattr(self, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name, value, indices=None):
        setattr(self, attr_name, value)

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        raise AttributeError(f"{method_name}: the worlds are one simulator, not environments with methods")

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False for _ in self._get_indices(indices)]
