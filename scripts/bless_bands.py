#!/usr/bin/env python3
"""Re-bless the regression bands of one profile from its report's tables.

    python3 scripts/bless_bands.py reference   # after `repro report --profile reference`
    python3 scripts/bless_bands.py reference reached_safely steps_to_track   # those metrics only

For every checked cell of every manifest, sets `bands.<profile>` to our 95 % interval widened
on each side by half its width plus a floor per metric, so that a re-run on another CPU kernel
(which trains differently, like another seed) stays inside while a real change of results
leaves it:
  rates (collision_rate, tracking_success, reached_safely, coverage): floor 0.05, clipped to [0, 1];
  convergence_reward: floor 20 % of |mean| + 10;  convergence_step: floor 25 % of the mean + 1000;
  steps_to_find, steps_to_track: floor 20 % of the mean + 10.
Say why in the commit that re-blesses (see docs/CHOICES.md).
"""
import csv
import math
import pathlib
import re
import sys

RATES = {"collision_rate", "tracking_success", "reached_safely", "coverage"}


def floor(metric, mean):
    if metric in RATES:
        return 0.05
    if metric == "convergence_reward":
        return 0.2 * abs(mean) + 10
    if metric == "convergence_step":
        return 0.25 * abs(mean) + 1000
    return 0.2 * abs(mean) + 10


def band(metric, mean, low, high):
    w = (high - low) / 2 + floor(metric, mean)
    lo, hi = low - w, high + w
    if metric in RATES:
        lo, hi = max(0.0, lo), min(1.0, hi)
    digits = 4 if metric in RATES else 1
    return round(lo, digits), round(hi, digits)


def main(profile, metrics):
    root = pathlib.Path(__file__).resolve().parent.parent
    tables = root / "results" / profile / "tables"
    for manifest in sorted((root / "experiments").glob("*.yaml")):
        table = tables / f"{manifest.stem}.csv"
        if not table.exists():
            continue
        with table.open(encoding="utf-8-sig") as f:
            cells = {(r["row"], r["metric"]): r for r in csv.DictReader(f)}
        text = manifest.read_text()
        out = []
        for line in text.splitlines(keepends=True):
            m = re.match(r"(\s*- \{row: (\w+), metric: (\w+), paper: [^,]+, bands: \{)(.*)(\}\}\s*)$", line)
            cell = m and cells.get((m.group(2), m.group(3)))
            # No value (runs missing, or an event that never happened): the cell stays unchecked.
            values = cell and [cell[k] for k in ("mean", "low", "high")]
            if not cell or not all(values) or not all(math.isfinite(float(v)) for v in values):
                out.append(line)
                continue
            lo, hi = band(m.group(3), float(cell["mean"]), float(cell["low"]), float(cell["high"]))
            if metrics and m.group(3) not in metrics:
                out.append(line)
                continue
            bands = [b.strip() for b in re.split(r",\s*(?=\w+:)", m.group(4)) if b.strip()]
            new = f"{profile}: [{lo}, {hi}]"
            # In place where the profile has a band, so that a re-bless changes only numbers.
            at = [i for i, b in enumerate(bands) if b.startswith(f"{profile}:")]
            if at:
                bands[at[0]] = new
            else:
                bands.append(new)
            out.append(f"{m.group(1)}{', '.join(bands)}{m.group(5)}")
        manifest.write_text("".join(out))
        print(f"{manifest.name}: {profile} bands blessed")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1], set(sys.argv[2:]))
