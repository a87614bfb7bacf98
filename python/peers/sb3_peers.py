"""Stable-Baselines3's learners in the paper's world: the peer runs of experiments/peers/sb3.yaml.

    python3 -m venv work/sb3 && work/sb3/bin/pip install ./python stable-baselines3 pyyaml \\
        --extra-index-url https://download.pytorch.org/whl/cpu      # a CPU torch, not 5 GB of CUDA
    work/sb3/bin/python python/peers/sb3_peers.py --learner td3 --seed 0  # 400k steps, ~30-45 min, one core
    target/release/repro peers                                       # evaluate, adopt and lock

Trains one (learner, seed) of the manifest in its profile's world on the *training* stream of
the seed: the k-th episode SB3 plays starts as episode k of ``repro train --seed S`` does, so no
evaluation episode is ever trained on (``repro peers`` scores the actor on the profile's
evaluation episodes). The learner's settings are the manifest's, passed to SB3 as they are
written (``action_noise_sigma`` becomes a ``NormalActionNoise``, ``net_arch`` the policy's), and
torch runs on one thread.

A checkpoint (the model, its replay buffer, how far the stream is) is written every
``--checkpoint-every`` steps under ``work/peers/<manifest's name>/<learner>-s<seed>/checkpoint/``, each file
atomically; a killed run started again resumes from it. A resumed run is not the one an unbroken
run would have been (SB3 does not save its random generators' states; the episode in progress
at the checkpoint is dropped and the next one starts), so ``made.yaml`` lists the steps it
resumed at. At the end it writes what ``repro peers`` adopts, beside the checkpoint:

    weights.safetensors  the deterministic actor's layers in repro's names and layout (TD3's and
                         DDPG's actor; SAC's mean, whose tanh is the action), no metadata: repro
                         writes the actor file with its world and the spec it was made by
    episodes.csv         every training episode, in repro's episodes.csv columns
    made.yaml            the learner, seed, steps, world, library versions, CPU, wall time and
                         the steps it resumed at

SB3's training is not bit-exact across CPUs (nor across torch builds); the evaluation of its
actor by repro is.
"""

import argparse
import json
import os
import pathlib
import platform
import struct
import sys
import time

import gymnasium
import numpy as np
import yaml

import repro_gym

ROOT = pathlib.Path(__file__).resolve().parents[2]
MANIFEST = ROOT / "experiments" / "peers" / "sb3.yaml"
EPISODE_COLUMNS = "step,return,length,collided,coverage,final_distance"


def write_atomic(path, data):
    """``data`` (bytes or str) at ``path`` through a temporary file and a rename."""
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


class TrainingStarts(gymnasium.Wrapper):
    """The seed's training stream, episode after episode, whatever seed SB3 resets with; and each
    finished episode as a row of repro's episodes.csv."""

    def __init__(self, env, seed, episode=0, steps=0):
        super().__init__(env)
        self.stream_seed, self.episode, self.steps = seed, episode, steps
        self.rows, self._return, self._length = [], 0.0, 0

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=self.stream_seed, options={"episode": self.episode})
        self.episode += 1
        self._return, self._length = 0.0, 0
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.steps += 1
        self._return += float(reward)
        self._length += 1
        if terminated or truncated:
            self.rows.append(
                f"{self.steps},{self._return!r},{self._length},{int(info['collided'])},"
                f"{info['coverage']!r},{info['target_distance']!r}"
            )
        return obs, reward, terminated, truncated, info


def load_manifest(path):
    with open(path) as f:
        manifest = yaml.safe_load(f)
    for field in ("profile", "beside", "task", "steps", "seeds", "learners"):
        if field not in manifest:
            sys.exit(f"{path}: {field}: missing")
    return manifest


def model_of(learner, settings, env, seed):
    """The SB3 model of ``learner`` (the manifest's entry) with its settings."""
    import stable_baselines3
    from stable_baselines3.common.noise import NormalActionNoise

    kwargs = dict(settings)
    kwargs["policy_kwargs"] = {"net_arch": list(kwargs.pop("net_arch"))}
    sigma = kwargs.pop("action_noise_sigma", None)
    if sigma is not None:
        kwargs["action_noise"] = NormalActionNoise(np.zeros(2), sigma * np.ones(2))
    cls = getattr(stable_baselines3, learner["class"])
    return cls("MlpPolicy", env, seed=seed, verbose=0, device="cpu", **kwargs)


def actor_layers(model, learner):
    """The deterministic actor's linear layers, first to last: (weight [out, in], bias)."""
    import torch

    if learner["class"] == "SAC":
        linears = [m for m in model.actor.latent_pi if isinstance(m, torch.nn.Linear)]
        linears.append(model.actor.mu)
    else:
        linears = [m for m in model.actor.mu if isinstance(m, torch.nn.Linear)]
    return [(m.weight.detach().numpy(), m.bias.detach().numpy()) for m in linears]


def safetensors_bytes(layers):
    """repro's actor tensors (``l{i}.weight`` [out, in], ``l{i}.bias``) as a safetensors file."""
    header, blobs, offset = {}, [], 0
    tensors = []
    for i, (w, b) in enumerate(layers):
        tensors += [(f"l{i}.bias", b), (f"l{i}.weight", w)]
    for name, t in sorted(tensors):
        data = np.ascontiguousarray(t, dtype="<f4").tobytes()
        header[name] = {"dtype": "F32", "shape": list(t.shape), "data_offsets": [offset, offset + len(data)]}
        blobs.append(data)
        offset += len(data)
    text = json.dumps(header, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 8)
    return struct.pack("<Q", len(text)) + text + b"".join(blobs)


