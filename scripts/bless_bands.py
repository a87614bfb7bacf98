#!/usr/bin/env python3
"""Re-bless the regression bands of one profile from its report's tables, or measure how often
such bands raise a false alarm.

    python3 scripts/bless_bands.py reference   # after `repro report --profile reference`
    python3 scripts/bless_bands.py reference reached_safely steps_to_track   # those metrics only
    python3 scripts/bless_bands.py --measure results/reference   # bless on seeds 0-4, check 5-9

A profile band is used where compare-lock cannot compare bytes (another CPU kernel trains
otherwise, like other seeds): it is a prediction interval for the mean of a rerun of the
profile's n seeds,

    mean +- t(1 - a/2, n - 1) * s * sqrt(1/n + 1/n),

s the seeds' standard deviation, with a = 0.05 / K per cell, K the profile's checked cells
(Bonferroni): a rerun of an unchanged profile leaves some band of the profile with probability
at most 5 %. Rates are clipped to [0, 1], step counts to [0, inf); a half-width is at least
half a point for a rate, 1 % of the mean for other metrics (cells whose seeds agree exactly, 0.0 % tracking say). A profile
of one seed has no spread to predict from: its band is the cell's interval widened by half its
width plus a floor per metric (rates 0.05; convergence_reward 20 % of |mean| + 10;
convergence_step 25 % of the mean + 1000; steps 20 % of the mean + 10).

--measure blesses on the seeds 0-4 of each checked cell and checks the mean of seeds 5-9 against
the band (and the other way round), at the profile's Bonferroni level and at a = 0.05 per cell,
and prints how many cells left their bands against how many the level predicts.
Needs scipy (t quantiles). Say why in the commit that re-blesses (see docs/CHOICES.md).
"""
import csv
import math
import pathlib
import re
import statistics
import sys

from scipy import stats

RATES = {"collision_rate", "tracking_success", "reached_safely", "coverage"}
# Counts of steps: never negative.
STEPS = {"convergence_step", "steps_to_find", "steps_to_track"}
FAMILY_ALPHA = 0.05
CHECK = re.compile(r"(\s*- \{row: (\w+), metric: (\w+), paper: [^,]+, bands: \{)(.*)(\}\}\s*)$")


def floor(metric, mean):
    if metric in RATES:
        return 0.05
    if metric == "convergence_reward":
        return 0.2 * abs(mean) + 10
    if metric == "convergence_step":
        return 0.25 * abs(mean) + 1000
    return 0.2 * abs(mean) + 10


def prediction(metric, values, alpha, rerun=None):
    """The band for the mean of a rerun of `rerun` seeds (default: as many as `values`)."""
    n, m = len(values), rerun or len(values)
    mean = statistics.fmean(values)
    half = stats.t.ppf(1 - alpha / 2, n - 1) * statistics.stdev(values) * math.sqrt(1 / n + 1 / m)
    half = max(half, 0.005 if metric in RATES else 0.01 * abs(mean))
    return clip(metric, mean - half, mean + half)


def widened(metric, mean, low, high):
    w = (high - low) / 2 + floor(metric, mean)
    return clip(metric, low - w, high + w)


def clip(metric, lo, hi):
    if metric in RATES:
        lo, hi = max(0.0, lo), min(1.0, hi)
    if metric in STEPS:
        lo = max(0.0, lo)
    digits = 4 if metric in RATES else 1
    return round(lo, digits), round(hi, digits)


def finite(values):
    return values and all(v not in ("", None) and math.isfinite(float(v)) for v in values)


def read_csv(path):
    with path.open(encoding="utf-8-sig") as f:
        return list(csv.DictReader(f))


def seed_values(tables, stem):
    """(row, metric) -> {seed: value} of a manifest's per-seed table."""
    path = tables / f"{stem}.seeds.csv"
    out = {}
    for r in read_csv(path) if path.exists() else []:
        if r["seed"] and finite([r["value"]]):
            out.setdefault((r["row"], r["metric"]), {})[int(r["seed"])] = float(r["value"])
    return out


def checked_cells(manifests):
    """(manifest, [(line match or None, line)]) for every manifest."""
    for manifest in manifests:
        lines = manifest.read_text().splitlines(keepends=True)
        yield manifest, [(CHECK.match(line), line) for line in lines]


