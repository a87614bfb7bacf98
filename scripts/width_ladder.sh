#!/usr/bin/env bash
# Issue 22's width ladder: tracking in the reference world with wider networks (128-128, and
# Table 2's 400-300), 400k steps, batch 256. Each rung's runs are exactly the runs of a manifest
# profile (`wide128`, `wide400` in experiments/table6.yaml: the same training spec, so the same
# run name); here they are trained with nine snapshots, and every snapshot is evaluated on the
# study's 1,000 episodes (evaluation seed 0) as soon as it is written, so that a run still
# training already answers part of the question. A stopped ladder resumes every run from its
# checkpoint and skips what is measured.
#
#   scripts/width_ladder.sh LANE...      LANE = hidden:algorithm:seed, e.g. 400,300:ddpg3c:0
#
# Lanes run one after another, each on THREADS threads (default 1; the bytes are the same on
# one or two); run the script twice for two lanes side by side.
# Snapshot rows go to work/wide/study-rows.csv, in the learning study's format. `scripts/width_ladder.sh --adopt` copies the
# finished runs into results/<profile>/runs/; then `repro run experiments/table6.yaml --profile
# <profile>` evaluates and locks them once all of a profile's runs are there.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${REPRO:-target/release/repro}
# Training resumes with the binary it started with (a copy kept beside the runs), so that a
# rebuild while a run trains changes none of its bytes; snapshots are evaluated with `bin`.
trainer_bin=work/wide/repro-train
out=work/wide
mkdir -p "$out"
[ -x "$trainer_bin" ] || cp "$bin" "$trainer_bin"
# Rows in the learning study's format (results/study/study.csv), one per snapshot, each variant
# named as the study names the reference's setting, with the widths (…-g0.95-h128x128-s0).
csv=$out/study-rows.csv
[ -f "$csv" ] || echo "variant,task,algorithm,hidden,seed,flags,steps,collision_rate,tracking_success,reached_any,reached_safely,found,coverage,mean_return" > "$csv"
# The reference world (experiments/table6.yaml's reference profile) and its evaluation world.
world=(--proximity-unit 200 --target-offset-range 25 --obstacle-offset-range 50)
steps=400000
snaps=40000,80000,120000,160000,200000,240000,280000,320000,360000

# A lane's fields are checked before any of them reaches a command: no data is evaluated.
lane_dir() {
  local hidden=$1 algorithm=$2 seed=$3
  [[ $hidden =~ ^[0-9]+(,[0-9]+)*$ ]] || { echo "bad hidden widths: $hidden" >&2; exit 2; }
  [[ $algorithm =~ ^(ddpg|td3|ddpg3c)$ ]] || { echo "bad algorithm: $algorithm" >&2; exit 2; }
  [[ $seed =~ ^[0-9]+$ ]] || { echo "bad seed: $seed" >&2; exit 2; }
  echo "$out/tracking-$algorithm-s$seed-h${hidden//,/-}"
}

# Evaluates every snapshot of `dir` not yet measured.
measure() {
  local dir=$1 hidden=$2 algorithm=$3 seed=$4 actor at variant flags
  # The study's name of the reference's setting, with the widths: trk-…-g0.95-h128x128-s0.
  variant=trk-$algorithm-u200-r25-o50-g0.95-h${hidden//,/x}-s$seed
  flags="${world[*]} --gamma 0.95"
  # The snapshots, and the final actor as the last point.
  for actor in "$dir"/actor-*.safetensors "$dir"/actor.safetensors; do
    [ -f "$actor" ] || continue
    at=${actor##*/actor-}
    at=${at%.safetensors}
    [ "$actor" = "$dir/actor.safetensors" ] && at=$steps
    [[ $at =~ ^[0-9]+$ ]] || continue
    grep -q "^$variant,.*,$at," "$csv" && continue
    "$bin" evaluate --task tracking --policy "$actor" --episodes 1000 --seed 0 --threads 1 \
      --out "$dir/eval-$at.yaml" "${world[@]}" > /dev/null 2>&1
    python3 - "$dir/eval-$at.yaml" "$variant,tracking,$algorithm,${hidden//,/-},$seed,${flags// /_},$at" >> "$csv" <<'PY'
import sys, yaml
m = yaml.safe_load(open(sys.argv[1]))
rate = lambda k: f"{m[k]['rate']:.4f}" if k in m else ""
print(",".join([sys.argv[2], rate("collisions"), rate("tracking_success"), rate("reached_any"),
                rate("reached_safely"), rate("found"), f"{m['coverage']:.4f}",
                f"{m['mean_return']:.2f}"]))
PY
  done
}

# Each finished run goes into its profile's store under its run name (the sha256 of its
# spec.yaml, as `repro run` names it), without its snapshots and their evaluations.
adopt() {
  local dir profile algorithm seed id dest f
  for dir in "$out"/tracking-*-h*; do
    [ -f "$dir/metrics.yaml" ] || continue
    case ${dir##*-h} in 128-128) profile=wide128 ;; 400-300) profile=wide400 ;; *) continue ;; esac
    algorithm=$(sed -n 's/^algorithm: //p' "$dir/spec.yaml")
    seed=$(sed -n 's/^seed: //p' "$dir/spec.yaml")
    id=$(sha256sum < "$dir/spec.yaml" | cut -c1-12)
    dest=results/$profile/runs/tracking-$algorithm-s$seed-$id
    [ -e "$dest" ] && continue
    rm -rf "$dest.adopting"
    mkdir -p "$dest.adopting"
    for f in actor.safetensors critics.safetensors episodes.csv q.csv spec.yaml provenance.yaml metrics.yaml; do
      cp "$dir/$f" "$dest.adopting/$f"
    done
    mv "$dest.adopting" "$dest"
    echo "adopted $dir as $dest"
  done
}

if [ "${1:-}" = "--adopt" ]; then
  adopt
  exit 0
fi

for lane in "$@"; do
  IFS=: read -r hidden algorithm seed <<< "$lane"
  dir=$(lane_dir "$hidden" "$algorithm" "$seed")
  mkdir -p "$dir"
  if [ ! -f "$dir/metrics.yaml" ]; then
    "$trainer_bin" train --task tracking --algorithm "$algorithm" --steps "$steps" --batch 256 \
      --hidden "$hidden" --seed "$seed" --threads "${THREADS:-1}" --eval-episodes 10000 --eval-seed 0 \
      --snapshots "$snaps" --gamma 0.95 "${world[@]}" --out "$dir" > "$dir.log" 2>&1 &
    trainer=$!
    while kill -0 "$trainer" 2> /dev/null; do
      measure "$dir" "$hidden" "$algorithm" "$seed"
      sleep 60
    done
    wait "$trainer"
  fi
  measure "$dir" "$hidden" "$algorithm" "$seed"
  echo "done: $dir"
done
