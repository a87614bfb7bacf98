#!/usr/bin/env python3
"""Steps per second of the Python environments against the CLI's simulator, in one run.

    python scripts/bench_python.py [REPRO]    # with repro_gym installed (README, "in Python")

Every figure is world-steps per second on one thread, tracking, random actions:
  cli       `repro evaluate --policy random --threads 1 --batch 64` (the batched simulator and
            the policy, in Rust), its steps from `--out`'s mean episode length
  single    `gymnasium.make("repro/Tracking-v0")`: one step a Python call
  vector    `ReproVectorEnv` with 64 worlds: one call a batch step
and the ratios of the last two to the first. Then (issue 48) the seconds `repro_gym.evaluate`
takes for the reference's DDPG-3C seed 0 on 1,000 episodes on the single env, batched over 64
worlds, and `repro evaluate --threads 1`; and, where stable-baselines3 imports, SB3 TD3's env
steps/s (64-64, batch 256, one torch thread, 6,000 steps after 1,000 of warm-up) on the single
env and on `repro_gym.sb3.ReproSB3VecEnv` with 8 worlds.
"""
import pathlib
import re
import subprocess
import sys
import tempfile
import time

import gymnasium
import numpy as np

import repro_gym

ROOT = pathlib.Path(__file__).resolve().parent.parent
REPRO = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "target" / "debug" / "repro")
STEPS = 200_000


def cli():
    episodes = 2000
    with tempfile.TemporaryDirectory() as d:
        out = pathlib.Path(d) / "m.yaml"
        start = time.perf_counter()
        subprocess.run(
            [REPRO, "evaluate", "--task", "tracking", "--policy", "random", "--episodes", str(episodes),
             "--threads", "1", "--batch", "64", "--out", str(out)],
            check=True, capture_output=True,
        )
        wall = time.perf_counter() - start
        mean_steps = float(re.search(r"^mean_steps: ([0-9.e]+)$", out.read_text(), re.M).group(1))
    return episodes * mean_steps / wall


def single():
    env = gymnasium.make("repro/Tracking-v0")
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, size=(STEPS, 2)).astype(np.float32)
    env.reset(seed=0)
    start = time.perf_counter()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    return STEPS / (time.perf_counter() - start)


def vector(n=64):
    env = repro_gym.ReproVectorEnv("tracking", num_envs=n)
    rng = np.random.default_rng(0)
    batches = STEPS // n
    actions = rng.uniform(-1, 1, size=(batches, n, 2)).astype(np.float32)
    env.reset(seed=0)
    start = time.perf_counter()
    for a in actions:
        env.step(a)
    return batches * n / (time.perf_counter() - start)


def timed(f):
    start = time.perf_counter()
    out = f()
    return out, time.perf_counter() - start


def evaluation(episodes=1000):
    """Seconds to evaluate a committed actor: single env, batched, the CLI; and whether the
    two Python forms give the same metrics."""
    path = next((ROOT / "results" / "reference" / "runs").glob("tracking-ddpg3c-s0-*")) / "actor.safetensors"
    actor = repro_gym.Actor(str(path))
    world = {**actor.world, "proximity_unit": 200.0}
    env = repro_gym.ReproEnv("tracking", **world)
    one, t_one = timed(lambda: repro_gym.evaluate(env, lambda o: actor.act(o[None])[0], episodes))
    vec = repro_gym.ReproVectorEnv("tracking", 64, **world)
    many, t_many = timed(lambda: repro_gym.evaluate(vec, actor.act, episodes))
    cli_args = [REPRO, "evaluate", "--task", "tracking", "--policy", str(path), "--episodes",
                str(episodes), "--proximity-unit", "200", "--threads", "1"]
    _, t_cli = timed(lambda: subprocess.run(cli_args, check=True, capture_output=True))
    print(f"evaluate {episodes} episodes: single env {t_one:.2f} s, 64 worlds {t_many:.2f} s, "
          f"repro evaluate --threads 1 {t_cli:.2f} s; same metrics: {one == many}")


def sb3(steps=6000):
    try:
        import stable_baselines3
        import torch
    except ImportError:
        print("sb3: stable-baselines3 not installed, skipped")
        return
    from repro_gym.sb3 import ReproSB3VecEnv

    torch.set_num_threads(1)

    def rate(env):
        model = stable_baselines3.TD3("MlpPolicy", env, learning_starts=1000, batch_size=256, seed=0,
                                      device="cpu", policy_kwargs={"net_arch": [64, 64]})
        _, t = timed(lambda: model.learn(total_timesteps=steps))
        return steps / t

    one = rate(repro_gym.ReproEnv("tracking", world="reference"))
    many = rate(ReproSB3VecEnv("tracking", 8, world="reference"))
    print(f"SB3 TD3 env steps/s: single env {one:,.0f}, 8 worlds {many:,.0f} ({many / one:.1f} x; "
          "one gradient step per 8 env steps there)")


if __name__ == "__main__":
    rates = {"cli": cli(), "single": single(), "vector (64 worlds)": vector()}
    for name, rate in rates.items():
        print(f"{name:20s} {rate:12,.0f} steps/s   {rate / rates['cli']:.3f} x cli")
    evaluation()
    sb3()
