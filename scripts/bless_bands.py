#!/usr/bin/env python3
"""Re-bless the regression bands of one profile from its report's tables, or measure how often
such bands raise a false alarm.

    python3 scripts/bless_bands.py reference   # after `repro report --profile reference`:
                                               # rewrites experiments/profiles/bands/reference.yaml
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
import os
import pathlib
import re
import statistics
import sys

import yaml

RATES = {"collision_rate", "tracking_success", "reached_safely", "coverage"}
# Counts of steps: never negative.
STEPS = {"convergence_step", "steps_to_find", "steps_to_track"}
FAMILY_ALPHA = 0.05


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
    # Imported here: checking the arguments needs no scipy.
    from scipy import stats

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


def item_stem(manifest):
    """The paper item of a manifest as its bands file keys it ("Table 6" -> table6)."""
    return manifest["reproduces"]["paper"].lower().replace(" ", "")


def checked_cells(manifests):
    """(manifest path, item stem, [(row, metric)]) for every manifest, in its checks' order."""
    for path in manifests:
        m = yaml.safe_load(path.read_text())
        yield path, item_stem(m), [(c["row"], c["metric"]) for c in m.get("checks", [])]


def found_cells(manifests, tables):
    """(item stem, row, metric, table cell, {seed: value}) of every checked cell with a value (no
    value: runs missing, or an event that never happened; the cell stays unchecked)."""
    found = []
    for path, stem, cells_checked in checked_cells(manifests):
        table = tables / f"{path.stem}.csv"
        cells = {(r["row"], r["metric"]): r for r in read_csv(table)} if table.exists() else {}
        seeds = seed_values(tables, path.stem)
        for key in cells_checked:
            cell = cells.get(key)
            if cell and finite([cell[k] for k in ("mean", "low", "high")]):
                found.append((stem, *key, cell, seeds.get(key, {})))
    return found


def manifests_of(root):
    return sorted((root / "experiments").glob("*.yaml"))


def write_bands(path, bands, order, header):
    """`bands` ({stem: {row: {metric: [lo, hi]}}}) as the bands file `path`, items, rows and
    metrics in the manifests' order (`order`: [(stem, [(row, metric)])]), after `header`."""
    out = list(header)
    for stem, cells in order:
        rows = bands.get(stem, {})
        if not rows:
            continue
        out.append(f"{stem}:\n")
        for row in dict.fromkeys(r for r, _ in cells):
            metrics = rows.get(row, {})
            parts = [f"{m}: [{metrics[m][0]}, {metrics[m][1]}]" for r, m in cells if r == row and m in metrics]
            if parts:
                out.append(f"  {row}: {{{', '.join(parts)}}}\n")
    # Atomically: a temporary file beside it, then a rename.
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text("".join(out))
    os.replace(tmp, path)


def check_profile(root, profile):
    """A profile by name: one the profiles file declares, whose report's tables exist (issue 47:
    the argument was taken as a path, and a misspelt one wrote a bands file of no profile)."""
    declared = yaml.safe_load((root / "experiments" / "profiles" / "profiles.yaml").read_text())
    if not re.fullmatch(r"[a-z0-9-]+", profile) or profile not in declared:
        print(f"bless_bands.py: `{profile}` is not a profile experiments/profiles/profiles.yaml "
              f"declares (it declares {', '.join(declared)})", file=sys.stderr)
        sys.exit(2)
    tables = root / "results" / profile / "tables"
    if not tables.is_dir():
        print(f"bless_bands.py: {tables}: no tables; `repro report --profile {profile}` makes "
              "them", file=sys.stderr)
        sys.exit(2)


def bless(root, profile, metrics):
    check_profile(root, profile)
    manifests = manifests_of(root)
    found = found_cells(manifests, root / "results" / profile / "tables")
    alpha = FAMILY_ALPHA / max(1, len(found))
    path = root / "experiments" / "profiles" / "bands" / f"{profile}.yaml"
    text = path.read_text() if path.exists() else ""
    header = [line for line in text.splitlines(keepends=True) if line.startswith("#")][:2] or [
        f"# The bands of the {profile} profile's checked cells ([low, high] by paper item, row and metric;\n",
        f"# a cell without one is not checked), blessed by `python3 scripts/bless_bands.py {profile}`.\n",
    ]
    bands = yaml.safe_load(text) or {}
    blessed = 0
    for stem, row, metric, cell, seeds in found:
        if metrics and metric not in metrics:
            continue
        if len(seeds) >= 2:
            band = prediction(metric, list(seeds.values()), alpha)
        else:
            band = widened(metric, float(cell["mean"]), float(cell["low"]), float(cell["high"]))
        bands.setdefault(stem, {}).setdefault(row, {})[metric] = list(band)
        blessed += 1
    order = [(stem, cells) for _, stem, cells in checked_cells(manifests)]
    order.sort(key=lambda o: (not o[0].startswith("table"), int("".join(c for c in o[0] if c.isdigit()))))
    write_bands(path, bands, order, header)
    print(f"{path.relative_to(root)}: {blessed} bands blessed")
    print(f"{len(found)} cells, {sum(len(c[4]) >= 2 for c in found)} by prediction interval at a = {alpha:.5f} each")


def measure(profile_dir):
    """Bless on seeds 0-4, check the mean of 5-9, and the other way round."""
    root = pathlib.Path(__file__).resolve().parent.parent
    halves = (range(0, 5), range(5, 10))
    found = found_cells(manifests_of(root), profile_dir / "tables")
    cells = [
        (stem, row, metric, by_seed)
        for stem, row, metric, _, by_seed in found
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
