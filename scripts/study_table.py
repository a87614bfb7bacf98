#!/usr/bin/env python3
"""The learning study's table for docs/LEARNING.md: per variant of work/study/study.csv, its
last snapshot and its snapshot of best strict tracking success (search: best coverage), as
Markdown rows. Usage: scripts/study_table.py [work/study/study.csv]"""
import csv
import sys

path = sys.argv[1] if len(sys.argv) > 1 else "work/study/study.csv"
rows = list(csv.DictReader(open(path)))
variants = {}
for r in rows:
    variants.setdefault(r["variant"], []).append(r)

pct = lambda x: f"{100 * float(x):.1f} %" if x else ""
print("| variant | algorithm | seed | settings | snapshot | steps | collisions | tracking success | reached | coverage |")
print("|---|---|---|---|---|---|---|---|---|---|")
for name, snaps in variants.items():
    snaps.sort(key=lambda r: int(r["steps"]))
    task = snaps[0]["task"]
    key = "coverage" if task == "search" else "tracking_success"
    best = max(snaps, key=lambda r: (float(r[key] or 0), -int(r["steps"])))
    last = snaps[-1]
    settings = snaps[0]["flags"].replace("_", " ").replace("--", "").strip() or "SPEC"
    for label, r in (("last", last), ("best", best)):
        if label == "best" and r is last:
            continue
        print(
            f"| {name} | {r['algorithm']} | {r['seed']} | {settings} | {label} | {int(r['steps']) // 1000}k "
            f"| {pct(r['collision_rate'])} "
            f"| {pct(r['tracking_success']) if task != 'search' else ''} "
            f"| {pct(r['reached_any']) if task != 'search' else ''} "
            f"| {pct(r['coverage']) if task == 'search' else ''} |"
        )
