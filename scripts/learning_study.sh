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
[ -f "$variants" ] || { echo "$variants: no such variants file" >&2; exit 2; }
bin=${REPRO:-target/release/repro}
[ -x "$bin" ] || cargo build --release --quiet
# The world flags the binary declares (`repro world`: --proximity-unit, --dt, …): a variant's
# evaluation runs in the world its training flags set.
mapfile -t world_flags < <("$bin" world | cut -f1)
# The world flags among a training command's extra words, each with its value.
world_of() {
  local words=("$@") kept=() i f
  for ((i = 0; i + 1 < ${#words[@]}; i++)); do
    for f in "${world_flags[@]}"; do
      [ "${words[i]}" = "$f" ] && kept+=("$f" "${words[i + 1]}")
    done
  done
  echo "${kept[*]}"
}
# The study's folder (STUDY_OUT, default work/study).
out=${STUDY_OUT:-work/study}
mkdir -p "$out"
# The table of every evaluated snapshot; copy it to results/study/ to commit it.
csv=$out/study.csv
# On another machine (work/ is not committed) the study goes on from the committed table: a
# variant whose final row is there is done.
[ -f "$csv" ] || [ ! -f results/study/study.csv ] || cp results/study/study.csv "$csv"
[ -f "$csv" ] || echo "variant,task,algorithm,hidden,seed,flags,steps,collision_rate,tracking_success,reached_any,reached_safely,found,coverage,mean_return" > "$csv"
# Claims of an earlier, stopped study (their worker is gone): their runs resume. A claim of a
# study still running is kept, so a second study started beside it (more workers) takes
# other variants.
for claim in "$out"/*.claim; do
  [ -d "$claim" ] || continue
  pid=$(cat "$claim/pid" 2> /dev/null || true)
  if [ -z "$pid" ] || ! kill -0 "$pid" 2> /dev/null; then rm -rf "$claim"; fi
done

# A variant's fields are checked before any of them reaches a command, a path or arithmetic:
# no data is evaluated by the shell, and a name is one plain path component.
check_variant() {
  local name=$1 task=$2 algorithm=$3 hidden=$4 seed=$5 steps=$6 word
  shift 6
  [[ $name =~ ^[A-Za-z0-9][A-Za-z0-9._+-]*$ && $name != *..* ]] || { echo "$variants: bad variant name: $name" >&2; return 1; }
  [[ $task =~ ^(search|tracking|single_stage)$ ]] || { echo "$variants: $name: bad task: $task" >&2; return 1; }
  [[ $algorithm =~ ^(ddpg|td3|ddpg3c)$ ]] || { echo "$variants: $name: bad algorithm: $algorithm" >&2; return 1; }
  [[ $hidden =~ ^[0-9]{1,5}(,[0-9]{1,5}){0,7}$ ]] || { echo "$variants: $name: bad hidden widths: $hidden" >&2; return 1; }
  [[ $seed =~ ^[0-9]{1,18}$ ]] || { echo "$variants: $name: bad seed: $seed" >&2; return 1; }
  [[ $steps =~ ^[1-9][0-9]{0,9}$ ]] || { echo "$variants: $name: bad steps: $steps" >&2; return 1; }
  for word in "$@"; do
    [[ $word =~ ^--[a-z][a-z-]*$ || $word =~ ^-?[0-9][0-9.eE+-]*$ ]] || { echo "$variants: $name: bad flag word: $word" >&2; return 1; }
  done
}

one() {
  check_variant "$@" || return 1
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
  # shellcheck disable=SC2086 # the extra flags are words
  world=$(world_of $flags)
  for at in "${snaps[@]}" "$steps"; do
    local actor="$dir/actor-$at.safetensors"
    [ "$at" = "$steps" ] && actor="$dir/actor.safetensors"
    measured "$name" "$at" && continue
    # shellcheck disable=SC2086
    "$bin" evaluate --task "$task" --policy "$actor" --episodes 1000 --seed 0 --threads 1 \
      --out "$dir/eval-$at.yaml" $world > /dev/null
    python3 - "$dir/eval-$at.yaml" "$name,$task,$algorithm,${hidden//,/-},$seed,${flags// /_},$at" >> "$csv" <<'PY'
import sys, yaml
m = yaml.safe_load(open(sys.argv[1]))
rate = lambda k: f"{m[k]['rate']:.4f}" if k in m else ""
print(",".join([sys.argv[2], rate("collisions"), rate("tracking_success"), rate("reached_any"),
                rate("reached_safely"),
                rate("found"), f"{m['coverage']:.4f}", f"{m['mean_return']:.2f}"]))
PY
  done
  touch "$dir.done"
  echo "done: $name"
}

# Whether the study's CSV has a row of variant $1 at $2 steps: the name and the steps compared
# as text, field by field (a name is never a pattern: `a.b` is not `aXb`).
measured() {
  awk -F, -v name="$1" -v steps="$2" '$1 == name && $7 == steps { found = 1 } END { exit !found }' "$csv"
}

worker() {
  while true; do
    local line="" name steps
    local -a fields
    while read -r candidate; do
      # Words without globbing or any other expansion.
      read -ra fields <<< "$candidate"
      check_variant "${fields[@]}" || exit 2
      name=${fields[0]} steps=${fields[5]}
      [ -e "$out/$name.done" ] && continue
      measured "$name" "$steps" && continue
      mkdir "$out/$name.claim" 2> /dev/null || continue
      echo "$BASHPID" > "$out/$name.claim/pid"
      line=$candidate
      break
    done < <(grep -v '^\s*\(#\|$\)' "$variants")
    [ -n "$line" ] || return 0
    read -ra fields <<< "$line"
    one "${fields[@]}"
  done
}

workers=${STUDY_WORKERS:-2}
[[ $workers =~ ^[1-9][0-9]?$ ]] || { echo "STUDY_WORKERS: not a count of workers: $workers" >&2; exit 2; }
# Every line checked before any work (a worker checks again what it reads later).
while read -ra fields; do
  check_variant "${fields[@]}" || exit 2
done < <(grep -v '^\s*\(#\|$\)' "$variants")
pids=()
for _ in $(seq "$workers"); do
  worker &
  pids+=("$!")
done
status=0
for pid in "${pids[@]}"; do wait "$pid" || status=$?; done
column -s, -t < "$csv"
exit "$status"
