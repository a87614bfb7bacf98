#!/usr/bin/env bash
# The throughput of a sweep: two independent training runs (the reference shape: DDPG-3C,
# search, 64-64, batch 256; 8,000 steps each) one after another with two threads each, against
# side by side with one thread each (what `repro run --jobs 2` does). Prints
# `sweep.jobs2_over_sequential_t2: R` (> 1: side by side is faster) and checks that both ways
# give the same actors. REPRO defaults to target/release/repro.
set -euo pipefail
cd "$(dirname "$0")/.."
repro=${REPRO:-target/release/repro}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
run() {
    "$repro" train --task search --algorithm ddpg3c --steps 8000 --warmup 1000 --hidden 64,64 \
        --batch 256 --seed "$1" --threads "$2" --out "$dir/$3-s$1" --eval-episodes 10 >/dev/null 2>&1
}
t0=$(date +%s.%N)
run 1 2 seq
run 2 2 seq
t1=$(date +%s.%N)
run 1 1 par &
run 2 1 par &
wait
t2=$(date +%s.%N)
for s in 1 2; do
    cmp -s "$dir/seq-s$s/actor.safetensors" "$dir/par-s$s/actor.safetensors" ||
        { echo "seed $s: one and two threads gave different actors" >&2; exit 1; }
done
awk -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN {
    printf "sweep.sequential_t2: %.1f s\nsweep.jobs2_t1: %.1f s\nsweep.jobs2_over_sequential_t2: %.2f\n", b - a, c - b, (b - a) / (c - b)
}'
