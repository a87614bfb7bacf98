#!/usr/bin/env python3
"""Issue 46's decision rule (docs/LEARNING.md, "What the UAV sees"), applied to the study's rows.

    python3 scripts/study_rule.py results/study/study.csv

For each arm (a variant stem ending in -800k) and each of seeds 0, 1, 2: the late mean of strict
success and of collisions over its snapshots at 480k-800k, against the baseline's (the
reference's own 800k runs, `trk-ddpg3c-u200-r25-o50-g0.95-800k`). An arm is promoted when it
raises strict success and lowers collisions on every one of the three seeds. An arm with a seed
not finished (fewer than the five late snapshots) is "incomplete" and never promoted. Prints one
line per arm and seed, then the verdict; exits 0 (the rule decides, the exit status does not).
"""
import csv
import statistics
import sys

BASELINE = "trk-ddpg3c-u200-r25-o50-g0.95-800k"
LATE = (480_000, 560_000, 640_000, 720_000, 800_000)
SEEDS = (0, 1, 2)


def late_means(rows, stem):
    """{seed: (strict, collisions)} over the late snapshots, for the seeds that have all five."""
    out = {}
    for seed in SEEDS:
        name = f"{stem}-s{seed}"
        by_step = {int(r["steps"]): r for r in rows if r["variant"] == name}
        if all(s in by_step for s in LATE):
            out[seed] = tuple(
                statistics.fmean(float(by_step[s][k]) for s in LATE)
                for k in ("tracking_success", "collision_rate")
            )
    return out


def main(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    base = late_means(rows, BASELINE)
    if len(base) < len(SEEDS):
        sys.exit(f"{path}: the baseline {BASELINE} lacks seeds {set(SEEDS) - set(base)}")
    stems = sorted(
        {r["variant"].rsplit("-s", 1)[0] for r in rows if r["variant"].startswith("trk-ddpg3c-") and r["variant"].endswith(("-800k-s0", "-800k-s1", "-800k-s2"))}
        - {BASELINE}
    )
    print(f"{'arm':<48} seed  strict (base)     collisions (base)  better on both")
    for stem in stems:
        arm = late_means(rows, stem)
        wins = []
        for seed in SEEDS:
            if seed not in arm:
                print(f"{stem:<48} {seed:>4}  not finished")
                continue
            (s, c), (bs, bc) = arm[seed], base[seed]
            win = s > bs and c < bc
            wins.append(win)
            print(f"{stem:<48} {seed:>4}  {100*s:5.1f} % ({100*bs:5.1f})  {100*c:5.1f} % ({100*bc:5.1f})   {'yes' if win else 'no'}")
        if len(wins) < len(SEEDS):
            verdict = "incomplete" if all(wins) else "not promoted (a finished seed fails)"
        else:
            verdict = "PROMOTED" if all(wins) else "not promoted"
        print(f"{stem:<48}       -> {verdict}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
