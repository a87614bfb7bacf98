#!/usr/bin/env bash
# How learning depends on budget on this machine (issue 3): DDPG-3C, batch 256, on tracking and
# search, evaluated on 1,000 episodes (evaluation seed 0) after 50k, 100k and 200k env steps, for
# three network sizes. Tracking and search run side by side, one thread each. Runs resume from
# their checkpoints if stopped. Output under work/budget/ (ignored by git); prints one table row
# per (task, network, budget).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/repro
out=work/budget
mkdir -p "$out"

lane() {
  local task=$1
  for net in 64,64 128,128 400,300; do
    # 400-300 costs ~45 ms an update here: 50k steps only (about 40 minutes).
    local steps=200000 snaps=(--snapshots 50000,100000)
    [ "$net" = 400,300 ] && steps=50000 snaps=()
    local dir="$out/$task-${net/,/-}"
    local started=$(date +%s.%N)
    "$bin" train --task "$task" --algorithm ddpg3c --steps "$steps" --batch 256 --hidden "$net" \
      --seed 0 --threads 1 --out "$dir" --eval-episodes 1000 "${snaps[@]}" \
      > "$dir.log" 2>&1
    echo "$(date +%s.%N) $started" > "$dir.time"
  done
}

lane tracking & lane search & wait

printf '| task | network | steps | collisions | tracking success | coverage | mean return |\n|---|---|---|---|---|---|---|\n'
for task in tracking search; do
  for net in 64-64 128-128 400-300; do
    dir="$out/$task-$net"
    for snap in "$dir"/actor-*.safetensors "$dir"/actor.safetensors; do
      [ -f "$snap" ] || continue
      steps=$(basename "$snap" .safetensors | sed 's/actor-//; s/^actor$/final/')
      "$bin" evaluate --task "$task" --policy "$snap" --episodes 1000 --seed 0 --out "$snap.metrics.yaml" > /dev/null
      python3 - "$snap.metrics.yaml" "$task" "$net" "$steps" <<'PY'
import sys, yaml
m = yaml.safe_load(open(sys.argv[1]))
pct = lambda r: f"{100*r['rate']:.1f} %"
print(f"| {sys.argv[2]} | {sys.argv[3]} | {sys.argv[4]} | {pct(m['collisions'])} | {pct(m['tracking_success'])} | {100*m['coverage']:.1f} % | {m['mean_return']:.1f} |")
PY
    done
  done
done
