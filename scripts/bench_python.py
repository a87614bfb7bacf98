#!/usr/bin/env python3
"""Steps per second of the Python environments against the CLI's simulator, in one run.

    python scripts/bench_python.py [REPRO]    # with repro_gym installed (README, "in Python")

Every figure is world-steps per second on one thread, tracking, random actions:
  cli       `repro evaluate --policy random --threads 1 --batch 64` (the batched simulator and
            the policy, in Rust), its steps from `--out`'s mean episode length
  single    `gymnasium.make("repro/Tracking-v0")`: one step a Python call
  vector    `ReproVectorEnv` with 64 worlds: one call a batch step
and the ratios of the last two to the first.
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


if __name__ == "__main__":
    rates = {"cli": cli(), "single": single(), "vector (64 worlds)": vector()}
    for name, rate in rates.items():
        print(f"{name:20s} {rate:12,.0f} steps/s   {rate / rates['cli']:.3f} x cli")