def found_cells(manifests, tables):
    """(manifest, row, metric, table cell, {seed: value}) of every checked cell with a value (no
    value: runs missing, or an event that never happened; the cell stays unchecked)."""
    found = []
    for manifest, lines in checked_cells(manifests):
        table = tables / f"{manifest.stem}.csv"
        cells = {(r["row"], r["metric"]): r for r in read_csv(table)} if table.exists() else {}
        seeds = seed_values(tables, manifest.stem)
        for m, _ in lines:
            key = m and (m.group(2), m.group(3))
            cell = key and cells.get(key)
            if cell and finite([cell[k] for k in ("mean", "low", "high")]):
                found.append((manifest, *key, cell, seeds.get(key, {})))
    return found


def bless(root, profile, metrics):
    manifests = sorted((root / "experiments").glob("*.yaml"))
    found = found_cells(manifests, root / "results" / profile / "tables")
    alpha = FAMILY_ALPHA / max(1, len(found))
    bands = {}
    for manifest, row, metric, cell, seeds in found:
        if len(seeds) >= 2:
            bands[(manifest, row, metric)] = prediction(metric, list(seeds.values()), alpha)
        else:
            bands[(manifest, row, metric)] = widened(
                metric, float(cell["mean"]), float(cell["low"]), float(cell["high"])
            )
    for manifest, lines in checked_cells(manifests):
        out = []
        for m, line in lines:
            band = m and bands.get((manifest, m.group(2), m.group(3)))
            if not band or (metrics and m.group(3) not in metrics):
                out.append(line)
                continue
            parts = [b.strip() for b in re.split(r",\s*(?=\w+:)", m.group(4)) if b.strip()]
            new = f"{profile}: [{band[0]}, {band[1]}]"
            # In place where the profile has a band, so that a re-bless changes only numbers.
            at = [i for i, b in enumerate(parts) if b.startswith(f"{profile}:")]
            if at:
                parts[at[0]] = new
            else:
                parts.append(new)
            out.append(f"{m.group(1)}{', '.join(parts)}{m.group(5)}")
        manifest.write_text("".join(out))
        if any(key[0] == manifest for key in bands):
            print(f"{manifest.name}: {profile} bands blessed")
    print(f"{len(found)} cells, {sum(len(c[4]) >= 2 for c in found)} by prediction interval at a = {alpha:.5f} each")


def measure(profile_dir):
    """Bless on seeds 0-4, check the mean of 5-9, and the other way round."""
    root = pathlib.Path(__file__).resolve().parent.parent
    halves = (range(0, 5), range(5, 10))
    found = found_cells(sorted((root / "experiments").glob("*.yaml")), profile_dir / "tables")
    cells = [
        (manifest.stem, row, metric, by_seed)
        for manifest, row, metric, _, by_seed in found
        if all(s in by_seed for h in halves for s in h)
    ]
    if not cells:
        sys.exit(f"{profile_dir}: no checked cell has seeds 0-9")
    family = FAMILY_ALPHA / len(found)
    print(f"{len(cells)} of the profile's {len(found)} checked cells have seeds 0-9")
    for alpha, what in ((family, f"Bonferroni over {len(found)} cells"), (0.05, "0.05 a cell")):
        left = []
        for stem, row, metric, by_seed in cells:
            for blessed, checked in (halves, halves[::-1]):
                lo, hi = prediction(metric, [by_seed[s] for s in blessed], alpha)
                mean = statistics.fmean(by_seed[s] for s in checked)
                if not lo <= mean <= hi:
                    left.append(f"{stem} {row} {metric}: {mean:.4g} outside [{lo}, {hi}]")
        trials = 2 * len(cells)
        print(
            f"a = {alpha:.5f} ({what}): {len(left)} of {trials} checks left the band "
            f"({len(left) / trials:.1%}; expected {alpha:.1%})"
        )
        for line in left:
            print(f"  {line}")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--measure":
        measure(pathlib.Path(sys.argv[2]))
    elif len(sys.argv) >= 2 and not sys.argv[1].startswith("-"):
        bless(pathlib.Path(__file__).resolve().parent.parent, sys.argv[1], set(sys.argv[2:]))
    else:
        sys.exit(__doc__)
