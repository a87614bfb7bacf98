#!/usr/bin/env python3
"""Why a run is or is not converged by SPEC §5's rule (the report says only which): the parts
of the rule for each run's smoothed reward curve (episodes.csv, EMA s = 0.95), as
`stats::Convergence::of` computes them (docs/LEARNING.md, the paper's step budget, quotes it).

    python3 scripts/convergence_detail.py RUN_DIR ...
    e.g. python3 scripts/convergence_detail.py results/long-reference/runs/*

Per run: the convergence reward (the curve's mean over the last 10 % of the budget), the band's
half-width (5 % of the curve's range), the mean over the 10 % before (rising when the reward
exceeds it by more than the half-width), the convergence step (where the curve enters the band
for good; in the last 10 % means not converged) and the share of the second half's points that
lie outside the band.
"""
import csv
import pathlib
import re
import sys

S = 0.95


def detail(run):
    total = int(re.search(r"^steps: (\d+)$", (run / "spec.yaml").read_text(), re.M).group(1))
    steps, smoothed, y = [], [], None
    with open(run / "episodes.csv") as f:
        for row in csv.DictReader(f):
            x = float(row["return"])
            y = x if y is None else S * y + (1 - S) * x
            steps.append(int(row["step"]))
            smoothed.append(y)
    tail_from = total - total // 10
    tail = [y for s, y in zip(steps, smoothed) if s > tail_from]
    reward = sum(tail) / len(tail)
    half = 0.05 * (max(smoothed) - min(smoothed))
    first_inside = len(smoothed)
    while first_inside > 0 and abs(smoothed[first_inside - 1] - reward) <= half:
        first_inside -= 1
    step = steps[first_inside] if first_inside < len(steps) else total
    before = [y for s, y in zip(steps, smoothed) if tail_from - total // 10 < s <= tail_from]
    before_mean = sum(before) / len(before)
    late = [y for s, y in zip(steps, smoothed) if s > total // 2]
    outside = sum(abs(y - reward) > half for y in late) / len(late)
    converged = step <= tail_from and reward - before_mean <= half
    print(
        f"{run.name}: reward {reward:.1f}, band ±{half:.1f} (range {min(smoothed):.1f} to "
        f"{max(smoothed):.1f}), 10 % before {before_mean:.1f}, step {step:,} of {total:,}, "
        f"second half outside the band {100 * outside:.0f} %: "
        f"{'converged' if converged else 'not converged'}"
    )


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for arg in sys.argv[1:]:
        detail(pathlib.Path(arg))
