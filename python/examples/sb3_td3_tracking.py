"""Stable-Baselines3's TD3 on the paper's tracking task, evaluated with the project's metrics.

    python3 -m venv work/sb3 && work/sb3/bin/pip install ./python stable-baselines3
    work/sb3/bin/python python/examples/sb3_td3_tracking.py --steps 5000 --episodes 100

Trains SB3's TD3 (64-64 networks, batch 256, gamma 0.95: the reference profile's learner
settings) in the reference profile's world (``world="reference"``) for ``--steps`` env steps on
the training stream of ``--seed`` (``reset``'s default: never an evaluation episode), then
evaluates its deterministic policy on episodes 0..N of evaluation seed 0, the episodes
every ``repro evaluate --seed 0`` policy is compared on, with ``repro_gym.evaluate`` (the
project's code for SPEC section 5's metrics). The last line compares the committed reference
TD3 actor (seed 0, 400k steps) on the same episodes. A few thousand steps learn little: this
shows the wiring, not a result.
"""

import argparse
import pathlib

import gymnasium
import numpy as np
import repro_gym
from stable_baselines3 import TD3
from stable_baselines3.common.noise import NormalActionNoise

ROOT = pathlib.Path(__file__).resolve().parents[2]


def summary(name, m):
    rate = lambda k: f"{100 * m[k]['rate']:.1f} %"
    return (
        f"{name:<22} collisions {rate('collisions'):>7}  tracking success {rate('tracking_success'):>7}  "
        f"reached safely {rate('reached_safely'):>7}  mean return {m['mean_return']:9.2f}"
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5000, help="training env steps")
    parser.add_argument("--episodes", type=int, default=100, help="evaluation episodes")
    parser.add_argument("--seed", type=int, default=0, help="training seed (SB3's and the starts')")
    args = parser.parse_args()

    env = gymnasium.make("repro/Tracking-v0", world="reference")
    env.reset(seed=args.seed)
    model = TD3(
        "MlpPolicy",
        env,
        learning_rate=1e-3,
        buffer_size=100_000,
        learning_starts=min(1000, args.steps // 2),
        batch_size=256,
        gamma=0.95,
        action_noise=NormalActionNoise(np.zeros(2), 0.1 * np.ones(2)),
        policy_kwargs={"net_arch": [64, 64]},
        seed=args.seed,
        verbose=0,
    )
    model.learn(total_timesteps=args.steps)

    evaluation = gymnasium.make("repro/Tracking-v0", world="reference")
    learned = repro_gym.evaluate(
        evaluation, lambda o: model.predict(o, deterministic=True)[0], args.episodes
    )
    print(summary(f"SB3 TD3, {args.steps} steps", learned))
    runs = sorted((ROOT / "results" / "reference" / "runs").glob("tracking-td3-s0-*"))
    if runs:
        actor = repro_gym.Actor(str(runs[0] / "actor.safetensors"))
        committed = repro_gym.evaluate(evaluation, lambda o: actor.act(o[None, :])[0], args.episodes)
        print(summary("repro TD3, 400k steps", committed))


if __name__ == "__main__":
    main()