def versions():
    import stable_baselines3
    import torch

    return {
        "stable_baselines3": str(stable_baselines3.__version__),
        "torch": str(torch.__version__),
        "numpy": str(np.__version__),
        "gymnasium": str(gymnasium.__version__),
        "python": platform.python_version(),
    }


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--learner", required=True, help="a learner of the manifest: td3, ddpg, sac")
    parser.add_argument("--seed", type=int, required=True, help="a seed of the manifest")
    parser.add_argument("--manifest", type=pathlib.Path, default=MANIFEST)
    parser.add_argument("--out", type=pathlib.Path, default=ROOT / "work" / "peers")
    parser.add_argument("--checkpoint-every", type=int, default=40000, help="steps between checkpoints")
    parser.add_argument("--steps", type=int, help="train this many steps instead of the manifest's (a trial; repro peers refuses it)")
    args = parser.parse_args()

    manifest = load_manifest(args.manifest)
    learners = manifest["learners"]
    if args.learner not in learners:
        sys.exit(f"{args.manifest}: learners: no learner {args.learner!r} (the learners are {', '.join(learners)})")
    if args.seed not in manifest["seeds"]:
        sys.exit(f"{args.manifest}: seeds: {args.seed} is not among {manifest['seeds']}")
    learner = learners[args.learner]
    steps = args.steps or int(manifest["steps"])
    if args.checkpoint_every <= 0:
        sys.exit(f"--checkpoint-every {args.checkpoint_every}: a positive number of steps")

    import torch

    torch.set_num_threads(1)
    # A peers manifest's store is named by its file: experiments/peers/sb3.yaml, results/sb3/.
    folder = args.out / args.manifest.stem / f"{args.learner}-s{args.seed}"
    ckpt = folder / "checkpoint"
    ckpt.mkdir(parents=True, exist_ok=True)
    if (folder / "made.yaml").exists():
        print(f"{folder}: already trained (made.yaml); remove the folder to train it again")
        return

    state_file = ckpt / "state.json"
    state = {"steps": 0, "episode": 0, "wall_seconds": 0.0, "resumed_at": [], "rows": 0}
    if state_file.exists():
        state = json.loads(state_file.read_text())
    env = TrainingStarts(
        repro_gym.ReproEnv(manifest["task"], world=manifest["profile"]), args.seed, state["episode"], state["steps"]
    )
    csv = folder / "episodes.partial.csv"
    if state["steps"]:
        # The rows up to the checkpoint; the episodes after it are trained again.
        env.rows = csv.read_text().splitlines()[1 : 1 + state["rows"]]
        import stable_baselines3

        cls = getattr(stable_baselines3, learner["class"])
        model = cls.load(ckpt / "model.zip", env=env, device="cpu")
        model.load_replay_buffer(ckpt / "replay.pkl")
        state["resumed_at"].append(state["steps"])
        print(f"{folder}: resuming at step {state['steps']} of {steps}", flush=True)
    else:
        model = model_of(learner, learner["settings"], env, args.seed)

    started = time.monotonic()

    def checkpoint():
        state.update(
            steps=model.num_timesteps,
            episode=env.episode,
            rows=len(env.rows),
            wall_seconds=state["wall_seconds"] + time.monotonic() - started,
        )
        write_atomic(csv, "\n".join([EPISODE_COLUMNS, *env.rows]) + "\n")
        for name, save in (("model.zip", model.save), ("replay.pkl", model.save_replay_buffer)):
            tmp = ckpt / f"tmp-{name}"
            save(tmp)
            os.replace(tmp, ckpt / name)
        write_atomic(state_file, json.dumps(state))

    while model.num_timesteps < steps:
        chunk = min(args.checkpoint_every - model.num_timesteps % args.checkpoint_every, steps - model.num_timesteps)
        t0, s0 = time.monotonic(), model.num_timesteps
        model.learn(total_timesteps=chunk, reset_num_timesteps=False)
        checkpoint()
        started = time.monotonic()
        rate = (model.num_timesteps - s0) / max(time.monotonic() - t0, 1e-9)
        recent = [float(r.split(",")[1]) for r in env.rows[-50:]]
        print(
            f"{args.learner} s{args.seed}: step {model.num_timesteps} of {steps} "
            f"({100 * model.num_timesteps // steps} %), {rate:.0f} steps/s, "
            f"recent return {np.mean(recent) if recent else float('nan'):.1f}",
            flush=True,
        )

    write_atomic(folder / "weights.safetensors", safetensors_bytes(actor_layers(model, learner)))
    write_atomic(folder / "episodes.csv", "\n".join([EPISODE_COLUMNS, *env.rows]) + "\n")
    made = {
        "learner": args.learner,
        "seed": args.seed,
        "steps": int(model.num_timesteps),
        "library": learner["library"],
        "version": versions()["stable_baselines3"],
        "world": repro_gym.world_kwargs(manifest["profile"]),
        "versions": versions(),
        "cpu_model": cpu_model(),
        "threads": 1,
        "wall_seconds": round(state["wall_seconds"], 1),
        "resumed_at": state["resumed_at"],
    }
    write_atomic(folder / "made.yaml", yaml.safe_dump(made, sort_keys=False))
    print(f"{folder}: trained; `repro peers` adopts it", flush=True)


if __name__ == "__main__":
    main()
