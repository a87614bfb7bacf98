#!/usr/bin/env python3
"""How a tracking policy fails: `repro rollout` of evaluation episodes 0..N-1, read step by step.

    scripts/failure_anatomy.py POLICY [--episodes N] [--seed S] [--csv FILE] [-- WORLD FLAGS]

POLICY is an actor (.safetensors) or a scripted policy's name (pursuit, ...). Episode i under
--seed S is the start `repro evaluate --seed S` gives its episode i, so the first N episodes of
an evaluation are the ones read here. WORLD FLAGS (--dt, --proximity-unit, --target-offset-range,
--obstacle-offset-range, ...) go to `repro rollout` as they are; an actor refuses a world that is
not the one it was trained in.

Each episode gets one outcome (SPEC §5's metrics, 20 m, the last 50 steps):
  success       no collision, within 20 m at each of the last 50 steps (Table 6's strict success)
  excursion     within 20 m at some of the last 50 steps, not all (a slip after a turn, say)
  standing off  none of the last 50 steps within 20 m, all within 50 m (a steady offset)
  lost          none of the last 50 within 20 m, some beyond 50 m
  collided      with a wall or an obstacle disc (which is nearer the UAV when it happens), and the
                steps since the target last turned (a bounce off a wall or disc)
It prints a summary table (markdown) and, with --csv, one row per episode, and checks its
counts of successes and collisions against `repro evaluate` over the same episodes.
"""

import argparse
import csv
import math
import os
import re
import subprocess
import sys
import tempfile

NEAR = 20.0  # m, SPEC §5
WINDOW = 50  # steps, SPEC §5
FAR = 50.0  # m: beyond it a failure is "lost" rather than "standing off"
TURN = 0.05  # rad: a change of the target's heading this large between steps is a turn
ARENA = 800.0  # m, SPEC §1
OBSTACLE_RADIUS = 50.0  # m, SPEC §1
OUTCOMES = ["success", "excursion", "standing off", "lost", "collided"]


def heading(row):
    return math.atan2(float(row["target_vy"]), float(row["target_vx"]))


def turned(a, b):
    d = abs(heading(a) - heading(b))
    return min(d, 2 * math.pi - d) > TURN


def read_episode(rows, obstacles):
    """One episode's anatomy from its trace rows (the start row first)."""
    dist = [
        math.hypot(float(r["uav_x"]) - float(r["target_x"]), float(r["uav_y"]) - float(r["target_y"]))
        for r in rows[1:]
    ]
    last = dist[-WINDOW:]
    collided = rows[-1]["collided"] == "1"
    turns = [i for i in range(1, len(rows)) if turned(rows[i - 1], rows[i])]
    out = {
        "steps": len(rows) - 1,
        "last50_min": min(last),
        "last50_mean": sum(last) / len(last),
        "last50_max": max(last),
        "last50_far": sum(1 for d in last if d > NEAR),
        "turns_last50": sum(1 for i in turns if i > len(rows) - 1 - WINDOW),
        "hit": "",
        "since_turn": "",
    }
    run = 0
    out["reached_at"] = ""
    for step, d in enumerate(dist, start=1):
        run = run + 1 if d <= NEAR else 0
        if run == 10:
            out["reached_at"] = step - 9
            break
    if collided:
        x, y = float(rows[-1]["uav_x"]), float(rows[-1]["uav_y"])
        wall = min(x, y, ARENA - x, ARENA - y)
        disc = min((math.hypot(x - ox, y - oy) - OBSTACLE_RADIUS for ox, oy in obstacles), default=math.inf)
        out["hit"] = "wall" if wall <= disc else "obstacle"
        out["since_turn"] = len(rows) - 1 - turns[-1] if turns else ""
        out["outcome"] = "collided"
    elif len(last) == WINDOW and out["last50_far"] == 0:
        out["outcome"] = "success"
    elif out["last50_far"] < len(last):
        out["outcome"] = "excursion"
    elif out["last50_max"] <= FAR:
        out["outcome"] = "standing off"
    else:
        out["outcome"] = "lost"
    return out


