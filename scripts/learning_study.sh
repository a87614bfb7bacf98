#!/usr/bin/env bash
# The learning study of issue 12: which reading of Eq. 17's distance, which budget and which
# settings make the agents learn tracking and search on this machine. Each variant is one
# `repro train` with nine snapshots; every snapshot and the final actor are evaluated on the same
# 1,000 episodes (evaluation seed 0) and become rows of work/study/study.csv. Two workers
# (STUDY_WORKERS), one thread each, take the variants in file order; each reads the file afresh
# when it is free, so variants may be added or reordered while the study runs. A stopped study resumes every run
# from its checkpoint and skips the rows already measured.
#
#   scripts/learning_study.sh [VARIANTS_FILE]
#
# VARIANTS_FILE (default scripts/learning_study.variants) has one variant a line:
#   name task algorithm hidden seed steps [extra repro-train flags …]
# Then `repro plot-study work/study/study.csv --task tracking --out results/study/tracking.png`
# (`--only PREFIX,...` draws just the variants named so).
set -euo pipefail
cd "$(dirname "$0")/.."
variants=${1:-scripts/learning_study.variants}
bin=${REPRO:-target/release/repro}
[ -x "$bin" ] || cargo build --release --quiet
out=work/study
mkdir -p "$out"
# The table of every evaluated snapshot; copy it to results/study/ to commit it.
csv=$out/study.csv
# On another machine (work/ is not committed) the study goes on from the committed table: a
# variant whose final row is there is done.
[ -f "$csv" ] || [ ! -f results/study/study.csv ] || cp results/study/study.csv "$csv"
[ -f "$csv" ] || echo "variant,task,algorithm,hidden,seed,flags,steps,collision_rate,tracking_success,reached,found,coverage,mean_return" > "$csv"
# Claims of an earlier, stopped study (their worker is gone): their runs resume. A claim of a
# study still running is kept, so a second study started beside it (more workers) takes
# other variants.
for claim in "$out"/*.claim; do
  [ -d "$claim" ] || continue
  pid=$(cat "$claim/pid" 2> /dev/null || true)
  if [ -z "$pid" ] || ! kill -0 "$pid" 2> /dev/null; then rm -rf "$claim"; fi
done

one() {
  local name=$1 task=$2 algorithm=$3 hidden=$4 seed=$5 steps=$6
  shift 6
  local flags="$*" dir="$out/$name"
  local every=$(( steps / 10 )) snaps=()
  for k in 1 2 3 4 5 6 7 8 9; do snaps+=("$(( k * every ))"); done
  # shellcheck disable=SC2086 # the extra flags are words
  "$bin" train --task "$task" --algorithm "$algorithm" --steps "$steps" --batch 256 \
    --hidden "$hidden" --seed "$seed" --threads 1 --out "$dir" --eval-episodes 1000 \
    --snapshots "$(IFS=,; echo "${snaps[*]}")" $flags > "$dir.log" 2>&1
  # The evaluation world: the world flags of the training command.
  local world
  world=$(echo "$flags" | grep -o -- '--\(proximity-unit\|target-offset-range\|obstacle-offset-range\|collision-reward\|braking-reward\|dt\|target-within\) [^ ]*' | tr '\n' ' ' || true)
  for at in "${snaps[@]}" "$steps"; do
    local actor="$dir/actor-$at.safetensors"
    [ "$at" = "$steps" ] && actor="$dir/actor.safetensors"
    grep -q "^$name,.*,$at," "$csv" && continue
    # shellcheck disable=SC2086
    "$bin" evaluate --task "$task" --policy "$actor" --episodes 1000 --seed 0 --threads 1 \
      --out "$dir/eval-$at.yaml" $world > /dev/null
    python3 - "$dir/eval-$at.yaml" "$name,$task,$algorithm,${hidden/,/-},$seed,${flags// /_},$at" >> "$csv" <<'PY'
import sys, yaml
m = yaml.safe_load(open(sys.argv[1]))
rate = lambda k: f"{m[k]['rate']:.4f}" if k in m else ""
print(",".join([sys.argv[2], rate("collisions"), rate("tracking_success"), rate("reached"),
                rate("found"), f"{m['coverage']:.4f}", f"{m['mean_return']:.2f}"]))
PY
  done
  touch "$dir.done"
  echo "done: $name"
}

worker() {
  while true; do
    local line="" name
    while read -r candidate; do
      read -r name _ _ _ _ steps _ <<< "$candidate"
      [ -e "$out/$name.done" ] && continue
      grep -q "^$name,.*,$steps," "$csv" && continue
      mkdir "$out/$name.claim" 2> /dev/null || continue
      echo "$BASHPID" > "$out/$name.claim/pid"
      line=$candidate
      break
    done < <(grep -v '^\s*\(#\|$\)' "$variants")
    [ -n "$line" ] || return 0
    # shellcheck disable=SC2086 # a variant line is words
    one $line
  done
}

for _ in $(seq "${STUDY_WORKERS:-2}"); do worker & done
wait
column -s, -t < "$csv"
