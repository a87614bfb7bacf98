#!/usr/bin/env python3
"""Do the wider networks' critics overestimate? Each run's mean TD target (q.csv's `mean_y`)
beside its training episodes' collision share and length, over the 20k env steps before each
checkpoint (docs/LEARNING.md wave 6 quotes it).

    python3 scripts/q_by_width.py LABEL=RUN_DIR ...
    e.g. python3 scripts/q_by_width.py 64-64=results/reference/runs/tracking-ddpg3c-s0-c9ee7bb1e07f \\
             400-300=work/wide/tracking-ddpg3c-s0-h400-300

A critic that overestimates shows a target that grows away from what its episodes earn; one that
only learns slower shows a lower target with its lower returns.
"""
import csv
import sys

WINDOW = 20_000
AT = (100_000, 200_000, 300_000, 400_000)


def window(rows, at):
    """The rows whose `step` falls in the WINDOW env steps up to `at`."""
    return [r for r in rows if at - WINDOW < int(r["step"]) <= at]


def main(args):
    if not args or any("=" not in a for a in args):
        sys.exit(__doc__)
    print("| run | " + " | ".join(f"{at // 1000}k: target / collided / length" for at in AT) + " |")
    print("|---|" + "---|" * len(AT))
    for arg in args:
        label, run = arg.split("=", 1)
        with open(f"{run}/q.csv") as f:
            q = list(csv.DictReader(f))
        with open(f"{run}/episodes.csv") as f:
            episodes = list(csv.DictReader(f))
        cells = []
        for at in AT:
            qs, eps = window(q, at), window(episodes, at)
            if not qs or not eps:
                cells.append("—")
                continue
            target = sum(float(r["mean_y"]) for r in qs) / len(qs)
            collided = sum(int(r["collided"]) for r in eps) / len(eps)
            length = sum(int(r["length"]) for r in eps) / len(eps)
            cells.append(f"{target:.1f} / {collided:.0%} / {length:.0f}")
        print(f"| {label} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
