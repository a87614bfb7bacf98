#!/usr/bin/env bash
# How much a tracking actor steers towards the target (docs/LEARNING.md): the mean cosine between
# its thrust and the UAV→target direction, its mean speed and mean distance to the target, over
# rollouts of evaluation episodes 0..N−1 (seed 0).
#   scripts/thrust_alignment.sh DIR/actor.safetensors [episodes]
set -euo pipefail
cd "$(dirname "$0")/.."
actor=$1 n=${2:-8}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cargo build --release --quiet
for ((e = 0; e < n; e++)); do
  target/release/repro rollout --task tracking --seed 0 --episode "$e" --policy "$actor" \
    --trace "$tmp/$e.csv" 2>/dev/null
done
python3 - "$tmp" "$n" <<'PY'
import csv, math, sys
cos, speed, dist = [], [], []
for e in range(int(sys.argv[2])):
    for r in list(csv.DictReader(open(f"{sys.argv[1]}/{e}.csv")))[1:]:
        fx, fy = float(r["force_x"]), float(r["force_y"])
        dx, dy = float(r["target_x"]) - float(r["uav_x"]), float(r["target_y"]) - float(r["uav_y"])
        n = math.hypot(fx, fy) * math.hypot(dx, dy)
        if n > 0:
            cos.append((fx * dx + fy * dy) / n)
        speed.append(math.hypot(float(r["uav_vx"]), float(r["uav_vy"])))
        dist.append(math.hypot(dx, dy))
mean = lambda xs: sum(xs) / len(xs)
print(f"cosine(thrust, target direction): {mean(cos):.3f}")
print(f"mean speed: {mean(speed):.1f} m/s")
print(f"mean distance to target: {mean(dist):.0f} m")
PY