def rollout(repro, policy, seed, episode, world, trace):
    cmd = [repro, "rollout", "--task", "tracking", "--policy", policy, "--seed", str(seed),
           "--episode", str(episode), "--trace", trace] + world
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: {done.stderr.strip()}")
    found = re.search(r"obstacles \[(.*?)\]", done.stderr)
    pairs = re.findall(r"\(([-0-9.]+), ([-0-9.]+)\)", found.group(1)) if found else []
    with open(trace, newline="") as f:
        return list(csv.DictReader(f)), [(float(a), float(b)) for a, b in pairs]


def check_against_evaluate(a, world, rows):
    """The reading of the traces must count what `repro evaluate` counts: exit 1 where not."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "metrics.yaml")
        cmd = [a.repro, "evaluate", "--task", "tracking", "--policy", a.policy, "--seed", str(a.seed),
               "--episodes", str(len(rows)), "--out", out] + world
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit(f"{' '.join(cmd)}: {done.stderr.strip()}")
        text = open(out).read()
    count = lambda key: int(re.search(rf"^{key}:\n  count: (\d+)", text, re.M).group(1))  # noqa: E731
    ours = {k: sum(1 for r in rows if r["outcome"] == o) for k, o in
            [("tracking_success", "success"), ("collisions", "collided")]}
    theirs = {k: count(k) for k in ours}
    if ours != theirs:
        sys.exit(f"the traces count {ours}, repro evaluate counts {theirs}: the reading is wrong")
    print(f"\nchecked against repro evaluate: {theirs['tracking_success']} successes and "
          f"{theirs['collisions']} collided of {len(rows)}, as here")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("policy")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--seed", type=int, default=0, help="the evaluation seed (repro evaluate --seed)")
    p.add_argument("--repro", default="target/release/repro")
    p.add_argument("--csv", help="write one row per episode here")
    argv = sys.argv[1:]
    cut = argv.index("--") if "--" in argv else len(argv)
    a = p.parse_args(argv[:cut])
    world = argv[cut + 1 :]
    if a.episodes < 1:
        sys.exit("--episodes: at least 1")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        trace = os.path.join(tmp, "trace.csv")
        for e in range(a.episodes):
            steps, obstacles = rollout(a.repro, a.policy, a.seed, e, world, trace)
            rows.append({"episode": e, **read_episode(steps, obstacles)})
    n = len(rows)
    print(f"{a.policy}: episodes 0..{n - 1} of evaluation seed {a.seed}" + (f", {' '.join(world)}" if world else ""))
    print()
    print("| outcome | episodes | share | last 50 steps: mean distance | steps beyond 20 m | target turns |")
    print("|---|---|---|---|---|---|")
    for o in OUTCOMES:
        of = [r for r in rows if r["outcome"] == o]
        if not of:
            continue
        mean = lambda k: sum(r[k] for r in of) / len(of)  # noqa: E731
        print(f"| {o} | {len(of)} | {100 * len(of) / n:.1f} % | {mean('last50_mean'):.1f} m "
              f"| {mean('last50_far'):.1f} | {mean('turns_last50'):.2f} |")
    hits = [r for r in rows if r["outcome"] == "collided"]
    if hits:
        print()
        walls = sum(1 for r in hits if r["hit"] == "wall")
        soon = sum(1 for r in hits if r["since_turn"] != "" and r["since_turn"] <= 30)
        print(f"collisions: {walls} with a wall, {len(hits) - walls} with an obstacle disc; "
              f"{soon} within 30 steps of a turn of the target")
    check_against_evaluate(a, world, rows)
    if a.csv:
        keys = ["episode", "outcome", "steps", "reached_at", "last50_min", "last50_mean", "last50_max",
                "last50_far", "turns_last50", "hit", "since_turn"]
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
            w.writeheader()
            for r in rows:
                w.writerow({k: (f"{v:.2f}" if isinstance(v, float) else v) for k, v in r.items()})


if __name__ == "__main__":
    main()
